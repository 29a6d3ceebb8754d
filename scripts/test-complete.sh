#!/usr/bin/env bash
# The tests that the README's test command (`cargo test --workspace`, debug, without Rerun)
# leaves out, in the two steps that keep every heavy build to one:
#   1. the recording tests, with the `rerun` feature (debug: reuses the test command's build
#      and adds the Rerun stack, once): recordings written and decoded again, the layout they
#      carry, `run --record`, the README's commands with `--record`, the hanging-arm example;
#   2. in release: all 48 human runs (the debug test runs a sample of 8), and every figure of
#      the full benchmark and the full human batch drawn (none has a box over its data).
# Usage: bash scripts/test-complete.sh   (CI runs it after the test command)
set -euo pipefail
cd "$(dirname "$0")/.."
echo "== recording tests (the rerun feature)"
cargo test --workspace --locked --all-features --test record --test run_cli --test scene_cli --test readme_commands --examples
echo "== all 48 human runs, every figure of the full runs (release)"
cargo test --release --locked -p human_scene --test all_runs
cargo test --release --locked -p musclebench --test full_run_figures -- --test-threads=1
