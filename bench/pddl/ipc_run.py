#!/usr/bin/env python3
"""Run ctask and Fast Downward's LAMA-first over the IPC selection of ipc.py.

Reads `<dir>/manifest.tsv` (written by ipc.py) and runs, one at a time, each
selected planner on each problem under a wall limit (default 30 s) and an
address-space limit (default 4 GiB):

* ctask: `ctask plan DOMAIN PROBLEM <ctask-args> --timeout LIMIT ...` under
  `prlimit --as`, through run.py's `run_ctask`;
* lama: Fast Downward's driver from `pip install up-fast-downward`,
  `fast-downward.py --alias lama-first --overall-memory-limit 4G`.

Every plan is kept under `<out>.plans/` and checked by VAL's `Validate` (an
outside validator; `--val`), whose `Final value` is the cost reported for both
planners. The TSV has the columns
`domain problem planner solved wall_s plan_len cost valid status`;
`--validate TSV` (re)checks the kept plans of a finished run in place, and
`--summary TSV` prints its domain-by-domain Markdown table.

Python 3.11 standard library only.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shlex
import shutil
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import run as harness  # noqa: E402

COLUMNS = ["domain", "problem", "planner", "solved", "wall_s", "plan_len",
           "cost", "valid", "status"]
FINAL_VALUE_RE = re.compile(r"Final value:\s*(-?[0-9.]+)")


def fd_driver() -> Path | None:
    try:
        import importlib.util
        spec = importlib.util.find_spec("up_fast_downward")
    except (ImportError, ValueError):
        return None
    if spec is None or not spec.submodule_search_locations:
        return None
    p = Path(list(spec.submodule_search_locations)[0]) / "downward" / "fast-downward.py"
    return p if p.is_file() else None


def run_lama(driver: Path, dom: Path, prob: Path, limit: float, mem: str,
             work: Path) -> tuple[bool, float, Path | None, str]:
    plan = work / "sas_plan"
    cmd = [sys.executable, str(driver), "--alias", "lama-first",
           "--overall-memory-limit", mem, "--plan-file", str(plan),
           str(dom), str(prob)]
    r = harness.run_limited(cmd, limit, cwd=work)
    # lama-first writes its only plan to the plan file itself; anytime
    # configurations would write sas_plan.1, sas_plan.2, ...
    found = plan if plan.is_file() else None
    if r.timed_out:
        status = "timeout"
    elif found is not None and r.returncode == 0:
        status = "solved"
    else:
        status = f"exit {r.returncode}"
    return status == "solved", r.wall_s, found, status


def validate(val: Path | None, dom: Path, prob: Path, plan: Path) -> tuple[str, str]:
    """('1'|'0'|'', the cost VAL reports)."""
    if val is None:
        return "", ""
    r = harness.run_limited([str(val), str(dom), str(prob), str(plan)],
                            harness.VALIDATE_LIMIT_S)
    ok = r.returncode == 0 and "Plan valid" in r.stdout
    m = FINAL_VALUE_RE.search(r.stdout)
    cost = m.group(1) if m else ""
    if cost.endswith(".0"):
        cost = cost[:-2]
    return ("1" if ok else "0"), cost


def first_diagnostic(detail: dict) -> str:
    diags = detail.get("diagnostics") or []
    if diags:
        d = diags[0]
        return f"{d.get('code', '')} {d.get('message', '')}".strip()[:160]
    return ""


def run_all(args) -> int:
    root = args.dir
    rows = []
    with open(root / "manifest.tsv") as f:
        next(f)
        for ln in f:
            d, p, df, pf = ln.rstrip("\n").split("\t")
            rows.append((d, p, root / df, root / pf))
    if args.domains:
        keep = set(args.domains.split(","))
        rows = [r for r in rows if r[0] in keep]
    planners = args.planners.split(",")
    driver = fd_driver()
    if "lama" in planners and driver is None:
        sys.exit("ipc_run.py: no Fast Downward driver; `pip install up-fast-downward`")
    val = args.val if args.val and args.val.is_file() else None
    if val is None:
        print("ipc_run.py: note: no VAL Validate; the valid column stays empty",
              file=sys.stderr)
    ctask_args = shlex.split(args.ctask_args)
    mem_bytes = int(args.mem_gib * 2**30)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    meta = {"loadavg_start": os.getloadavg(), "limit_s": args.limit,
            "mem_gib": args.mem_gib, "ctask_args": ctask_args, "planners": planners}
    with open(args.out, "w") as tsv, open(str(args.out) + ".details.jsonl", "w") as det:
        tsv.write("\t".join(COLUMNS) + "\n")
        for i, (d, p, dom, prob) in enumerate(rows, 1):
            for planner in planners:
                work = Path(tempfile.mkdtemp(prefix="ctask-ipc-"))
                detail: dict = {}
                try:
                    if planner == "ctask":
                        prl = ("prlimit", f"--as={mem_bytes}", "--")
                        o = harness.run_ctask(args.ctask, ctask_args,
                                              harness.Problem(d, p, dom, prob),
                                              args.limit, work, prl)
                        solved, wall, plan = o.solved, o.wall_s, o.plan_file
                        detail = o.detail
                        status = detail.get("status", "")
                        if not solved and status == "error":
                            status = "error: " + first_diagnostic(detail)
                    else:
                        solved, wall, plan, status = run_lama(
                            driver, dom, prob, args.limit, f"{args.mem_gib:g}G", work)
                    plan_len = harness.count_plan_lines(plan) if plan else None
                    valid, cost = (validate(val, dom, prob, plan) if plan
                                   else ("", ""))
                    if plan:
                        keep = plans_dir(args.out) / d / f"{p}.{planner}.plan"
                        keep.parent.mkdir(parents=True, exist_ok=True)
                        shutil.copyfile(plan, keep)
                finally:
                    shutil.rmtree(work, ignore_errors=True)
                row = [d, p, planner, "1" if solved else "0", f"{wall:.3f}",
                       "" if plan_len is None else str(plan_len), cost, valid,
                       status.replace("\t", " ").replace("\n", " ")]
                tsv.write("\t".join(row) + "\n")
                tsv.flush()
                det.write(json.dumps({"domain": d, "problem": p, "planner": planner,
                                      **detail}) + "\n")
                det.flush()
                print(f"[{i}/{len(rows)}] {d}/{p} {planner}: {status} "
                      f"{wall:.2f}s len={plan_len} cost={cost} valid={valid or '-'}",
                      file=sys.stderr, flush=True)
    meta["loadavg_end"] = os.getloadavg()
    Path(str(args.out) + ".meta.json").write_text(json.dumps(meta, indent=2) + "\n")
    return 0


def plans_dir(out: Path) -> Path:
    return out.with_name(out.name + ".plans")


def revalidate(path: Path, root: Path, val: Path) -> int:
    """Checks the kept plans of a finished run with VAL and rewrites its TSV."""
    files = {}
    with open(root / "manifest.tsv") as f:
        next(f)
        for ln in f:
            d, p, df, pf = ln.rstrip("\n").split("\t")
            files[(d, p)] = (root / df, root / pf)
    lines = path.read_text().splitlines()
    head = lines[0].split("\t")
    out = [lines[0]]
    for ln in lines[1:]:
        r = dict(zip(head, ln.split("\t")))
        plan = plans_dir(path) / r["domain"] / f"{r['problem']}.{r['planner']}.plan"
        if r["solved"] == "1" and plan.is_file():
            dom, prob = files[(r["domain"], r["problem"])]
            r["valid"], r["cost"] = validate(val, dom, prob, plan)
            print(f"{r['domain']}/{r['problem']} {r['planner']}: valid={r['valid']} "
                  f"cost={r['cost']}", file=sys.stderr, flush=True)
        out.append("\t".join(r[c] for c in head))
    path.write_text("\n".join(out) + "\n")
    return 0


def summary(path: Path) -> int:
    """The domain-by-domain Markdown table of a run and the headline figures."""
    res: dict[tuple[str, str], dict[str, dict]] = {}
    order: list[str] = []
    with open(path) as f:
        head = next(f).rstrip("\n").split("\t")
        for ln in f:
            r = dict(zip(head, ln.rstrip("\n").split("\t")))
            if r["domain"] not in order:
                order.append(r["domain"])
            res.setdefault((r["domain"], r["problem"]), {})[r["planner"]] = r

    def ok(r: dict | None) -> bool:
        # A plan counts only when VAL accepted it (or no VAL was run).
        return bool(r) and r["solved"] == "1" and r["valid"] in ("1", "")

    def med(xs: list[float]) -> str:
        return f"{statistics.median(xs):.2f}" if xs else "–"

    print("| domain | problems | ctask | LAMA-first | time ratio (median) "
          "| cost ratio (median) |")
    print("|---|---:|---:|---:|---:|---:|")
    tot = {"n": 0, "c": 0, "l": 0, "invalid": 0}
    all_t: list[float] = []
    all_c: list[float] = []
    for d in order:
        probs = [(k, v) for k, v in res.items() if k[0] == d]
        c = sum(ok(v.get("ctask")) for _, v in probs)
        lm = sum(ok(v.get("lama")) for _, v in probs)
        tot["invalid"] += sum(1 for _, v in probs for r in v.values()
                              if r["solved"] == "1" and r["valid"] == "0")
        ts, cs = [], []
        for _, v in probs:
            a, b = v.get("ctask"), v.get("lama")
            if ok(a) and ok(b):
                ts.append(float(a["wall_s"]) / max(float(b["wall_s"]), 1e-3))
                if a["cost"] and b["cost"] and float(b["cost"]) > 0:
                    cs.append(float(a["cost"]) / float(b["cost"]))
        all_t += ts
        all_c += cs
        tot["n"] += len(probs)
        tot["c"] += c
        tot["l"] += lm
        print(f"| {d} | {len(probs)} | {c} | {lm} | {med(ts)} | {med(cs)} |")
    print(f"| **all** | {tot['n']} | {tot['c']} | {tot['l']} | {med(all_t)} "
          f"| {med(all_c)} |")
    print(f"\ncommonly solved: {len(all_t)}; plans VAL rejected: {tot['invalid']}")
    return 0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--dir", type=Path, default=Path("/tmp/ctask-ipc"),
                    help="the folder ipc.py wrote (default /tmp/ctask-ipc)")
    ap.add_argument("--ctask", type=Path, default=harness.DEFAULT_CTASK)
    ap.add_argument("--ctask-args", default="",
                    help="extra arguments for `ctask plan` ('' = its defaults)")
    ap.add_argument("--planners", default="ctask,lama")
    ap.add_argument("--domains", default=None, help="comma-separated subset")
    ap.add_argument("--limit", type=float, default=30.0)
    ap.add_argument("--mem-gib", type=float, default=4.0)
    ap.add_argument("--val", type=Path, default=None, help="VAL's Validate binary")
    ap.add_argument("--out", type=Path, default=harness.REPO / "bench" / "out" / "ipc.tsv")
    ap.add_argument("--summary", type=Path, default=None,
                    help="print the table of this finished run and stop")
    ap.add_argument("--validate", type=Path, default=None,
                    help="check the kept plans of this finished run with --val")
    args = ap.parse_args(argv)
    if args.summary:
        return summary(args.summary)
    if args.validate:
        if not (args.val and args.val.is_file()):
            ap.error("--validate needs --val VALIDATE")
        return revalidate(args.validate, args.dir, args.val)
    return run_all(args)


if __name__ == "__main__":
    sys.exit(main())
