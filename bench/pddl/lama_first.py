#!/usr/bin/env python3
"""Run `ctask plan` and Fast Downward's `--alias lama-first` side by side on the later-half
problems of IPC domains from a checkout of aibasel/downward-benchmarks.

For every domain named, the middle, the three-quarter and the last problem (in natural
file order) are run, one planner and one problem at a time, under a wall-clock limit
(the whole process group is killed at it) and an address-space limit. Every plan either
planner finds is checked with `ctask plan DOMAIN PROBLEM --validate PLAN`.

Output: a TSV with the columns
  domain problem planner solved wall_s cost valid status
(written as it goes), then a Markdown summary on standard output: per domain the
coverage of each planner, and over the problems both solve the median of ctask's time
and plan cost relative to Fast Downward's.

Fast Downward comes from `pip install up-fast-downward` (its driver script is found
without importing the package). Python 3.11 standard library only.
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import re
import resource
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
DEFAULT_CTASK = REPO / "target" / "release" / "ctask"
# Domains without action costs that the shared set does not use.
DEFAULT_DOMAINS = (
    "airport childsnack-sat14-strips freecell grid hiking-sat14-strips logistics98 movie "
    "mprime mystery openstacks-strips optical-telegraphs pathways philosophers "
    "pipesworld-notankage pipesworld-tankage psr-small schedule snake-sat18-strips storage "
    "termes-sat18-strips thoughtful-sat14-strips tidybot-sat11-strips tpp trucks-strips "
    "visitall-sat11-strips"
)


def natural_key(s: str) -> list:
    return [int(t) if t.isdigit() else t for t in re.split(r"(\d+)", s)]


def problems(root: Path, domain: str) -> list[tuple[Path, Path]]:
    """The middle, three-quarter and last problem of a domain, each with its domain file."""
    ddir = root / domain
    files = sorted((p for p in ddir.glob("*.pddl") if "domain" not in p.name), key=lambda p: natural_key(p.name))
    n = len(files)
    out = []
    for i in sorted({n // 2, 3 * n // 4, n - 1} if n else ()):
        p = files[i]
        stem = p.stem
        for cand in (f"{stem.split('-')[0]}-domain.pddl", f"{stem}-domain.pddl",
                     f"domain_{stem}.pddl", "domain.pddl"):
            if (ddir / cand).is_file():
                out.append((ddir / cand, p))
                break
    return out


def fd_driver() -> Path | None:
    spec = importlib.util.find_spec("up_fast_downward")
    if spec is None or not spec.submodule_search_locations:
        return None
    driver = Path(list(spec.submodule_search_locations)[0]) / "downward" / "fast-downward.py"
    return driver if driver.is_file() else None


def run(cmd: list[str], limit: float, memory: int, cwd: Path) -> tuple[int | None, float, str]:
    """Runs cmd in its own session; returns (exit code or None at the limit, wall, stdout)."""
    def limits() -> None:
        os.setsid()
        resource.setrlimit(resource.RLIMIT_AS, (memory, memory))

    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                            preexec_fn=limits, text=True)
    try:
        out, _ = proc.communicate(timeout=limit)
        return proc.returncode, time.perf_counter() - t0, out
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.communicate()
        return None, time.perf_counter() - t0, ""


def plan_cost(path: Path) -> int | None:
    """The `; cost = N` comment of a plan file, or else its number of steps."""
    try:
        text = path.read_text()
    except OSError:
        return None
    m = re.search(r";\s*cost\s*=\s*(\d+)", text)
    if m:
        return int(m.group(1))
    return sum(1 for ln in text.splitlines() if ln.strip().startswith("("))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("benchmarks", type=Path, help="a checkout of aibasel/downward-benchmarks")
    ap.add_argument("--domains", default=DEFAULT_DOMAINS, help="space- or comma-separated")
    ap.add_argument("--limit", type=float, default=30.0, help="seconds per run")
    ap.add_argument("--memory", type=int, default=4 << 30, help="bytes of address space")
    ap.add_argument("--ctask", type=Path, default=DEFAULT_CTASK)
    ap.add_argument("--config", action="append", metavar="NAME=ARGS",
                    help="a ctask configuration: a planner column NAME running `ctask plan` "
                         "with the extra ARGS (repeatable; default `ctask=`, the defaults)")
    ap.add_argument("--no-lama", action="store_true", help="run ctask only")
    ap.add_argument("--out", type=Path, default=REPO / "bench" / "out" / "lama-first.tsv")
    ap.add_argument("--summarize", action="store_true", help="only summarize --out")
    args = ap.parse_args()
    if not args.summarize:
        measure(args)
    summarize(args.out)
    return 0


def measure(args: argparse.Namespace) -> None:
    configs = dict(c.split("=", 1) for c in (args.config or ["ctask="]))
    planners = list(configs) + ([] if args.no_lama else ["lama"])
    fd = fd_driver()
    if not args.no_lama and fd is None:
        sys.exit("lama_first.py: Fast Downward not found (pip install up-fast-downward)")
    args.out.parent.mkdir(parents=True, exist_ok=True)
    with open(args.out, "w") as tsv, tempfile.TemporaryDirectory() as tmp:
        tsv.write("domain\tproblem\tplanner\tsolved\twall_s\tcost\tvalid\tstatus\n")
        for domain in re.split(r"[,\s]+", args.domains.strip()):
            for dfile, pfile in problems(args.benchmarks, domain):
                for planner in planners:
                    plan = Path(tmp) / "plan"
                    plan.unlink(missing_ok=True)
                    if planner != "lama":
                        cmd = [str(args.ctask), "plan", str(dfile), str(pfile), "--timeout",
                               str(args.limit), "--plan-file", str(plan), "--format", "json",
                               *configs[planner].split()]
                    else:
                        cmd = [sys.executable, str(fd), "--alias", "lama-first", "--plan-file",
                               str(plan), str(dfile), str(pfile)]
                    code, wall, _ = run(cmd, args.limit, args.memory, Path(tmp))
                    solved = code == 0 and plan.is_file()
                    status = "timeout" if code is None else f"exit {code}"
                    valid = ""
                    if solved:
                        vcode, _, _ = run([str(args.ctask), "plan", str(dfile), str(pfile),
                                           "--validate", str(plan)], 120, args.memory, Path(tmp))
                        valid = "1" if vcode == 0 else "0"
                    cost = plan_cost(plan) if solved else None
                    row = [domain, pfile.name, planner, "1" if solved else "0", f"{wall:.3f}",
                           "" if cost is None else str(cost), valid, status]
                    tsv.write("\t".join(row) + "\n")
                    tsv.flush()
                    print("\t".join(row), file=sys.stderr)


def summarize(path: Path) -> None:
    rows = [ln.rstrip("\n").split("\t") for ln in open(path)][1:]
    for name in dict.fromkeys(r[2] for r in rows if r[2] != "lama"):
        print(f"\n`{name}` against LAMA:\n")
        table(rows, name)


def table(rows: list[list[str]], name: str) -> None:
    by = {}
    for d, p, planner, solved, wall, cost, valid, _ in rows:
        planner = "ctask" if planner == name else planner
        by[(d, p, planner)] = (solved == "1" and valid != "0", float(wall), cost)
    domains = list(dict.fromkeys(r[0] for r in rows))
    print("| domain | problems | ctask solved | LAMA solved | ctask / LAMA time (median) | ctask / LAMA cost (median) |")
    print("|---|---|---|---|---|---|")
    tot = [0, 0, 0]
    times, costs = [], []
    for d in domains:
        probs = list(dict.fromkeys(r[1] for r in rows if r[0] == d))
        c = sum(by.get((d, p, "ctask"), (False,))[0] for p in probs)
        f = sum(by.get((d, p, "lama"), (False,))[0] for p in probs)
        tr, cr = [], []
        for p in probs:
            a, b = by.get((d, p, "ctask")), by.get((d, p, "lama"))
            if a and b and a[0] and b[0]:
                tr.append(a[1] / b[1])
                if a[2] and b[2] and int(b[2]) > 0:
                    cr.append(int(a[2]) / int(b[2]))
        times += tr
        costs += cr
        tot[0] += len(probs)
        tot[1] += c
        tot[2] += f
        med = lambda xs: f"{statistics.median(xs):.2f}" if xs else "–"
        print(f"| {d} | {len(probs)} | {c} | {f} | {med(tr)} | {med(cr)} |")
    med = lambda xs: f"{statistics.median(xs):.2f}" if xs else "–"
    print(f"| **all** | {tot[0]} | {tot[1]} | {tot[2]} | {med(times)} ({len(times)} both solved) | {med(costs)} |")


if __name__ == "__main__":
    sys.exit(main())
