#!/usr/bin/env node
// Decodes the messages of an MCAP recording the way a robotics viewer does: Foxglove's
// @mcap/core reads the file, @foxglove/omgidl-parser parses each channel's OMG IDL schema and
// @foxglove/omgidl-serialization decodes the CDR payloads with it. None of that is ptgraph's
// code, so a recording that decodes here opens in Foxglove Studio. Prints one JSON line per
// channel: its topic, schema, message count, and the first message decoded (large arrays
// shortened to their length).
//
//   node tests/tools/mcap_decode.mjs FILE
//
// The packages are found in $MCAP_NODE_MODULES (a node_modules folder), else by normal imports.
// Exit codes: 0 every message decoded, 1 a schema or message did not decode, 2 packages missing.
import { open } from "node:fs/promises";
import { createRequire } from "node:module";
import { join, resolve } from "node:path";

function loader() {
  const dir = process.env.MCAP_NODE_MODULES && resolve(process.env.MCAP_NODE_MODULES);
  const req = createRequire(dir ? join(dir, "resolve-from-here.cjs") : import.meta.url);
  return (name) => {
    try {
      return req(name);
    } catch (error) {
      console.error(`mcap_decode: cannot load ${name} (${error.message}); npm install it, or set MCAP_NODE_MODULES`);
      process.exit(2);
    }
  };
}

const file = process.argv[2];
if (!file) {
  console.error("usage: node tests/tools/mcap_decode.mjs FILE");
  process.exit(2);
}
const load = loader();
const { McapStreamReader } = load("@mcap/core");
const { parseIDL } = load("@foxglove/omgidl-parser");
const { MessageReader } = load("@foxglove/omgidl-serialization");

function shorten(value) {
  if (ArrayBuffer.isView(value)) return `<${value.length} values>`;
  if (Array.isArray(value)) return value.length > 8 ? `<${value.length} items>` : value.map(shorten);
  if (typeof value === "bigint") return value.toString();
  if (value && typeof value === "object") {
    return Object.fromEntries(Object.entries(value).map(([k, v]) => [k, shorten(v)]));
  }
  return value;
}

const handle = await open(file, "r");
const bytes = await handle.readFile();
await handle.close();
const stream = new McapStreamReader({ validateCrcs: true });
stream.append(bytes);
const schemas = new Map();
const channels = new Map();
const readers = new Map();
let failed = false;
for (let record; (record = stream.nextRecord()); ) {
  if (record.type === "Schema" && !schemas.has(record.id)) schemas.set(record.id, record);
  // The summary section repeats Schema and Channel records: keep the first of each.
  if (record.type === "Channel" && !channels.has(record.id)) {
    channels.set(record.id, { ...record, count: 0, first: undefined });
  }
  if (record.type !== "Message") continue;
  const channel = channels.get(record.channelId);
  let reader = readers.get(record.channelId);
  if (!reader) {
    const schema = schemas.get(channel.schemaId);
    try {
      const text = new TextDecoder().decode(schema.data);
      reader = new MessageReader(schema.name, parseIDL(text));
    } catch (error) {
      console.error(`mcap_decode: ${channel.topic}: schema ${schema?.name} does not parse: ${error.message}`);
      process.exit(1);
    }
    readers.set(record.channelId, reader);
  }
  try {
    const message = reader.readMessage(record.data);
    if (channel.count === 0) channel.first = shorten(message);
    channel.count += 1;
  } catch (error) {
    console.error(`mcap_decode: ${channel.topic}: message ${channel.count} does not decode: ${error.message}`);
    failed = true;
  }
}
for (const channel of channels.values()) {
  const schema = schemas.get(channel.schemaId);
  console.log(JSON.stringify({ topic: channel.topic, schema: schema?.name, count: channel.count, first: channel.first }));
}
process.exit(failed ? 1 : 0);
