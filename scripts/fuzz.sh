#!/usr/bin/env bash
# libFuzzer over "read an image file and tone-map it", seeded from the built-in scenes and
# ../shared/hdr when present. usage: scripts/fuzz.sh [SECONDS]   (default 60)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
seconds="${1:-60}"
if ! command -v clang++ >/dev/null; then
  sudo=""; [[ $(id -u) -ne 0 ]] && sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends clang libclang-rt-14-dev
fi
CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DOCIO_TONEMAP_FUZZ=ON >/dev/null
cmake --build build-fuzz -j"$(nproc)" --target fuzz_read_tonemap ocio-tonemap
# Seeds: the first byte picks the extension (0 = .exr, 1 = .hdr); files up to 64 KiB
seeds=build-fuzz/seeds
rm -rf "$seeds"; mkdir -p "$seeds" build-fuzz/scenes
build/bin/ocio-tonemap scenes -o build-fuzz/scenes --size 24x16 >/dev/null
for f in build-fuzz/scenes/*.exr; do (printf '\x00'; cat "$f") > "$seeds/$(basename "$f")"; done
if [[ -d ../shared/hdr ]]; then
  find ../shared/hdr -name '*.exr' -size -64k | while read -r f; do (printf '\x00'; cat "$f") > "$seeds/shared_$(basename "$f")"; done
fi
corpus=build-fuzz/corpus
mkdir -p "$corpus"
export ASAN_OPTIONS=detect_leaks=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
echo "== fuzzing for ${seconds}s"
build-fuzz/tests/../bin/fuzz_read_tonemap -max_total_time="$seconds" -max_len=65536 -rss_limit_mb=4096 \
  -timeout=20 -print_final_stats=1 "$corpus" "$seeds"
