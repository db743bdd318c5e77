#!/usr/bin/env bash
# Times `ctask check` (release build) on generated large inputs, RUNS times each, and prints
# a Markdown table of wall times (min, median, max) and user CPU time (median).
#   large   the 50 000-line program of gen_large.py
#   items   290 000 small items on one 5 MB line
#   joined  the 50 000-line program without comments, on one line, repeated to 5 MB
#   unknown 200 000 one-line actions, each calling an unknown name
#   broken  308 000 broken items (`task t in w = a(`) on one 5 MB line
#   stray   262 000 items each followed by a stray word, on one 5 MB line
#   worlds  107 000 one-entity worlds on one 5 MB line
# With a second argument, another `ctask` binary (say, one built at an older commit) runs
# alternately with this tree's on every input, run by run, and the table has a row for
# each: the host's speed drifts by a third within minutes, so only interleaved runs compare.
# Usage: bash bench/ctask/run.sh [RUNS [OTHER_BINARY]]
runs=${1:-10}
other=${2:-}
source "$(dirname "$0")/prelude.sh"
python3 bench/ctask/gen_large.py 50000 > "$work/large.ctask"
python3 - "$work" "$root/target/release/ctask" "$runs" $other <<'PY'
import os, re, resource, statistics, subprocess, sys, time
work, binary, runs = sys.argv[1], sys.argv[2], int(sys.argv[3])
binaries = [binary] + sys.argv[4:]
with open(f"{work}/items.ctask", "w") as f:
    f.write("task t in w = a() " * ((5 << 20) // 18))
text = re.sub(r"//[^\n]*", "", open(f"{work}/large.ctask").read())
one = " ".join(text.split())
out = one
while len(out) < 5_200_000:
    out += " " + one
with open(f"{work}/joined.ctask", "w") as f:
    f.write(out)
with open(f"{work}/broken.ctask", "w") as f:
    f.write("task t in w = a( " * ((5 << 20) // 17))
with open(f"{work}/stray.ctask", "w") as f:
    f.write("task t in w = a() x " * ((5 << 20) // 20))
with open(f"{work}/worlds.ctask", "w") as f:
    unit = "world w { object o: box(1, 1, 1) at (0, 0, 0) } "
    f.write(unit * ((5 << 20) // len(unit)))
with open(f"{work}/unknown.ctask", "w") as f:
    f.write("".join(f"action a{i}() = zz{i}()\n" for i in range(200_000)))
print("| input | size | lines | binary | runs | wall min | wall median | wall max | user CPU median | exit |")
print("|---|---|---|---|---|---|---|---|---|---|")
for name in ["large", "items", "joined", "unknown", "broken", "stray", "worlds"]:
    path = f"{work}/{name}.ctask"
    size = os.path.getsize(path)
    lines = open(path).read().count("\n") + 1
    walls = {b: [] for b in binaries}
    users = {b: [] for b in binaries}
    codes = {}
    for _ in range(runs):
        for b in binaries:
            before = resource.getrusage(resource.RUSAGE_CHILDREN)
            t = time.perf_counter()
            codes[b] = subprocess.run([b, "check", path], stdout=subprocess.DEVNULL,
                                      stderr=subprocess.DEVNULL).returncode
            walls[b].append(time.perf_counter() - t)
            after = resource.getrusage(resource.RUSAGE_CHILDREN)
            users[b].append(after.ru_utime - before.ru_utime)
    for b in binaries:
        label = "this tree" if b == binary else os.path.basename(b)
        w = walls[b]
        print(f"| {name} | {size / 1e6:.2f} MB | {lines} | {label} | {runs} | {min(w):.2f} s | "
              f"{statistics.median(w):.2f} s | {max(w):.2f} s | "
              f"{statistics.median(users[b]):.2f} s | {codes[b]} |")
PY
