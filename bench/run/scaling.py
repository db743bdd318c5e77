#!/usr/bin/env python3
"""Table clearing with n glasses: how `ctask run` scales with the number of glasses.

For n in --ns (default 1, 2, 4, 8, 12) and seeds 1..K (default 10), generate the
task with bench/run/gen_table_clearing.py (layout seed = the run's seed, so
each seed is a different table as well as a different search; --layout-seed S
fixes one layout per n instead), check it with `ctask check`, and solve it with
`ctask run --task clear_table --seed SEED --timeout T` (with --policy and --focus
when given) pinned to one core, then
validate the plan. Runs are sequential, seeds in the outer loop, so a change of
machine load falls on every n alike.

Output:
  <out>                 TSV: n, layout_seed, the common.COLUMNS, then
                        segments, glass_moves (glasses put down), glasses_moved
                        (distinct), path_glasses (glasses standing in the
                        plate's way), path_glasses_moved
  <out>.details.jsonl   one record per run
  <out>.meta.json       machine, load, commit, settings
  <gen-dir>/table_clearing_n<N>_s<S>.ctask   the generated tasks

Prints a Markdown table (n, success rate, valid, median and p90 planning time,
median iterations, median motion calls, median glass moves) and the exponent b
of a least-squares fit of log(median planning time) on log(n) (time ~ a n^b).
An unsolved run counts as +inf in medians and percentiles; an n whose median is
+inf is left out of the fit, which the output says. `--summarize TSV` prints
the table and the fit of an existing TSV without running anything.

Python 3.11 standard library only.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import common  # noqa: E402
import gen_table_clearing  # noqa: E402

EXTRA = ["segments", "glass_moves", "glasses_moved", "path_glasses", "path_glasses_moved"]
HEADER = ["n", "layout_seed"] + common.COLUMNS + EXTRA


def path_glasses(text: str) -> list[str]:
    return re.findall(r"object (glass\d+):[^\n]*// in the plate's way", text)


def fit_power(points: list[tuple[float, float]]) -> tuple[float, float]:
    """Least squares of log t = log a + b log n; returns (a, b)."""
    xs = [math.log(n) for n, _ in points]
    ys = [math.log(t) for _, t in points]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    sxx = sum((x - mx) ** 2 for x in xs)
    b = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx
    return math.exp(my - b * mx), b


def summarize(tsv: Path) -> int:
    rows = common.read_tsv(tsv)
    ns = sorted({int(r["n"]) for r in rows})
    print("| n | runs | solved | valid (of solved) | median planning | p90 planning "
          "| median iterations | median motion calls | median glass moves "
          "(distinct glasses) |")
    print("|---|---|---|---|---|---|---|---|---|")
    medians = []
    notes = []
    for n in ns:
        rs = [r for r in rows if int(r["n"]) == n]
        solved = [r for r in rs if r["solved"] == "1"]
        valid = [r for r in solved if r["valid"] == "1"]
        times = [common.fnum(r["planning_s"]) if r["solved"] == "1" else math.inf
                 for r in rs]
        med = common.median(times)
        medians.append((n, med))
        its = common.median([common.fnum(r["iterations"]) or 0 for r in rs])
        mc = common.median([common.fnum(r["motion_calls"]) or 0 for r in rs])
        moves = common.median([common.fnum(r["glass_moves"]) for r in solved]) \
            if solved else math.nan
        distinct = common.median([common.fnum(r["glasses_moved"]) for r in solved]) \
            if solved else math.nan
        print(f"| {n} | {len(rs)} | {len(solved)}/{len(rs)} "
              f"({100 * len(solved) / len(rs):.0f} %) | {len(valid)}/{len(solved)} "
              f"| {common.fmt_s(med, 2)} | {common.fmt_s(common.percentile(times, 90), 2)} "
              f"| {its:g} | {mc:g} | {moves:g} ({distinct:g}) |")
        for r in rs:
            if r["solved"] != "1" or r["valid"] != "1":
                why = "unsolved" if r["solved"] != "1" else "plan does not validate"
                notes.append(f"- n = {n}, seed {r['seed']}: {why} after "
                             f"{r['planning_s'] or '?'} s, {r['iterations'] or '?'} "
                             f"iterations")
    finite = [(n, t) for n, t in medians if math.isfinite(t) and t > 0]
    left = [n for n, t in medians if not math.isfinite(t)]
    print()
    if len(finite) >= 2:
        a, b = fit_power(finite)
        print(f"Fit of median planning time: t ≈ {a:.3g} s · n^{b:.2f} "
              f"(least squares on log t vs log n over n = "
              f"{', '.join(str(n) for n, _ in finite)}); "
              f"exponent b = {b:.2f}, target b ≤ 2: {'met' if b <= 2 else 'NOT met'}.")
        if left:
            print(f"Left out of the fit (median unsolved): n = "
                  f"{', '.join(map(str, left))}.")
        slopes = [f"{n0}→{n1}: {math.log(t1 / t0) / math.log(n1 / n0):.2f}"
                  for (n0, t0), (n1, t1) in zip(finite, finite[1:])]
        print(f"Local exponents between consecutive n: {'; '.join(slopes)}.")
    else:
        print("Too few n with a finite median planning time to fit a power law.")
    if notes:
        print()
        print("\n".join(notes))
    return 0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--ns", default="1,2,4,8,12", help="glass counts (default 1,2,4,8,12)")
    ap.add_argument("--seeds", type=int, default=10, help="seeds 1..K (default 10)")
    ap.add_argument("--layout-seed", type=int, default=None,
                    help="one layout per n from this seed (default: the run's seed)")
    ap.add_argument("--timeout", type=float, default=120.0,
                    help="ctask run --timeout in seconds (default 120)")
    ap.add_argument("--max-iterations", type=int, default=None,
                    help="ctask run --max-iterations (default: the CLI's own)")
    ap.add_argument("--policy", default=None,
                    help="ctask run --policy (default: the CLI's own)")
    ap.add_argument("--focus", type=float, default=None,
                    help="ctask run --focus (default: the CLI's own)")
    ap.add_argument("--ctask", type=Path, default=common.DEFAULT_CTASK)
    ap.add_argument("--out", type=Path, default=common.OUT_DIR / "scaling.tsv")
    ap.add_argument("--gen-dir", type=Path, default=common.OUT_DIR / "generated")
    ap.add_argument("--example", type=Path, default=gen_table_clearing.EXAMPLE,
                    help="the table-clearing file to derive the tasks from "
                         "(default: examples/table_clearing.ctask)")
    ap.add_argument("--cpu", type=int, default=0)
    ap.add_argument("--no-pin", action="store_true")
    ap.add_argument("--summarize", type=Path, default=None, metavar="TSV",
                    help="only print the table and fit of an existing TSV")
    args = ap.parse_args()
    if args.summarize:
        return summarize(args.summarize)
    if not args.ctask.exists():
        sys.exit(f"no ctask binary at {args.ctask}: cargo build --release -p ctask-cli")
    ns = [int(x) for x in args.ns.split(",")]
    cpu = None if args.no_pin else args.cpu
    args.gen_dir.mkdir(parents=True, exist_ok=True)
    args.out.parent.mkdir(parents=True, exist_ok=True)

    # Generate and check every task first: a generator bug should stop the run
    # before any time is spent planning.
    files: dict[tuple[int, int], tuple[Path, list[str]]] = {}
    for seed in range(1, args.seeds + 1):
        for n in ns:
            ls = args.layout_seed if args.layout_seed is not None else seed
            if (n, ls) in files:
                continue
            text = gen_table_clearing.generate(n, ls, args.example)
            f = args.gen_dir / f"table_clearing_n{n}_s{ls}.ctask"
            f.write_text(text)
            files[(n, ls)] = (f, path_glasses(text))
    chk = subprocess.run([str(args.ctask), "check"] + [str(f) for f, _ in files.values()],
                         capture_output=True, text=True)
    if chk.returncode != 0:
        sys.exit("ctask check rejects a generated task:\n" + chk.stdout + chk.stderr)
    print(f"generated and checked {len(files)} tasks in {args.gen_dir}", file=sys.stderr)

    meta = common.machine_meta(args.ctask, cpu)
    meta.update(ns=ns, seeds=args.seeds, layout_seed=args.layout_seed or "per run",
                timeout_s=args.timeout, max_iterations=args.max_iterations,
                policy=args.policy or "default", focus=args.focus,
                example=str(args.example))
    extra = (["--policy", args.policy] if args.policy else []) + \
        (["--focus", f"{args.focus:g}"] if args.focus is not None else [])
    with open(args.out, "w") as out, open(f"{args.out}.details.jsonl", "w") as det:
        out.write("\t".join(HEADER) + "\n")
        for seed in range(1, args.seeds + 1):
            for n in ns:
                ls = args.layout_seed if args.layout_seed is not None else seed
                f, in_way = files[(n, ls)]
                row, details = common.run_one(
                    args.ctask, f, "clear_table", seed, timeout_s=args.timeout,
                    max_iterations=args.max_iterations, cpu=cpu, extra_args=extra)
                moved = {o: k for o, k in details["detaches"].items() if o != "plate"}
                solved = row["solved"] == 1
                row.update(
                    n=n, layout_seed=ls, segments=details["segments"],
                    glass_moves=sum(moved.values()) if solved else "",
                    glasses_moved=len(moved) if solved else "",
                    path_glasses=len(in_way),
                    path_glasses_moved=len(set(moved) & set(in_way)) if solved else "")
                out.write("\t".join(str(row[c]) for c in HEADER) + "\n")
                out.flush()
                details.update(n=n, layout_seed=ls, path_glass_names=in_way)
                det.write(json.dumps(details) + "\n")
                det.flush()
                print(f"n={n} seed {seed}: solved={row['solved']} valid={row['valid']} "
                      f"planning {row['planning_s']} s, moves {row['glass_moves']}",
                      file=sys.stderr)
    meta["loadavg_end"] = list(os.getloadavg())
    Path(f"{args.out}.meta.json").write_text(json.dumps(meta, indent=1) + "\n")
    print(f"wrote {args.out}", file=sys.stderr)
    return summarize(args.out)


if __name__ == "__main__":
    sys.exit(main())
