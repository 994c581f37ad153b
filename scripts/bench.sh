#!/usr/bin/env bash
# Every speed figure of issue 12 in one command on a fresh machine (docs/performance.md): setup,
# package both FMUs, build the release Rust helpers the bench runs (control's step_cost
# example, pathfmu-master and master's make_batch example), then `pathfmu bench` with
# this script's arguments (e.g. --quick, --only 1,2, --batch-runs 200); writes results/bench.md.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cargo xtask fmu
cargo build --release -p control --example step_cost
cargo build --release -p master --bin pathfmu-master --example make_batch
.venv/bin/pathfmu bench --no-build "$@"
