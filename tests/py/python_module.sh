#!/usr/bin/env bash
# pip-installs the Python module into build/venv (made by scripts/setup.sh --venv, with
# opencolorio 2.6.0, scikit-build-core, pybind11, numpy), then runs test_python_module.py.
# Exit 77 (ctest SKIP) without the venv. The module's CMake build stays in
# BUILD/python-build, so a second run rebuilds only what changed.
# usage: python_module.sh SOURCE_DIR BUILD_DIR CLI WORKDIR
set -euo pipefail
src=$1 build=$2 cli=$3 work=$4
venv="$build/venv"
if [[ ! -x "$venv/bin/python" ]]; then
  echo "SKIP: no venv at $venv (scripts/setup.sh --venv makes it)"
  exit 77
fi
py="$venv/bin/python"
if ! "$py" -c "import scikit_build_core, pybind11, numpy, PyOpenColorIO" 2>/dev/null; then
  "$py" -m pip install -q --disable-pip-version-check scikit-build-core pybind11 numpy
fi
export CMAKE_BUILD_PARALLEL_LEVEL=${CMAKE_BUILD_PARALLEL_LEVEL:-$(nproc)}
args=()
if command -v ccache >/dev/null; then args+=(-C "cmake.define.CMAKE_CXX_COMPILER_LAUNCHER=ccache"); fi
# The README's command, with a kept build folder and the venv's build tools
"$py" -m pip install -q --disable-pip-version-check --no-build-isolation --no-deps \
    -C build-dir="$build/python-build" "${args[@]}" "$src"
rm -rf "$work" && mkdir -p "$work"
cd "$work"   # not the source folder: import the installed package
exec "$py" "$src/tests/py/test_python_module.py" "$src" "$cli" "$work"
