#!/usr/bin/env bash
# Counts the instructions `ctask check` (release build) executes on some of the stress items
# of gen_hostile.py (one 1 MB item each) and on the 50 000-line program of gen_large.py,
# under valgrind's callgrind, and prints a Markdown table in millions. Instruction counts do
# not drift with the host's speed as wall times do, so they compare two binaries (or grammar
# variants) exactly; each run takes 5-15 s. Needs valgrind (`apt-get install valgrind`).
# With a second argument, that `ctask` binary is counted too.
# Usage: bash bench/ctask/instructions.sh [OTHER_BINARY]
set -euo pipefail
other=${1:-}
command -v valgrind >/dev/null || { echo "needs valgrind" >&2; exit 2; }
source "$(dirname "$0")/prelude.sh"
python3 bench/ctask/gen_hostile.py "$work" > /dev/null
python3 bench/ctask/gen_large.py 50000 > "$work/large.ctask"
# callgrind's summary goes to standard error; the check's own exit code (1 on inputs with
# errors) is not the script's.
count() {
  { valgrind --tool=callgrind --callgrind-out-file=/dev/null "$1" check "$2" 2>&1 >/dev/null \
      || true; } | awk '/Collected/ { printf "%.0f", $4 / 1e6 }'
}
head="this tree"
[ -n "$other" ] && head="$head | $(basename "$other")"
echo "| input | $head |"
echo "|---|---$([ -n "$other" ] && echo "|---")|"
for name in entities param_uses conjuncts unknown_surfaces pddl_actions sequence large; do
  row="| $name | $(count "$root/target/release/ctask" "$work/$name.ctask") M"
  [ -n "$other" ] && row="$row | $(count "$other" "$work/$name.ctask") M"
  echo "$row |"
done
