#!/usr/bin/env bash
# The main job until the full benchmark lands: the HL2002 cat soleus stretched 9 mm at 9 mm/s
# while fully active (Herzog & Leonard 2002, Fig 7B), for each of the three models, through
# `musclebench simulate` (reference stepping) and through the one-muscle Rapier rig
# (`musclebench scene`), with a Markdown table of the key forces.
# Output: results/active_stretch/ (CSV per model and per rig probe, summary.md).
set -euo pipefail
cd "$(dirname "$0")/.."
out=results/active_stretch
mkdir -p "$out"
cargo build --release --locked -p musclebench --no-default-features
bin=target/release/musclebench

{
  echo "| model | F(t_s − 0.01 s) [N] | F(t_e) [N] | peak [N] (t [s]) | rig F(t_e) [N] | F(t_e + 5 s − 0.01 s) [N] |"
  echo "|---|---|---|---|---|---|"
} > "$out/summary.md"
for model in mat156 ehtm vexat; do
  "$bin" simulate --model "$model" --params models/catsoleus/hl2002.toml \
    --input "examples/inputs/hl2002_stretch_9mm_9mmps_$model.csv" \
    --out "$out/simulate_$model.csv"
  "$bin" scene "scenes/benchmark/hl2002_stretch_9mm_9mmps_$model.toml" --out "$out/rig_$model"
  python3 - "$out" "$model" >> "$out/summary.md" <<'PY'
import csv, sys
out, model = sys.argv[1], sys.argv[2]
def rows(path):
    return [(float(r["time_s"]), float(r["force_n"])) for r in csv.DictReader(open(path))]
sim = rows(f"{out}/simulate_{model}.csv")
rig = rows(f"{out}/rig_{model}/muscle_soleus.csv")
at = lambda series, t: min(series, key=lambda r: abs(r[0] - t))[1]
t_peak, f_peak = max(sim, key=lambda r: r[1])
print(f"| {model} | {at(sim, 2.37):.3f} | {at(sim, 3.38):.3f} | {f_peak:.3f} ({t_peak:.2f}) | "
      f"{at(rig, 3.38):.3f} | {at(sim, 8.37):.3f} |")
PY
done
echo "| experiment (HL2002 Fig 7B) | | | 36.59 | | |" >> "$out/summary.md"
cat "$out/summary.md"
