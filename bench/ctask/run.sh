#!/usr/bin/env bash
# Times `ctask check` (release build) on generated large inputs, RUNS times each, and prints
# a Markdown table of wall times (min, median, max) and user CPU time (median).
#   large   the 50 000-line program of gen_large.py
#   items   290 000 small items on one 5 MB line
#   joined  the 50 000-line program without comments, on one line, repeated to 5 MB
#   unknown 200 000 one-line actions, each calling an unknown name
# Usage: bash bench/ctask/run.sh [RUNS]
set -euo pipefail
runs=${1:-10}
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
cargo build --release -q -p ctask-cli
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
python3 bench/ctask/gen_large.py 50000 > "$work/large.ctask"
python3 - "$work" "$root/target/release/ctask" "$runs" <<'PY'
import os, re, resource, statistics, subprocess, sys, time
work, binary, runs = sys.argv[1], sys.argv[2], int(sys.argv[3])
with open(f"{work}/items.ctask", "w") as f:
    f.write("task t in w = a() " * ((5 << 20) // 18))
text = re.sub(r"//[^\n]*", "", open(f"{work}/large.ctask").read())
one = " ".join(text.split())
out = one
while len(out) < 5_200_000:
    out += " " + one
with open(f"{work}/joined.ctask", "w") as f:
    f.write(out)
with open(f"{work}/unknown.ctask", "w") as f:
    f.write("".join(f"action a{i}() = zz{i}()\n" for i in range(200_000)))
print("| input | size | lines | runs | wall min | wall median | wall max | user CPU median | exit |")
print("|---|---|---|---|---|---|---|---|---|")
for name in ["large", "items", "joined", "unknown"]:
    path = f"{work}/{name}.ctask"
    size = os.path.getsize(path)
    lines = open(path).read().count("\n") + 1
    walls, users, code = [], [], None
    for _ in range(runs):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t = time.perf_counter()
        code = subprocess.run([binary, "check", path], stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL).returncode
        walls.append(time.perf_counter() - t)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        users.append(after.ru_utime - before.ru_utime)
    print(f"| {name} | {size / 1e6:.2f} MB | {lines} | {runs} | {min(walls):.2f} s | "
          f"{statistics.median(walls):.2f} s | {max(walls):.2f} s | "
          f"{statistics.median(users):.2f} s | {code} |")
PY
