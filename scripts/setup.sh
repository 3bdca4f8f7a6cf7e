#!/usr/bin/env bash
# Installs what is missing (Debian bookworm packages; the PyPI OpenColorIO wheel in a venv
# when --venv is given), then configures and builds into build/. Safe to run again.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"

packages=(build-essential cmake ninja-build pkg-config
          libopencolorio-dev opencolorio-tools libopenimageio-dev openimageio-tools
          libopenexr-dev libimath-dev libgtest-dev nlohmann-json3-dev fonts-dejavu-core
          python3-dev pybind11-dev)
if [[ " $* " == *" --test "* ]]; then
  packages+=(pfstools pfstmo python3-venv blender libosmesa6-dev xvfb x11-apps imagemagick libxtst6
            octave octave-image octave-statistics
            openjdk-17-jdk-headless maven postgresql)   # the OpenCue farm test (Cuebot, its database)
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "== installing: ${missing[*]}"
  sudo=""
  [[ $(id -u) -ne 0 ]] && sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

if [[ " $* " == *" --venv "* ]]; then
  # OCIO 2.6 (PyPI wheel) to check that the config loads and gives the same pixels there
  if [[ ! -x build/venv/bin/ociocheck ]]; then
    echo "== creating build/venv with opencolorio 2.6.0"
    mkdir -p build
    python3 -m venv build/venv
    build/venv/bin/pip install -q --disable-pip-version-check opencolorio==2.6.0
  fi
  # What the Python module's build and test use (tests/py/python_module.sh: pip install
  # --no-build-isolation, so that a test run needs no download)
  if ! build/venv/bin/python -c "import scikit_build_core, pybind11, numpy" 2>/dev/null; then
    echo "== adding scikit-build-core, pybind11 and numpy to build/venv"
    build/venv/bin/pip install -q --disable-pip-version-check "scikit-build-core>=0.10" "pybind11>=2.10" numpy
  fi
fi

echo "== building into build/"
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)"
