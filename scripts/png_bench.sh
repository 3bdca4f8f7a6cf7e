#!/usr/bin/env bash
# 8-bit PNG output at 4K: zlib level against time and size, and Luminance HDR on the same job,
# side by side; builds in Release and writes docs/png-bench.md.
#   bash scripts/png_bench.sh [--quick]   (about 1 minute)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build --target ocio-tonemap >/dev/null
shared=""
[[ -d ../shared/hdr/openexr-images ]] && shared="$(cd ../shared/hdr/openexr-images && pwd)"
python3 scripts/png_bench.py "$root/build/bin/ocio-tonemap" "$shared" "$root/build/bench/png" docs/png-bench.md "$@"
