#!/usr/bin/env python3
"""List the Rust functions longer than N lines (default 150), longest first.

    python3 tools/long_functions.py            # src/, functions over 150 lines
    python3 tools/long_functions.py 100 tests  # another threshold and folder

A function runs from its `fn` line to the brace that closes its body; strings, chars and
comments are skipped when braces are counted, so the count is the body's real extent.
"""
import re
import sys
from pathlib import Path

FN = re.compile(r"^\s*(pub(\([^)]*\))?\s+)?(const\s+)?(async\s+)?(unsafe\s+)?fn\s+(\w+)")


def strip(line, state):
    """The line with strings, chars and comments blanked; `state` carries a block comment."""
    out, i, n = [], 0, len(line)
    while i < n:
        if state["block"]:
            j = line.find("*/", i)
            if j < 0:
                return "".join(out)
            state["block"], i = False, j + 2
        elif line.startswith("//", i):
            break
        elif line.startswith("/*", i):
            state["block"], i = True, i + 2
        elif line[i] == '"':
            j = i + 1
            while j < n and line[j] != '"':
                j += 2 if line[j] == "\\" else 1
            i = j + 1
        elif line[i] == "'" and re.match(r"'(\\.|[^\\'])'", line[i:]):
            i += len(re.match(r"'(\\.|[^\\'])'", line[i:]).group(0))
        else:
            out.append(line[i])
            i += 1
    return "".join(out)


def functions(path):
    lines = path.read_text(encoding="utf-8").splitlines()
    state = {"block": False}
    clean = [strip(l, state) for l in lines]
    for start, line in enumerate(lines):
        m = FN.match(line)
        if not m:
            continue
        depth, opened = 0, False
        for k in range(start, len(clean)):
            for c in clean[k]:
                if c == "{":
                    depth, opened = depth + 1, True
                elif c == "}":
                    depth -= 1
            if not opened and ";" in clean[k]:
                break  # a declaration without a body
            if opened and depth == 0:
                yield m.group(6), start + 1, k - start + 1
                break


def main():
    limit = int(sys.argv[1]) if len(sys.argv) > 1 else 150
    root = Path(sys.argv[2] if len(sys.argv) > 2 else "src")
    rows = [
        (n, f"{p}:{line}", name)
        for p in sorted(root.rglob("*.rs"))
        for name, line, n in functions(p)
        if n > limit
    ]
    for n, where, name in sorted(rows, reverse=True):
        print(f"{n:5d}  {where}  {name}")


if __name__ == "__main__":
    main()
