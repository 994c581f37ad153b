#!/usr/bin/env bash
# The main job (README "Build and run"): build both FMUs and run the paper's scenarios end to end
# (double lane change and ramp, controller 1 vs controller 2 and the baselines) with the embedded
# defaults, print the comparison table and write results/report.md with its figures.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cargo xtask fmu
.venv/bin/pathfmu main "$@"
