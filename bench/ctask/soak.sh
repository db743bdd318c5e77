#!/usr/bin/env bash
# Runs `ctask check` (release build) on the slowest 5 MB lines of gen_hostile.py (five dense
# 1 MB items on one line) over and over for MINUTES minutes, a few seconds apart, and prints
# each input's wall-time distribution: the host's speed drifts over minutes, and a bound such
# as "within a second" has to hold in its slow phases too, not only in one good run. With a
# second argument, that `ctask` binary runs right after (or before: the order alternates)
# this tree's on every input, and each cell shows both (this tree / other).
# Usage: bash bench/ctask/soak.sh [MINUTES [OTHER_BINARY]]
minutes=${1:-5}
other=${2:-}
source "$(dirname "$0")/prelude.sh"
python3 bench/ctask/gen_hostile.py "$work" --copies 5 > /dev/null
python3 - "$work" "$root/target/release/ctask" "$minutes" $other <<'PY'
import os, statistics, subprocess, sys, time
work, minutes = sys.argv[1], float(sys.argv[3])
binaries = [sys.argv[2]] + sys.argv[4:]
names = ["param_uses", "conjuncts", "goal_conjuncts", "entities", "placed_on_chain",
         "transitions", "groups", "plan_goal", "fields", "distinct_fields", "broken_block",
         "broken_conjuncts"]
times = {(n, b): [] for n in names for b in binaries}
end = time.time() + 60 * minutes
round_ = 0
while time.time() < end:
    for n in names:
        order = binaries if round_ % 2 == 0 else binaries[::-1]
        for b in order:
            t = time.perf_counter()
            subprocess.run([b, "check", f"{work}/{n}.ctask"], stdout=subprocess.DEVNULL,
                           stderr=subprocess.DEVNULL)
            times[(n, b)].append(time.perf_counter() - t)
    round_ += 1
    time.sleep(3)

def cell(n, f):
    return " / ".join(f"{f(sorted(times[(n, b)])):.2f} s" for b in binaries)

p95 = lambda ts: ts[min(len(ts) - 1, int(0.95 * len(ts)))]
print(f"| 5 MB line | runs | min | median | 95th percentile | max |")
print("|---|---|---|---|---|---|")
for n in names:
    print(f"| {n} | {len(times[(n, binaries[0])])} | {cell(n, lambda ts: ts[0])} | "
          f"{cell(n, statistics.median)} | {cell(n, p95)} | {cell(n, lambda ts: ts[-1])} |")
PY
