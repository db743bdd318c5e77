#!/usr/bin/env python3
"""Write a table-clearing .ctask with N glasses, derived from examples/table_clearing.ctask.

Usage: gen_table_clearing.py N [--seed S] [--out FILE] [--example FILE]
       (N >= 1; default output: standard output; default example:
       examples/table_clearing.ctask)

The robot, the actions and the task are those of the example, copied from it
verbatim (the task body is its repeat/parallel over `move_glass(any glass,
table)` and `slide(plate, table)`, then `grasp(plate)`); only the world is
replaced. The world keeps the example's robot pose, table (box(0.7, 0.8) at
(1.95, 0, 0.72)) and plate (radius 0.12 at the table's local (-0.05, 0)), and
places N glasses (radius 0.035, height 0.12) from the seed, deterministically:

- glass centres lie in local x in [-0.32, 0.32], y in [-0.37, 0.37], narrowed
  so that the whole glass stands on the table top (|x| <= 0.315, |y| <= 0.365);
- every gap (glass-glass and glass-plate) is at least 1 cm, measured on the
  coordinates as written (3 decimals);
- round(N / 3) glasses, at least one when N >= 1, stand in the plate's path to
  the near edge (local x in [-0.35, -0.05], |y| < 0.15); the others stand
  outside that region.

If the glasses do not fit with those gaps, the table is made 0.1 m longer in y
(keeping its centre) until they do, and the file's header says so. If even the
path region cannot hold its share, the share is lowered to what fits, which the
header also says.

The placement: rejection sampling with random.Random(1_000_003 * S + N), in the
order path glasses first, then the others; a layout that gets stuck starts over
(up to 200 times) before the table grows.

Python 3.11 standard library only.
"""

from __future__ import annotations

import argparse
import hashlib
import math
import random
import re
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
EXAMPLE = REPO / "examples" / "table_clearing.ctask"

TABLE_SIZE = (0.7, 0.8, 0.05)
TABLE_AT = (1.95, 0.0, 0.72)
PLATE_R, PLATE_AT = 0.12, (-0.05, 0.0)
GLASS_R, GLASS_H = 0.035, 0.12
GAP = 0.01
X_LIM, Y_LIM = 0.32, 0.37            # the brief's centre bounds
PATH_X, PATH_Y = (-0.35, -0.05), 0.15  # the plate's way to the near edge
TRIES_PER_GLASS = 5000
RESTARTS = 200


def in_path(x: float, y: float) -> bool:
    return PATH_X[0] <= x <= PATH_X[1] and abs(y) < PATH_Y


def fits(p, placed) -> bool:
    x, y = p
    if math.hypot(x - PLATE_AT[0], y - PLATE_AT[1]) < PLATE_R + GLASS_R + GAP:
        return False
    return all(math.hypot(x - a, y - b) >= 2 * GLASS_R + GAP for a, b in placed)


def layout(n: int, n_path: int, half_y: float, rng: random.Random):
    """One attempt at a layout; None when a glass found no place."""
    # Centre bounds: the brief's (3 cm inside the edge of the 0.7 x 0.8 table, moved out
    # with the edge when the table grows), and the whole glass on the table top.
    xmax = min(X_LIM, TABLE_SIZE[0] / 2 - GLASS_R)
    ymax = min(Y_LIM + (half_y - TABLE_SIZE[1] / 2), half_y - GLASS_R)
    placed: list[tuple[float, float]] = []
    for i in range(n):
        want_path = i < n_path
        for _ in range(TRIES_PER_GLASS):
            if want_path:
                x = rng.uniform(max(PATH_X[0], -xmax), PATH_X[1])
                y = rng.uniform(-PATH_Y, PATH_Y)
            else:
                x = rng.uniform(-xmax, xmax)
                y = rng.uniform(-ymax, ymax)
            x, y = round(x, 3), round(y, 3)
            if in_path(x, y) != want_path or not fits((x, y), placed):
                continue
            placed.append((x, y))
            break
        else:
            return None
    return placed


def attempt(n: int, n_path: int, half_y: float, rng: random.Random):
    for _ in range(RESTARTS):
        got = layout(n, n_path, half_y, rng)
        if got is not None:
            return got
    return None


def place(n: int, seed: int):
    """(glasses, table y size, path share, notes)."""
    n_path = max(1, round(n / 3)) if n >= 1 else 0
    notes = []
    # The path region does not grow with the table: if it cannot hold its share
    # (about 8 glasses fit), lower the share. A separate generator, so that the
    # layouts do not depend on whether this check ran.
    k = n_path
    while k > 1 and attempt(k, k, TABLE_SIZE[1] / 2, random.Random(seed)) is None:
        k -= 1
    if k < n_path:
        notes.append(f"the plate's way holds only {k} glasses with 1 cm gaps, "
                     f"so {k} (not {n_path}) stand in it")
        n_path = k
    rng = random.Random(1_000_003 * seed + n)
    size_y = TABLE_SIZE[1]
    while True:
        got = attempt(n, n_path, size_y / 2, rng)
        if got is not None:
            if size_y > TABLE_SIZE[1] + 1e-9:
                notes.append(f"no layout of {n} glasses with 1 cm gaps was found on the "
                             f"0.8 m table ({RESTARTS} tries), so the table is "
                             f"{size_y:.1f} m long in y instead (same centre)")
            return got, size_y, n_path, notes
        size_y = round(size_y + 0.1, 3)
        if size_y > 6.0:
            sys.exit(f"cannot place {n} glasses even on a {size_y:.1f} m table")


def world_text(glasses, size_y: float, n_path: int, notes: list[str]) -> str:
    tx, ty, tz = TABLE_AT
    lines = [
        f"// {len(glasses)} glass{'es' if len(glasses) != 1 else ''}, {n_path} in the "
        "plate's way to the near edge (local x -0.35..-0.05, |y| < 0.15).",
    ]
    lines += [f"// Note: {s}." for s in notes]
    lines += [
        "world cluttered {",
        "  robot mm at (1.25, 0.0) yaw 0",
        f"  surface table: box({TABLE_SIZE[0]:g}, {size_y:g}, {TABLE_SIZE[2]:g}) "
        f"at ({tx:g}, {ty:.1f}, {tz:g})",
        f"  object plate:  cylinder(r: {PLATE_R:g}, h: 0.02) on table at "
        f"({PLATE_AT[0]:g}, {PLATE_AT[1]:.1f}) as plate",
    ]
    for i, (x, y) in enumerate(glasses, 1):
        tag = "  // in the plate's way" if in_path(x, y) else ""
        lines.append(f"  object glass{i}: cylinder(r: {GLASS_R:g}, h: {GLASS_H:g}) on table "
                     f"at ({x:.3f}, {y:.3f}) as glass{tag}")
    lines.append("}")
    return "\n".join(lines)


def generate(n: int, seed: int, example: Path = EXAMPLE) -> str:
    src = example.read_text()
    m = re.search(r"^world cluttered \{\n.*?^\}\n", src, re.S | re.M)
    if m is None:
        sys.exit(f"{example}: no `world cluttered {{ … }}` block to replace")
    # The example's comment on its own world (the lines right above it) describes
    # four hand-placed glasses; drop it with the world.
    start = m.start()
    before = src[:start].rstrip("\n").split("\n")
    while before and before[-1].startswith("//"):
        before.pop()
    head_end = len("\n".join(before))
    glasses, size_y, n_path, notes = place(n, seed)
    digest = hashlib.sha256(src.encode()).hexdigest()[:12]
    try:
        name = example.resolve().relative_to(REPO)
    except ValueError:
        name = example
    header = (f"// Generated by bench/run/gen_table_clearing.py {n} --seed {seed}: the "
              f"table-clearing task of\n// {name} (sha256 {digest}…; "
              f"robot, actions and tasks copied from it)\n// with {n} glasses placed "
              f"from the seed.\n")
    return (header + "\n" + src[:head_end].rstrip("\n") + "\n\n"
            + world_text(glasses, size_y, n_path, notes) + "\n"
            + src[m.end():])


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("n", type=int, help="number of glasses")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", type=Path, default=None, help="default: standard output")
    ap.add_argument("--example", type=Path, default=EXAMPLE,
                    help="the table-clearing file to derive from "
                         "(default: examples/table_clearing.ctask)")
    args = ap.parse_args()
    if args.n < 1:
        # With no glass the class `glass` that move_glass names does not exist.
        sys.exit("N must be at least 1")
    text = generate(args.n, args.seed, args.example)
    if args.out:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(text)
    else:
        sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
