#!/usr/bin/env bash
# Times `ctask check` (release build) on the slowest 5 MB lines of gen_hostile.py, each run
# after IDLE seconds with nothing running, ROUNDS times, and prints each input's times. A
# run right after an idle spell pays for fresh memory (on this machine 1-3 ms per 2 MiB
# page the kernel hands out, against 0.1 ms back to back), so it is slower than the runs of
# soak.sh and is the case a user sees on the first check of a large file. With a third
# argument, that `ctask` binary runs too, each run after its own idle spell (the order
# alternates by round), and each cell shows both (this tree / other).
# Usage: bash bench/ctask/cold.sh [ROUNDS [IDLE [OTHER_BINARY]]]
rounds=${1:-2}
idle=${2:-15}
other=${3:-}
source "$(dirname "$0")/prelude.sh"
python3 bench/ctask/gen_hostile.py "$work" --copies 5 > /dev/null
python3 - "$work" "$root/target/release/ctask" "$rounds" "$idle" $other <<'PY'
import subprocess, sys, time
work, binary, rounds, idle = sys.argv[1], sys.argv[2], int(sys.argv[3]), float(sys.argv[4])
binaries = [binary] + sys.argv[5:]
names = ["param_uses", "conjuncts", "goal_conjuncts", "transitions", "plan_goal", "fields",
         "distinct_fields", "entities", "broken_block", "broken_conjuncts"]
times = {(n, b): [] for n in names for b in binaries}
for r in range(rounds):
    for n in names:
        for b in binaries if r % 2 == 0 else binaries[::-1]:
            time.sleep(idle)
            t = time.perf_counter()
            subprocess.run([b, "check", f"{work}/{n}.ctask"], stdout=subprocess.DEVNULL,
                           stderr=subprocess.DEVNULL)
            times[(n, b)].append(time.perf_counter() - t)
head = "this tree" + (" / other" if len(binaries) > 1 else "")
print(f"| 5 MB line, after {idle:.0f} s idle | runs | times ({head}) | max ({head}) |")
print("|---|---|---|---|")
for n in names:
    ts = [times[(n, b)] for b in binaries]
    cells = " / ".join(", ".join(f"{t:.2f} s" for t in x) for x in ts)
    worst = " / ".join(f"{max(x):.2f} s" for x in ts)
    print(f"| {n} | {rounds} | {cells} | {worst} |")
PY
