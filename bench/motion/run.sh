#!/usr/bin/env bash
# Side-by-side run of ctask and OMPL 1.5.2 RRTConnect on the shared motion suite, on this
# machine, then the Markdown table of docs/benchmarks.md ("Motion planning").
#
#   usage: bench/motion/run.sh [SEEDS]        (default 50; outputs in bench/out/motion/)
#
# Needs Debian's libompl-dev, nlohmann-json3-dev, libeigen3-dev and g++ for the OMPL runner:
#   apt-get update && apt-get install -y libompl-dev nlohmann-json3-dev libeigen3-dev g++
# Problems run one at a time and alternate between the two planners (OMPL's seeds for a
# problem, then ctask's), so that both see the same machine load; times are process CPU
# time of the solve on both sides.
set -euo pipefail
cd "$(dirname "$0")/../.."
SEEDS=${1:-50}
SHARED=${SHARED:-../shared/benchmarks/motion}
OUT=bench/out/motion
mkdir -p "$OUT"
export OUT_DIR="$PWD/$OUT/ompl-build"
"$SHARED/build.sh" >/dev/null
OMPL="$OUT_DIR/ompl_bench"
cargo build --release -q -p ctask-cli
CTASK=target/release/ctask
PROBLEMS="arm3_shelves arm7_shelves arm12_shelves se2_bugtrap se2_slots arm7_shelf"
rm -f "$OUT/ompl.tsv" "$OUT/ctask.tsv"
for p in $PROBLEMS; do
  # The OMPL driver skips runs already in its output and runs each under `timeout`.
  OMPL_BENCH="$OMPL" "$SHARED/run_bench.sh" "$PWD/$OUT/ompl.tsv" RRTConnect "$SEEDS" 1 "$p"
  "$CTASK" experiment motion "$SHARED/problems.json" --planner rrt-connect --seeds "$SEEDS" \
    --problem "$p" --out "$OUT/ctask-$p.tsv"
done
head -1 "$OUT/ctask-arm3_shelves.tsv" > "$OUT/ctask.tsv"
for p in $PROBLEMS; do tail -n +2 "$OUT/ctask-$p.tsv" >> "$OUT/ctask.tsv"; done
python3 "$SHARED/../../benchmarks/motion/summarize.py" "$OUT/ompl.tsv" "$OUT/ompl_summary.tsv" >/dev/null 2>&1 || true
python3 bench/motion/summarize.py "$OUT/ctask.tsv" "$OUT/ompl.tsv" --md-out "$OUT/side_by_side.md"
python3 bench/motion/check_agreement.py "$OMPL" "$CTASK" "$SHARED/problems.json" 5000 > "$OUT/agreement.md" || true
cat "$OUT/agreement.md"
