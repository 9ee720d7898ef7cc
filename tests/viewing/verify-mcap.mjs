// Reads a uavrelay MCAP recording with readers no one here wrote and compares it with
// the recorder's trace: @mcap/core (stream and indexed readers: framing, chunk CRCs,
// summary CRC, indexes, statistics), @foxglove/crc (the data section CRC, which
// @mcap/core does not check), @foxglove/ros2idl-parser and
// @foxglove/rosmsg2-serialization (the ros2idl schemas and every CDR message); with a
// viewer recording, every JSON message against Foxglove's own JSON Schemas
// (@foxglove/schemas, checked by ajv) and its positions against the trace. Compressed
// chunks are opened with Foxglove's own WebAssembly zstd and lz4 (what its app uses).
//   node verify-mcap.mjs MISSION.mcap TRACE.csv [MISSION.viewer.mcap]
//   node verify-mcap.mjs --viewer-only RUN.viewer.mcap TRACE.csv   (uavrelay-experiment --mcap)
//   [--start-ns N]: the log time of mission time 0 (the recordings' date) must be N
//   [--compression none|zstd|lz4]: every chunk must be compressed so (default zstd)
// Exit 0 when every check holds; 1 with the first difference otherwise.
import fs from "node:fs";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import zstd from "@foxglove/wasm-zstd";
import lz4 from "@foxglove/wasm-lz4";
import { crc32 } from "@foxglove/crc";
import { parseRos2idl } from "@foxglove/ros2idl-parser";
import { MessageReader } from "@foxglove/rosmsg2-serialization";
import * as foxglove from "@foxglove/schemas/jsonschema.js";
import Ajv from "ajv";
import { readTrace } from "./trace.mjs";

// A reader that throws (a bad CRC, a malformed record) is a failed check, said in one line.
for (const event of ["uncaughtException", "unhandledRejection"]) {
  process.on(event, (e) => {
    console.error(`verify-mcap: ${e?.message ?? e}`);
    process.exit(1);
  });
}

let args = process.argv.slice(2);
// --start-ns N: the recordings' date (log time of mission time 0) must be exactly N;
// without it, one date for every message, between 2020 and now.
let startNs = null;
const at = args.indexOf("--start-ns");
if (at >= 0) {
  startNs = BigInt(args[at + 1]);
  args = args.filter((_, i) => i !== at && i !== at + 1);
}
let compression = "zstd";
const ci = args.indexOf("--compression");
if (ci >= 0) {
  compression = args[ci + 1];
  args = args.filter((_, i) => i !== ci && i !== ci + 1);
}
await zstd.isLoaded;
await lz4.isLoaded;
const decompressHandlers = {
  zstd: (buffer, size) => zstd.decompress(buffer, Number(size)),
  lz4: (buffer, size) => lz4(buffer, Number(size)),
};
const viewerOnly = args[0] === "--viewer-only";
const [mcapPath, tracePath, viewerPath] = viewerOnly ? [null, args[2], args[1]] : args;
if ((!mcapPath && !viewerOnly) || !tracePath || (viewerOnly && !viewerPath)) {
  console.error("usage: node verify-mcap.mjs MISSION.mcap TRACE.csv");
  process.exit(2);
}
const fail = (msg) => {
  console.error(`verify-mcap: ${msg}`);
  process.exit(1);
};
// Log time = the mission's start + mission time: one start for every message of both files.
const earliest = BigInt(Date.UTC(2020, 0, 1)) * 1000000n;
const latest = BigInt(Date.now() + 86400000) * 1000000n;
const dated = (logTime, tS, what) => {
  const start = logTime - BigInt(Math.round(tS * 1e9));
  if (startNs === null) {
    if (start < earliest || start > latest) fail(`${what}: dated ${start} ns, not between 2020 and now`);
    startNs = start;
  } else if (start !== startNs) {
    fail(`${what}: log time ${logTime} is not the start ${startNs} + t_s ${tS}`);
  }
};
// 1-3 for one file: stream, data CRC, indexed reader. Returns the indexed reader.
async function openChecked(path) {
const bytes = new Uint8Array(fs.readFileSync(path));

// 1. The whole file, record by record, as a streaming reader sees it (chunk CRCs on).
const stream = new McapStreamReader({ validateCrcs: true, decompressHandlers });
stream.append(bytes);
let streamed = 0;
let dataEnd;
let footer;
let metadata = 0;
for (let r; (r = stream.nextRecord()); ) {
  if (r.type === "Message") streamed++;
  if (r.type === "Metadata") {
    metadata++;
    if (r.name !== "uavrelay.mission" || !/^\d+(,\d+)*$/.test(r.metadata.get("roster") ?? "")) fail(`${path}: metadata ${r.name} without the mission's roster`);
  }
  if (r.type === "DataEnd") dataEnd = r;
  if (r.type === "Footer") footer = r;
}
if (!stream.done()) fail("the stream reader did not reach the end of the file");
if (!dataEnd || !footer) fail("no Data End or Footer record");

// 2. The data section CRC: everything before the Data End record (13 bytes).
const dataEndAt = Number(footer.summaryStart) - 13;
if (bytes[dataEndAt] !== 0x0f) fail(`no Data End record at ${dataEndAt}`);
const dataCrc = crc32(bytes.subarray(0, dataEndAt));
if (dataCrc !== dataEnd.dataSectionCrc) fail(`data section CRC ${dataCrc} != ${dataEnd.dataSectionCrc}`);

// 3. The indexed reader: footer, summary CRC, summary offsets, chunk indexes.
const readable = {
  size: async () => BigInt(bytes.length),
  read: async (offset, size) => bytes.subarray(Number(offset), Number(offset + size)),
};
if (metadata !== 1) fail(`${path}: ${metadata} uavrelay.mission metadata records, not 1`);
const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
const want = compression === "none" ? "" : compression;
for (const c of reader.chunkIndexes) {
  if (c.compression !== want) fail(`${path}: a chunk compressed "${c.compression}", not "${want}"`);
}
// Real dates: a strict reader flags log time 0 (1970); every message is dated.
if (reader.statistics.messageStartTime === 0n) fail(`${path}: a message at log time 0 (1 January 1970)`);
if (Number(reader.statistics.messageCount) !== streamed) fail(`${path}: statistics and the stream disagree on the message count`);
if (reader.chunkIndexes.length !== reader.statistics.chunkCount) fail(`${path}: chunk indexes != statistics.chunkCount`);
reader.streamed = streamed;
return reader;
}
// 5. The same values as the trace (printed to 1 mm there).
const { header, rows, col } = readTrace(tracePath, fail);
const near = (a, b, what) => {
  if (!(Math.abs(a - Number(b)) <= 0.0005 + 1e-9)) fail(`${what}: MCAP ${a}, trace ${b}`);
};
const trackers = header.filter((h) => /^tracker\d+_x_m$/.test(h)).map((h) => `/${h.replace("_x_m", "")}/truth`);
let compared = 0, streamed = 0, channelCount = 0, chunkCount = 0;
if (!viewerOnly) {
const reader = await openChecked(mcapPath);
streamed = reader.streamed;
channelCount = reader.channelsById.size;
chunkCount = reader.chunkIndexes.length;
if (reader.header.profile !== "ros2") fail(`profile ${reader.header.profile}`);

// 4. Every message, decoded with its channel's schema, in log time order.
const decoders = new Map();
for (const [id, ch] of reader.channelsById) {
  const schema = reader.schemasById.get(ch.schemaId);
  if (ch.messageEncoding !== "cdr" || schema.encoding !== "ros2idl") fail(`${ch.topic}: ${ch.messageEncoding}/${schema.encoding}`);
  const defs = parseRos2idl(new TextDecoder().decode(schema.data));
  // The schema's own type first, then what it uses (MessageReader wants that order).
  const root = defs.find((d) => d.name === schema.name);
  if (!root) fail(`${ch.topic}: schema ${schema.name} does not define its own type`);
  decoders.set(id, { topic: ch.topic, type: schema.name, reader: new MessageReader([root, ...defs.filter((d) => d !== root)]) });
}
const byTopic = new Map();
let last = -1n;
let indexed = 0;
for await (const m of reader.readMessages({ validateCrcs: true })) {
  if (m.logTime < last) fail("readMessages out of log time order");
  last = m.logTime;
  indexed++;
  const d = decoders.get(m.channelId);
  const msg = d.reader.readMessage(m.data);
  dated(m.logTime, msg.t_s, d.topic);
  if (m.publishTime !== m.logTime) fail(`${d.topic}: publish time ${m.publishTime} != log time ${m.logTime}`);
  if (!byTopic.has(d.topic)) byTopic.set(d.topic, []);
  byTopic.get(d.topic).push(msg);
}
if (indexed !== streamed) fail(`indexed reader read ${indexed} messages, the stream ${streamed}`);

const states = byTopic.get("/relay/state") ?? [];
if (states.length !== rows.length) fail(`${states.length} relay states for ${rows.length} trace rows`);
const stateAt = new Map(states.map((s) => [Number(s.step), s]));
const estimates = byTopic.get("/relay/estimates") ?? [];
for (const r of rows) {
  const step = Number(r[col("step")]);
  const s = stateAt.get(step);
  if (!s) fail(`no relay state for step ${step}`);
  near(s.position_m[0], r[col("relay_x_m")], `step ${step} relay x`);
  near(s.position_m[1], r[col("relay_y_m")], `step ${step} relay y`);
  trackers.forEach((topic, i) => {
    const truth = byTopic.get(topic).find((t) => Number(t.step) === step);
    if (!truth) fail(`${topic}: no sample for step ${step}`);
    near(truth.position_m[0], r[col(`tracker${i + 1}_x_m`)], `step ${step} ${topic} x`);
    const e = estimates.find((x) => Number(x.step) === step && x.uav_id === truth.uav_id);
    if (!e) fail(`no estimate of ${truth.uav_id} at step ${step}`);
    near(e.position_m[0], r[col(`est${i + 1}_x_m`)], `step ${step} estimate ${truth.uav_id} x`);
    near(e.position_m[1], r[col(`est${i + 1}_y_m`)], `step ${step} estimate ${truth.uav_id} y`);
    compared += 4;
  });
  compared += 2;
}
for (const t of trackers) {
  const tele = byTopic.get(t.replace("/truth", "/telemetry")) ?? [];
  if (tele.length !== rows.length) fail(`${t.replace("/truth", "/telemetry")}: ${tele.length} samples for ${rows.length} steps`);
}
if ((byTopic.get("/relay/plan") ?? []).length !== rows.length) fail("not one plan per step");

}
// 6. The viewer recording: Foxglove's schemas, the trace's positions, fixes that keep
// the distances of the mission plane (haversine on the sphere PX4 projects onto).
let viewerSummary = "";
if (viewerPath) {
  const v = await openChecked(viewerPath);
  const ajv = new Ajv({ allErrors: true, strict: false });
  const validators = { "foxglove.SceneUpdate": ajv.compile(foxglove.SceneUpdate), "foxglove.LocationFix": ajv.compile(foxglove.LocationFix) };
  const channels = new Map();
  for (const [id, ch] of v.channelsById) {
    const schema = v.schemasById.get(ch.schemaId);
    if (ch.messageEncoding !== "json" || schema.encoding !== "jsonschema") fail(`${ch.topic}: ${ch.messageEncoding}/${schema.encoding}`);
    if (!validators[schema.name]) fail(`${ch.topic}: unexpected schema ${schema.name}`);
    JSON.parse(new TextDecoder().decode(schema.data));  // our schema is JSON
    channels.set(id, { topic: ch.topic, validate: validators[schema.name] });
  }
  const scenes = [];
  const fixes = new Map();
  for await (const m of v.readMessages({ validateCrcs: true })) {
    const ch = channels.get(m.channelId);
    const msg = JSON.parse(new TextDecoder().decode(m.data));
    if (!ch.validate(msg)) fail(`${ch.topic}: not a valid ${ch.validate.schema.title}: ${ajv.errorsText(ch.validate.errors)}`);
    if (ch.topic === "/viewer/scene") {
      const row = rows[scenes.length];
      if (row) dated(m.logTime, Number(row[col("t_s")]), `/viewer/scene ${scenes.length}`);
      scenes.push(msg);
    }
    else {
      if (!fixes.has(ch.topic)) fixes.set(ch.topic, []);
      fixes.get(ch.topic).push(msg);
    }
  }
  if (scenes.length !== rows.length) fail(`${scenes.length} scenes for ${rows.length} steps`);
  const nearCm = (a, b, what) => {
    if (!(Math.abs(a - Number(b)) <= 0.0051)) fail(`${what}: viewer ${a}, trace ${b}`);
  };
  rows.forEach((r, k) => {
    const e = new Map(scenes[k].entities.map((x) => [x.id, x]));
    nearCm(e.get("relay").cubes[0].pose.position.x, r[col("relay_x_m")], `scene ${k} relay x`);
    trackers.forEach((topic, i) => {
      const name = topic.split("/")[1];
      nearCm(e.get(name).spheres[0].pose.position.y, r[col(`tracker${i + 1}_y_m`)], `scene ${k} ${name} y`);
    });
    // Every pair of nodes once (relay-tracker and tracker-tracker), a colour per end.
    const link = e.get("links").lines[0];
    const n = trackers.length;
    if (link.points.length !== 2 * (n + (n * (n - 1)) / 2) || link.colors.length !== link.points.length) {
      fail(`scene ${k}: ${link.points.length} link ends, ${link.colors.length} colours for ${n} trackers`);
    }
  });
  if (fixes.size > 0) {
    const R = 6371000;
    const rad = (d) => (d * Math.PI) / 180;
    const haversine = (a, b) => {
      const h = Math.sin(rad(b.latitude - a.latitude) / 2) ** 2 +
        Math.cos(rad(a.latitude)) * Math.cos(rad(b.latitude)) * Math.sin(rad(b.longitude - a.longitude) / 2) ** 2;
      return 2 * R * Math.asin(Math.sqrt(h));
    };
    const relay = fixes.get("/relay/fix");
    if (!relay || relay.length !== rows.length) fail("not one relay fix per step");
    let worst = 0;
    trackers.forEach((topic, i) => {
      const f = fixes.get(`/${topic.split("/")[1]}/fix`);
      if (!f || f.length !== rows.length) fail(`not one fix per step for ${topic}`);
      rows.forEach((r, k) => {
        const plane = Math.hypot(Number(r[col(`tracker${i + 1}_x_m`)]) - Number(r[col("relay_x_m")]),
                                 Number(r[col(`tracker${i + 1}_y_m`)]) - Number(r[col("relay_y_m")]));
        const globe = haversine(relay[k], f[k]);
        worst = Math.max(worst, Math.abs(globe - plane));
        if (Math.abs(globe - plane) > 1 + 1e-3 * plane) fail(`step ${k}: relay-${topic} ${globe} m on the globe, ${plane} m in the plane`);
      });
    });
    viewerSummary = `; viewer: ${scenes.length} scenes and ${[...fixes.values()].reduce((n, f) => n + f.length, 0)} fixes valid by Foxglove's schemas, ` +
      `positions as the trace's, fix distances within ${worst.toFixed(2)} m of the plane's`;
  } else {
    viewerSummary = `; viewer: ${scenes.length} scenes valid by Foxglove's schemas, positions as the trace's (no fixes: no origin)`;
  }
}
console.log(viewerOnly ? `verify-mcap${viewerSummary}`.replace("; viewer:", ": viewer:") :
  `verify-mcap: ${streamed} messages on ${channelCount} channels in ${chunkCount} chunks (${compression}); metadata uavrelay.mission; ` +
    `CRCs (data, summary, chunks) valid; ${compared} values equal the trace's over ${rows.length} steps${viewerSummary}`,
);
console.log(`verify-mcap: every message dated from the mission's start, ${new Date(Number(startNs / 1000000n)).toISOString()}`);
