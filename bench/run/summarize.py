#!/usr/bin/env python3
"""Summarise a runs TSV written by bench/run/run.py as Markdown.

Prints two tables, one row per task:

1. success rate, valid rate (plans that `ctask validate` accepts, of the solved
   runs), median / p90 / max planning time (`stats.planning_s`; an unsolved run
   counts as +inf, so a median or p90 that needs one shows "∞"), median
   iterations (all runs), median process wall time, and the task's target:
   pick_place median planning time under 1 s, the others under 5 s.
2. where the planning time goes: collision checking (inside motion-planner
   calls), the rest of motion planning, goal sampling (IK, including the
   collision check of each drawn goal), symbolic planning, and the framework
   (planning_s - motion - sampling - symbolic). By default these are shares of
   the summed times of all runs of the task (--shares summed); --shares median
   gives the median of the per-run shares instead (which need not add to 100 %).
   When <tsv>.details.jsonl is there, a last column gives the share spent inside
   motion-planner calls that found no path (a part of the two motion columns).

Then a list of the runs that were unsolved or invalid, and planning-time
outliers (over 3x the task's median), each with the command that reproduces it.

Python 3.11 standard library only.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import common  # noqa: E402
from run import TASKS  # noqa: E402

TARGETS = {"pick_place": 1.0}
DEFAULT_TARGET = 5.0
COMPONENTS = ["collision", "rest of motion planning", "goal sampling (IK)",
              "symbolic planning", "framework"]


def parts(r: dict) -> list[float]:
    f = common.fnum
    total = f(r["planning_s"]) or 0.0
    col, mot = f(r["collision_s"]) or 0.0, f(r["motion_s"]) or 0.0
    samp, sym = f(r["sampling_s"]) or 0.0, f(r["symbolic_s"]) or 0.0
    return [col, mot - col, samp, sym, total - mot - samp - sym]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("tsv", type=Path, nargs="?", default=common.OUT_DIR / "tasks.tsv")
    ap.add_argument("--shares", choices=["summed", "median"], default="summed")
    args = ap.parse_args()
    rows = common.read_tsv(args.tsv)
    order = [t[0] for t in TASKS]
    files = {t[0]: (t[1], t[2]) for t in TASKS}
    by_task: dict[str, list[dict]] = {}
    for r in rows:
        by_task.setdefault(r["task"], []).append(r)
    names = [t for t in order if t in by_task] + [t for t in by_task if t not in order]

    print("| task | runs | solved | valid (of solved) | median planning | p90 planning "
          "| max planning | median iterations | median wall | target (median) | met |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    notes = []
    for name in names:
        rs = by_task[name]
        n = len(rs)
        solved = [r for r in rs if r["solved"] == "1"]
        valid = [r for r in solved if r["valid"] == "1"]
        times = [common.fnum(r["planning_s"]) if r["solved"] == "1" else math.inf
                 for r in rs]
        its = [common.fnum(r["iterations"]) or 0 for r in rs]
        walls = [common.fnum(r["wall_s"]) for r in rs]
        med, p90 = common.median(times), common.percentile(times, 90)
        target = TARGETS.get(name, DEFAULT_TARGET)
        met = "yes" if med < target else "**no**"
        print(f"| {name} | {n} | {len(solved)}/{n} ({100 * len(solved) / n:.0f} %) "
              f"| {len(valid)}/{len(solved)} "
              f"| {common.fmt_s(med)} | {common.fmt_s(p90)} | {common.fmt_s(max(times))} "
              f"| {common.median(its):g} | {common.fmt_s(common.median(walls))} "
              f"| < {target:g} s | {met} |")
        rel, task = files.get(name, ("FILE", name))
        for r, t in zip(rs, times):
            why = None
            if r["solved"] != "1":
                why = "unsolved"
            elif r["valid"] != "1":
                why = "plan does not validate"
            elif t > 3 * med:
                why = f"planning {t:.2f} s, {t / med:.1f}x the median"
            if why:
                notes.append(f"- {name} seed {r['seed']}: {why} "
                             f"(`taskset -c 0 target/release/ctask run examples/{rel} --task {task} "
                             f"--seed {r['seed']} -o plan.json`)")

    print()
    how = ("shares of the summed times of all runs" if args.shares == "summed"
           else "medians of the per-run shares")
    print(f"Where the planning time goes ({how}):")
    print()
    # Time inside motion-planner calls that found no path (collision checking included),
    # from the details file when it is there.
    failed: dict[tuple[str, str], float] = {}
    det = Path(f"{args.tsv}.details.jsonl")
    if det.exists():
        for line in det.read_text().splitlines():
            d = json.loads(line)
            failed[(d["task"], str(d["seed"]))] = d.get("motion_failed_s") or 0.0
    extra = " | motion calls that failed (part of collision + rest of motion)" \
        if failed else ""
    print("| task | total planning (sum) | " + " | ".join(COMPONENTS) + extra + " |")
    print("|---|---|" + "---|" * (len(COMPONENTS) + bool(failed)))
    for name in names:
        rs = [r for r in by_task[name] if common.fnum(r["planning_s"])]
        per = [parts(r) for r in rs]
        totals = [common.fnum(r["planning_s"]) for r in rs]
        if args.shares == "summed":
            s = sum(totals)
            shares = [sum(p[i] for p in per) / s for i in range(len(COMPONENTS))]
        else:
            shares = [common.median([p[i] / t for p, t in zip(per, totals)])
                      for i in range(len(COMPONENTS))]
        cells = [f"{100 * x:.1f} %" for x in shares]
        if failed:
            fs = [failed.get((name, r["seed"]), 0.0) for r in rs]
            if args.shares == "summed":
                cells.append(f"{100 * sum(fs) / sum(totals):.1f} %")
            else:
                cells.append(f"{100 * common.median([f / t for f, t in zip(fs, totals)]):.1f} %")
        print(f"| {name} | {sum(totals):.2f} s | " + " | ".join(cells) + " |")

    if notes:
        print()
        print("Unsolved, invalid and slow runs:")
        print()
        print("\n".join(notes))
    return 0


if __name__ == "__main__":
    sys.exit(main())
