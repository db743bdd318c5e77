#!/usr/bin/env python3
"""Geometric action costs: the inspection tour with and without `cost distance(a, b)`.

For seeds 1..N, runs `ctask run examples/inspection_tour.ctask --task inspect --seed S`
on the example as written and on a copy with the binding's `cost` removed (so the
symbolic planner counts steps), validates every solved plan, and reports per variant the
runs solved, the order of the visits, the base's travel in the plane (metres, summed over
the plan's base motions) and the planning time from the plan document.

    python3 bench/run/cost_binding.py --seeds 10

Python 3.11 standard library only; runs are sequential and pinned to one core.
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import subprocess
import tempfile
from pathlib import Path

from common import DEFAULT_CTASK, REPO, pin_prefix

EXAMPLE = REPO / "examples" / "inspection_tour.ctask"
COST = " cost distance(a, b)"


def tour(doc: dict) -> tuple[list[str], float]:
    """The points the drives go to, in order, and the base's travel in the plane."""
    order, travel = [], 0.0
    for seg in doc.get("segments", []):
        if seg.get("kind") != "motion" or seg.get("group") != "base":
            continue
        name = seg.get("action", "")
        if "/drive_to(" in name:
            order.append(name.split("/drive_to(")[1].split(")")[0].split(", ")[1])
        path = seg.get("path", [])
        for p, q in zip(path, path[1:]):
            travel += math.hypot(q[0] - p[0], q[1] - p[1])
    return order, travel


def run(ctask: Path, src: Path, seed: int, out: Path, cpu: int | None) -> dict:
    pin = pin_prefix(cpu)
    plan = out / f"{src.stem}-{seed}.json"
    r = subprocess.run(pin + [str(ctask), "run", str(src), "--task", "inspect", "--seed",
                              str(seed), "-q", "-o", str(plan)],
                       capture_output=True, text=True)
    row = {"seed": seed, "solved": r.returncode == 0, "valid": False, "order": [],
           "travel_m": math.nan, "planning_s": math.nan, "symbolic_s": math.nan}
    if r.returncode == 0:
        doc = json.loads(plan.read_text())
        row["order"], row["travel_m"] = tour(doc)
        row["planning_s"] = doc["stats"]["planning_s"]
        row["symbolic_s"] = doc["stats"]["time_s"].get("symbolic", 0.0)
        v = subprocess.run(pin + [str(ctask), "validate", str(plan)], capture_output=True)
        row["valid"] = v.returncode == 0
    return row


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--ctask", type=Path, default=DEFAULT_CTASK)
    ap.add_argument("--cpu", type=int, default=0)
    ap.add_argument("--no-pin", action="store_true")
    a = ap.parse_args()
    cpu = None if a.no_pin else a.cpu
    text = EXAMPLE.read_text()
    assert COST in text, "the example binds its drive's cost"
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp)
        # The copy sits beside the example's imports-free text: nothing else changes.
        unit = out / "inspection_tour_unit.ctask"
        unit.write_text(text.replace(COST, ""))
        variants = [("cost distance(a, b)", EXAMPLE), ("no cost (steps)", unit)]
        print("| variant | solved | valid | order of visits | base travel (m), median [min, max] "
              "| planning time (ms), median [min, max] | symbolic planning (ms), median |")
        print("|---|---|---|---|---|---|---|")
        for label, src in variants:
            rows = [run(a.ctask, src, s, out, cpu) for s in range(1, a.seeds + 1)]
            ok = [r for r in rows if r["solved"]]
            orders = sorted({" → ".join(r["order"]) for r in ok})
            tr = [r["travel_m"] for r in ok]
            pt = [1000 * r["planning_s"] for r in ok]
            st = [1000 * r["symbolic_s"] for r in ok]
            fmt = lambda v, d: (f"{statistics.median(v):.{d}f} [{min(v):.{d}f}, {max(v):.{d}f}]"
                                if v else "–")
            print(f"| {label} | {len(ok)}/{len(rows)} | {sum(r['valid'] for r in ok)}/{len(ok)} "
                  f"| {'; '.join(orders)} | {fmt(tr, 2)} | {fmt(pt, 2)} "
                  f"| {statistics.median(st) if st else math.nan:.3f} |")


if __name__ == "__main__":
    main()
