#!/usr/bin/env python3
"""Example external subscriber for aspace's ZeroMQ stream, using Debian's python3-zmq and
python3-protobuf. It asks the state endpoint for a snapshot (current SessionInfo of every
session), then prints live frames, phase states and events, one line each.

    python3 subscribe.py tcp://127.0.0.1:5555 [--state tcp://127.0.0.1:5556] [--count N] [--session S]

The generated wire_pb2.py / common_pb2.py are in build/proto/python: put that directory on
PYTHONPATH or pass --proto DIR. Wire contract: docs/wire.md.
"""
import argparse
import math
import sys


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("endpoint")
    ap.add_argument("--state", help="state endpoint (default: endpoint port + 1)")
    ap.add_argument("--no-state", action="store_true", help="skip the snapshot")
    ap.add_argument("--session", default="", help="only this session")
    ap.add_argument("--count", type=int, default=0, help="stop after N frames/phase/events (0 = never)")
    ap.add_argument("--timeout", type=float, default=10.0, help="give up after S seconds without a message")
    ap.add_argument("--proto", help="directory holding aspace/wire_pb2.py")
    args = ap.parse_args()
    if args.proto:
        sys.path.insert(0, args.proto)
    import zmq
    from aspace import wire_pb2

    major = 1  # wire schema major this script understands
    kinds = {"session": wire_pb2.SessionInfo, "frames": wire_pb2.MarkerFrame,
             "phase": wire_pb2.PhaseState, "events": wire_pb2.PhaseEvent}
    skipped = {"garbage": 0, "wrong_schema": 0}
    labels = {}

    def decode(topic, payload):
        try:
            kind, session = topic.decode("ascii").split("/", 1)
            message = kinds[kind]()
            message.ParseFromString(payload)
        except Exception:
            skipped["garbage"] += 1
            return None
        if message.schema.major != major or message.session != session:
            skipped["wrong_schema"] += 1
            return None
        return kind, message

    context = zmq.Context()
    state = args.state
    if not state and args.endpoint.startswith("tcp://") and not args.no_state:
        host, port = args.endpoint.rsplit(":", 1)
        state = "%s:%d" % (host, int(port) + 1)
    if state:
        dealer = context.socket(zmq.DEALER)
        dealer.setsockopt(zmq.LINGER, 0)
        dealer.connect(state)
        dealer.send_multipart([b"SNAPSHOT", args.session.encode()])
        if dealer.poll(1000):
            reply = dealer.recv_multipart()
            if reply[0] == b"SNAPSHOT":
                for topic, payload in zip(reply[2::2], reply[3::2]):
                    decoded = decode(topic, payload)
                    if decoded and decoded[0] == "session":
                        info = decoded[1]
                        labels[info.session] = list(info.labels)
                        print("snapshot session %s: %d markers at %g Hz from %s" %
                              (info.session, len(info.labels), info.rate_hz, info.source_name), flush=True)
        dealer.close()

    sub = context.socket(zmq.SUB)
    sub.setsockopt(zmq.LINGER, 0)
    sub.setsockopt(zmq.RCVHWM, 10000)
    if args.session:
        for kind in kinds:
            sub.setsockopt(zmq.SUBSCRIBE, ("%s/%s" % (kind, args.session)).encode())
    else:
        sub.setsockopt(zmq.SUBSCRIBE, b"")
    sub.connect(args.endpoint)

    printed = 0
    status = 0
    while args.count == 0 or printed < args.count:
        if not sub.poll(int(args.timeout * 1000)):
            print("no message for %g s" % args.timeout, file=sys.stderr)
            status = 3
            break
        parts = sub.recv_multipart()
        if len(parts) != 2:
            skipped["garbage"] += 1
            continue
        decoded = decode(parts[0], parts[1])
        if not decoded:
            continue
        kind, m = decoded
        if args.session and m.session != args.session:
            continue  # SUB filters by prefix: "frames/a" also matches "frames/ab"
        if kind == "session":
            labels[m.session] = list(m.labels)
            print("session %s: %d markers at %g Hz" % (m.session, len(m.labels), m.rate_hz), flush=True)
            continue
        if kind == "frames":
            first = labels.get(m.session, ["marker0"])[0]
            x, y, z = m.xyz[0], m.xyz[1], m.xyz[2]
            shown = "missing" if m.missing and m.missing[0] else "%.4f %.4f %.4f" % (x, y, z)
            print("frame %s seq=%d frame=%d t=%.3f %s=%s" % (m.session, m.sequence, m.frame, m.time_s, first, shown),
                  flush=True)
        elif kind == "phase":
            print("phase %s frame=%d phase=%.3f stride=%d confidence=%.2f" %
                  (m.session, m.frame, m.phase, m.stride, m.confidence), flush=True)
        else:
            print("event %s %s frame=%d t=%.3f" % (m.session, m.WhichOneof("kind"), m.frame, m.time_s), flush=True)
        printed += 1
    print("skipped garbage=%d wrong_schema=%d" % (skipped["garbage"], skipped["wrong_schema"]), file=sys.stderr)
    return status


if __name__ == "__main__":
    sys.exit(main())
