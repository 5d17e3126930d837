#!/usr/bin/env python3
"""Puts each test file's code in a namespace of its own, so the suite can compile as unity batches.

tests/CMakeLists.txt builds every test executable with UNITY_BUILD and names ASPACE_TEST_FILE as the
unique-id macro: CMake defines it to a different identifier before each file of a batch. A file's
helpers (`kWalk`, `train()`, fixtures, `using` lines) then stay in that file, as they would in a build
of one file at a time. Run it on new test files (it leaves wrapped ones alone):
    tests/wrap_test_files.py [FILE...]   (default: every tests/<module>/*.cpp)
The namespace opens after the file's last #include. A file whose code sits in `namespace aspace::...`
blocks gets the per-file namespace inside each of those blocks, so lookups into aspace still work.
"""
import glob
import os
import re
import sys

OPEN = "namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)"
CLOSE = "}  // namespace ASPACE_TEST_FILE"
SKIP = {"common/AllocationCounter.cpp"}  # replaces operator new: built on its own


def wrap(text):
    if "ASPACE_TEST_FILE" in text:
        return None
    lines = text.split("\n")
    last_include = max(i for i, l in enumerate(lines) if l.startswith("#include"))
    body = lines[last_include + 1:]
    top = [l for l in body if l and not l.startswith((" ", "\t", "//", "}", "#"))]
    reopens = [l for l in top if re.match(r"namespace aspace(::\w+)* \{", l)]
    if reopens:
        # Every top-level block must be such a namespace block: wrap inside each.
        out, depth = lines[:last_include + 1], 0
        for l in body:
            m = re.match(r"(namespace aspace(::\w+)*) \{(.*)$", l)
            if depth == 0 and m:
                out += [l, OPEN]
                depth = 1
                continue
            if depth == 1 and re.match(r"\}\s*// namespace aspace", l):
                out += [CLOSE, l]
                depth = 0
                continue
            if depth == 0 and l and not l.startswith(("//", "#")) and l.strip():
                raise SystemExit("code outside the aspace namespace blocks: " + l)
            out.append(l)
        return "\n".join(out)
    while body and body[-1] == "":
        body.pop()
    return "\n".join(lines[:last_include + 1] + ["", OPEN] + body + [CLOSE, ""])


def main():
    root = os.path.dirname(os.path.abspath(__file__))
    files = sys.argv[1:] or sorted(glob.glob(os.path.join(root, "*", "*.cpp")))
    for f in files:
        if os.path.relpath(f, root) in SKIP:
            continue
        with open(f) as fh:
            text = fh.read()
        wrapped = wrap(text)
        if wrapped is not None:
            with open(f, "w") as fh:
                fh.write(wrapped)
            print("wrapped", os.path.relpath(f, root))


if __name__ == "__main__":
    main()
