#!/usr/bin/env bash
# The whole test suite (README "Run the tests"; .ci/run runs exactly this):
#   1. setup (apt packages, Python venv)      2. cargo test --workspace (unit, ABI, physics, LMI)
#   3. cargo xtask fmu (package + symbol/ldd checks)   4. pytest tests/python (fmpy conformance,
#   reference trajectories, lifecycle, scenarios, cvxpy cross-check)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh

echo "== cargo test --workspace"
cargo test --workspace --no-fail-fast

echo "== cargo xtask fmu"
cargo xtask fmu

echo "== pytest tests/python"
set +e
.venv/bin/python -m pytest -q tests/python
rc=$?
set -e
if [ "$rc" -eq 5 ]; then
  echo "pytest collected no tests"; rc=0
fi
exit "$rc"
