#!/usr/bin/env python3
"""Example external subscriber for aspace's ZeroMQ stream, using Debian's python3-zmq and
python3-protobuf. It asks each publisher's state endpoint for a snapshot (current SessionInfo of
every session), then prints live frames, phase states and events, one line each.

    aspace proto --python DIR        # the generated wire_pb2.py / common_pb2.py, no protoc needed
    python3 subscribe.py tcp://127.0.0.1:5555 [tcp://127.0.0.1:5557 ...] --proto DIR [--count N] [--session S]

Give the capture's endpoint for frames and the online stage's for phase states and events (or
both). The modules are also installed in <prefix>/share/aspace/python and built in
build/proto/python: put one on PYTHONPATH instead of --proto. Wire contract: docs/wire.md.
"""
import argparse
import math
import sys


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("endpoint", nargs="+", help="publishing endpoints to connect to")
    ap.add_argument("--state", action="append", help="state endpoint (default: each TCP endpoint's port + 1)")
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
    states = args.state or []
    if not states and not args.no_state:
        for endpoint in args.endpoint:
            if endpoint.startswith("tcp://"):
                host, port = endpoint.rsplit(":", 1)
                states.append("%s:%d" % (host, int(port) + 1))
    for state in states:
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
    for endpoint in args.endpoint:
        sub.connect(endpoint)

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
            kind = m.WhichOneof("kind")
            detail = ""
            if kind == "keyframe":
                detail = " index=%d" % m.keyframe.index  # 0 is not sent on the wire; the field reads 0
            elif kind == "stride":
                detail = " stride=%d duration_s=%.3f first_after_acquisition=%d" % (
                    m.stride.stride, m.stride.duration_s, m.stride.first_after_acquisition)
            print("event %s %s frame=%d t=%.3f%s" % (m.session, kind, m.frame, m.time_s, detail), flush=True)
        printed += 1
    print("skipped garbage=%d wrong_schema=%d" % (skipped["garbage"], skipped["wrong_schema"]), file=sys.stderr)
    return status


if __name__ == "__main__":
    sys.exit(main())
