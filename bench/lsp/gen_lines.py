#!/usr/bin/env python3
"""Writes one-line `.ctask` files for bench/lsp/tokens.py: an action block of calls
`f(p1) f(p2) …` of about 100 KB and 1 MB, and the same with a non-ASCII string argument
`f("é€😀1") …`, as line100k, line1m, uni100k and uni1m.ctask.

Usage: python3 bench/lsp/gen_lines.py OUT_DIR
"""
import os
import sys


def line(size, uni):
    parts = ["action a() = sequence { "]
    n, i = len(parts[0]), 0
    while n < size:
        p = f'f("é€😀{i}") ' if uni else f"f(p{i % 100}) "
        parts.append(p)
        n += len(p)
        i += 1
    return "".join(parts) + "}\naction f(x: object) = sequence { }\n"


def main():
    out = sys.argv[1]
    os.makedirs(out, exist_ok=True)
    for name, size, uni in [("line100k", 100_000, False), ("uni100k", 100_000, True),
                            ("line1m", 1_000_000, False), ("uni1m", 1_000_000, True)]:
        with open(os.path.join(out, name + ".ctask"), "w", encoding="utf-8") as f:
            f.write(line(size, uni))


if __name__ == "__main__":
    main()
