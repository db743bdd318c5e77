#!/usr/bin/env bash
# Times `ctask check` (release build) on the slowest 5 MB lines of gen_hostile.py, each run
# after IDLE seconds with nothing running, ROUNDS times, and prints each input's times. A
# run right after an idle spell pays for fresh memory (on this machine 1-3 ms per 2 MiB
# page the kernel hands out, against 0.1 ms back to back), so it is slower than the runs of
# soak.sh and is the case a user sees on the first check of a large file.
# Usage: bash bench/ctask/cold.sh [ROUNDS [IDLE]]
rounds=${1:-2}
idle=${2:-15}
source "$(dirname "$0")/prelude.sh"
python3 bench/ctask/gen_hostile.py "$work" --copies 5 > /dev/null
python3 - "$work" "$root/target/release/ctask" "$rounds" "$idle" <<'PY'
import subprocess, sys, time
work, binary, rounds, idle = sys.argv[1], sys.argv[2], int(sys.argv[3]), float(sys.argv[4])
names = ["param_uses", "conjuncts", "goal_conjuncts", "transitions", "plan_goal", "fields",
         "distinct_fields", "entities"]
times = {n: [] for n in names}
for _ in range(rounds):
    for n in names:
        time.sleep(idle)
        t = time.perf_counter()
        subprocess.run([binary, "check", f"{work}/{n}.ctask"], stdout=subprocess.DEVNULL,
                       stderr=subprocess.DEVNULL)
        times[n].append(time.perf_counter() - t)
print(f"| 5 MB line, after {idle:.0f} s idle | runs | times | max |")
print("|---|---|---|---|")
for n in names:
    ts = times[n]
    print(f"| {n} | {len(ts)} | {', '.join(f'{t:.2f} s' for t in ts)} | {max(ts):.2f} s |")
PY
