#!/usr/bin/env python3
"""Run `ctask run` on the four thesis tasks, seeds 1..N, and validate every plan.

For each task (examples/pick_place.ctask move_glass, blocks_rearrange.ctask
rearrange, table_clearing.ctask clear_table, three_glasses_bin.ctask
bin_glasses) and seed, one release `ctask run` process pinned to one core
(`taskset -c 0`), then `ctask validate` on its plan document. Runs are
sequential. Output:

  <out>                 TSV, columns as common.COLUMNS
  <out>.details.jsonl   one record per run (exit codes, failed-motion time,
                        CPU time, load, stderr tail)
  <out>.meta.json       machine, load, commit, binary version, settings

Then summarise with `python3 bench/run/summarize.py <out>`.

Python 3.11 standard library only.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import common  # noqa: E402

TASKS = [
    ("pick_place", "pick_place.ctask", "move_glass"),
    ("blocks_rearrange", "blocks_rearrange.ctask", "rearrange"),
    ("table_clearing", "table_clearing.ctask", "clear_table"),
    ("three_glasses_bin", "three_glasses_bin.ctask", "bin_glasses"),
]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seeds", type=int, default=20, help="seeds 1..N (default 20)")
    ap.add_argument("--tasks", default=",".join(t[0] for t in TASKS),
                    help="comma-separated subset of: "
                         + ", ".join(t[0] for t in TASKS))
    ap.add_argument("--ctask", type=Path, default=common.DEFAULT_CTASK,
                    help="the ctask binary (default: target/release/ctask)")
    ap.add_argument("--out", type=Path, default=common.OUT_DIR / "tasks.tsv")
    ap.add_argument("--timeout", type=float, default=120.0,
                    help="ctask run --timeout in seconds (default 120)")
    ap.add_argument("--max-iterations", type=int, default=None,
                    help="ctask run --max-iterations (default: the CLI's own)")
    ap.add_argument("--cpu", type=int, default=0,
                    help="core to pin to with taskset (default 0)")
    ap.add_argument("--no-pin", action="store_true", help="do not use taskset")
    ap.add_argument("--examples", type=Path, default=common.REPO / "examples",
                    help="directory holding the task files (default: examples/; e.g. a "
                         "`git archive` export to measure a committed version)")
    ap.add_argument("--keep-plans", type=Path, default=None,
                    help="copy every plan document into this directory")
    args = ap.parse_args()

    if not args.ctask.exists():
        sys.exit(f"no ctask binary at {args.ctask}: cargo build --release -p ctask-cli")
    wanted = args.tasks.split(",")
    unknown = set(wanted) - {t[0] for t in TASKS}
    if unknown:
        sys.exit(f"unknown task(s): {', '.join(sorted(unknown))}")
    cpu = None if args.no_pin else args.cpu

    args.out.parent.mkdir(parents=True, exist_ok=True)
    meta = common.machine_meta(args.ctask, cpu)
    meta.update(seeds=args.seeds, timeout_s=args.timeout,
                max_iterations=args.max_iterations, tasks=wanted,
                examples=str(args.examples))
    with open(args.out, "w") as out, open(f"{args.out}.details.jsonl", "w") as det:
        out.write("\t".join(common.COLUMNS) + "\n")
        for name, rel, task in TASKS:
            if name not in wanted:
                continue
            for seed in range(1, args.seeds + 1):
                keep = (args.keep_plans / f"{name}-{seed}.json"
                        if args.keep_plans else None)
                row, details = common.run_one(
                    args.ctask, args.examples / rel, task, seed, timeout_s=args.timeout,
                    max_iterations=args.max_iterations, cpu=cpu, keep_plan=keep)
                row["task"] = name
                details["task"] = name
                common.write_row(out, row)
                det.write(json.dumps(details) + "\n")
                det.flush()
                print(f"{name} seed {seed}: solved={row['solved']} valid={row['valid']} "
                      f"planning {row['planning_s']} s, wall {row['wall_s']} s",
                      file=sys.stderr)
    meta["loadavg_end"] = list(os.getloadavg())
    Path(f"{args.out}.meta.json").write_text(json.dumps(meta, indent=1) + "\n")
    print(f"wrote {args.out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
