#!/usr/bin/env python3
"""ctask's rows of `ctask experiment motion` on the MotionBenchMaker suite beside VAMP's
(../shared/benchmarks/mbm/vamp_results.tsv), per robot and scene, as a Markdown table.

usage: mbm_side_by_side.py CTASK.tsv VAMP.tsv
Median times count failed runs as +inf; lengths are medians over solved runs."""
import csv
import math
import statistics
import sys
from collections import defaultdict


def median(xs):
    return statistics.median(xs) if xs else math.nan


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f, delimiter="\t"))


def fmt_time(s):
    if math.isinf(s):
        return "∞"
    if s < 1e-3:
        return f"{s * 1e6:.0f} µs"
    return f"{s * 1e3:.2f} ms"


def main():
    ours, vamp = rows(sys.argv[1]), rows(sys.argv[2])
    groups = defaultdict(lambda: {"t": [], "len": [], "solved": 0, "runs": 0, "hull": 0,
                                  "vt": [], "vlen": [], "vsolved": 0, "vruns": 0})
    for r in ours:
        robot, scene, _ = r["problem"].split("/")
        g = groups[(robot, scene)]
        g["runs"] += 1
        if r["solved"] == "1":
            g["solved"] += 1
            g["t"].append(float(r["time_s"]))
            g["len"].append(float(r["simp_len"]))
        else:
            g["t"].append(math.inf)
        g["hull"] += r["hull_valid"] == "1"
    for r in vamp:
        g = groups[(r["robot"], r["scenario"])]
        g["vruns"] += 1
        if r["solved"] == "1":
            g["vsolved"] += 1
            g["vt"].append(float(r["plan_us"]) * 1e-6)
            g["vlen"].append(float(r["simp_cost"]))
        else:
            g["vt"].append(math.inf)
    print("| robot | scene | solved (ctask / VAMP) | median planning time (ctask / VAMP) | "
          "median simplified length (ctask / VAMP) | paths passing the hulls |")
    print("|---|---|---|---|---|---|")
    for (robot, scene), g in sorted(groups.items()):
        t, vt = median(g["t"]), median(g["vt"])
        ratio = f" ({t / vt:.0f}×)" if vt > 0 and not math.isinf(t) else ""
        print(f"| {robot} | {scene} | {g['solved']}/{g['runs']} / {g['vsolved']}/{g['vruns']} | "
              f"{fmt_time(t)} / {fmt_time(vt)}{ratio} | "
              f"{median(g['len']):.2f} / {median(g['vlen']):.2f} | {g['hull']}/{g['solved']} |")


if __name__ == "__main__":
    main()
