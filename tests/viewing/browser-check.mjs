// The browser page of uavrelay-view in headless Chromium (Debian chromium, driven by
// npm playwright-core): after a mission, the page must show its last step where the
// trace has it, in its own state and in the pixels of its canvas; and a screenshot.
//   node browser-check.mjs http://HOST:PORT/ TRACE.csv OUT.png
import fs from "node:fs";
import { chromium } from "playwright-core";

const [url, tracePath, png] = process.argv.slice(2);
const fail = (msg) => {
  console.error(`browser-check: ${msg}`);
  process.exit(1);
};
const lines = fs.readFileSync(tracePath, "utf8").trim().split("\n");
const header = lines[0].split(",");
const last = lines[lines.length - 1].split(",");
const v = (name) => Number(last[header.indexOf(name)]);
const lastStep = v("step");

const browser = await chromium.launch({ executablePath: process.env.CHROMIUM ?? "/usr/bin/chromium", args: ["--no-sandbox"] });
try {
  const page = await browser.newPage({ viewport: { width: 1200, height: 800 } });
  await page.goto(url);
  await page.waitForFunction((step) => window.viewerState && window.viewerState.step === step, lastStep, { timeout: 60000 });
  const s = await page.evaluate(() => {
    const st = window.viewerState;
    const canvas = document.getElementById("map");
    const g = canvas.getContext("2d");
    const dpr = window.devicePixelRatio || 1;
    const px = (x, y) => {
      const [cx, cy] = st.toPixel(x, y);
      const d = g.getImageData(Math.round(cx * dpr), Math.round(cy * dpr), 1, 1).data;
      return [d[0], d[1], d[2], cx, cy];
    };
    return {
      step: st.step, relay: st.relay, trackers: st.trackers, scenes: st.scenes,
      relayPixel: px(st.relay.x, st.relay.y),
      trackerPixels: Object.fromEntries(Object.entries(st.trackers).map(([id, t]) => [id, px(t.x, t.y)])),
      status: document.getElementById("conn").textContent, timeline: st.timeline.size,
    };
  });
  const near = (a, b, what) => {
    if (!(Math.abs(a - b) <= 0.0051)) fail(`${what}: page ${a}, trace ${b}`);
  };
  near(s.relay.x, v("relay_x_m"), "relay x");
  near(s.relay.y, v("relay_y_m"), "relay y");
  // Each tracker at its truth: the view draws the last step only once every truth is in
  // or its writer has left, and in a lockstep mission every tracker's truth comes.
  for (let i = 1; i <= Object.keys(s.trackers).length; i++) {
    const t = s.trackers[`tracker${i}`];
    if (t.truthMissing) fail(`the last scene drew tracker${i} without its truth`);
    near(t.x, v(`tracker${i}_x_m`), `tracker${i} x`);
    near(t.y, v(`tracker${i}_y_m`), `tracker${i} y`);
  }
  // Pixels: the relay's orange at the relay, the trackers' blue at each tracker not
  // drawn under another node (within 12 px).
  const [r, g, b] = s.relayPixel;
  if (!(r > 200 && g > 100 && g < 180 && b < 80)) fail(`no relay orange at the relay's place: rgb(${r},${g},${b})`);
  let blue = 0;
  for (const [id, [tr, tg, tb, cx, cy]] of Object.entries(s.trackerPixels)) {
    const crowded = [s.relayPixel, ...Object.entries(s.trackerPixels).filter(([o]) => o !== id).map(([, p]) => p)]
      .some((p) => Math.hypot(p[3] - cx, p[4] - cy) < 12);
    if (crowded) continue;
    if (!(tb > 200 && tr < 100)) fail(`no tracker blue at ${id}'s place: rgb(${tr},${tg},${tb})`);
    blue++;
  }
  if (blue === 0) fail("every tracker is drawn under another node: no pixel to check");
  const connected = v("graph_connected") === 1;
  if (connected !== (s.status === "network connected")) fail(`the page says "${s.status}", the trace graph_connected=${v("graph_connected")}`);
  await page.screenshot({ path: png });
  console.log(`browser-check: step ${s.step} drawn as the trace has it (relay and ${Object.keys(s.trackers).length} trackers, ` +
    `${blue} checked by pixel; "${s.status}"; ${s.timeline} steps in the timeline); screenshot ${png}`);
} finally {
  await browser.close();
}
