#!/usr/bin/env bash
# Runs `ctask check` (release build) on the slowest 5 MB lines of gen_hostile.py (five dense
# 1 MB items on one line) over and over for MINUTES minutes, a few seconds apart, and prints
# each input's wall-time distribution: the host's speed drifts over minutes, and a bound such
# as "within a second" has to hold in its slow phases too, not only in one good run.
# Usage: bash bench/ctask/soak.sh [MINUTES]
minutes=${1:-5}
source "$(dirname "$0")/prelude.sh"
python3 bench/ctask/gen_hostile.py "$work" --copies 5 > /dev/null
python3 - "$work" "$root/target/release/ctask" "$minutes" <<'PY'
import os, statistics, subprocess, sys, time
work, binary, minutes = sys.argv[1], sys.argv[2], float(sys.argv[3])
names = ["param_uses", "conjuncts", "goal_conjuncts", "entities", "placed_on_chain",
         "transitions", "groups", "plan_goal"]
times = {n: [] for n in names}
end = time.time() + 60 * minutes
while time.time() < end:
    for n in names:
        t = time.perf_counter()
        subprocess.run([binary, "check", f"{work}/{n}.ctask"], stdout=subprocess.DEVNULL,
                       stderr=subprocess.DEVNULL)
        times[n].append(time.perf_counter() - t)
    time.sleep(3)
print(f"| 5 MB line | runs | min | median | 95th percentile | max |")
print("|---|---|---|---|---|---|")
for n in names:
    ts = sorted(times[n])
    p95 = ts[min(len(ts) - 1, int(0.95 * len(ts)))]
    print(f"| {n} | {len(ts)} | {ts[0]:.2f} s | {statistics.median(ts):.2f} s | "
          f"{p95:.2f} s | {ts[-1]:.2f} s |")
PY
