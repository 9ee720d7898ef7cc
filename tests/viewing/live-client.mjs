// A Foxglove WebSocket client no one here wrote (npm @foxglove/ws-protocol over `ws`)
// against uavrelay-view, its messages decoded by Foxglove's ROS 2 CDR decoders and
// compared with the recorder's trace.
//   node live-client.mjs ws://HOST:PORT TRACE.csv live   collect a whole mission as it flies
//   node live-client.mjs ws://HOST:PORT TRACE.csv late   after it: the newest at once, and refusals
// Exit 0 when every check holds; 1 with the first difference.
import fs from "node:fs";
import WebSocket from "ws";
import wsProtocol from "@foxglove/ws-protocol";
const { FoxgloveClient } = wsProtocol;  // a CommonJS module
import { parseRos2idl } from "@foxglove/ros2idl-parser";
import { MessageReader } from "@foxglove/rosmsg2-serialization";

const [url, tracePath, mode] = process.argv.slice(2);
const fail = (msg) => {
  console.error(`live-client: ${msg}`);
  process.exit(1);
};
for (const event of ["uncaughtException", "unhandledRejection"]) process.on(event, (e) => fail(e?.message ?? e));
// The trace is read when the client is done: in live mode the recorder is still writing
// it while the mission flies.
let header = [], rows = new Map();
const col = (name) => header.indexOf(name);
async function readTrace(steps) {
  for (const until = Date.now() + 60000; Date.now() < until; await new Promise((r) => setTimeout(r, 100))) {
    if (!fs.existsSync(tracePath)) continue;
    const lines = fs.readFileSync(tracePath, "utf8").trim().split("\n");
    if (lines.length - 1 < steps) continue;
    header = lines[0].split(",");
    rows = new Map(lines.slice(1).map((l) => l.split(",")).map((r) => [Number(r[0]), r]));
    return;
  }
  fail(`the trace ${tracePath} did not reach ${steps} rows`);
}
let lastStep = -1;
const received = [];  // [topic, timestamp, message], checked against the trace at the end
const near = (a, b, what) => {
  if (!(Math.abs(a - Number(b)) <= 0.0051)) fail(`${what}: live ${a}, trace ${b}`);
};

const client = new FoxgloveClient({ ws: new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
let info;
const channels = new Map(); // id -> channel
const subs = new Map(); // subscription id -> {channel, decode}
const got = { states: 0, scenes: 0, estimates: 0, telemetry: 0, withoutTruth: 0, statuses: [] };
let newestScene = -1;
const timeout = setTimeout(() => fail(`timed out (states ${got.states}, scenes ${got.scenes}, newest scene ${newestScene})`), 120000);

client.on("serverInfo", (m) => {
  info = m;
  if (!m.metadata?.range_m || !m.metadata?.steps) fail("serverInfo without the mission's metadata");
  lastStep = Number(m.metadata.steps) - 1;
});
client.on("status", (s) => got.statuses.push(s));
client.on("advertise", (list) => {
  for (const c of list) channels.set(c.id, c);
  const topics = [...channels.values()].map((c) => c.topic);
  for (const t of ["/relay/state", "/relay/estimates", "/relay/plan", "/viewer/scene", "/tracker1/telemetry", "/relay/fix"]) {
    if (!topics.includes(t)) fail(`no channel ${t} advertised (${topics.join(", ")})`);
  }
  const wanted = mode === "live" ? ["/relay/state", "/relay/estimates", "/viewer/scene", "/tracker1/telemetry"] : ["/relay/state", "/viewer/scene"];
  for (const c of channels.values()) {
    if (!wanted.includes(c.topic)) continue;
    let decode;
    if (c.encoding === "cdr") {
      if (c.schemaEncoding !== "ros2idl") fail(`${c.topic}: schema encoding ${c.schemaEncoding}`);
      const defs = parseRos2idl(c.schema);
      const root = defs.find((d) => d.name === c.schemaName);
      const reader = new MessageReader([root, ...defs.filter((d) => d !== root)]);
      decode = (view) => reader.readMessage(new Uint8Array(view.buffer, view.byteOffset, view.byteLength));
    } else {
      decode = (view) => JSON.parse(new TextDecoder().decode(view));
    }
    subs.set(client.subscribe(c.id), { channel: c, decode });
  }
});
client.on("message", ({ subscriptionId, timestamp, data }) => {
  const s = subs.get(subscriptionId);
  if (!s) fail(`a message for unknown subscription ${subscriptionId}`);
  const m = s.decode(data);
  received.push([s.channel.topic, timestamp, m]);
  if (s.channel.topic === "/viewer/scene") {
    const relay = m.entities.find((e) => e.id === "relay");
    newestScene = Math.max(newestScene, Number(relay.metadata.find((kv) => kv.key === "step").value));
  }
  const states = received.filter(([t]) => t === "/relay/state").length;
  if (states > 0 && (mode === "live" ? newestScene === lastStep : newestScene >= 0)) finish();
});
function check() {
  for (const [topic, timestamp, m] of received) {
    if (topic === "/relay/state") {
      const r = rows.get(Number(m.step));
      if (!r) fail(`relay state of step ${m.step}, which the trace does not have`);
      if (BigInt(Math.round(m.t_s * 1e9)) !== timestamp) fail(`timestamp ${timestamp} is not t_s ${m.t_s}`);
      near(m.position_m[0], r[col("relay_x_m")], `step ${m.step} relay x`);
      near(m.position_m[1], r[col("relay_y_m")], `step ${m.step} relay y`);
      got.states++;
    } else if (topic === "/viewer/scene") {
      const relay = m.entities.find((e) => e.id === "relay");
      const step = Number(relay.metadata.find((kv) => kv.key === "step").value);
      const r = rows.get(step);
      near(relay.cubes[0].pose.position.x, r[col("relay_x_m")], `scene ${step} relay x`);
      const t1 = m.entities.find((e) => e.id === "tracker1");
      // A scene drawn before tracker 1's truth arrived says so; it must not pass off the estimate.
      const missing = t1.metadata.some((kv) => kv.key === "truth" && kv.value === "missing");
      if (!missing) near(t1.spheres[0].pose.position.x, r[col("tracker1_x_m")], `scene ${step} tracker1 x`);
      else got.withoutTruth++;
      got.scenes++;
    } else if (topic === "/relay/estimates") {
      const r = rows.get(Number(m.step));
      if (m.uav_id === 1) near(m.position_m[0], r[col("est1_x_m")], `step ${m.step} estimate 1 x`);
      got.estimates++;
    } else {
      got.telemetry++;
    }
  }
  // After the mission, a new client gets the newest of each channel at once: the last step.
  if (mode === "late" && newestScene !== lastStep) fail(`the late client got scene ${newestScene}, not the last step ${lastStep}`);
}
let finishing = false;
async function finish() {
  if (finishing) return;
  finishing = true;
  await readTrace(lastStep + 1);
  check();
  // A refused subscription is said with an error status (channel 99999 does not exist).
  const ws2 = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  ws2.on("message", (data, isBinary) => {
    if (isBinary) return;
    const m = JSON.parse(data.toString());
    if (m.op === "advertise") {
      ws2.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 0, channelId: 99999 }] }));
      ws2.send(JSON.stringify({ op: "getParameters", parameterNames: [] }));
      ws2.send("not json");
    }
    if (m.op === "status") got.statuses.push(m);
    if (got.statuses.filter((x) => x.op === "status").length >= 3) {
      const texts = got.statuses.map((x) => `${x.level}:${x.message}`).join(" | ");
      if (!/2:no channel 99999/.test(texts) || !/1:not supported here: getParameters/.test(texts) || !/2:malformed message/.test(texts)) {
        fail(`refusals not reported as expected: ${texts}`);
      }
      clearTimeout(timeout);
      console.log(`live-client (${mode}): ${got.states} relay states, ${got.scenes} scenes, ${got.estimates} estimates, ` +
        `${got.telemetry} telemetry samples, all equal to the trace (${got.withoutTruth} scenes marked without tracker 1's truth); newest scene step ${newestScene}; refusals reported (${texts})`);
      ws2.close();
      process.exit(0);
    }
  });
}
