#!/usr/bin/env bash
# Local adaptation on a 4K frame: the extra time of --local over the global operator, ours and
# pfstmo_reinhard02 --scales --phi 8 side by side in one run, and the Gaussians' accuracy against
# a direct convolution. Builds in Release and writes docs/local-bench.md (docs/local.md cites it).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build --target ocio-tonemap-bench >/dev/null
build/bin/ocio-tonemap-bench local --work build/bench --out docs/local-bench.md "$@"
