#!/usr/bin/env node
// Independent check of aspace's MCAP exports, with no aspace code: each file is read twice with
// @mcap/core, once with McapStreamReader (every record in order, chunk CRCs checked, the file must
// end with a valid footer) and once with McapIndexedReader (through the summary, chunk and message
// indexes, CRCs checked), and every message is decoded with protobufjs from its channel's schema
// (a FileDescriptorSet, the MCAP protobuf profile). Prints one JSON object per file on stdout:
//   {file, profile, library, messages, chunks, channels: {topic: {count, schema, encoding,
//    indexed, decoded, first: <first message as an object, defaults included>}}, attachments: [...],
//    metadata: {name: {...}}, statistics: {...}}
// and exits 1 with the reason on stderr when a reader rejects a file or a message does not decode.
//   node check_mcap.js FILE.mcap...        (NODE_PATH holds @mcap/core and protobufjs)
"use strict";
const fs = require("fs");
const { McapIndexedReader, McapStreamReader } = require("@mcap/core");
const protobuf = require("protobufjs");
require("protobufjs/ext/descriptor");

function fail(message) {
  process.stderr.write("check_mcap: " + message + "\n");
  process.exit(1);
}

// protobufjs Root per schema id, built from the schema's FileDescriptorSet.
function typeFor(cache, schema) {
  if (!cache.has(schema.id)) {
    if (schema.encoding !== "protobuf") fail(`schema ${schema.name}: encoding ${schema.encoding}, expected protobuf`);
    const set = protobuf.descriptor.FileDescriptorSet.decode(schema.data);
    const root = protobuf.Root.fromDescriptor(set);
    cache.set(schema.id, root.lookupType(schema.name));
  }
  return cache.get(schema.id);
}

async function check(file) {
  const bytes = new Uint8Array(fs.readFileSync(file));
  // 1. Stream reader: every record, in order.
  const stream = new McapStreamReader({ validateCrcs: true });
  stream.append(bytes);
  const streamCounts = new Map();
  let header;
  for (let r; (r = stream.nextRecord()); ) {
    if (r.type === "Header") header = r;
    if (r.type === "Message") streamCounts.set(r.channelId, (streamCounts.get(r.channelId) || 0) + 1);
  }
  if (!stream.done()) fail(`${file}: the stream reader did not reach a valid footer`);

  // 2. Indexed reader: summary, chunk indexes, message indexes.
  const readable = {
    size: async () => BigInt(bytes.length),
    read: async (offset, size) => bytes.subarray(Number(offset), Number(offset + size)),
  };
  const reader = await McapIndexedReader.Initialize({ readable });
  const types = new Map();
  const channels = {};
  for (const [id, c] of reader.channelsById) {
    const schema = reader.schemasById.get(c.schemaId);
    if (!schema) fail(`${file}: channel ${c.topic} has no schema`);
    channels[c.topic] = { id, count: 0, indexed: 0, decoded: 0, schema: schema.name, encoding: c.messageEncoding,
                          metadata: Object.fromEntries(c.metadata), stream: streamCounts.get(id) || 0 };
  }
  let messages = 0;
  let lastLogTime = -1n;
  for await (const m of reader.readMessages({ validateCrcs: true })) {
    const c = reader.channelsById.get(m.channelId);
    const entry = channels[c.topic];
    entry.indexed += 1;
    entry.count += 1;
    messages += 1;
    if (m.logTime < lastLogTime) fail(`${file}: messages out of log-time order`);
    lastLogTime = m.logTime;
    const type = typeFor(types, reader.schemasById.get(c.schemaId));
    let decoded;
    try {
      decoded = type.decode(m.data);
    } catch (e) {
      fail(`${file}: ${c.topic} message ${entry.count}: ${e.message}`);
    }
    entry.decoded += 1;
    if (entry.decoded === 1) {
      entry.first = type.toObject(decoded, { defaults: true, longs: String, enums: String });
      entry.first_log_time = m.logTime.toString();
      entry.first_publish_time = m.publishTime.toString();
    }
  }
  const attachments = [];
  for await (const a of reader.readAttachments({ validateCrcs: true }))
    attachments.push({ name: a.name, media_type: a.mediaType, size: a.data.length });
  const metadata = {};
  for await (const m of reader.readMetadata()) metadata[m.name] = Object.fromEntries(m.metadata);
  const s = reader.statistics;
  return {
    file, profile: header ? header.profile : null, library: header ? header.library : null, messages,
    chunks: reader.chunkIndexes.length, channels, attachments, metadata,
    statistics: s ? { messages: s.messageCount.toString(), channels: s.channelCount, chunks: s.chunkCount,
                      attachments: s.attachmentCount, metadata: s.metadataCount } : null,
  };
}

(async () => {
  const files = process.argv.slice(2);
  if (files.length === 0) fail("usage: node check_mcap.js FILE.mcap...");
  for (const f of files) {
    try {
      process.stdout.write(JSON.stringify(await check(f)) + "\n");
    } catch (e) {
      fail(`${f}: ${e.message}`);
    }
  }
})();
