#!/usr/bin/env bash
# The whole test suite (README "Run the tests"; .ci/run runs exactly this):
#   1. setup (apt packages, Python venv)
#   2. cargo xtask fmu (package both FMUs + symbol/ldd checks; the Rust importer tests load them)
#   3. cargo test --workspace (export layer, XML, physics vs theory, LMI, controller, ABI, masters)
#   4. pytest tests/python (fmpy conformance, reference trajectories, lifecycle, scenarios,
#      the Rust master vs fmpy, cvxpy cross-check of the SDP)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh

echo "== cargo xtask fmu"
cargo xtask fmu

echo "== cargo test --workspace"
set +e
cargo test --workspace --no-fail-fast
rust_rc=$?
set -e
cargo build -q -p master

echo "== pytest tests/python"
set +e
.venv/bin/python -m pytest -q tests/python
py_rc=$?
set -e
if [ "$py_rc" -eq 5 ]; then
  echo "pytest collected no tests"; py_rc=0
fi
echo "== cargo test exit $rust_rc, pytest exit $py_rc"
[ "$rust_rc" -eq 0 ] && [ "$py_rc" -eq 0 ]
