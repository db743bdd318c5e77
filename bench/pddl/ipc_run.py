#!/usr/bin/env python3
"""Run ctask configurations and Fast Downward's LAMA-first over the IPC selection of ipc.py.

Reads `<dir>/manifest.tsv` (written by ipc.py) and, problem by problem, runs
every ctask configuration and then LAMA-first on it, one process at a time,
under a wall limit (default 30 s) and an address-space limit (default 4 GiB).
Interleaving the planners per problem makes a changing machine load fall on
all of them alike.

* a ctask configuration `NAME=ARGS` (`--config`, repeatable; default `ctask=`,
  the CLI's own defaults): `ctask plan DOMAIN PROBLEM ARGS --timeout LIMIT ...`
  under `prlimit --as`, through run.py's `run_ctask`, in the planner column NAME;
* lama: Fast Downward's driver from `pip install up-fast-downward`,
  `fast-downward.py --alias lama-first --overall-memory-limit 4G`.

Every plan is kept under `<out>.plans/` and checked by VAL's `Validate` when
`--val` names it (an outside validator, whose `Final value` is the cost
reported for every planner), else by `ctask plan --validate` (the cost is then
the plan file's `; cost = N` comment, or its number of steps). The TSV has the
columns `domain problem planner solved wall_s plan_len cost valid status`;
`--validate TSV` (re)checks the kept plans of a finished run in place, and
`--summary TSV` prints its domain-by-domain Markdown table, one per ctask
configuration against LAMA, with the targets of the comparison.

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
PLAN_COST_RE = re.compile(r";\s*cost\s*=\s*(-?[0-9.]+)")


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


def plan_cost(plan: Path) -> str:
    """The `; cost = N` comment of a plan file, or else its number of steps."""
    try:
        text = plan.read_text()
    except OSError:
        return ""
    m = PLAN_COST_RE.search(text)
    if m:
        return m.group(1)
    return str(sum(1 for ln in text.splitlines() if ln.strip().startswith("(")))


class Checker:
    """VAL's `Validate` when given, else `ctask plan --validate`."""

    def __init__(self, val: Path | None, ctask: Path):
        self.val = val
        self.ctask = ctask

    def name(self) -> str:
        return "VAL" if self.val else "ctask plan --validate"

    def check(self, dom: Path, prob: Path, plan: Path) -> tuple[str, str]:
        """('1'|'0', the plan's cost)."""
        if self.val is None:
            r = harness.run_limited([str(self.ctask), "plan", str(dom), str(prob),
                                     "--validate", str(plan)], harness.VALIDATE_LIMIT_S)
            return ("1" if r.returncode == 0 else "0"), plan_cost(plan)
        r = harness.run_limited([str(self.val), str(dom), str(prob), str(plan)],
                                harness.VALIDATE_LIMIT_S)
        ok = r.returncode == 0 and "Plan valid" in r.stdout
        m = FINAL_VALUE_RE.search(r.stdout)
        cost = m.group(1) if m else ""
        if cost.endswith(".0"):
            cost = cost[:-2]
        return ("1" if ok else "0"), cost


def parse_configs(specs: list[str] | None) -> dict[str, list[str]]:
    """`NAME=ARGS` pairs, in order; NAME is the planner column, ARGS go to `ctask plan`."""
    out: dict[str, list[str]] = {}
    for spec in specs or ["ctask="]:
        name, sep, rest = spec.partition("=")
        if not sep or not name or name == "lama":
            sys.exit(f"ipc_run.py: --config wants NAME=ARGS with NAME not 'lama', got {spec!r}")
        out[name] = shlex.split(rest)
    return out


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
    configs = parse_configs(args.config)
    planners = list(configs) + ([] if args.no_lama else ["lama"])
    driver = fd_driver()
    if "lama" in planners and driver is None:
        sys.exit("ipc_run.py: no Fast Downward driver; `pip install up-fast-downward`")
    if args.val and not args.val.is_file():
        sys.exit(f"ipc_run.py: no VAL Validate at {args.val}")
    checker = Checker(args.val, args.ctask)
    mem_bytes = int(args.mem_gib * 2**30)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    meta = {"loadavg_start": os.getloadavg(), "limit_s": args.limit,
            "mem_gib": args.mem_gib, "configs": configs, "planners": planners,
            "validator": checker.name(), "commit": harness_commit()}
    print(f"ipc_run.py: {len(rows)} problems, planners {', '.join(planners)}, "
          f"plans checked by {checker.name()}", file=sys.stderr, flush=True)
    with open(args.out, "w") as tsv, open(str(args.out) + ".details.jsonl", "w") as det:
        tsv.write("\t".join(COLUMNS) + "\n")
        for i, (d, p, dom, prob) in enumerate(rows, 1):
            for planner in planners:
                work = Path(tempfile.mkdtemp(prefix="ctask-ipc-"))
                detail: dict = {}
                try:
                    if planner != "lama":
                        prl = ("prlimit", f"--as={mem_bytes}", "--")
                        o = harness.run_ctask(args.ctask, configs[planner],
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
                    valid, cost = (checker.check(dom, prob, plan) if plan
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


def harness_commit() -> str:
    try:
        return subprocess.run(["git", "-C", str(harness.REPO), "rev-parse", "--short", "HEAD"],
                              capture_output=True, text=True, timeout=10).stdout.strip()
    except (OSError, subprocess.TimeoutExpired):
        return ""


def plans_dir(out: Path) -> Path:
    return out.with_name(out.name + ".plans")


def revalidate(path: Path, root: Path, checker: Checker) -> int:
    """Checks the kept plans of a finished run again and rewrites its TSV."""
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
            r["valid"], r["cost"] = checker.check(dom, prob, plan)
            print(f"{r['domain']}/{r['problem']} {r['planner']}: valid={r['valid']} "
                  f"cost={r['cost']}", file=sys.stderr, flush=True)
        out.append("\t".join(r[c] for c in head))
    path.write_text("\n".join(out) + "\n")
    return 0


def summary(path: Path) -> int:
    """One domain-by-domain Markdown table per ctask configuration against LAMA."""
    res: dict[tuple[str, str], dict[str, dict]] = {}
    order: list[str] = []
    planners: list[str] = []
    with open(path) as f:
        head = next(f).rstrip("\n").split("\t")
        for ln in f:
            r = dict(zip(head, ln.rstrip("\n").split("\t")))
            if r["domain"] not in order:
                order.append(r["domain"])
            if r["planner"] not in planners:
                planners.append(r["planner"])
            res.setdefault((r["domain"], r["problem"]), {})[r["planner"]] = r
    for name in [p for p in planners if p != "lama"]:
        if len(planners) > 2:
            print(f"\n`{name}` against LAMA-first:\n")
        table(res, order, name, "lama" in planners)
    return 0


def table(res: dict[tuple[str, str], dict[str, dict]], order: list[str], name: str,
          with_lama: bool) -> None:
    def ok(r: dict | None) -> bool:
        # A plan counts only when the validator accepted it (or none was run).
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
        probs = [v for k, v in res.items() if k[0] == d and name in v]
        c = sum(ok(v.get(name)) for v in probs)
        lm = sum(ok(v.get("lama")) for v in probs)
        tot["invalid"] += sum(1 for v in probs for p in (name, "lama")
                              if v.get(p) and v[p]["solved"] == "1" and v[p]["valid"] == "0")
        ts, cs = [], []
        for v in probs:
            a, b = v.get(name), v.get("lama")
            if ok(a) and ok(b):
                ts.append(float(a["wall_s"]) / max(float(b["wall_s"]), 1e-3))
                if a["cost"] and b["cost"] and float(b["cost"]) > 0:
                    cs.append(float(a["cost"]) / float(b["cost"]))
        all_t += ts
        all_c += cs
        tot["n"] += len(probs)
        tot["c"] += c
        tot["l"] += lm
        print(f"| {d} | {len(probs)} | {c} | {lm if with_lama else '–'} | {med(ts)} "
              f"| {med(cs)} |")
    print(f"| **all** | {tot['n']} | {tot['c']} | {tot['l'] if with_lama else '–'} "
          f"| {med(all_t)} | {med(all_c)} |")
    print(f"\ncommonly solved: {len(all_t)}; plans the validator rejected: {tot['invalid']}")
    if not with_lama:
        return
    checks = [
        ("coverage at least LAMA-first's", f"{tot['c']} ≥ {tot['l']}", tot["c"] >= tot["l"]),
        ("median time ratio on commonly solved ≤ 0.5", med(all_t),
         bool(all_t) and statistics.median(all_t) <= 0.5),
        ("every plan valid", f"{tot['invalid']} rejected", tot["invalid"] == 0),
        ("median cost ratio ≤ 1.2", med(all_c),
         bool(all_c) and statistics.median(all_c) <= 1.2),
    ]
    for what, fig, met in checks:
        print(f"- {what}: {fig} — {'met' if met else 'NOT met'}")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--dir", type=Path, default=Path("/tmp/ctask-ipc"),
                    help="the folder ipc.py wrote (default /tmp/ctask-ipc)")
    ap.add_argument("--ctask", type=Path, default=harness.DEFAULT_CTASK)
    ap.add_argument("--config", action="append", metavar="NAME=ARGS",
                    help="a ctask configuration: planner column NAME runs `ctask plan` with "
                         "the extra ARGS (repeatable; default `ctask=`, the CLI's defaults)")
    ap.add_argument("--no-lama", action="store_true", help="run the ctask configurations only")
    ap.add_argument("--domains", default=None, help="comma-separated subset")
    ap.add_argument("--limit", type=float, default=30.0)
    ap.add_argument("--mem-gib", type=float, default=4.0)
    ap.add_argument("--val", type=Path, default=None,
                    help="VAL's Validate binary (else plans are checked by `ctask plan --validate`)")
    ap.add_argument("--out", type=Path, default=harness.REPO / "bench" / "out" / "ipc.tsv")
    ap.add_argument("--summary", type=Path, default=None,
                    help="print the table of this finished run and stop")
    ap.add_argument("--validate", type=Path, default=None,
                    help="check the kept plans of this finished run again")
    args = ap.parse_args(argv)
    if args.summary:
        return summary(args.summary)
    if args.validate:
        if args.val and not args.val.is_file():
            ap.error(f"no VAL Validate at {args.val}")
        return revalidate(args.validate, args.dir, Checker(args.val, args.ctask))
    return run_all(args)


if __name__ == "__main__":
    sys.exit(main())
