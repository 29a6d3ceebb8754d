#!/usr/bin/env bash
# The main job: the full benchmark of the study (all four experiments, the three models) in
# release mode, then the human-body scenes, and the wall time of each (the figures the README
# states).
# Usage: bash scripts/benchmark.sh [OUT_DIR] [extra musclebench run options, e.g. --data DIR]
# Output: OUT_DIR (default results/): summary.json, report.md, figures, a CSV per trial;
# OUT_DIR/human/: the same for the human scenes; OUT_DIR/timing.txt.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-results}
shift || true
# Without the (opt-in) `rerun` feature: the benchmark does not need it, and the build is much
# shorter; scripts/record.sh builds the binary that records.
cargo build --release --locked -p musclebench
bin=target/release/musclebench
start=$(date +%s.%N)
"$bin" run all --out "$out" "$@"
end=$(date +%s.%N)
wall=$(python3 -c "print(f'{$end - $start:.1f}')")
cores=$(nproc)
echo "musclebench run all: ${wall} s wall time on ${cores} cores ($(date -u +%Y-%m-%d))" | tee "$out/timing.txt"
# The human-body scenes: 4 scenes x 3 models x 4 control modes.
start=$(date +%s.%N)
"$bin" human --out "$out/human"
end=$(date +%s.%N)
wall=$(python3 -c "print(f'{$end - $start:.1f}')")
echo "musclebench human: ${wall} s wall time on ${cores} cores ($(date -u +%Y-%m-%d))" | tee -a "$out/timing.txt"
