#!/usr/bin/env python3
"""Inclusive instructions per call of the functions whose name contains PATTERN, from a callgrind file.

Usage: callgrind_per_call.py CALLGRIND_OUT PATTERN -> "PATTERN: N calls, I Ir inclusive, R Ir per call".
Reads the callgrind format's call records (cfn=, calls=, then the inclusive cost line), following its
name compression ("(id) name" once, "(id)" after)."""
import re, sys
path, pattern = sys.argv[1], sys.argv[2]
names = {}
calls = ir = 0
pending = None  # (name, count) after a calls= line
cfn = None
for line in open(path, errors='replace'):
    line = line.rstrip('\n')
    m = re.match(r'cfn=\((\d+)\)(?: (.*))?$', line)
    if m:
        if m.group(2): names[m.group(1)] = m.group(2)
        cfn = names.get(m.group(1), '')
        continue
    m = re.match(r'fn=\((\d+)\)(?: (.*))?$', line)
    if m:
        if m.group(2): names[m.group(1)] = m.group(2)
        continue
    m = re.match(r'(?:cfl|cfi|fl|fi|fe)=\((\d+)\)', line)
    if m: continue
    m = re.match(r'calls=(\d+)', line)
    if m:
        pending = int(m.group(1)) if cfn and pattern in cfn else None
        continue
    if pending is not None:
        parts = line.split()
        if len(parts) >= 2:
            calls += pending; ir += int(parts[1])
        pending = None
if calls == 0:
    sys.exit(f"error: {path}: no call of a function matching '{pattern}' (inlined, or not run)")
print(f"{pattern}: {calls} calls, {ir} Ir inclusive, {ir / calls:.0f} Ir per call")
