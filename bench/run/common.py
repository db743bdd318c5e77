"""Shared pieces of the `ctask run` benchmarks (run.py, scaling.py, summarize.py).

One run = one `ctask run FILE --task T --seed S -o PLAN` process (release build),
pinned to one core with `taskset -c CPU` when taskset exists, followed by
`ctask validate PLAN` on the document it wrote (also pinned). Runs are strictly
sequential: the caller waits for each process before starting the next.

Timing comes from the plan document (`stats.planning_s`, `stats.time_s`), which
`ctask run` fills when it is not given `--no-timing`; wall_s is the whole
process (parse, check, compile, plan, write the document) measured here.

Python 3.11 standard library only.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import platform
import resource
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
DEFAULT_CTASK = REPO / "target" / "release" / "ctask"
OUT_DIR = REPO / "bench" / "out" / "run"

# The columns of every runs TSV, in this order.
COLUMNS = ["task", "seed", "solved", "valid", "wall_s", "planning_s",
           "iterations", "states", "motion_calls", "collision_checks",
           "symbolic_plans", "collision_s", "motion_s", "sampling_s",
           "symbolic_s"]


def pin_prefix(cpu: int | None) -> list[str]:
    """`taskset -c CPU` when asked for and available, else nothing."""
    if cpu is None:
        return []
    ts = shutil.which("taskset")
    return [ts, "-c", str(cpu)] if ts else []


def git_commit() -> str:
    try:
        out = subprocess.run(["git", "-C", str(REPO), "rev-parse", "--short=12", "HEAD"],
                             capture_output=True, text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(REPO), "status", "--porcelain",
                                "--untracked-files=no", "--", "crates", "Cargo.toml",
                                "Cargo.lock"],
                               capture_output=True, text=True).stdout.strip()
        return out + ("+dirty-crates" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def _sha256(path: Path) -> str | None:
    try:
        return hashlib.sha256(path.read_bytes()).hexdigest()[:16]
    except OSError:
        return None


def machine_meta(ctask: Path, cpu: int | None) -> dict:
    try:
        version = subprocess.run([str(ctask), "--version"], capture_output=True,
                                 text=True).stdout.strip()
    except OSError:
        version = "unknown"
    return {
        "date_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
        "host": platform.node(),
        "cpus": os.cpu_count(),
        "loadavg_start": list(os.getloadavg()),
        "ctask": str(ctask),
        "ctask_version": version,
        # The checkout's commit; the binary may be older or a copy (--ctask), so its
        # own hash and time are recorded too.
        "commit": git_commit(),
        "ctask_sha256": _sha256(ctask),
        "ctask_mtime_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ",
                                         time.gmtime(ctask.stat().st_mtime))
        if ctask.exists() else None,
        "pinned": " ".join(pin_prefix(cpu)) or "no",
    }


def _num(x, default=0.0):
    return default if x is None else x


def run_one(ctask: Path, file: Path, task: str, seed: int, *, timeout_s: float,
            max_iterations: int | None, cpu: int | None,
            extra_args: list[str] | None = None,
            keep_plan: Path | None = None) -> tuple[dict, dict]:
    """Run one task with one seed, validate its plan; return (row, details).

    row has the COLUMNS keys; details holds what the TSV leaves out (exit codes,
    failed-motion time, CPU time, load, stderr tail).
    """
    pin = pin_prefix(cpu)
    with tempfile.TemporaryDirectory(prefix="ctask-run-") as tmp:
        plan = Path(tmp) / "plan.json"
        cmd = pin + [str(ctask), "run", str(file), "--task", task, "--seed", str(seed),
                     "-q", "-o", str(plan), "--timeout", f"{timeout_s:g}"]
        if max_iterations is not None:
            cmd += ["--max-iterations", str(max_iterations)]
        cmd += extra_args or []
        load0 = os.getloadavg()[0]
        ru0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        try:
            # The runtime stops itself at --timeout; the margin covers parsing and
            # writing the document. A run past it is killed and counts as unsolved.
            p = subprocess.run(cmd, capture_output=True, text=True,
                               timeout=timeout_s + 60)
            rc, stderr = p.returncode, p.stderr
        except subprocess.TimeoutExpired as e:
            rc, stderr = None, (e.stderr or b"").decode(errors="replace") \
                if isinstance(e.stderr, bytes) else (e.stderr or "")
        wall = time.perf_counter() - t0
        ru1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        doc = None
        if plan.exists():
            try:
                doc = json.loads(plan.read_text())
            except (OSError, json.JSONDecodeError):
                doc = None
        solved = rc == 0 and doc is not None and bool(doc.get("solved"))
        valid: int | str = ""
        vrc = None
        vout = ""
        if solved:
            v = subprocess.run(pin + [str(ctask), "validate", str(plan)],
                               capture_output=True, text=True, timeout=600)
            vrc = v.returncode
            vout = (v.stdout + v.stderr).strip()
            valid = 1 if vrc == 0 else 0
        if keep_plan is not None and plan.exists():
            keep_plan.parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(plan, keep_plan)

    # Which objects the plan puts down, and how often (one `detach` segment each).
    detaches: dict[str, int] = {}
    for seg in (doc or {}).get("segments", []) if solved else []:
        if isinstance(seg, dict) and seg.get("kind") == "detach":
            o = str(seg.get("object"))
            detaches[o] = detaches.get(o, 0) + 1
    st = (doc or {}).get("stats", {})
    ts = st.get("time_s", {}) or {}
    row = {
        "task": task, "seed": seed, "solved": int(solved), "valid": valid,
        "wall_s": round(wall, 4),
        "planning_s": st.get("planning_s", ""),
        "iterations": st.get("iterations", ""),
        "states": st.get("states", ""),
        "motion_calls": st.get("motion_calls", ""),
        "collision_checks": st.get("collision_checks", ""),
        "symbolic_plans": st.get("symbolic_plans", ""),
        "collision_s": _num(ts.get("collision")) if doc else "",
        "motion_s": _num(ts.get("motion")) if doc else "",
        "sampling_s": _num(ts.get("sampling")) if doc else "",
        "symbolic_s": _num(ts.get("symbolic")) if doc else "",
    }
    details = {
        "task": task, "seed": seed, "file": str(file), "cmd": cmd, "exit_code": rc,
        "validate_exit_code": vrc, "validate_output": vout[-400:],
        "motion_failed_s": _num(ts.get("motion_failed")) if doc else None,
        "segments": len((doc or {}).get("segments", [])),
        "detaches": detaches,
        "child_user_s": round(ru1.ru_utime - ru0.ru_utime, 4),
        "child_sys_s": round(ru1.ru_stime - ru0.ru_stime, 4),
        "loadavg1_before": load0, "loadavg1_after": os.getloadavg()[0],
        "stderr_tail": stderr[-1500:] if stderr else "",
    }
    return row, details


def write_row(fh, row: dict) -> None:
    fh.write("\t".join(str(row[c]) for c in COLUMNS) + "\n")
    fh.flush()


def read_tsv(path: Path) -> list[dict]:
    rows = []
    with open(path) as fh:
        header = fh.readline().rstrip("\n").split("\t")
        for line in fh:
            if not line.strip():
                continue
            rows.append(dict(zip(header, line.rstrip("\n").split("\t"))))
    return rows


def fnum(x: str) -> float | None:
    try:
        return float(x)
    except (TypeError, ValueError):
        return None


# ------------------------------------------------------------ statistics ---

def median(xs: list[float]) -> float:
    """Median; +inf values (unsolved runs) take part like any large number."""
    s = sorted(xs)
    n = len(s)
    if n == 0:
        return math.nan
    if n % 2:
        return s[n // 2]
    a, b = s[n // 2 - 1], s[n // 2]
    return math.inf if math.isinf(a) or math.isinf(b) else (a + b) / 2


def percentile(xs: list[float], p: float) -> float:
    """Nearest-rank percentile: the smallest value with at least p % of the runs at or
    below it (for 20 runs, p90 is the 18th smallest, p10 the 2nd)."""
    s = sorted(xs)
    if not s:
        return math.nan
    k = max(1, math.ceil(p / 100 * len(s)))
    return s[k - 1]


def fmt_s(x: float, digits: int = 3) -> str:
    if math.isnan(x):
        return "-"
    if math.isinf(x):
        return "∞ (unsolved)"
    return f"{x:.{digits}f} s"
