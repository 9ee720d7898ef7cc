// A Foxglove WebSocket client no one here wrote (npm @foxglove/ws-protocol over `ws`)
// driving uavrelay-view --replay FILE --paused as a user would: it publishes replay
// commands on /viewer/replay_control (the protocol's clientPublish) and checks what
// comes back against the recorded mission's trace:
//   1. serverInfo says replay, with the clientPublish and time capabilities; the
//      timeline is the whole mission from step 0, equal to the trace's score columns;
//   2. seek to step 40: that scene, its relay trail the trace's relay path over steps
//      0..40 point for point; Time messages come;
//   3. seek back to step 10: that scene, the trail started again (11 points);
//   4. an unknown command refused with an error status naming it;
//   5. rate 1000 and play: scenes to the last step, in order (the server sends each
//      client at most --max-rate-hz of them, the newest), each equal to the trace (and the
//      relay states, for a mission recording); the state says ended, and the last Time
//      message is the last scene's log time.
//   node replay-client.mjs ws://HOST:PORT TRACE.csv
// Exit 0 when every check holds; 1 with the first difference.
import WebSocket from "ws";
import { readTrace } from "./trace.mjs";
import wsProtocol from "@foxglove/ws-protocol";
const { FoxgloveClient } = wsProtocol;
import { parseRos2idl } from "@foxglove/ros2idl-parser";
import { MessageReader } from "@foxglove/rosmsg2-serialization";

const [url, tracePath] = process.argv.slice(2);
const fail = (msg) => {
  console.error(`replay-client: ${msg}`);
  process.exit(1);
};
for (const event of ["uncaughtException", "unhandledRejection"]) process.on(event, (e) => fail(e?.message ?? e));
const timeout = setTimeout(() => fail(`timed out in phase ${phase}`), 120000);

const trace = readTrace(tracePath, fail), col = trace.col;
const rows = new Map(trace.rows.map((r) => [Number(r[0]), r]));
const lastStep = Math.max(...rows.keys());
const near = (a, b, what) => {
  if (!(Math.abs(a - Number(b)) <= 0.0051)) fail(`${what}: replay ${a}, trace ${b}`);
};
const meta = (e, key) => (e.metadata.find((kv) => kv.key === key) || {}).value;

const client = new FoxgloveClient({ ws: new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
const subs = new Map();
let control = null, phase = "connect", timeline = null, state = null, lastTime = null;
const scenes = [];  // [step, scene] in arrival order
let relayStates = 0, statuses = [];
const send = (c) => client.sendMessage(control, new TextEncoder().encode(JSON.stringify(c)));

client.on("serverInfo", (m) => {
  if (m.metadata?.replay !== "true") fail("serverInfo does not say replay");
  for (const c of ["clientPublish", "time"]) if (!m.capabilities.includes(c)) fail(`no capability ${c} (${m.capabilities})`);
  if (Number(m.metadata.steps) !== lastStep + 1) fail(`serverInfo says ${m.metadata.steps} steps, the trace has ${lastStep + 1}`);
});
client.on("status", (s) => { statuses.push(s); advance(); });
client.on("time", ({ timestamp }) => { lastTime = timestamp; advance(); });
client.on("advertise", (list) => {
  for (const c of list) {
    if (!["/viewer/scene", "/viewer/timeline", "/viewer/replay", "/relay/state"].includes(c.topic)) continue;
    let decode;
    if (c.encoding === "cdr") {
      const defs = parseRos2idl(c.schema);
      const root = defs.find((d) => d.name === c.schemaName);
      const reader = new MessageReader([root, ...defs.filter((d) => d !== root)]);
      decode = (v) => reader.readMessage(new Uint8Array(v.buffer, v.byteOffset, v.byteLength));
    } else {
      decode = (v) => JSON.parse(new TextDecoder().decode(v));
    }
    subs.set(client.subscribe(c.id), { topic: c.topic, decode });
  }
  control = client.advertise({ topic: "/viewer/replay_control", encoding: "json", schemaName: "uavrelay.ReplayCommand" });
});
client.on("message", ({ subscriptionId, timestamp, data }) => {
  const s = subs.get(subscriptionId);
  const m = s.decode(data);
  if (s.topic === "/viewer/timeline") timeline = m;
  if (s.topic === "/viewer/replay") state = m;
  if (s.topic === "/relay/state") {
    const r = rows.get(Number(m.step));
    if (!r) fail(`relay state of step ${m.step}, which the trace does not have`);
    near(m.position_m[0], r[col("relay_x_m")], `relay state ${m.step} x`);
    relayStates++;
  }
  if (s.topic === "/viewer/scene") {
    const relay = m.entities.find((e) => e.id === "relay");
    const step = Number(meta(relay, "step"));
    const r = rows.get(step);
    near(relay.cubes[0].pose.position.x, r[col("relay_x_m")], `scene ${step} relay x`);
    near(relay.cubes[0].pose.position.y, r[col("relay_y_m")], `scene ${step} relay y`);
    const t1 = m.entities.find((e) => e.id === "tracker1");
    near(t1.spheres[0].pose.position.x, r[col("tracker1_x_m")], `scene ${step} tracker1 x`);
    scenes.push([step, m, timestamp]);
  }
  advance();
});
// The relay's trail in a scene against the trace's relay path over steps first..step.
function checkTrail(scene, step, first) {
  const trails = scene.entities.find((e) => e.id === "trails");
  if (!trails) fail(`scene ${step} has no trails`);
  const i = trails.lines.findIndex((_, k) => meta(trails, `trail${k}`) === "relay");
  const pts = trails.lines[i].points;
  if (pts.length !== step - first + 1) fail(`scene ${step}: the relay trail has ${pts.length} points, not ${step - first + 1}`);
  pts.forEach((p, k) => {
    near(p.x, rows.get(first + k)[col("relay_x_m")], `scene ${step} trail point ${k} x`);
    near(p.y, rows.get(first + k)[col("relay_y_m")], `scene ${step} trail point ${k} y`);
  });
}
const sceneOf = (step) => scenes.find(([s]) => s === step);
let played = 0;
function advance() {
  if (phase === "connect" && control !== null && timeline && state && scenes.length > 0) {
    if (state.playing || state.step !== 0) fail(`--paused: the replay is ${JSON.stringify(state)}, not paused at step 0`);
    // 1. the whole timeline at once: 2 connected, 1 feasible, 0 not.
    const want = [...rows.keys()].sort((a, b) => a - b).map((k) => {
      const r = rows.get(k);
      return r[col("graph_connected")] === "1" ? "2" : r[col("graph_feasible")] === "1" ? "1" : "0";
    }).join("");
    if (timeline.codes !== want) fail(`the timeline ${timeline.codes} is not the trace's ${want}`);
    phase = "seek40";
    send({ command: "seek", step: 40 });
  } else if (phase === "seek40" && sceneOf(40)) {
    const [, scene] = sceneOf(40);
    checkTrail(scene, 40, 0);
    if (state.step !== 40) return;  // (the state follows its scene)
    if (state.playing) fail(`a seek while paused started the replay: ${JSON.stringify(state)}`);
    if (lastTime === null) return;  // (it follows its scene)
    phase = "seek10";
    scenes.length = 0;
    send({ command: "seek", step: 10 });
  } else if (phase === "seek10" && sceneOf(10)) {
    checkTrail(sceneOf(10)[1], 10, 0);
    phase = "refused";
    send({ command: "rewind" });
  } else if (phase === "refused" && statuses.some((x) => x.level === 2 && /unknown replay command "rewind"/.test(x.message))) {
    phase = "play";
    scenes.length = 0;
    send({ command: "rate", rate: 1000 });
    send({ command: "play" });
  } else if (phase === "play" && state?.ended && sceneOf(lastStep) && lastTime === sceneOf(lastStep)[2]) {
    const steps = scenes.map(([s]) => s);
    for (let k = 1; k < steps.length; k++) if (steps[k] <= steps[k - 1]) fail(`scenes out of order: ${steps[k - 1]} then ${steps[k]}`);
    checkTrail(sceneOf(lastStep)[1], lastStep, 0);
    const [, , ts] = sceneOf(lastStep);
    clearTimeout(timeout);
    console.log(`replay-client: paused at 0, seek 40 and back to 10 with their trails, an unknown command refused, ` +
      `then ${scenes.length} scenes to step ${lastStep} in order and ${relayStates} relay states, all equal to the trace; ` +
      `Time messages (the last ${lastTime}, the last scene's ${ts}); the timeline whole from step 0`);
    process.exit(0);
  }
}
