// The browser page of uavrelay-view in headless Chromium (Debian chromium, driven by
// npm playwright-core): after a mission, the page must show its last step where the
// trace has it, in its own state and in the pixels of its canvas, the whole mission's
// timeline from step 0 although it joined after the last step, the relay's trail
// along the trace's path (its points, and its orange in the pixels), its plan (its
// points, and its last waypoint's dot in the pixels, zoomed in); and a screenshot.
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
const rows = lines.slice(1).map((l) => l.split(","));
const at = (row, name) => Number(row[header.indexOf(name)]);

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
      status: document.getElementById("conn").textContent, timeline: st.timeline.size, codes: st.timelineCodes,
      trails: st.trails.map((t) => ({ id: t.id, n: t.points.length, points: t.points })),
      nodes: [st.relay, ...Object.values(st.trackers)].map((q) => st.toPixel(q.x, q.y)),
      size: [canvas.clientWidth, canvas.clientHeight],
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
  // The timeline: every step of the mission from step 0, as the trace scores it.
  if (s.codes.length !== rows.length) fail(`timeline of ${s.codes.length} steps, the trace has ${rows.length}`);
  rows.forEach((row, k) => {
    const want = at(row, "graph_connected") === 1 ? "2" : at(row, "graph_feasible") === 1 ? "1" : "0";
    if (s.codes[k] !== want) fail(`timeline step ${k}: ${s.codes[k]}, the trace ${want}`);
  });
  // The relay's trail: one point per step, at the trace's positions.
  const trail = s.trails.find((t) => t.id === "relay");
  if (!trail || trail.n !== rows.length) fail(`the relay's trail has ${trail ? trail.n : "no"} points, the trace ${rows.length} steps`);
  rows.forEach((row, k) => {
    near(trail.points[k].x, at(row, "relay_x_m"), `relay trail x at step ${k}`);
    near(trail.points[k].y, at(row, "relay_y_m"), `relay trail y at step ${k}`);
  });
  let trailChecked = -1;
  for (let k = rows.length - 2; k >= 0 && trailChecked < 0; k--) {
    const [px, py] = await page.evaluate(([x, y]) => window.viewerState.toPixel(x, y), [at(rows[k], "relay_x_m"), at(rows[k], "relay_y_m")]);
    if (px < 5 || py < 5 || px > s.size[0] - 5 || py > s.size[1] - 5) continue;
    if (s.nodes.some(([nx, ny]) => Math.hypot(nx - px, ny - py) < 14)) continue;
    // (nor under a label, right of each marker, or the scale bar's corner)
    if (s.nodes.some(([nx, ny]) => px > nx + 6 && px < nx + 90 && py > ny - 24 && py < ny + 10)) continue;
    if (px < 260 && py > s.size[1] - 64) continue;
    const [r, g, b] = await page.evaluate(([x, y]) => {
      const canvas = document.getElementById("map"), dpr = window.devicePixelRatio || 1;
      const d = canvas.getContext("2d").getImageData(Math.round(x * dpr), Math.round(y * dpr), 1, 1).data;
      return [d[0], d[1], d[2]];
    }, [px, py]);
    if (!(r > 200 && g > 100 && g < 180 && b < 80)) fail(`no relay orange on its trail at step ${k} (${px.toFixed(1)}, ${py.toFixed(1)}): rgb(${r},${g},${b})`);
    trailChecked = k;
  }
  if (trailChecked < 0) fail("no step of the relay's trail lies clear of the markers on the canvas: nothing to check");
  const connected = v("graph_connected") === 1;
  if (connected !== (s.status === "network connected")) fail(`the page says "${s.status}", the trace graph_connected=${v("graph_connected")}`);
  // The relay's plan at the last step: from the relay through its F waypoints.
  const plan = await page.evaluate(() => window.viewerState.plans.find((p) => p.id === "relay"));
  const horizon = Number(process.env.HORIZON ?? 4);
  if (!plan || plan.points.length !== horizon + 1) fail(`the relay's plan has ${plan ? plan.points.length : "no"} points, expected the relay and ${horizon} waypoints`);
  near(plan.points[0].x, v("relay_x_m"), "plan start x");
  near(plan.points[0].y, v("relay_y_m"), "plan start y");
  // Zoom about the pointer (wheel), pan (drag), follow a UAV, fit: checked on the view's
  // transform, with real pointer events.
  const box = await page.locator("#map").boundingBox();
  const view = () => page.evaluate(() => ({ k: window.viewerState.view.k, user: window.viewerState.user, follow: window.viewerState.follow }));
  const pixelOf = (w) => page.evaluate((q) => window.viewerState.toPixel(q.x, q.y), w);
  const fitted = await view();
  const w0 = await page.evaluate(() => window.viewerState.toWorld(400, 300));
  await page.mouse.move(box.x + 400, box.y + 300);
  await page.mouse.wheel(0, -200);
  await page.waitForFunction(() => window.viewerState.user !== null, null, { timeout: 10000 });
  const zoomed = await view();
  if (!(zoomed.k > fitted.k * 1.2)) fail(`the wheel did not zoom in: scale ${fitted.k} -> ${zoomed.k}`);
  const [zx, zy] = await pixelOf(w0);
  if (Math.hypot(zx - 400, zy - 300) > 1) fail(`zooming moved the point under the pointer to (${zx}, ${zy})`);
  await page.mouse.down();
  for (let i = 1; i <= 10; i++) await page.mouse.move(box.x + 400 + 10 * i, box.y + 300 + 5 * i);
  await page.mouse.up();
  const [dx, dy] = await pixelOf(w0);
  if (Math.hypot(dx - 500, dy - 350) > 1) fail(`dragging by (100, 50) put the point at (${dx}, ${dy}), not (500, 350)`);
  await page.selectOption("#follow", "tracker2");
  const t2 = await page.evaluate(() => { const st = window.viewerState, t = st.trackers.tracker2; return st.toPixel(t.x, t.y); });
  if (Math.hypot(t2[0] - box.width / 2, t2[1] - box.height / 2) > 1) fail(`following tracker2 put it at (${t2}), not the centre`);
  await page.click("#fit");
  const refit = await view();
  if (refit.user !== null || refit.follow !== "" || Math.abs(refit.k - fitted.k) > 1e-12) fail("fit did not return to the swarm's view");
  // The plan by its pixels: following the relay, zoomed (wheel) until the plan's last
  // waypoint is clear of the relay's marker and label, its dot's colour is there.
  await page.selectOption("#follow", "relay");
  const planGap = () => page.evaluate(() => {
    const st = window.viewerState, p = st.plans.find((q) => q.id === "relay"), w = p.points[p.points.length - 1];
    const a = st.toPixel(st.relay.x, st.relay.y), b = st.toPixel(w.x, w.y);
    return { gap: Math.hypot(a[0] - b[0], a[1] - b[1]), at: b, relay: a, k: st.view.k };
  });
  let pg = await planGap();
  for (let i = 0; i < 12 && pg.gap < 30; i++) {
    await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
    await page.mouse.wheel(0, -600);
    await page.waitForFunction((k) => window.viewerState.view.k > k, pg.k, { timeout: 10000 });
    pg = await planGap();
  }
  if (pg.gap < 30) fail(`zooming in never put the plan's last waypoint clear of the relay (${pg.gap.toFixed(1)} px)`);
  const [wx, wy] = pg.at, [rx, ry] = pg.relay;
  if (wx > rx + 8 && wx < rx + 70 && wy > ry - 14 && wy < ry + 10) fail("the plan's last waypoint lies under the relay's label: nothing to check");
  const dot = await page.evaluate(([x, y]) => {
    const canvas = document.getElementById("map"), dpr = window.devicePixelRatio || 1;
    return Array.from(canvas.getContext("2d").getImageData(Math.round(x * dpr), Math.round(y * dpr), 1, 1).data);
  }, [wx, wy]);
  if (!(dot[0] > 235 && dot[1] > 195 && dot[1] < 235 && dot[2] > 125 && dot[2] < 180)) fail(`no plan colour at the plan's last waypoint: rgb(${dot.slice(0, 3)})`);
  await page.click("#fit");
  await page.screenshot({ path: png });
  console.log(`browser-check: step ${s.step} drawn as the trace has it (relay and ${Object.keys(s.trackers).length} trackers, ` +
    `${blue} checked by pixel; "${s.status}"; ${s.timeline} steps in the timeline, all of them the trace's; ` +
    `the relay's trail of ${trail.n} points on the trace's path, its pixel checked at step ${trailChecked}; ` +
    `its plan of ${plan.points.length - 1} waypoints, its last one's dot checked by pixel ${pg.gap.toFixed(0)} px from the relay; ` +
    `zoom, pan, follow and fit checked); screenshot ${png}`);
} finally {
  await browser.close();
}
