#!/usr/bin/env bash
# libFuzzer over "read an image file and tone-map it" (seeded from the built-in scenes and
# ../shared/hdr when present) and over the option parser (seeded with real command lines).
# usage: scripts/fuzz.sh [SECONDS]   (default 60 in all: two thirds reading, one third options)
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
cmake --build build-fuzz -j"$(nproc)" --target fuzz_read_tonemap fuzz_args ocio-tonemap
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
read_seconds=$(( seconds * 2 / 3 )); args_seconds=$(( seconds - read_seconds ))
echo "== fuzzing the readers for ${read_seconds}s"
build-fuzz/bin/fuzz_read_tonemap -max_total_time="$read_seconds" -max_len=65536 -rss_limit_mb=4096 \
  -timeout=20 -print_final_stats=1 "$corpus" "$seeds"
# Option seeds: NUL-separated argv words after the command
args_seeds=build-fuzz/args-seeds args_corpus=build-fuzz/args-corpus
rm -rf "$args_seeds"; mkdir -p "$args_seeds" "$args_corpus"
i=0
for line in "in.exr -o out.png --key 0.3" "in.exr -o=x --white=auto --per-channel" "in.exr -o o.exr --max-memory 16G --depth half" \
            "--seed 4294967295 --night-noise 0.1 in.exr" "--gamma nan --delta -0 --ld-max 1e400 --force=1" "--keyy 1 --key"; do
  printf '%s' "$line" | tr ' ' '\0' > "$args_seeds/seed$((i++))"
done
echo "== fuzzing the option parser for ${args_seconds}s"
build-fuzz/bin/fuzz_args -max_total_time="$args_seconds" -max_len=4096 -rss_limit_mb=2048 -timeout=10 \
  -print_final_stats=1 "$args_corpus" "$args_seeds"
