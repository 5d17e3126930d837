#!/usr/bin/env node
// Example Node.js subscriber for aspace's ZeroMQ stream (npm: zeromq, protobufjs). It asks each
// publisher's state endpoint for a snapshot (the current SessionInfo of every session, zguide
// Clone pattern), then prints live frames, phase states and events, one line each.
//
//   aspace proto --descriptor wire.desc          # the wire contract, no protoc needed
//   npm ci
//   node subscribe.js tcp://127.0.0.1:5555 [more endpoints] [--descriptor wire.desc] [--json]
//        [--count N] [--timeout S] [--session S] [--no-state]
//
// With --json each message is printed as one JSON object: the protobuf message with every field,
// defaults included (proto3 does not send zeros: key-frame index 0 arrives as "no index"), enum
// values by name as they appear in wire.proto (TRACKING_LOCKED), 64-bit integers as strings.
// Wire contract: docs/wire.md.
"use strict";
const fs = require("fs");
const zmq = require("zeromq");
const protobuf = require("protobufjs");
require("protobufjs/ext/descriptor");

function parseArgs(argv) {
  const o = { endpoints: [], descriptor: "wire.desc", json: false, count: 0, timeout: 10, session: "", state: true };
  for (let i = 0; i < argv.length; ++i) {
    const a = argv[i];
    if (a === "--descriptor") o.descriptor = argv[++i];
    else if (a === "--json") o.json = true;
    else if (a === "--count") o.count = Number(argv[++i]);
    else if (a === "--timeout") o.timeout = Number(argv[++i]);
    else if (a === "--session") o.session = argv[++i];
    else if (a === "--no-state") o.state = false;
    else if (a.startsWith("--")) throw new Error("unknown option " + a);
    else o.endpoints.push(a);
  }
  if (o.endpoints.length === 0) throw new Error("give at least one endpoint, e.g. tcp://127.0.0.1:5555");
  return o;
}

const MAJOR = 1;  // the wire schema major this script understands
const KINDS = { session: "SessionInfo", frames: "MarkerFrame", phase: "PhaseState", events: "PhaseEvent" };

async function main() {
  const o = parseArgs(process.argv.slice(2));
  const set = protobuf.descriptor.FileDescriptorSet.decode(fs.readFileSync(o.descriptor));
  const root = protobuf.Root.fromDescriptor(set);
  const types = {};
  for (const [kind, name] of Object.entries(KINDS)) types[kind] = root.lookupType("aspace.proto." + name);
  const skipped = { garbage: 0, wrong_schema: 0 };
  const labels = {};

  function decode(topic, payload) {
    const text = topic.toString("latin1");
    const slash = text.indexOf("/");
    const kind = text.slice(0, slash), session = text.slice(slash + 1);
    if (slash < 0 || !types[kind]) { skipped.garbage += 1; return null; }
    let message;
    try { message = types[kind].decode(payload); } catch (e) { skipped.garbage += 1; return null; }
    if (!message.schema || message.schema.major !== MAJOR || message.session !== session) {
      skipped.wrong_schema += 1;
      return null;
    }
    return { kind, message, object: types[kind].toObject(message, { defaults: true, enums: String, longs: String }) };
  }

  // Snapshot first (state endpoint = publish port + 1 for TCP), then live messages.
  if (o.state) {
    for (const endpoint of o.endpoints) {
      const m = /^(tcp:\/\/.*):(\d+)$/.exec(endpoint);
      if (!m) continue;
      const dealer = new zmq.Dealer({ linger: 0, receiveTimeout: 1000 });
      dealer.connect(`${m[1]}:${Number(m[2]) + 1}`);
      await dealer.send(["SNAPSHOT", o.session]);
      try {
        const reply = await dealer.receive();
        if (reply[0].toString() === "SNAPSHOT")
          for (let i = 2; i + 1 < reply.length; i += 2) {
            const d = decode(reply[i], reply[i + 1]);
            if (!d || d.kind !== "session") continue;
            labels[d.message.session] = d.message.labels;
            if (o.json) console.log(JSON.stringify({ snapshot: true, kind: d.kind, ...d.object }));
            else console.log(`snapshot session ${d.message.session}: ${d.message.labels.length} markers at ${d.message.rate_hz} Hz from ${d.message.source_name}`);
          }
      } catch (e) {
        // no state endpoint there: live messages only
      }
      dealer.close();
    }
  }

  const sub = new zmq.Subscriber({ linger: 0, receiveHighWaterMark: 10000, receiveTimeout: o.timeout * 1000 });
  if (o.session) for (const kind of Object.keys(KINDS)) sub.subscribe(`${kind}/${o.session}`);
  else sub.subscribe();
  for (const endpoint of o.endpoints) sub.connect(endpoint);

  let printed = 0, status = 0;
  while (o.count === 0 || printed < o.count) {
    let parts;
    try {
      parts = await sub.receive();
    } catch (e) {
      if (e.code !== "EAGAIN") throw e;
      process.stderr.write(`no message for ${o.timeout} s\n`);
      status = 3;
      break;
    }
    if (parts.length !== 2) { skipped.garbage += 1; continue; }
    const d = decode(parts[0], parts[1]);
    if (!d) continue;
    const m = d.message;
    if (o.session && m.session !== o.session) continue;  // SUB filters by prefix: "frames/a" also matches "frames/ab"
    if (d.kind === "session") labels[m.session] = m.labels;
    if (o.json) {
      console.log(JSON.stringify({ kind: d.kind, ...d.object }));
    } else if (d.kind === "session") {
      console.log(`session ${m.session}: ${m.labels.length} markers at ${m.rate_hz} Hz`);
    } else if (d.kind === "frames") {
      const first = (labels[m.session] || ["marker0"])[0];
      const shown = m.missing.length && m.missing[0] ? "missing" : `${m.xyz[0].toFixed(4)} ${m.xyz[1].toFixed(4)} ${m.xyz[2].toFixed(4)}`;
      console.log(`frame ${m.session} seq=${m.sequence} frame=${m.frame} t=${m.time_s.toFixed(3)} ${first}=${shown}`);
    } else if (d.kind === "phase") {
      console.log(`phase ${m.session} frame=${m.frame} phase=${m.phase.toFixed(3)} stride=${m.stride} status=${d.object.status}`);
    } else {
      const kind = m.kind || "unknown";  // the oneof case, as in wire.proto
      const detail = kind === "keyframe" ? ` index=${m.keyframe.index}` : kind === "stride" ? ` stride=${m.stride.stride} duration_s=${m.stride.duration_s.toFixed(3)}` : "";
      console.log(`event ${m.session} ${kind} frame=${m.frame} t=${m.time_s.toFixed(3)}${detail}`);
    }
    if (d.kind !== "session") printed += 1;
  }
  process.stderr.write(`skipped garbage=${skipped.garbage} wrong_schema=${skipped.wrong_schema}\n`);
  sub.close();
  return status;
}

main().then((status) => process.exit(status), (e) => {
  process.stderr.write(`subscribe.js: ${e.message}\n`);
  process.exit(1);
});
