// Reads an MCAP file with Foxglove's own readers and prints what it holds as JSON
// (tests/deploy/fleet_test.py mcap_record, tests/apps run MCAP test):
//   node check_mcap.mjs FILE.mcap
// 1. @mcap/core's McapStreamReader walks every record from magic to magic with
//    every CRC checked; 2. McapIndexedReader opens it through the summary and
//    reads every message through the chunk indexes, CRCs checked; 3. each message
//    is decoded by @foxglove/rosmsg2-serialization with the ros2msg schema the file
//    embeds (parsed by @foxglove/rosmsg). Any failure exits 1 with one line.
import { readFile } from "node:fs/promises";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { parse } from "@foxglove/rosmsg";
import { MessageReader } from "@foxglove/rosmsg2-serialization";

const path = process.argv[2];
if (!path) {
  console.error("usage: node check_mcap.mjs FILE.mcap");
  process.exit(2);
}

function fail(msg) {
  console.error(`check_mcap: ${path}: ${msg}`);
  process.exit(1);
}

let bytes;
try {
  bytes = new Uint8Array(await readFile(path));
} catch (e) {
  fail(`cannot read: ${e.message}`);
}

// 1. The whole file as a stream of records.
const stream = new McapStreamReader({ validateCrcs: true });
stream.append(bytes);
const recordCounts = {};
let sawFooter = false;
try {
  for (let r; (r = stream.nextRecord()); ) {
    recordCounts[r.type] = (recordCounts[r.type] ?? 0) + 1;
    if (r.type === "Footer") sawFooter = true;
  }
} catch (e) {
  fail(`stream reader: ${e.message}`);
}
if (!sawFooter || !stream.done()) fail("stream reader: the file does not end with a Footer and the magic");

// 2. and 3. Indexed access and decoding with the embedded schemas.
const readable = {
  size: async () => BigInt(bytes.length),
  read: async (offset, size) => bytes.subarray(Number(offset), Number(offset + size)),
};
let reader;
try {
  reader = await McapIndexedReader.Initialize({ readable });
} catch (e) {
  fail(`indexed reader: ${e.message}`);
}
const decoders = new Map();
const topics = {};
for (const ch of reader.channelsById.values()) {
  const schema = reader.schemasById.get(ch.schemaId);
  topics[ch.topic] = {
    count: 0,
    schema: schema.name,
    schema_encoding: schema.encoding,
    message_encoding: ch.messageEncoding,
    metadata: Object.fromEntries(ch.metadata),
  };
  if (schema.encoding !== "ros2msg" || ch.messageEncoding !== "cdr") continue;
  const text = new TextDecoder().decode(schema.data);
  decoders.set(ch.id, new MessageReader(parse(text, { ros2: true })));
}

const toJson = (v) =>
  JSON.parse(JSON.stringify(v, (_, x) => (typeof x === "bigint" ? Number(x) : ArrayBuffer.isView(x) ? Array.from(x) : x)));
const messages = {}; // per topic, the decoded messages (log and publish times in ns)
let previousLogTime = -1n;
try {
  for await (const m of reader.readMessages({ validateCrcs: true })) {
    const ch = reader.channelsById.get(m.channelId);
    const dec = decoders.get(m.channelId);
    if (!dec) fail(`topic ${ch.topic}: no ros2msg/cdr decoder`);
    if (m.logTime < previousLogTime) fail("messages out of log-time order");
    previousLogTime = m.logTime;
    let value;
    try {
      value = dec.readMessage(m.data);
    } catch (e) {
      fail(`topic ${ch.topic}: message ${m.sequence} does not decode with its schema: ${e.message}`);
    }
    topics[ch.topic].count += 1;
    (messages[ch.topic] ??= []).push({ log_time: Number(m.logTime), publish_time: Number(m.publishTime), value: toJson(value) });
  }
} catch (e) {
  fail(`indexed reader: ${e.message}`);
}

const stats = reader.statistics;
console.log(JSON.stringify({
  profile: reader.header.profile,
  library: reader.header.library,
  records: recordCounts,
  statistics: stats && { message_count: Number(stats.messageCount), chunk_count: stats.chunkCount,
                         channel_count: stats.channelCount, schema_count: stats.schemaCount },
  topics,
  messages,
}));
