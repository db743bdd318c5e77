#!/usr/bin/env bash
# Times `ctask check` (release build) on the stress inputs of gen_hostile.py: each case is
# one item of nearly 1 MiB built around one long list, alone ("1 MB item") and five of them
# on one line ("5 MB line"). Prints a Markdown table of median wall times over RUNS runs.
# With a second argument, another `ctask` binary runs alternately with this tree's, run by
# run, and each cell shows both medians (this tree / other). A run is cut off after 30 s.
# CASES=a,b,… limits the table to those cases.
# Usage: [CASES=…] bash bench/ctask/hostile.sh [RUNS [OTHER_BINARY]]
runs=${1:-3}
other=${2:-}
source "$(dirname "$0")/prelude.sh"
names=$(python3 bench/ctask/gen_hostile.py "$work/one")
if [ -n "${CASES:-}" ]; then names=${CASES//,/ }; fi
python3 bench/ctask/gen_hostile.py "$work/five" --copies 5 > /dev/null
python3 - "$work" "$root/target/release/ctask" "$runs" "$names" $other <<'PY'
import os, statistics, subprocess, sys, threading, time
work, binary, runs, names = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4].split()
binaries = [binary] + sys.argv[5:]
LIMIT = 30.0

def wall(b, path):
    # A blocking wait, with a timer that kills the run at the limit: waiting with a timeout
    # polls, and would round each time up to the next 50 ms.
    t = time.perf_counter()
    p = subprocess.Popen([b, "check", path], stdout=subprocess.DEVNULL,
                         stderr=subprocess.DEVNULL)
    timer = threading.Timer(LIMIT, p.kill)
    timer.start()
    _, status = os.waitpid(p.pid, 0)
    elapsed = time.perf_counter() - t
    timer.cancel()
    p.returncode = os.waitstatus_to_exitcode(status)  # reaped here, not by Popen
    return float("inf") if elapsed >= LIMIT else elapsed

def cell(ts):
    m = statistics.median(ts)
    return f"> {LIMIT:.0f} s" if m == float("inf") else f"{m:.2f} s"

head = "this tree" + (" / other" if len(binaries) > 1 else "")
print(f"| case | 1 MB item ({head}) | 5 MB line ({head}) |")
print("|---|---|---|")
for name in names:
    cells = []
    for size in ["one", "five"]:
        path = f"{work}/{size}/{name}.ctask"
        ts = {b: [] for b in binaries}
        for _ in range(runs):
            for b in binaries:
                # A binary that hit the limit once is not run again on this input.
                if ts[b] and ts[b][-1] == float("inf"):
                    ts[b].append(float("inf"))
                    continue
                ts[b].append(wall(b, path))
        cells.append(" / ".join(cell(ts[b]) for b in binaries))
    print(f"| {name} | {cells[0]} | {cells[1]} |")
PY
