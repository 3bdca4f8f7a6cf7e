#!/usr/bin/env bash
# The whole test suite again, built with AddressSanitizer and UndefinedBehaviorSanitizer.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DOCIO_TONEMAP_SANITIZE=ON >/dev/null
cmake --build build-asan -j"$(nproc)"
ln -sfn "$root/build/venv" build-asan/venv 2>/dev/null || true
# Leak checking is off: OCIO and OIIO keep process-lifetime caches that LeakSanitizer reports.
export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
cd build-asan
ctest --output-on-failure -j"$(nproc)" "$@"
