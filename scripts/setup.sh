#!/usr/bin/env bash
# Installs what pathfmu's build and tests need on a fresh Debian machine:
#   apt: libclang-dev (bindgen for fmi-sys), libblas-dev + liblapack-dev + libgfortran-12-dev
#        (the static reference BLAS/LAPACK linked into the controller FMU: small, no thread pool
#        inside an importer's process), libopenblas-serial-dev (the alternative provider,
#        PATHFMU_BLAS=openblas), libxml2-utils (xmllint), binutils (nm), valgrind (memcheck test);
#   .venv: the pinned Python tools of requirements.txt (fmpy, pytest, numpy, scipy, matplotlib, cvxpy,
#          setuptools), then the pathfmu package itself (python/pathfmu, pyproject.toml) installed
#          editable (`pip install -e .`, offline: no index, the build backend from requirements.txt),
#          which puts the `pathfmu` command into .venv/bin.
# Idempotent: does nothing that is already done.
set -euo pipefail
cd "$(dirname "$0")/.."

need=()
for pkg in libclang-dev libblas-dev liblapack-dev libopenblas-serial-dev libgfortran-12-dev libxml2-utils binutils valgrind; do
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

# The pathfmu package, editable: .venv imports python/pathfmu of this checkout. Reinstalled when
# pyproject.toml or requirements.txt change or when .venv's pathfmu is not this checkout's.
here="$(pwd -P)"
pkg_stamp=.venv/.pathfmu.sha256
pkg_want=$(cat pyproject.toml requirements.txt | sha256sum | cut -d' ' -f1)
pkg_here() {
  .venv/bin/python -c 'import pathlib, sys, pathfmu; sys.exit(pathlib.Path(pathfmu.__file__).resolve().parent != pathlib.Path(sys.argv[1]) / "python" / "pathfmu")' "$here" 2>/dev/null
}
if [ ! -x .venv/bin/pathfmu ] || [ "$(cat "$pkg_stamp" 2>/dev/null)" != "$pkg_want" ] || ! pkg_here; then
  if [ -L .venv ] && ! pkg_here; then
    # a venv shared by several checkouts imports one checkout's python/pathfmu: never repoint it
    echo "setup: .venv is a link to $(readlink -f .venv), a venv outside this checkout; the pathfmu" >&2
    echo "setup: package is installed editable per checkout, so this one needs its own .venv:" >&2
    echo "setup: rm .venv && bash scripts/setup.sh" >&2
    exit 1
  fi
  echo "setup: installing the pathfmu package into .venv (editable, offline)"
  .venv/bin/pip install -q --disable-pip-version-check --no-build-isolation --no-index -e .
  echo "$pkg_want" > "$pkg_stamp"
fi
