#!/usr/bin/env python3
"""Reads C3D files with py-c3d (the `c3d` package, vendored unchanged in third_party/pyc3d), a reader
the project did not write, and prints what it read as one JSON object per file, for the C++ tests to
compare with the recording field by field:

  {file, warnings: [...], points, frames, first_frame, last_frame, rate, scale, labels, descriptions,
   units, screen: [X_SCREEN, Y_SCREEN] | null, analog_used, analog_rate, events: [{label, context,
   description, time_s}], header_events: [{label, time_s}], frame_numbers: [first, last],
   xyz: [x, y, z per point per frame], invalid: [0/1 per point per frame]}

py-c3d checks the header against the parameters when it opens a file (point count, scale, rate,
analog rate, analog count) with assertions, and warns on the rest (DATA_START, missing LABELS or
DESCRIPTIONS, data blocks left unread): an assertion is a refusal (exit status 1, the message on
stderr); warnings are listed, and the test decides which it accepts. Must not run under `python -O`
(that would switch py-c3d's checks off), so the script refuses it.

  python3 read_c3d_pyc3d.py FILE.c3d... [--no-samples FILE.c3d...]   (needs numpy: Debian python3-numpy)
  (files after --no-samples: xyz and invalid left empty, for long files; one process for many
  files, as importing numpy is most of the time a small file takes)
"""
import json
import os
import sys
import warnings

if not __debug__:
    sys.exit("read_c3d_pyc3d: run without -O (py-c3d checks files with assertions)")

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "third_party", "pyc3d"))
import c3d  # noqa: E402  (py-c3d, from third_party/pyc3d)


def strings(reader, name):
    p = reader.get(name)
    return [s.strip() for s in p.string_array.flatten().tolist()] if p is not None else None


def read(path, samples):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        with open(path, "rb") as handle:
            try:
                r = c3d.Reader(handle)
            except AssertionError as e:
                sys.exit(f"read_c3d_pyc3d: {path}: py-c3d refuses the file: {e}")
            xyz, invalid, numbers = [], [], []
            try:
                for number, points, _analog in r.read_frames():
                    numbers.append(int(number))
                    if not samples:
                        continue
                    xyz.extend(float(v) for v in points[:, :3].flatten())
                    invalid.extend(int(v < 0) for v in points[:, 3])
            except AssertionError as e:
                sys.exit(f"read_c3d_pyc3d: {path}: py-c3d cannot read the frames: {e}")
            out = {
                "file": path,
                "points": int(r.point_used),
                "frames": len(numbers),
                "first_frame": int(r.first_frame),
                "last_frame": int(r.last_frame),
                "rate": float(r.point_rate),
                "scale": float(r.point_scale),
                "labels": strings(r, "POINT:LABELS"),
                "descriptions": strings(r, "POINT:DESCRIPTIONS"),
                "units": strings(r, "POINT:UNITS"),
                "screen": list(r.get_screen_axis()) if r.get_screen_axis() else None,
                "analog_used": int(r.analog_used),
                "analog_rate": float(r.analog_rate),
                "frame_numbers": [numbers[0], numbers[-1]] if numbers else [],
                "xyz": xyz,
                "invalid": invalid,
            }
            events = []
            used = r.get("EVENT:USED")
            if used is not None and used.int16_value > 0:
                times = r.get("EVENT:TIMES").float_array  # (USED, 2): minutes, seconds
                columns = [strings(r, "EVENT:" + name) or [] for name in ("LABELS", "CONTEXTS", "DESCRIPTIONS")]
                for i in range(used.int16_value):
                    label, context, description = (c[i] if i < len(c) else None for c in columns)
                    events.append({"label": label, "context": context, "description": description,
                                   "time_s": float(times[i][0]) * 60.0 + float(times[i][1])})
            out["events"] = events
            out["header_events"] = [{"label": str(label).strip(), "time_s": float(t)} for t, label in r.header.events]
    out["warnings"] = sorted(set(" ".join(str(w.message).split()) for w in caught))
    return out


def main(args):
    samples, paths = True, 0
    for a in args:
        if a == "--no-samples":  # for the files after it
            samples = False
            continue
        print(json.dumps(read(a, samples)), flush=True)
        paths += 1
    if not paths:
        sys.exit("usage: read_c3d_pyc3d.py [FILE.c3d...] [--no-samples FILE.c3d...]")


if __name__ == "__main__":
    main(sys.argv[1:])
