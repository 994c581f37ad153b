"""The FMI 2.0 export layer's tests under valgrind memcheck (issue 14): every test binary of the
``fmi2`` crate — the seeded call-sequence fuzzer and the ABI tests — run by
``scripts/valgrind_abi.sh`` with no suppression file. ``PATHFMU_VALGRIND_FUZZ_SEQUENCES`` sets the
fuzzer's sequences (default 2000, what ``cargo test`` runs; docs/reliability.md section 7)."""

from __future__ import annotations

import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SEQUENCES = int(os.environ.get("PATHFMU_VALGRIND_FUZZ_SEQUENCES", "2000"))


def test_fmi2_tests_and_fuzzer_are_clean_under_valgrind() -> None:
    if shutil.which("valgrind") is None:
        pytest.fail("valgrind is not installed: scripts/setup.sh installs it (apt valgrind)")
    proc = subprocess.run(["bash", str(ROOT / "scripts" / "valgrind_abi.sh"), str(SEQUENCES)],
                          capture_output=True, text=True, timeout=1800, cwd=ROOT)
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0, out
    summary = re.search(r"valgrind_abi: (\d+) binaries, (\d+) failed, fuzzer sequences (\d+)", out)
    assert summary, out
    binaries, failed, sequences = (int(g) for g in summary.groups())
    assert failed == 0 and sequences == SEQUENCES, out
    # every test binary of fmi2/tests (one per file, plus the unit tests of the crate)
    assert binaries == len(list((ROOT / "fmi2" / "tests").glob("*.rs"))) + 1, out
    fuzz = re.search(r"fuzz_calls: (\d+) sequences .*?(\d+) calls kept every property", out)
    assert fuzz and int(fuzz.group(1)) == SEQUENCES and int(fuzz.group(2)) > 10 * SEQUENCES, out
