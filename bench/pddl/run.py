#!/usr/bin/env python3
"""Run `ctask plan` and pyperplan side by side over the PDDL benchmarks.

For every problem of the shared IPC set (../shared/benchmarks/pddl/<domain>/)
and, with --include-generated, of the generated large instances (gen.py), each
selected planner is run once, sequentially, under a wall-clock limit. The
child runs in its own session/process group, which is SIGKILLed at the limit.
Wall time is time.perf_counter() around the child; peak RSS is ru_maxrss
(KiB on Linux) from os.wait4() on the child pid.

Every plan found by either planner is checked with
`ctask plan DOMAIN PROBLEM --validate PLANFILE` (valid = 1/0; empty when no
ctask binary that supports --validate is available).

Output TSV columns (exactly):
  domain problem planner solved wall_s plan_len expanded peak_rss_kb valid
Side files next to it: <out>.details.jsonl (one JSON record per run: exit
code, status, stats, stderr tail) and <out>.meta.json (machine, load,
versions, settings).

Python 3.11 standard library only.
"""

from __future__ import annotations

import argparse
import datetime as _dt
import json
import os
import platform
import re
import shlex
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
# ../shared beside the checkout, wherever the checkout is.
SHARED = Path(__file__).resolve().parents[3] / "shared" / "benchmarks" / "pddl"
DEFAULT_CTASK = REPO / "target" / "release" / "ctask"
DEFAULT_OUT = REPO / "bench" / "out" / "pddl.tsv"
DEFAULT_GENERATED = REPO / "bench" / "out" / "generated"
COLUMNS = ["domain", "problem", "planner", "solved", "wall_s", "plan_len",
           "expanded", "peak_rss_kb", "valid"]
# Default ctask configuration: the analogue of the fd-lazy-ff peer
# (lazy greedy best-first search with the FF heuristic).
DEFAULT_CTASK_ARGS = "--search lazy-gbfs --heuristic ff"
VALIDATE_LIMIT_S = 60.0


# ------------------------------------------------------------ processes ---

@dataclass
class RunResult:
    returncode: int | None      # None if killed at the limit
    timed_out: bool
    wall_s: float
    peak_rss_kb: int
    stdout: str
    stderr: str


def _spawn(cmd: list[str], cwd: Path | None, env: dict[str, str] | None,
           out_fd: int, err_fd: int) -> int:
    """fork+exec cmd in a new session (so it leads its own process group).

    Plain fork is used instead of subprocess.Popen on purpose: Popen spawns
    with vfork/posix_spawn, and Linux then charges the *harness's* high-water
    RSS to the child's ru_maxrss. After fork the child's floor is only the
    harness's anonymous resident pages (recorded as rss_floor_kb in the meta
    file). The child only calls async-signal-safe os functions before exec.
    """
    exe = shutil.which(cmd[0]) if os.sep not in cmd[0] else cmd[0]
    if exe is None:
        raise FileNotFoundError(cmd[0])
    env_b = os.environ.copy() if env is None else env
    devnull = os.open(os.devnull, os.O_RDONLY)
    try:
        pid = os.fork()
        if pid == 0:  # child
            try:
                os.setsid()
                if cwd is not None:
                    os.chdir(cwd)
                os.dup2(devnull, 0)
                os.dup2(out_fd, 1)
                os.dup2(err_fd, 2)
                os.execve(exe, cmd, env_b)
            except BaseException as e:  # noqa: BLE001 - must never return
                try:
                    os.write(2, f"run.py: exec {exe} failed: {e}\n".encode())
                finally:
                    os._exit(127)
        return pid
    finally:
        os.close(devnull)


def run_limited(cmd: list[str], limit_s: float, cwd: Path | None = None,
                env: dict[str, str] | None = None) -> RunResult:
    """Run cmd with stdout/stderr captured to files, SIGKILL its process
    group at limit_s wall seconds, return wall time and peak RSS (wait4)."""
    with tempfile.TemporaryFile() as out, tempfile.TemporaryFile() as err:
        timed_out = threading.Event()
        t0 = time.perf_counter()
        pid = _spawn(cmd, cwd, env, out.fileno(), err.fileno())
        pgid = pid  # setsid: the child leads its own group

        def kill_group() -> None:
            timed_out.set()
            try:
                os.killpg(pgid, signal.SIGKILL)
            except ProcessLookupError:
                pass

        timer = threading.Timer(limit_s, kill_group)
        timer.daemon = True
        timer.start()
        try:
            while True:
                try:
                    _, status, rusage = os.wait4(pid, 0)
                    break
                except InterruptedError:
                    continue
        finally:
            wall = time.perf_counter() - t0
            timer.cancel()
        # Kill stragglers left in the group (e.g. grandchildren of a killed
        # driver). The group id cannot be reused while members remain.
        try:
            os.killpg(pgid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError):
            pass
        out.seek(0)
        err.seek(0)
        rc = None if timed_out.is_set() else os.waitstatus_to_exitcode(status)
        return RunResult(rc, timed_out.is_set(), wall, int(rusage.ru_maxrss),
                         out.read().decode("utf-8", "replace"),
                         err.read().decode("utf-8", "replace"))


def rss_floor_kb() -> int:
    """ru_maxrss reported for a trivial child (/bin/true): the part of every
    peak_rss_kb value that is inherited from the harness at fork."""
    true = shutil.which("true") or "/bin/true"
    return run_limited([true], 10).peak_rss_kb


# ------------------------------------------------------------- problems ---

def natural_key(s: str) -> list:
    return [int(t) if t.isdigit() else t.lower() for t in re.split(r"(\d+)", s)]


@dataclass
class Problem:
    domain: str          # TSV domain column (directory name)
    name: str            # TSV problem column (file name)
    domain_file: Path
    problem_file: Path
    generated: bool = False


def discover(root: Path, domains: list[str] | None, generated: bool) -> list[Problem]:
    probs: list[Problem] = []
    if not root.is_dir():
        return probs
    for ddir in sorted((d for d in root.iterdir() if d.is_dir()),
                       key=lambda d: natural_key(d.name)):
        if domains and ddir.name not in domains:
            continue
        dfile = ddir / "domain.pddl"
        if not dfile.is_file():
            continue
        for pfile in sorted(ddir.glob("*.pddl"), key=lambda p: natural_key(p.name)):
            if "domain" in pfile.name.lower():
                continue
            probs.append(Problem(ddir.name, pfile.name, dfile, pfile, generated))
    return probs


def count_plan_lines(path: Path) -> int | None:
    """Number of actions in an IPC plan file (lines starting with '(')."""
    try:
        text = path.read_text()
    except OSError:
        return None
    return sum(1 for ln in text.splitlines() if ln.strip().startswith("("))


# ------------------------------------------------------------- planners ---

@dataclass
class Outcome:
    solved: bool
    wall_s: float
    plan_len: int | None
    expanded: int | None
    peak_rss_kb: int
    plan_file: Path | None
    detail: dict = field(default_factory=dict)


def tail(s: str, n: int = 1500) -> str:
    return s if len(s) <= n else "..." + s[-n:]


def parse_json_object(text: str) -> dict | None:
    """The JSON object ctask prints; tolerates stray lines around it (the
    last line that parses as an object wins)."""
    try:
        data = json.loads(text)
        return data if isinstance(data, dict) else None
    except ValueError:
        pass
    for line in reversed(text.splitlines()):
        line = line.strip()
        if line.startswith("{"):
            try:
                data = json.loads(line)
            except ValueError:
                continue
            if isinstance(data, dict):
                return data
    return None


def run_ctask(ctask: Path, extra: list[str], prob: Problem, limit: float,
              work: Path, prefix: tuple[str, ...] = ()) -> Outcome:
    """`prefix` goes before the command (ipc_run.py's memory limit)."""
    plan_file = work / "plan.ipc"
    cmd = [*prefix, str(ctask), "plan", str(prob.domain_file), str(prob.problem_file),
           *extra, "--timeout", f"{limit:g}", "--format", "json",
           "--plan-file", str(plan_file)]
    r = run_limited(cmd, limit)
    detail: dict = {"cmd": cmd, "returncode": r.returncode,
                    "timed_out": r.timed_out}
    data = parse_json_object(r.stdout)
    status = None
    plan_len = None
    expanded = None
    if data is not None:
        status = data.get("status")
        stats = data.get("stats") or {}
        detail["stats"] = stats
        detail["cost"] = data.get("cost")
        if data.get("diagnostics"):
            detail["diagnostics"] = data["diagnostics"][:5]
        exp = stats.get("expanded")
        if isinstance(exp, int):
            expanded = exp
        if isinstance(data.get("plan"), list):
            plan_len = len(data["plan"])
    elif not r.timed_out:
        detail["stdout_tail"] = tail(r.stdout)
    detail["status"] = status or ("timeout" if r.timed_out else "unparsed")
    solved = (not r.timed_out and r.returncode == 0
              and (status == "solved" or (status is None and plan_file.is_file())))
    if solved:
        file_len = count_plan_lines(plan_file)
        if plan_len is None:
            plan_len = file_len
        elif file_len is not None and file_len != plan_len:
            detail["plan_len_mismatch"] = {"json": plan_len, "plan_file": file_len}
        if not plan_file.is_file():
            # Contract says --plan-file writes the plan; fall back to JSON.
            detail["plan_file_missing"] = True
            if data is not None and isinstance(data.get("plan"), list):
                plan_file.write_text("".join(f"{a}\n" for a in data["plan"]))
    if r.returncode not in (0, None) or not solved:
        detail["stderr_tail"] = tail(r.stderr)
    return Outcome(solved, r.wall_s, plan_len if solved else None, expanded,
                   r.peak_rss_kb,
                   plan_file if solved and plan_file.is_file() else None, detail)


EXPANDED_RE = re.compile(r"(\d+) Nodes expanded")


def run_pyperplan(python: str, prob: Problem, limit: float, work: Path,
                  search: str, heuristic: str) -> Outcome:
    # pyperplan writes PROBLEM.soln next to the problem file, and the shared
    # set is read-only: work on copies.
    dom = work / "domain.pddl"
    pfile = work / prob.name
    shutil.copyfile(prob.domain_file, dom)
    shutil.copyfile(prob.problem_file, pfile)
    soln = work / (prob.name + ".soln")
    env = dict(os.environ, PYTHONHASHSEED="0")
    cmd = [python, "-m", "pyperplan", "-s", search, "-H", heuristic,
           str(dom), str(pfile)]
    r = run_limited(cmd, limit, cwd=work, env=env)
    log = r.stdout + r.stderr  # pyperplan logs to stdout; tracebacks to stderr
    m = EXPANDED_RE.findall(log)
    expanded = int(m[-1]) if m else None
    detail: dict = {"cmd": cmd, "returncode": r.returncode,
                    "timed_out": r.timed_out}
    solved = (not r.timed_out and r.returncode == 0 and soln.is_file())
    if r.timed_out:
        detail["status"] = "timeout"
    elif solved:
        detail["status"] = "solved"
    elif "No solution could be found" in log:
        detail["status"] = "unsolvable"
    else:
        detail["status"] = "error"
        detail["log_tail"] = tail(log)
    plan_len = count_plan_lines(soln) if solved else None
    return Outcome(solved, r.wall_s, plan_len, expanded, r.peak_rss_kb,
                   soln if solved else None, detail)


class Validator:
    """Wraps `ctask plan DOMAIN PROBLEM --validate PLANFILE`."""

    def __init__(self, ctask: Path, enabled: bool):
        self.ctask = ctask
        self.available = enabled and self._probe()

    def _probe(self) -> bool:
        if not (self.ctask.is_file() and os.access(self.ctask, os.X_OK)):
            return False
        try:
            p = subprocess.run([str(self.ctask), "plan", "--help"],
                               capture_output=True, text=True, timeout=30)
        except (OSError, subprocess.TimeoutExpired):
            return False
        return "--validate" in (p.stdout + p.stderr)

    def check(self, prob: Problem, plan_file: Path) -> tuple[str, dict]:
        if not self.available:
            return "", {}
        cmd = [str(self.ctask), "plan", str(prob.domain_file),
               str(prob.problem_file), "--validate", str(plan_file)]
        r = run_limited(cmd, VALIDATE_LIMIT_S)
        info = {"validate_rc": r.returncode, "validate_wall_s": round(r.wall_s, 3)}
        if r.returncode != 0:
            info["validate_out"] = tail(r.stdout + r.stderr, 800)
        return ("1" if r.returncode == 0 else "0"), info


# ------------------------------------------------------------------ main ---

def fmt_wall(x: float) -> str:
    return f"{x:.3f}"


def collect_meta(args, ctask: Path, ctask_args: list[str], validator: Validator) -> dict:
    meta = {
        "date": _dt.datetime.now().isoformat(timespec="seconds"),
        "host": platform.node(),
        "cpus": os.cpu_count(),
        "loadavg_start": os.getloadavg(),
        "python": sys.version.split()[0],
        "limit_s": args.limit,
        "planners": args.planners,
        "ctask": str(ctask),
        "ctask_args": ctask_args,
        "ctask_validate": validator.available,
        "pyperplan_config": f"-s {args.pyperplan_search} -H {args.pyperplan_heuristic}",
    }
    try:
        meta["git_commit"] = subprocess.run(
            ["git", "-C", str(REPO), "rev-parse", "HEAD"], capture_output=True,
            text=True, timeout=10).stdout.strip()
    except (OSError, subprocess.TimeoutExpired):
        pass
    if ctask.is_file():
        try:
            meta["ctask_version"] = subprocess.run(
                [str(ctask), "--version"], capture_output=True, text=True,
                timeout=10).stdout.strip()
        except (OSError, subprocess.TimeoutExpired):
            pass
    meta["pyperplan_python"] = args.python
    try:
        meta["pyperplan_version"] = subprocess.run(
            [args.python, "-c", "import sys, importlib.metadata as m; "
             "print(m.version('pyperplan'), sys.version.split()[0])"],
            capture_output=True, text=True, timeout=30).stdout.strip()
    except (OSError, subprocess.TimeoutExpired):
        pass
    return meta


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--ctask", type=Path, default=DEFAULT_CTASK,
                    help=f"ctask binary (default {DEFAULT_CTASK})")
    ap.add_argument("--ctask-args", default=DEFAULT_CTASK_ARGS,
                    help="extra arguments for `ctask plan` (shell-split; "
                         f"default {DEFAULT_CTASK_ARGS!r}; '' = CLI defaults)")
    ap.add_argument("--limit", type=float, default=30.0,
                    help="wall-clock limit per run in seconds (default 30)")
    ap.add_argument("--planners", default="ctask,pyperplan",
                    help="comma-separated subset of ctask,pyperplan")
    ap.add_argument("--domains", default=None,
                    help="comma-separated domain directory names "
                         "(e.g. blocks,gripper,blocks-large); default all")
    ap.add_argument("--problems", default=None,
                    help="regex; only problems whose file name matches")
    ap.add_argument("--benchmarks", type=Path, default=SHARED,
                    help=f"shared IPC benchmark dir (default {SHARED})")
    ap.add_argument("--include-generated", action="store_true",
                    help="also run the generated large instances "
                         "(runs gen.py first if the directory is missing)")
    ap.add_argument("--generated-dir", type=Path, default=DEFAULT_GENERATED,
                    help=f"generated instances dir (default {DEFAULT_GENERATED})")
    ap.add_argument("--out", type=Path, default=DEFAULT_OUT,
                    help=f"output TSV (default {DEFAULT_OUT})")
    ap.add_argument("--python", default=sys.executable,
                    help="interpreter that has pyperplan installed "
                         "(default: this one)")
    ap.add_argument("--pyperplan-search", default="gbf")
    ap.add_argument("--pyperplan-heuristic", default="hff")
    ap.add_argument("--no-validate", action="store_true",
                    help="skip plan validation (valid column left empty)")
    args = ap.parse_args(argv)

    planners = [p.strip() for p in args.planners.split(",") if p.strip()]
    bad = [p for p in planners if p not in ("ctask", "pyperplan")]
    if bad or not planners:
        ap.error(f"unknown planner(s) {bad}; choose from ctask,pyperplan")
    ctask = args.ctask.resolve() if args.ctask.exists() else args.ctask
    ctask_args = shlex.split(args.ctask_args)
    if "ctask" in planners and not (ctask.is_file() and os.access(ctask, os.X_OK)):
        ap.error(f"ctask binary not found or not executable: {ctask} "
                 "(build with `cargo build --release -p ctask-cli`, or pass "
                 "--planners pyperplan)")
    domains = ([d.strip() for d in args.domains.split(",") if d.strip()]
               if args.domains else None)

    problems = discover(args.benchmarks, domains, generated=False)
    if args.include_generated:
        gdir = args.generated_dir
        if not gdir.is_dir() or not any(gdir.glob("*-large/domain.pddl")):
            gen = Path(__file__).resolve().parent / "gen.py"
            subprocess.run([sys.executable, str(gen), "--out", str(gdir),
                            "--shared", str(args.benchmarks)], check=True,
                           stdout=subprocess.DEVNULL)
        problems += discover(gdir, domains, generated=True)
    if args.problems:
        rx = re.compile(args.problems)
        problems = [p for p in problems if rx.search(p.name)]
    if not problems:
        print("run.py: no problems selected", file=sys.stderr)
        return 1

    validator = Validator(ctask, enabled=not args.no_validate)
    if not validator.available and not args.no_validate:
        print(f"run.py: note: {ctask} cannot validate plans (missing, or "
              "`ctask plan --help` does not mention --validate); the valid "
              "column will be empty", file=sys.stderr)

    out = args.out
    out.parent.mkdir(parents=True, exist_ok=True)
    details_path = out.with_name(out.name + ".details.jsonl")
    meta_path = out.with_name(out.name + ".meta.json")
    meta = collect_meta(args, ctask, ctask_args, validator)
    meta["problems"] = len(problems)
    meta["rss_floor_kb"] = rss_floor_kb()
    started = time.time()

    with open(out, "w", newline="") as tsv, open(details_path, "w") as det:
        tsv.write("\t".join(COLUMNS) + "\n")
        tsv.flush()
        total = len(problems) * len(planners)
        i = 0
        for prob in problems:
            for planner in planners:
                i += 1
                work = Path(tempfile.mkdtemp(prefix="ctask-bench-"))
                try:
                    if planner == "ctask":
                        o = run_ctask(ctask, ctask_args, prob, args.limit, work)
                    else:
                        o = run_pyperplan(args.python, prob, args.limit, work,
                                          args.pyperplan_search,
                                          args.pyperplan_heuristic)
                    valid = ""
                    if o.solved and o.plan_file is not None:
                        valid, vinfo = validator.check(prob, o.plan_file)
                        o.detail.update(vinfo)
                finally:
                    shutil.rmtree(work, ignore_errors=True)
                row = [prob.domain, prob.name, planner, "1" if o.solved else "0",
                       fmt_wall(o.wall_s),
                       "" if o.plan_len is None else str(o.plan_len),
                       "" if o.expanded is None else str(o.expanded),
                       str(o.peak_rss_kb), valid]
                tsv.write("\t".join(row) + "\n")
                tsv.flush()
                rec = {"domain": prob.domain, "problem": prob.name,
                       "planner": planner, "generated": prob.generated,
                       "solved": o.solved, "wall_s": round(o.wall_s, 4),
                       "plan_len": o.plan_len, "expanded": o.expanded,
                       "peak_rss_kb": o.peak_rss_kb, "valid": valid, **o.detail}
                det.write(json.dumps(rec) + "\n")
                det.flush()
                status = o.detail.get("status", "")
                print(f"[{i}/{total}] {prob.domain}/{prob.name} {planner}: "
                      f"{status} {o.wall_s:.2f}s len={o.plan_len} "
                      f"exp={o.expanded} rss={o.peak_rss_kb}KiB valid={valid or '-'}",
                      file=sys.stderr, flush=True)

    meta["elapsed_s"] = round(time.time() - started, 1)
    meta["loadavg_end"] = os.getloadavg()
    meta_path.write_text(json.dumps(meta, indent=2) + "\n")
    print(f"run.py: wrote {out} ({details_path.name}, {meta_path.name})",
          file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
