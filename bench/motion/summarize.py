#!/usr/bin/env python3
"""Side-by-side summary of ctask and OMPL runs on the shared motion suite.

usage: summarize.py CTASK.tsv OMPL.tsv [--ompl-planner RRTConnect] [--md-out FILE] [--strict]

Both files have one row per (problem, planner, seed) with at least the columns
problem, planner, seed, solved, time_s, validity_checks, simp_len, final_path_valid.
Median time is over all runs with failures as +inf (as in the suite's summarize.py);
checks and lengths are medians over solved runs. ctask's targets: 100 % success,
median CPU time <= OMPL's, median checks <= 1.5x OMPL's, median simplified length
<= 1.1x OMPL's. --strict exits 1 unless every target passes. Standard library only.
"""
import csv
import math
import statistics
import sys


def load(path, planner=None):
    rows = list(csv.DictReader(open(path), delimiter="\t"))
    if planner:
        rows = [r for r in rows if r["planner"] == planner]
    groups = {}
    for r in rows:
        groups.setdefault(r["problem"], []).append(r)
    return groups


def med(xs):
    return statistics.median(xs) if xs else math.nan


def summary(rows):
    ok = [r for r in rows if r["solved"] == "1"]
    times = [float(r["time_s"]) if r["solved"] == "1" else math.inf for r in rows]
    return {
        "runs": len(rows),
        "success": len(ok) / len(rows) if rows else 0.0,
        "time": med(times),
        "checks": med([float(r["validity_checks"]) for r in ok]),
        "len": med([float(r["simp_len"]) for r in ok]),
        "valid": all(r.get("final_path_valid") == "1" for r in ok),
    }


def fmt_t(t):
    if t == math.inf:
        return "> limit"
    if math.isnan(t):
        return "-"
    return "%.2f ms" % (t * 1e3) if t < 1 else "%.2f s" % t


def main():
    args = sys.argv[1:]
    strict = "--strict" in args
    args = [a for a in args if a != "--strict"]
    md_out = None
    planner = "RRTConnect"
    if "--md-out" in args:
        i = args.index("--md-out")
        md_out = args[i + 1]
        del args[i:i + 2]
    if "--ompl-planner" in args:
        i = args.index("--ompl-planner")
        planner = args[i + 1]
        del args[i:i + 2]
    ours_all = load(args[0])
    ompl_all = load(args[1], planner)
    lines = [
        "| problem | runs (ctask / OMPL) | success | median CPU time | median validity checks | median simplified length | final paths valid | targets |",
        "|---|---|---|---|---|---|---|---|",
    ]
    all_pass = True
    for prob, rows in ours_all.items():
        o = summary(rows)
        if prob not in ompl_all:
            continue
        b = summary(ompl_all[prob])
        t_ok = o["time"] <= b["time"]
        c_ok = o["checks"] <= 1.5 * b["checks"]
        l_ok = o["len"] <= 1.1 * b["len"]
        s_ok = o["success"] == 1.0
        marks = []
        for name, ok in (("success", s_ok), ("time", t_ok), ("checks", c_ok), ("length", l_ok)):
            marks.append(name + (" ✓" if ok else " ✗"))
        all_pass &= s_ok and t_ok and c_ok and l_ok and o["valid"]
        lines.append(
            "| %s | %d / %d | %d%% / %d%% | %s / %s (%.2fx) | %d / %d (%.2fx) | %.2f / %.2f (%.2fx) | %s | %s |"
            % (
                prob, o["runs"], b["runs"], round(100 * o["success"]), round(100 * b["success"]),
                fmt_t(o["time"]), fmt_t(b["time"]), o["time"] / b["time"] if b["time"] else math.nan,
                o["checks"], b["checks"], o["checks"] / b["checks"],
                o["len"], b["len"], o["len"] / b["len"],
                "yes" if o["valid"] else "NO", ", ".join(marks),
            )
        )
    text = "\n".join(lines)
    print(text)
    if md_out:
        open(md_out, "w").write(text + "\n")
    if strict and not all_pass:
        sys.exit(1)


if __name__ == "__main__":
    main()
