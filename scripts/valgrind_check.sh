#!/usr/bin/env bash
# valgrind memcheck of a whole coupled scenario through both packaged FMUs (issue 6, item 5).
#
# Runs the Rust master (pathfmu-master: loads PathController.fmu and VehiclePlant.fmu, steps them
# Gauss-Seidel, frees and unloads them) under
#   valgrind --leak-check=full --errors-for-leak-kinds=definite,indirect --error-exitcode=99
# (no suppression file: valgrind's defaults only) and prints the memcheck summary. Exit status:
# 0 when valgrind reports no error (no invalid read/write, no use of uninitialised values, no
# invalid free, 0 bytes definitely and indirectly lost) and the master succeeded; 1 otherwise.
#
# usage: scripts/valgrind_check.sh [--scenario FILE] [--duration SECONDS] [--controller N]
#                                  [--fmu-dir DIR] [--master BINARY] [--log FILE]
#   --scenario   scenario file (default scripts/scenarios/dlc.toml)
#   --duration   run only this many seconds of it (default: the whole scenario)
#   --controller PathController's `controller` (default: the scenario's)
#   --fmu-dir    directory of the .fmu files (default $PATHFMU_FMU_DIR or target/fmu)
#   --master     the pathfmu-master binary (default $PATHFMU_MASTER, else the first of
#                $CARGO_TARGET_DIR/{debug,release}/pathfmu-master, target/{debug,release}/...;
#                build it with `cargo build -p master`)
#   --log        keep valgrind's full log here (default: a temporary file, printed on failure)
#
# The full documented run (about 10 s of simulated DLC; tens of minutes under valgrind):
#   bash scripts/valgrind_check.sh
# The short run that the test suite does (tests/python/test_soak.py):
#   bash scripts/valgrind_check.sh --duration 1
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"

scenario="$repo/scripts/scenarios/dlc.toml"
duration=""
controller=""
fmu_dir="${PATHFMU_FMU_DIR:-$repo/target/fmu}"
master="${PATHFMU_MASTER:-}"
log=""
while [ $# -gt 0 ]; do
  case "$1" in
    --scenario) scenario="$2"; shift 2 ;;
    --duration) duration="$2"; shift 2 ;;
    --controller) controller="$2"; shift 2 ;;
    --fmu-dir) fmu_dir="$2"; shift 2 ;;
    --master) master="$2"; shift 2 ;;
    --log) log="$2"; shift 2 ;;
    -h|--help) sed -n '2,25p' "$0"; exit 0 ;;
    *) echo "valgrind_check.sh: unknown argument '$1' (--help for usage)" >&2; exit 2 ;;
  esac
done

if [ -z "$master" ]; then
  for cand in ${CARGO_TARGET_DIR:+"$CARGO_TARGET_DIR/debug/pathfmu-master" "$CARGO_TARGET_DIR/release/pathfmu-master"} \
              "$repo/target/debug/pathfmu-master" "$repo/target/release/pathfmu-master"; do
    if [ -x "$cand" ]; then master="$cand"; break; fi
  done
fi
if [ -z "$master" ] || [ ! -x "$master" ]; then
  echo "valgrind_check.sh: pathfmu-master not found; build it with 'cargo build -p master' or pass --master" >&2
  exit 2
fi
command -v valgrind >/dev/null || { echo "valgrind_check.sh: valgrind is not installed" >&2; exit 2; }
for f in PathController VehiclePlant; do
  [ -f "$fmu_dir/$f.fmu" ] || { echo "valgrind_check.sh: $fmu_dir/$f.fmu missing (cargo xtask fmu)" >&2; exit 2; }
done

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
run_scenario="$scenario"
if [ -n "$duration" ]; then
  # the same scenario, shortened: only its `duration = ...` line is replaced
  run_scenario="$work/$(basename "$scenario")"
  sed -E "s/^duration[[:space:]]*=[[:space:]]*[0-9.eE+-]+/duration = $duration/" "$scenario" > "$run_scenario"
  grep -Eq "^duration = $duration\b" "$run_scenario" || {
    echo "valgrind_check.sh: $scenario has no 'duration = ...' line to shorten" >&2; exit 2; }
fi
[ -n "$log" ] || log="$work/valgrind.log"

args=("$run_scenario" --fmu-dir "$fmu_dir" --out "$work/run.csv")
[ -z "$controller" ] || args+=(--controller "$controller")

echo "== valgrind memcheck: $master ${args[*]}"
set +e
valgrind --tool=memcheck --leak-check=full --show-leak-kinds=definite,indirect \
  --errors-for-leak-kinds=definite,indirect --error-exitcode=99 --track-origins=yes \
  --num-callers=40 --keep-debuginfo=yes --log-file="$log" "$master" "${args[@]}"
rc=$?
set -e
rows=$(($(wc -l < "$work/run.csv" 2>/dev/null || echo 1) - 1))
echo "== master exit status $rc; $rows trajectory rows written"
grep -E "ERROR SUMMARY|(definitely|indirectly|possibly) lost:|still reachable:|suppressed:|in use at exit:|All heap blocks were freed|Invalid (read|write|free)|uninitialised" "$log" \
  | sed -E 's/^==[0-9]+== //' || true
if [ "$rc" -ne 0 ]; then
  echo "== valgrind reported errors or the master failed (status $rc); full log:"
  cat "$log"
  exit 1
fi
echo "== valgrind: no errors"
