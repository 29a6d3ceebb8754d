#!/usr/bin/env bash
# The tests that the README's test command (`cargo test --workspace`, debug, without Rerun)
# leaves out, in the two steps that keep every heavy build to one:
#   1. the recording tests, with the `rerun` feature (debug: reuses the test command's build
#      and adds the Rerun stack, once): recordings written and decoded again, the layout they
#      carry, `run --record`, the hanging-arm example;
#   2. all 48 human runs in release (the debug test runs a sample of 8).
# Usage: bash scripts/test-complete.sh   (CI runs it after the test command)
set -euo pipefail
cd "$(dirname "$0")/.."
echo "== recording tests (the rerun feature)"
cargo test --workspace --locked --all-features --test record --test run_cli --test scene_cli --examples
echo "== all 48 human runs (release)"
cargo test --release --locked -p human_scene --test all_runs
