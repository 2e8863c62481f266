// A live-view client written with Foxglove's own @foxglove/ws-protocol (over the
// `ws` package): connects to a foxglove.websocket.v1 server, subscribes to the given
// topics, decodes every message with the advertised ros2msg schema and prints JSON
// (tests/deploy/fleet_test.py live_view).
//   node check_live.mjs URL SECONDS TOPIC...
// Also checks that the server refuses a client without the subprotocol and answers
// a subscription to an unknown channel with an error status.
import wsProtocol from "@foxglove/ws-protocol"; // a CommonJS package
const { FoxgloveClient } = wsProtocol;
import { parse } from "@foxglove/rosmsg";
import { MessageReader } from "@foxglove/rosmsg2-serialization";
import WebSocket from "ws";

const [url, seconds, ...wanted] = process.argv.slice(2);
if (!url || !seconds || wanted.length === 0) {
  console.error("usage: node check_live.mjs URL SECONDS TOPIC...");
  process.exit(2);
}
const fail = (msg) => {
  console.error(`check_live: ${url}: ${msg}`);
  process.exit(1);
};
const toJson = (v) =>
  JSON.parse(JSON.stringify(v, (_, x) => (typeof x === "bigint" ? Number(x) : ArrayBuffer.isView(x) ? Array.from(x) : x)));

// 1. Without the subprotocol: refused.
const refused = await new Promise((resolve) => {
  const ws = new WebSocket(url);
  ws.on("open", () => { ws.close(); resolve(false); });
  ws.on("unexpected-response", (_, res) => resolve(res.statusCode));
  ws.on("error", () => resolve(true));
});

// 2. A Foxglove client.
const client = new FoxgloveClient({ ws: new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
let serverInfo = null;
const channels = new Map();
const bySub = new Map();
const out = {};
const statuses = [];
client.on("error", (e) => fail(`client error: ${e?.message ?? e}`));
client.on("serverInfo", (info) => { serverInfo = info; });
client.on("status", (s) => statuses.push(s));
client.on("advertise", (list) => {
  for (const ch of list) {
    channels.set(ch.topic, ch);
    if (!wanted.includes(ch.topic)) continue;
    if (ch.encoding !== "cdr" || ch.schemaEncoding !== "ros2msg") fail(`${ch.topic}: ${ch.encoding}/${ch.schemaEncoding}`);
    const reader = new MessageReader(parse(ch.schema, { ros2: true }));
    bySub.set(client.subscribe(ch.id), { topic: ch.topic, reader });
    out[ch.topic] = [];
  }
  // An unknown channel: the server must say so.
  client.subscribe(1_000_000);
});
client.on("message", ({ subscriptionId, timestamp, data }) => {
  const s = bySub.get(subscriptionId);
  if (!s) fail(`message for unknown subscription ${subscriptionId}`);
  let value;
  try {
    value = s.reader.readMessage(new Uint8Array(data.buffer, data.byteOffset, data.byteLength));
  } catch (e) {
    fail(`${s.topic}: message does not decode with the advertised schema: ${e.message}`);
  }
  out[s.topic].push({ timestamp: Number(timestamp), value: toJson(value) });
});
await new Promise((r) => setTimeout(r, Number(seconds) * 1000));
client.close();
if (!serverInfo) fail("no serverInfo");
const json = JSON.stringify({
  refused_without_subprotocol: refused,
  server: serverInfo.name,
  channels: [...channels.keys()],
  error_statuses: statuses.filter((s) => s.level === 2).map((s) => s.message),
  messages: out,
});
// exit only once the pipe has taken all of it (stdout to a pipe is asynchronous)
process.stdout.write(json + "\n", () => process.exit(0));
