#!/usr/bin/env bash
# Records to Rerun in one step: builds musclebench with the `rerun` feature (release, once;
# later calls only relink), then runs the command with --record.
#
# Usage:
#   bash scripts/record.sh scene SCENE.toml [OUT_DIR]   one scene: OUT_DIR/<scene>.rrd and the
#                                                      probe CSVs (default OUT_DIR: recordings/)
#   bash scripts/record.sh human [OUT_DIR] [OPTIONS]   the human scenes (default results/human),
#                                                      one recording per run under recordings/
#   bash scripts/record.sh run EXPERIMENT [OUT_DIR] [OPTIONS]
#                                                      a benchmark experiment (default results/),
#                                                      one recording per trial under recordings/
# OPTIONS are those of `musclebench human` or `musclebench run` (e.g. --models vexat).
# Open a recording with the viewer of the same version: pip install rerun-sdk==0.36.3, then
# rerun FILE.rrd (it opens in the layout the recording carries).
set -euo pipefail
usage() { sed -n '5,13p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }
[ $# -ge 1 ] || usage
root="$(cd "$(dirname "$0")/.." && pwd)"
command=$1
shift
case "$command" in
  scene)
    [ $# -ge 1 ] || usage
    scene=$1
    out=${2:-recordings}
    ;;
  human)
    out=${1:-results/human}
    shift || true
    ;;
  run)
    [ $# -ge 1 ] || usage
    experiment=$1
    shift
    out=${1:-results}
    shift || true
    ;;
  *) usage ;;
esac
(cd "$root" && cargo build --release --locked -p musclebench --features rerun)
bin="$root/target/release/musclebench"
case "$command" in
  scene)
    name=$(basename "$scene" .toml)
    mkdir -p "$out"
    "$bin" scene "$scene" --out "$out/$name" --record "$out/$name.rrd"
    ;;
  human) "$bin" human --out "$out" --record "$@" ;;
  run) "$bin" run "$experiment" --out "$out" --record "$@" ;;
esac
