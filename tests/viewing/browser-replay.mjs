// The browser page of uavrelay-view --replay FILE --paused in headless Chromium (Debian
// chromium, driven by npm playwright-core), used as a person would: the replay's
// controls are shown; the timeline is the whole mission from step 0 before anything
// plays; a click on the timeline seeks there (the page draws that step where the trace
// has it, the relay's trail along the trace's path up to it, and marks the place on the
// timeline); the speed menu and the play button play it to its last step; a screenshot.
//   node browser-replay.mjs http://HOST:PORT/ TRACE.csv OUT.png SEEK_STEP
import { chromium } from "playwright-core";
import { readTrace } from "./trace.mjs";

const [url, tracePath, png, seekArg] = process.argv.slice(2);
const fail = (msg) => {
  console.error(`browser-replay: ${msg}`);
  process.exit(1);
};
const { rows, col } = readTrace(tracePath, fail);
const at = (row, name) => Number(row[col(name)]);
const lastStep = at(rows[rows.length - 1], "step");
const seek = Number(seekArg);
const near = (a, b, what) => {
  if (!(Math.abs(a - b) <= 0.0051)) fail(`${what}: page ${a}, trace ${b}`);
};

const browser = await chromium.launch({ executablePath: process.env.CHROMIUM ?? "/usr/bin/chromium", args: ["--no-sandbox"] });
try {
  const page = await browser.newPage({ viewport: { width: 1200, height: 800 } });
  await page.goto(url);
  // Paused at step 0, the controls shown, the timeline whole.
  await page.waitForFunction(() => {
    const st = window.viewerState;
    return st && st.replay && !st.replay.playing && st.step === 0 && st.timelineCodes.length > 0;
  }, null, { timeout: 60000 });
  if (await page.locator("#replay").isHidden()) fail("the replay's controls are hidden");
  if ((await page.locator("#playpause").textContent()) !== "play") fail("a paused replay's button does not offer play");
  const codes = await page.evaluate(() => window.viewerState.timelineCodes);
  rows.forEach((row, k) => {
    const want = at(row, "graph_connected") === 1 ? "2" : at(row, "graph_feasible") === 1 ? "1" : "0";
    if (codes[k] !== want) fail(`at step 0 the timeline's step ${k} is ${codes[k]}, the trace's ${want}`);
  });
  // A click on the timeline at the middle of step `seek`'s column.
  const tl = await page.locator("#timeline").boundingBox();
  const n = await page.evaluate(() => Math.max(window.viewerState.steps, 1));
  const x = ((seek + 0.5) / n) * tl.width;
  await page.mouse.click(tl.x + x, tl.y + tl.height / 2);
  await page.waitForFunction((k) => window.viewerState.step === k && window.viewerState.replay.step === k, seek, { timeout: 30000 });
  const s = await page.evaluate(() => {
    const st = window.viewerState;
    return { relay: st.relay, trails: st.trails.map((t) => ({ id: t.id, points: t.points })), playing: st.replay.playing };
  });
  if (s.playing) fail("a seek while paused started the replay");
  near(s.relay.x, at(rows[seek], "relay_x_m"), `step ${seek} relay x`);
  near(s.relay.y, at(rows[seek], "relay_y_m"), `step ${seek} relay y`);
  const trail = s.trails.find((t) => t.id === "relay");
  if (!trail || trail.points.length !== seek + 1) fail(`after the seek the relay's trail has ${trail ? trail.points.length : "no"} points, not ${seek + 1}`);
  trail.points.forEach((p, k) => {
    near(p.x, at(rows[k], "relay_x_m"), `trail x at step ${k}`);
    near(p.y, at(rows[k], "relay_y_m"), `trail y at step ${k}`);
  });
  // The relay's orange at the relay, the white marker on the timeline at the step.
  const pixels = await page.evaluate(([mx]) => {
    const st = window.viewerState, dpr = window.devicePixelRatio || 1;
    const get = (id, px, py) => Array.from(document.getElementById(id).getContext("2d").getImageData(Math.round(px * dpr), Math.round(py * dpr), 1, 1).data);
    const [cx, cy] = st.toPixel(st.relay.x, st.relay.y);
    const tw = document.getElementById("timeline").clientWidth, n2 = Math.max(st.steps, st.step + 1, 1);
    return { relay: get("map", cx, cy), marker: get("timeline", Math.round((st.step / n2) * tw) + 1, 2), away: get("timeline", mx, 2) };
  }, [x > tl.width / 2 ? 10 : tl.width - 10]);
  if (!(pixels.relay[0] > 200 && pixels.relay[1] > 100 && pixels.relay[1] < 180 && pixels.relay[2] < 80)) fail(`no relay orange at the relay: ${pixels.relay}`);
  if (!(pixels.marker[0] > 240 && pixels.marker[1] > 240 && pixels.marker[2] > 240)) fail(`no white marker on the timeline at step ${seek}: ${pixels.marker}`);
  if (pixels.away[0] > 240 && pixels.away[1] > 240 && pixels.away[2] > 240) fail("the timeline is white away from the marker too");
  await page.screenshot({ path: png });
  // Speed x1000 and play: to the last step, then the button offers play again.
  await page.selectOption("#rate", "1000");
  await page.waitForFunction(() => window.viewerState.replay.rate === 1000, null, { timeout: 30000 });
  await page.click("#playpause");
  await page.waitForFunction((k) => window.viewerState.replay.ended && window.viewerState.step === k, lastStep, { timeout: 60000 });
  if ((await page.locator("#playpause").textContent()) !== "play") fail("an ended replay's button does not offer play");
  const end = await page.evaluate(() => ({ relay: window.viewerState.relay, n: window.viewerState.trails.find((t) => t.id === "relay").points.length }));
  near(end.relay.x, at(rows[rows.length - 1], "relay_x_m"), "last step relay x");
  // (past 2000 points a trail's older half is thinned: viewing::TrailKeeper)
  if (rows.length <= 2000 && end.n !== rows.length) fail(`at the end the relay's trail has ${end.n} points, the trace ${rows.length} steps`);
  console.log(`browser-replay: paused at step 0 with the whole timeline (${codes.length} steps, the trace's); a click on the timeline ` +
    `drew step ${seek} where the trace has it, its trail of ${trail.points.length} points on the trace's path, the marker at it; ` +
    `x1000 and play drew the mission to step ${lastStep}; screenshot ${png}`);
} finally {
  await browser.close();
}
