#!/usr/bin/env bash
# Runs `ctask check` (release build) on the slowest 5 MB lines of gen_hostile.py (five dense
# 1 MB items on one line) over and over for MINUTES minutes, a few seconds apart, and prints
# each input's wall-time distribution: the host's speed drifts over minutes, and a bound such
# as "within a second" has to hold in its slow phases too, not only in one good run. With a
# second argument, that `ctask` binary runs right after (or before: the order alternates)
# this tree's on every input, and each cell shows both (this tree / other).
# Each round first times a fixed CPU-bound loop (the host's speed at that moment); a second
# table keeps only the rounds where that loop took at least 1.4 times its fastest time, so
# that the figures of the host's slow phases can be read on their own.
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
# The loop time before each round, and for each run its round.
gauges, rounds = [], {(n, b): [] for n in names for b in binaries}

def gauge():
    t = time.perf_counter()
    x = 0
    for i in range(2_000_000):
        x += i
    return time.perf_counter() - t

end = time.time() + 60 * minutes
round_ = 0
while time.time() < end:
    gauges.append(gauge())
    for n in names:
        order = binaries if round_ % 2 == 0 else binaries[::-1]
        for b in order:
            t = time.perf_counter()
            subprocess.run([b, "check", f"{work}/{n}.ctask"], stdout=subprocess.DEVNULL,
                           stderr=subprocess.DEVNULL)
            times[(n, b)].append(time.perf_counter() - t)
            rounds[(n, b)].append(round_)
    round_ += 1
    time.sleep(3)

p95 = lambda ts: ts[min(len(ts) - 1, int(0.95 * len(ts)))]

def table(keep):
    def pick(n, b):
        return sorted(t for t, r in zip(times[(n, b)], rounds[(n, b)]) if keep(r))

    def cell(n, f):
        return " / ".join(f"{f(pick(n, b)):.2f} s" for b in binaries)

    print(f"| 5 MB line | runs | min | median | 95th percentile | max |")
    print("|---|---|---|---|---|---|")
    for n in names:
        print(f"| {n} | {len(pick(n, binaries[0]))} | {cell(n, lambda ts: ts[0])} | "
              f"{cell(n, statistics.median)} | {cell(n, p95)} | {cell(n, lambda ts: ts[-1])} |")

fast = min(gauges)
slow = {r for r, g in enumerate(gauges) if g >= 1.4 * fast}
print(f"Host loop: fastest {fast:.3f} s, slowest {max(gauges):.3f} s, "
      f"{len(slow)} of {len(gauges)} rounds slow (at least 1.4 times the fastest).")
print()
table(lambda r: True)
if slow:
    print()
    print("Slow rounds only:")
    print()
    table(lambda r: r in slow)
PY
