// Reads a uavrelay MCAP recording with readers no one here wrote and compares it with
// the recorder's trace: @mcap/core (stream and indexed readers: framing, chunk CRCs,
// summary CRC, indexes, statistics), @foxglove/crc (the data section CRC, which
// @mcap/core does not check), @foxglove/ros2idl-parser and
// @foxglove/rosmsg2-serialization (the ros2idl schemas and every CDR message).
//   node verify-mcap.mjs MISSION.mcap TRACE.csv
// Exit 0 when every check holds; 1 with the first difference otherwise.
import fs from "node:fs";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { crc32 } from "@foxglove/crc";
import { parseRos2idl } from "@foxglove/ros2idl-parser";
import { MessageReader } from "@foxglove/rosmsg2-serialization";

// A reader that throws (a bad CRC, a malformed record) is a failed check, said in one line.
for (const event of ["uncaughtException", "unhandledRejection"]) {
  process.on(event, (e) => {
    console.error(`verify-mcap: ${e?.message ?? e}`);
    process.exit(1);
  });
}

const [mcapPath, tracePath] = process.argv.slice(2);
if (!mcapPath || !tracePath) {
  console.error("usage: node verify-mcap.mjs MISSION.mcap TRACE.csv");
  process.exit(2);
}
const fail = (msg) => {
  console.error(`verify-mcap: ${msg}`);
  process.exit(1);
};
const bytes = new Uint8Array(fs.readFileSync(mcapPath));

// 1. The whole file, record by record, as a streaming reader sees it (chunk CRCs on).
const stream = new McapStreamReader({ validateCrcs: true });
stream.append(bytes);
let streamed = 0;
let dataEnd;
let footer;
for (let r; (r = stream.nextRecord()); ) {
  if (r.type === "Message") streamed++;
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
const reader = await McapIndexedReader.Initialize({ readable });
if (reader.header.profile !== "ros2") fail(`profile ${reader.header.profile}`);
if (Number(reader.statistics.messageCount) !== streamed) fail("statistics and the stream disagree on the message count");
if (reader.chunkIndexes.length !== reader.statistics.chunkCount) fail("chunk indexes != statistics.chunkCount");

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
  if (BigInt(Math.round(msg.t_s * 1e9)) !== m.logTime) fail(`${d.topic}: log time ${m.logTime} is not t_s ${msg.t_s}`);
  if (!byTopic.has(d.topic)) byTopic.set(d.topic, []);
  byTopic.get(d.topic).push(msg);
}
if (indexed !== streamed) fail(`indexed reader read ${indexed} messages, the stream ${streamed}`);

// 5. The same values as the trace (printed to 1 mm there).
const lines = fs.readFileSync(tracePath, "utf8").trim().split("\n");
const header = lines[0].split(",");
const col = (name) => {
  const i = header.indexOf(name);
  if (i < 0) fail(`no column ${name} in the trace`);
  return i;
};
const rows = lines.slice(1).map((l) => l.split(","));
const near = (a, b, what) => {
  if (!(Math.abs(a - Number(b)) <= 0.0005 + 1e-9)) fail(`${what}: MCAP ${a}, trace ${b}`);
};
const states = byTopic.get("/relay/state") ?? [];
if (states.length !== rows.length) fail(`${states.length} relay states for ${rows.length} trace rows`);
const stateAt = new Map(states.map((s) => [Number(s.step), s]));
const trackers = [...byTopic.keys()].filter((t) => /^\/tracker\d+\/truth$/.test(t)).sort();
const estimates = byTopic.get("/relay/estimates") ?? [];
let compared = 0;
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
console.log(
  `verify-mcap: ${streamed} messages on ${reader.channelsById.size} channels in ${reader.chunkIndexes.length} chunks; ` +
    `CRCs (data, summary, chunks) valid; ${compared} values equal the trace's over ${rows.length} steps`,
);
