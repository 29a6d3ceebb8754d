#!/usr/bin/env bash
# Regenerates the README's Rerun screenshots (docs/images/rerun_*.png) from fresh recordings,
# each shown in the layout the recording carries:
#   rerun_rig.png    the benchmark rig, VEXAT, 9 mm stretch at 9 mm/s (`musclebench scene`)
#   rerun_arm.png    the hanging arm example (`cargo run --example hanging_arm --features rerun`)
#   rerun_sled.png   the 5 g frontal sled, VEXAT, relaxed (`musclebench human`)
# It builds with the `rerun` feature in release (as scripts/record.sh does), records the three,
# then takes each screenshot with the viewer's own --screenshot-to under Xvfb (a 1600x1000
# window, drawn at twice that and scaled down with ImageMagick).
# Needs the viewer of the same version (pip install rerun-sdk==0.36.3), Xvfb with a software
# renderer and ImageMagick (Debian: apt-get install xvfb mesa-vulkan-drivers libgl1-mesa-dri
# imagemagick).
# Usage: bash scripts/screenshots.sh [OUT_DIR]   (default docs/images)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
out="$(mkdir -p "${1:-$root/docs/images}" && cd "${1:-$root/docs/images}" && pwd)"
for tool in rerun Xvfb convert; do
  command -v "$tool" >/dev/null || { echo "screenshots.sh: $tool not found (see the header of $0)" >&2; exit 1; }
done
work="$(mktemp -d)"
trap 'kill "${xvfb_pid:-}" 2>/dev/null || true; rm -rf "$work"' EXIT

cd "$root"
cargo build --release --locked -p musclebench --features rerun
bin="$root/target/release/musclebench"
"$bin" scene scenes/benchmark/hl2002_stretch_9mm_9mmps_vexat.toml --out "$work/rig" --record "$work/rig.rrd"
(cd "$work" && cargo run --release --locked --manifest-path "$root/Cargo.toml" --features rerun --example hanging_arm)
"$bin" human --scenes sled_5g --models vexat --controls relaxed --out "$work/human" --record --quiet

display=:97
Xvfb "$display" -screen 0 1920x1200x24 >/dev/null 2>&1 &
xvfb_pid=$!
sleep 2
shot() { # RECORDING PNG
  # The viewer 0.36.3 may panic while quitting after it saved the screenshot: the file, not
  # the exit status, tells whether it worked.
  rm -f "$work/shot.png"
  DISPLAY=$display timeout 300 rerun "$1" --window-size 1600x1000 --screenshot-to "$work/shot.png" \
    >"$work/viewer.log" 2>&1 || true
  [ -s "$work/shot.png" ] || { cat "$work/viewer.log" >&2; echo "screenshots.sh: no screenshot of $1" >&2; exit 1; }
  convert "$work/shot.png" -resize 50% "$2"
  echo "wrote $2"
}
shot "$work/rig.rrd" "$out/rerun_rig.png"
shot "$work/hanging_arm.rrd" "$out/rerun_arm.png"
shot "$work/human/recordings/sled_5g/vexat_relaxed.rrd" "$out/rerun_sled.png"
