#!/usr/bin/env bash
# Gradient-domain compression at 4K, ours against pfstmo_fattal02 and Luminance HDR side by side
# in one run (time and peak memory). Builds in Release and writes docs/fattal-bench.md.
#   bash scripts/fattal_bench.sh [--quick]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build --target ocio-tonemap >/dev/null
python3 scripts/fattal_bench.py "$root/build/bin/ocio-tonemap" "$root/build/bench/fattal" docs/fattal-bench.md "$@"
