#!/usr/bin/env python3
"""Deterministic generators for PDDL instances larger than the shared IPC set.

Writes <out>/<domain>-large/domain.pddl plus problem files, for:

  blocks-large       IPC 2000 4-operator 'blocks' domain (untyped): random
                     initial towers, random goal towers (goal lists only `on`
                     atoms, like the IPC instances).
  gripper-large      IPC 1998 gripper: all balls start in rooma, goal roomb.
  logistics00-large  IPC 2000 logistics: ceil(p/3) cities with one truck and
                     two locations each (pos<i>, airport apt<i>), about one
                     airplane per 2.5 cities; random package origins/goals.

The domain files are copied byte-for-byte from the shared benchmark set, so
the generated problems use exactly its predicate and action names. Every
random choice comes from random.Random(seed + per-instance offset), so the
output is a pure function of (seed, sizes); re-running overwrites the files
with identical content.

Python 3.11 standard library only.

  python3 bench/pddl/gen.py                       # default suite
  python3 bench/pddl/gen.py --out /tmp/g --domain blocks --sizes 8
"""

from __future__ import annotations

import argparse
import math
import random
import shutil
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
DEFAULT_OUT = REPO / "bench" / "out" / "generated"
# ../shared beside the checkout, wherever the checkout is.
DEFAULT_SHARED = Path(__file__).resolve().parents[3] / "shared" / "benchmarks" / "pddl"

# Default suite: the first size of each list is the headline instance.
DEFAULT_SIZES = {
    "blocks": [30, 35, 40],
    "gripper": [60, 40, 80],
    "logistics00": [20, 15, 25],
}


def _wrap(atoms: list[str], indent: str, width: int = 78) -> str:
    """Join atoms into lines no longer than `width` (for readability only)."""
    lines: list[str] = []
    cur = ""
    for a in atoms:
        if cur and len(indent) + len(cur) + 1 + len(a) > width:
            lines.append(cur)
            cur = a
        else:
            cur = f"{cur} {a}" if cur else a
    if cur:
        lines.append(cur)
    return ("\n" + indent).join(lines)


def _problem(name: str, domain: str, objects: list[str], init: list[str],
             goal: list[str]) -> str:
    return (
        f"(define (problem {name})\n"
        f"  (:domain {domain})\n"
        f"  (:objects {_wrap(objects, '    ')})\n"
        f"  (:init\n    {_wrap(init, '    ')})\n"
        f"  (:goal (and\n    {_wrap(goal, '    ')})))\n"
    )


# ---------------------------------------------------------------- blocks ---

def random_towers(blocks: list[str], rng: random.Random) -> list[list[str]]:
    """A random configuration: a list of towers, each listed bottom to top.

    Blocks are shuffled and cut into towers at random points; each gap
    starts a new tower with probability 1/3, which gives towers of about
    three blocks on average (mixing tall and short towers).
    """
    order = blocks[:]
    rng.shuffle(order)
    towers: list[list[str]] = [[order[0]]]
    for b in order[1:]:
        if rng.random() < 1 / 3:
            towers.append([b])
        else:
            towers[-1].append(b)
    return towers


def gen_blocks(n: int, seed: int) -> tuple[str, str]:
    rng = random.Random(seed * 1000 + n)
    blocks = [f"b{i}" for i in range(1, n + 1)]
    init_towers = random_towers(blocks, rng)
    while True:
        goal_towers = random_towers(blocks, rng)
        if goal_towers != init_towers:
            break
    init = ["(handempty)"]
    for t in init_towers:
        init.append(f"(ontable {t[0]})")
        for below, above in zip(t, t[1:]):
            init.append(f"(on {above} {below})")
        init.append(f"(clear {t[-1]})")
    goal = []
    for t in goal_towers:
        for below, above in zip(t, t[1:]):
            goal.append(f"(on {above} {below})")
    if not goal:  # all blocks on the table in the goal: state it explicitly
        goal = [f"(ontable {b})" for b in blocks]
    name = f"blocks-{n}-s{seed}"
    return f"blocks-{n}.pddl", _problem(name, "BLOCKS", blocks, init, goal)


# --------------------------------------------------------------- gripper ---

def gen_gripper(n: int, seed: int) -> tuple[str, str]:
    # The IPC gripper family has no random parameters; `seed` is unused but
    # kept for a uniform interface.
    balls = [f"ball{i}" for i in range(1, n + 1)]
    objects = ["rooma", "roomb", *balls, "left", "right"]
    init = ["(room rooma)", "(room roomb)"]
    init += [f"(ball {b})" for b in balls]
    init += ["(gripper left)", "(gripper right)", "(at-robby rooma)",
             "(free left)", "(free right)"]
    init += [f"(at {b} rooma)" for b in balls]
    goal = [f"(at {b} roomb)" for b in balls]
    return f"gripper-{n}.pddl", _problem(f"gripper-{n}", "gripper-strips",
                                         objects, init, goal)


# ----------------------------------------------------------- logistics00 ---

def logistics_shape(p: int) -> tuple[int, int]:
    """(cities, airplanes) for p packages, following the IPC 2000 track
    proportions (about 3 packages per city, 1 airplane per 2.5 cities)."""
    cities = max(2, math.ceil(p / 3))
    planes = max(1, round(cities / 2.5))
    return cities, planes


def gen_logistics(p: int, seed: int) -> tuple[str, str]:
    rng = random.Random(seed * 1000 + 500 + p)
    cities, planes = logistics_shape(p)
    cits = [f"cit{i}" for i in range(1, cities + 1)]
    poss = [f"pos{i}" for i in range(1, cities + 1)]
    apts = [f"apt{i}" for i in range(1, cities + 1)]
    trus = [f"tru{i}" for i in range(1, cities + 1)]
    apns = [f"apn{i}" for i in range(1, planes + 1)]
    objs = [f"obj{i}" for i in range(1, p + 1)]
    locs = poss + apts
    objects = apns + apts + poss + cits + trus + objs
    init = [f"(package {o})" for o in objs]
    init += [f"(truck {t})" for t in trus]
    init += [f"(city {c})" for c in cits]
    init += [f"(location {l})" for l in locs]
    init += [f"(airport {a})" for a in apts]
    init += [f"(airplane {a})" for a in apns]
    for i in range(cities):
        init.append(f"(in-city {poss[i]} {cits[i]})")
        init.append(f"(in-city {apts[i]} {cits[i]})")
    for a in apns:
        init.append(f"(at {a} {rng.choice(apts)})")
    for i, t in enumerate(trus):
        init.append(f"(at {t} {rng.choice([poss[i], apts[i]])})")
    goal = []
    for o in objs:
        start = rng.choice(locs)
        dest = rng.choice([l for l in locs if l != start])
        init.append(f"(at {o} {start})")
        goal.append(f"(at {o} {dest})")
    return (f"logistics-{p}.pddl",
            _problem(f"logistics-{p}-s{seed}", "logistics", objects, init,
                     goal))


GENERATORS = {
    "blocks": gen_blocks,
    "gripper": gen_gripper,
    "logistics00": gen_logistics,
}


def generate(out: Path, shared: Path, domains: list[str],
             sizes: dict[str, list[int]], seed: int) -> list[Path]:
    written: list[Path] = []
    for dom in domains:
        src_domain = shared / dom / "domain.pddl"
        if not src_domain.is_file():
            raise SystemExit(f"gen.py: missing {src_domain}")
        ddir = out / f"{dom}-large"
        ddir.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(src_domain, ddir / "domain.pddl")
        for n in sizes[dom]:
            fname, text = GENERATORS[dom](n, seed)
            path = ddir / fname
            path.write_text(text)
            written.append(path)
    return written


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=Path, default=DEFAULT_OUT,
                    help=f"output directory (default {DEFAULT_OUT})")
    ap.add_argument("--shared", type=Path, default=DEFAULT_SHARED,
                    help="shared IPC benchmark dir holding <domain>/domain.pddl")
    ap.add_argument("--seed", type=int, default=1, help="base seed (default 1)")
    ap.add_argument("--domain", action="append", choices=sorted(GENERATORS),
                    help="generate only this domain (repeatable)")
    ap.add_argument("--sizes", type=str, default=None,
                    help="comma-separated sizes (blocks / balls / packages), "
                         "overriding the defaults for the selected domains")
    args = ap.parse_args(argv)
    domains = args.domain or list(GENERATORS)
    sizes = {d: list(v) for d, v in DEFAULT_SIZES.items()}
    if args.sizes:
        custom = [int(x) for x in args.sizes.split(",") if x.strip()]
        if any(x < 1 for x in custom):
            ap.error("--sizes must be positive")
        for d in domains:
            sizes[d] = custom
    for p in generate(args.out, args.shared, domains, sizes, args.seed):
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main())
