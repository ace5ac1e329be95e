#!/usr/bin/env node
// Reads an MCAP file with Foxglove's @mcap/core, a reader independent of ours, and prints a JSON
// summary of it. The file is read twice: with McapIndexedReader, which starts from the footer and
// follows the summary (Schema, Channel, ChunkIndex records) and the message indexes, so it checks
// that our summary and indexes are right; and with McapStreamReader, which reads every record
// front to back and validates the chunk CRCs. The two must agree with each other, with the
// Statistics record and with the data section CRC, or the script exits 1.
//
//   node tests/tools/mcap_read.mjs FILE [--stream-only]
//
// --stream-only skips the indexed reader, for files without a footer (a cut recording).
// @mcap/core is found in $MCAP_NODE_MODULES (a node_modules folder) when that is set, else by a
// normal import, else through NODE_PATH. Exit codes: 0 ok, 1 the readers failed or disagree,
// 2 @mcap/core cannot be loaded or bad usage.
import { open } from "node:fs/promises";
import { createRequire } from "node:module";
import { join, resolve } from "node:path";
import zlib from "node:zlib";

async function loadMcapCore() {
  const attempts = [];
  const modulesDir = process.env.MCAP_NODE_MODULES && resolve(process.env.MCAP_NODE_MODULES);
  if (modulesDir) {
    try {
      // createRequire wants a file inside the folder to resolve from; it need not exist.
      return createRequire(join(modulesDir, "resolve-from-here.cjs"))("@mcap/core");
    } catch (error) {
      attempts.push(`MCAP_NODE_MODULES=${modulesDir}: ${error.message}`);
    }
  }
  try {
    return await import("@mcap/core");
  } catch (error) {
    attempts.push(`import: ${error.message}`);
  }
  try {
    // ESM imports ignore NODE_PATH; CommonJS require honours it.
    return createRequire(import.meta.url)("@mcap/core");
  } catch (error) {
    attempts.push(`require (NODE_PATH=${process.env.NODE_PATH ?? ""}): ${error.message}`);
  }
  process.stderr.write(
    "mcap_read.mjs: cannot load @mcap/core; install it (npm install @mcap/core) and set " +
      "MCAP_NODE_MODULES to its node_modules folder\n" +
      attempts.map((a) => `  ${a}\n`).join(""),
  );
  process.exit(2);
}

// The random-access interface McapIndexedReader reads through.
function fileReadable(handle, size) {
  return {
    size: async () => BigInt(size),
    read: async (offset, length) => {
      const buffer = new Uint8Array(Number(length));
      let filled = 0;
      while (filled < buffer.length) {
        const { bytesRead } = await handle.read(
          buffer,
          filled,
          buffer.length - filled,
          Number(offset) + filled,
        );
        if (bytesRead === 0) throw new Error(`short read at ${Number(offset) + filled}`);
        filled += bytesRead;
      }
      return buffer;
    },
  };
}

function messageKey(message) {
  return [
    message.channelId,
    message.sequence,
    message.logTime,
    message.publishTime,
    message.data.byteLength,
  ].join(":");
}

class Tally {
  constructor() {
    this.count = 0;
    this.perTopic = {};
    this.first = undefined;
    this.last = undefined;
    this.keys = [];
  }
  add(message, topic) {
    this.count += 1;
    this.perTopic[topic] = (this.perTopic[topic] ?? 0) + 1;
    if (this.first === undefined || message.logTime < this.first) this.first = message.logTime;
    if (this.last === undefined || message.logTime > this.last) this.last = message.logTime;
    this.keys.push(messageKey(message));
  }
}

async function readIndexed(mcap, handle, size) {
  const reader = await mcap.McapIndexedReader.Initialize({ readable: fileReadable(handle, size) });
  const tally = new Tally();
  for await (const message of reader.readMessages()) {
    tally.add(message, reader.channelsById.get(message.channelId).topic);
  }
  const schemas = [...reader.schemasById.values()];
  const channels = [...reader.channelsById.values()];
  return {
    header: reader.header,
    schemas,
    channels,
    statistics: reader.statistics,
    dataEndOffset: reader.dataEndOffset,
    dataSectionCrc: reader.dataSectionCrc,
    tally,
  };
}

async function readStream(mcap, handle, size) {
  const reader = new mcap.McapStreamReader({ validateCrcs: true });
  const schemas = new Map();
  const channels = new Map();
  const tally = new Tally();
  let header;
  const block = new Uint8Array(1 << 20);
  for (let offset = 0; offset < size; ) {
    const { bytesRead } = await handle.read(block, 0, block.length, offset);
    if (bytesRead === 0) break;
    offset += bytesRead;
    reader.append(block.slice(0, bytesRead));
    for (let record; (record = reader.nextRecord()); ) {
      if (record.type === "Header") header = record;
      else if (record.type === "Schema") schemas.set(record.id, record);
      else if (record.type === "Channel") channels.set(record.id, record);
      else if (record.type === "Message") tally.add(record, channels.get(record.channelId).topic);
    }
  }
  return {
    header,
    schemas: [...schemas.values()],
    channels: [...channels.values()],
    done: reader.done(),
    tally,
  };
}

function sameTally(a, b) {
  const sortedA = [...a.keys].sort();
  const sortedB = [...b.keys].sort();
  return sortedA.length === sortedB.length && sortedA.every((key, i) => key === sortedB[i]);
}

async function main() {
  const args = process.argv.slice(2);
  const streamOnly = args.includes("--stream-only");
  const files = args.filter((a) => a !== "--stream-only");
  if (files.length !== 1) {
    process.stderr.write("usage: node tests/tools/mcap_read.mjs FILE [--stream-only]\n");
    process.exit(2);
  }
  const path = files[0];
  const mcap = await loadMcapCore();
  const handle = await open(path, "r");
  const problems = [];
  try {
    const { size } = await handle.stat();
    const stream = await readStream(mcap, handle, size);
    if (!stream.done) problems.push("stream reader: the file ends before its closing magic");
    let primary = stream;
    if (!streamOnly) {
      const indexed = await readIndexed(mcap, handle, size);
      primary = indexed;
      if (!sameTally(indexed.tally, stream.tally)) {
        problems.push(
          `indexed reader found ${indexed.tally.count} messages, stream reader ` +
            `${stream.tally.count}, or they differ`,
        );
      }
      const stats = indexed.statistics;
      if (!stats) problems.push("no Statistics record in the summary");
      else if (stats.messageCount !== BigInt(indexed.tally.count)) {
        problems.push(`Statistics.messageCount ${stats.messageCount} != ${indexed.tally.count}`);
      }
      if (indexed.dataSectionCrc !== undefined && typeof zlib.crc32 === "function") {
        const dataSection = new Uint8Array(Number(indexed.dataEndOffset));
        await handle.read(dataSection, 0, dataSection.length, 0);
        const computed = zlib.crc32(dataSection);
        if (computed !== indexed.dataSectionCrc) {
          problems.push(`DataEnd.dataSectionCrc ${indexed.dataSectionCrc} != zlib ${computed}`);
        }
      }
    }
    const schemaNames = new Map(primary.schemas.map((s) => [s.id, s.name]));
    const summary = {
      profile: primary.header?.profile ?? null,
      library: primary.header?.library ?? null,
      schemas: primary.schemas.map((s) => ({ name: s.name, encoding: s.encoding })),
      channels: primary.channels.map((c) => ({
        topic: c.topic,
        messageEncoding: c.messageEncoding,
        schemaName: schemaNames.get(c.schemaId) ?? "",
      })),
      messageCount: primary.tally.count,
      perTopic: primary.tally.perTopic,
      firstLogTime: primary.tally.first?.toString() ?? null,
      lastLogTime: primary.tally.last?.toString() ?? null,
    };
    process.stdout.write(`${JSON.stringify(summary, null, 2)}\n`);
  } catch (error) {
    problems.push(`${error.message}`);
  } finally {
    await handle.close();
  }
  if (problems.length > 0) {
    process.stderr.write(problems.map((p) => `mcap_read.mjs: ${path}: ${p}\n`).join(""));
    process.exit(1);
  }
}

await main();
