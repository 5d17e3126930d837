#!/usr/bin/env python3
"""Independent structural check of a C3D file, written from the format description (c3d.org,
"The C3D File Format User Guide"), sharing no code with aspace's reader. Reads the header block and
the parameter section with struct, checks their consistency and the data section's size, and
prints what it found as JSON (the gtest compares it with the recording). Exit status 1 and a
message on any inconsistency."""
import json
import struct
import sys


def fail(msg):
    print("check_c3d: " + msg, file=sys.stderr)
    sys.exit(1)


def main(path):
    data = open(path, "rb").read()
    if len(data) < 1024:
        fail(f"{path}: {len(data)} bytes, expected at least a header and a parameter block")
    param_block, key = data[0], data[1]
    if key != 0x50:
        fail(f"header byte 2 is {key:#x}, expected 0x50")
    p0 = (param_block - 1) * 512
    reserved, pkey, nblocks, processor = struct.unpack_from("<BBBB", data, p0)
    if pkey != 0x50:
        fail(f"parameter header byte 2 is {pkey:#x}, expected 0x50")
    if processor != 84:
        fail(f"processor {processor}, expected 84 (Intel)")
    words = struct.unpack_from("<6H", data, 0)  # words 1-6
    points, analog, first, last, gap = words[1:6]
    (scale,) = struct.unpack_from("<f", data, 12)
    data_start, analog_per = struct.unpack_from("<HH", data, 16)
    (rate,) = struct.unpack_from("<f", data, 20)

    # Parameter records: int8 name length (negative = locked), int8 id (negative = group), name,
    # int16 offset to the next record (from the offset field), then for a parameter: int8 type,
    # uint8 dims, dims, data, uint8 description length, description.
    groups, params = {}, {}
    pos = p0 + 4
    end = p0 + nblocks * 512
    while pos + 2 <= end:
        nlen, gid = struct.unpack_from("<bb", data, pos)
        if nlen == 0 or gid == 0:
            break
        nlen = abs(nlen)
        name = data[pos + 2 : pos + 2 + nlen].decode("ascii")
        (offset,) = struct.unpack_from("<H", data, pos + 2 + nlen)
        body = pos + 4 + nlen
        if gid < 0:
            groups[-gid] = name
        else:
            ptype, ndims = struct.unpack_from("<bB", data, body)
            dims = list(data[body + 2 : body + 2 + ndims])
            count = 1
            for d in dims:
                count *= d
            v = body + 2 + ndims
            size = abs(ptype) * count
            raw = data[v : v + size]
            if ptype == -1:
                width = dims[0] if dims else 1
                value = [raw[i : i + width].decode("ascii").rstrip() for i in range(0, len(raw), width)] if width else []
            elif ptype == 1:
                value = list(raw)
            elif ptype == 2:
                value = list(struct.unpack(f"<{count}h", raw))
            elif ptype == 4:
                value = list(struct.unpack(f"<{count}f", raw))
            else:
                fail(f"parameter {name}: unknown type {ptype}")
            desc_len = data[v + size]
            if offset != 2 + 2 + ndims + size + 1 + desc_len:
                fail(f"parameter {name}: offset {offset} does not match its contents")
            params[(gid, name)] = {"type": ptype, "dims": dims, "value": value}
        if offset == 0:
            break
        pos = pos + 2 + nlen + offset
        if pos > end:
            fail(f"parameter records run past the {nblocks} declared blocks")

    def param(group, name):
        gid = [k for k, v in groups.items() if v == group]
        if not gid or (gid[0], name) not in params:
            fail(f"missing parameter {group}:{name}")
        return params[(gid[0], name)]

    used = param("POINT", "USED")["value"][0]
    if used != points:
        fail(f"POINT:USED {used} != header points {points}")
    frames = param("POINT", "FRAMES")["value"][0] & 0xFFFF
    if frames != last - first + 1:
        fail(f"POINT:FRAMES {frames} != header last - first + 1 = {last - first + 1}")
    if param("POINT", "DATA_START")["value"][0] != data_start:
        fail("POINT:DATA_START disagrees with header word 9")
    pscale = param("POINT", "SCALE")["value"][0]
    if abs(pscale - scale) > 1e-9 or scale >= 0:
        fail(f"scale {scale} / POINT:SCALE {pscale}: expected the same negative (float) value")
    if abs(param("POINT", "RATE")["value"][0] - rate) > 1e-6:
        fail("POINT:RATE disagrees with the header rate")
    labels = param("POINT", "LABELS")["value"]
    if len(labels) != points:
        fail(f"{len(labels)} labels for {points} points")
    descriptions = param("POINT", "DESCRIPTIONS")["value"]
    if len(descriptions) != points:
        fail(f"{len(descriptions)} POINT:DESCRIPTIONS for {points} points")
    # Analog: word 3 = ANALOG:USED x word 10, and ANALOG:RATE = word 10 x POINT:RATE (the manual's
    # rules, which py-c3d enforces).
    analog_used = param("ANALOG", "USED")["value"][0]
    analog_rate = param("ANALOG", "RATE")["value"][0]
    if analog != analog_used * analog_per:
        fail(f"header word 3 = {analog}, ANALOG:USED {analog_used} x word 10 {analog_per} = {analog_used * analog_per}")
    if abs(analog_rate - analog_per * rate) > 1e-6:
        fail(f"ANALOG:RATE {analog_rate} != header word 10 {analog_per} x POINT:RATE {rate}")
    screen = None
    gid = [k for k, v in groups.items() if v == "POINT"][0]
    if (gid, "X_SCREEN") in params or (gid, "Y_SCREEN") in params:
        screen = [param("POINT", "X_SCREEN")["value"][0], param("POINT", "Y_SCREEN")["value"][0]]
        for v in screen:
            if len(v) != 2 or v[0] not in "+-" or v[1] not in "XYZ":
                fail(f"POINT:X_SCREEN/Y_SCREEN {screen}: expected two of +X, -X, +Y, ...")
        if screen[0][1] == screen[1][1]:
            fail(f"POINT:X_SCREEN and Y_SCREEN name the same axis: {screen}")
    if data_start <= param_block + nblocks - 1:
        fail("data section overlaps the parameter section")
    need = (data_start - 1) * 512 + frames * points * 16
    if len(data) < need:
        fail(f"file has {len(data)} bytes, the data section needs {need}")
    ev_used = param("EVENT", "USED")["value"][0]
    events = []
    if ev_used:
        times = param("EVENT", "TIMES")
        if times["dims"] != [2, ev_used]:
            fail(f"EVENT:TIMES dims {times['dims']}, expected [2, {ev_used}]")
        ev_labels = param("EVENT", "LABELS")["value"]
        ev_contexts = param("EVENT", "CONTEXTS")["value"]
        ev_descriptions = param("EVENT", "DESCRIPTIONS")["value"]
        if not (len(ev_labels) == len(ev_contexts) == len(ev_descriptions) == ev_used):
            fail(f"EVENT:USED {ev_used}, LABELS {len(ev_labels)}, CONTEXTS {len(ev_contexts)}, DESCRIPTIONS {len(ev_descriptions)}")
        known_contexts = param("EVENT_CONTEXT", "LABELS")["value"]
        if param("EVENT_CONTEXT", "USED")["value"][0] != len(known_contexts):
            fail("EVENT_CONTEXT:USED disagrees with its LABELS")
        first_t, last_t = (first - 1) / rate, (last - 1) / rate
        for i in range(ev_used):
            t = times["value"][2 * i] * 60.0 + times["value"][2 * i + 1]
            if ev_contexts[i] not in known_contexts:
                fail(f"event {i} context {ev_contexts[i]!r} is not one of EVENT_CONTEXT:LABELS {known_contexts}")
            if not (first_t - 1e-4 <= t <= last_t + 1e-4):
                fail(f"event {i} ({ev_labels[i]}) at {t} s, outside the frames [{first_t}, {last_t}] s")
            events.append({"label": ev_labels[i], "context": ev_contexts[i], "time_s": t, "description": ev_descriptions[i]})
        keys = [(e["label"], e["context"], round(e["time_s"], 3)) for e in events]
        if len(set(keys)) != len(keys):
            fail("an event is stored twice (same label, context and time to the millisecond)")
    # The first frame's samples: x, y, z, word 4 as floats.
    first_frame = []
    base = (data_start - 1) * 512
    for p in range(points):
        x, y, z, w = struct.unpack_from("<4f", data, base + 16 * p)
        first_frame.append([x, y, z, w])
    print(json.dumps({"points": points, "analog": analog, "first_frame": first, "last_frame": last, "scale": scale,
                      "rate": rate, "data_start": data_start, "parameter_blocks": nblocks, "processor": processor,
                      "groups": sorted(groups.values()), "labels": labels, "units": param("POINT", "UNITS")["value"],
                      "events": events, "frame0": first_frame, "analog_rate": analog_rate,
                      "analog_per_frame": analog_per, "screen": screen, "descriptions": descriptions}))


if __name__ == "__main__":
    main(sys.argv[1])
