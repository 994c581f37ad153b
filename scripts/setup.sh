#!/usr/bin/env bash
# Installs what pathfmu's build and tests need on a fresh Debian machine:
#   apt: libclang-dev (bindgen for fmi-sys), libopenblas-serial-dev + libgfortran-12-dev (static
#        single-threaded BLAS/LAPACK linked into the controller FMU: no thread pool inside an
#        importer's process), libxml2-utils (xmllint), binutils (nm), valgrind (memcheck test);
#   .venv: the pinned Python tools of requirements.txt (fmpy, pytest, numpy, scipy, matplotlib, cvxpy).
# Idempotent: does nothing that is already done.
set -euo pipefail
cd "$(dirname "$0")/.."

need=()
for pkg in libclang-dev libopenblas-serial-dev libgfortran-12-dev libxml2-utils binutils valgrind; do
  dpkg -s "$pkg" >/dev/null 2>&1 || need+=("$pkg")
done
if [ ${#need[@]} -gt 0 ]; then
  echo "setup: installing ${need[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${need[@]}" >/dev/null
fi

stamp=.venv/.requirements.sha256
want=$(sha256sum requirements.txt | cut -d' ' -f1)
if [ ! -x .venv/bin/python ] || [ "$(cat "$stamp" 2>/dev/null)" != "$want" ]; then
  echo "setup: creating .venv with requirements.txt"
  python3 -m venv .venv
  .venv/bin/pip install -q --disable-pip-version-check -r requirements.txt
  echo "$want" > "$stamp"
fi
