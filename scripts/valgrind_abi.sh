#!/usr/bin/env bash
# valgrind memcheck of the FMI 2.0 export layer's tests (issue 14): every test binary of the
# `fmi2` crate — the seeded call-sequence fuzzer (fuzz_calls) and the ABI tests (values,
# instantiate, resources, lifecycle, FMU states incl. forged bytes, stepping, step limits,
# logging, soak, library memory, …) — under
#   valgrind --leak-check=full --errors-for-leak-kinds=definite,indirect --error-exitcode=99
# (no suppression file), one binary after the other, and prints a table: binary, tests passed,
# exit status, seconds. Exit status 0 when every binary passes with no valgrind error (no
# invalid read/write, no use of uninitialised values, no invalid free, nothing definitely or
# indirectly lost); 1 otherwise (the failing binary's valgrind log is printed).
#
# usage: scripts/valgrind_abi.sh [SEQUENCES]
#   SEQUENCES  call sequences of the fuzzer (default 2000, as in `cargo test`; sets
#              PATHFMU_FUZZ_SEQUENCES)
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
cd "$repo"
sequences="${1:-2000}"
command -v valgrind >/dev/null || { echo "valgrind_abi: valgrind not installed (apt valgrind; scripts/setup.sh)"; exit 1; }

bins="$(cargo test -q -p fmi2 --no-run --message-format=json 2>/dev/null | python3 -c '
import json, sys
for line in sys.stdin:
    try:
        m = json.loads(line)
    except ValueError:
        continue
    if m.get("reason") == "compiler-artifact" and m.get("executable") and m["profile"]["test"]:
        print(m["target"]["name"], m["executable"])
')"
[ -n "$bins" ] || { echo "valgrind_abi: no test binaries built (cargo test -p fmi2 --no-run)"; exit 1; }

log_dir="$(mktemp -d)"
trap 'rm -rf "$log_dir"' EXIT
failed=0
total=0
printf '%-18s %8s %6s %8s\n' binary passed status seconds
while read -r name exe; do
  start=$(date +%s.%N)
  set +e
  args=()
  if [ "$name" = fuzz_calls ]; then
    args=(--nocapture)  # its coverage line
  fi
  PATHFMU_FUZZ_SEQUENCES="$sequences" valgrind -q --leak-check=full \
    --errors-for-leak-kinds=definite,indirect --error-exitcode=99 \
    "$exe" "${args[@]}" >"$log_dir/$name.log" 2>&1
  rc=$?
  set -e
  end=$(date +%s.%N)
  passed=$( (grep -o 'test result: ok\. [0-9]* passed' "$log_dir/$name.log" || true) | awk '{s += $4} END {print s + 0}')
  if [ "$name" = library_memory ] && grep -q '^library_memory: ok' "$log_dir/$name.log"; then
    passed="(main)"  # its own main(), no test harness
  fi
  printf '%-18s %8s %6s %8.1f\n' "$name" "$passed" "$rc" "$(echo "$end - $start" | bc)"
  total=$((total + 1))
  if [ "$rc" -ne 0 ]; then
    failed=$((failed + 1))
    echo "---- $name: exit status $rc (99 = valgrind errors); its log:"
    cat "$log_dir/$name.log"
  fi
done <<< "$bins"
# the coverage line, wherever the harness's own "test … ok" output put it on its line
grep -ho 'fuzz_calls: [0-9][0-9]* sequences .*' "$log_dir"/fuzz_calls.log 2>/dev/null || true
echo "valgrind_abi: $total binaries, $failed failed, fuzzer sequences $sequences"
[ "$failed" -eq 0 ]
