#!/usr/bin/env bash
# The installed package, as a host developer meets it:
#   1. cmake --install BUILD into a temporary prefix, then move the prefix (relocatable);
#   2. only the public headers are installed, and they include nothing of ours but themselves;
#   3. this folder's CMake project (find_package(ocio_tonemap 0.2 REQUIRED), nothing else
#      named) builds against the moved prefix, and the same example.cpp builds with pkg-config;
#   4. README's "Use it from C++" blocks are this folder's CMakeLists.txt and example.cpp;
#   5. the example's pixels equal the installed CLI's (apply --engine ocio --display linear, the
#      config found by the CLI beside itself, no --config, no $OCIO) within 1e-5, for
#      four looks (four operators, one with a per-image curve) on a synthetic HDR image and a real photograph;
#   6. a look that is not ours fails with one line;
#   7. configuring the consumer prints only CMake's own lines (no warning of a dependency);
#   8. a consumer that also calls find_package(OpenImageIO) itself, before or after ours, and
#      links it configures quietly and builds (Debian's OpenImageIO targets name a missing
#      /usr/include/opencv4, which our package takes out).
# usage: run.sh SOURCE_DIR BUILD_DIR WORKDIR
set -euo pipefail
src=$1 build=$2 work=$3
here="$src/tests/consumer"
rm -rf "$work" && mkdir -p "$work"
cmake --install "$build" --prefix "$work/stage" >/dev/null
mv "$work/stage" "$work/prefix"
prefix="$work/prefix"

echo "== installed headers"
headers=$(cd "$prefix/include" && find . -type f | sort | tr '\n' ' ')
[[ "$headers" == "./ocio_tonemap/ocio_tonemap.h ./ocio_tonemap/version.h " ]] || { echo "FAIL: installed headers: $headers"; exit 1; }
if grep -h '#include "' "$prefix"/include/ocio_tonemap/*.h | grep -v '"ocio_tonemap/version.h"'; then
  echo "FAIL: an installed header includes a path of ours that is not installed"; exit 1
fi
[[ -f "$prefix/share/ocio-tonemap/ocio/config.ocio" ]] || { echo "FAIL: no share/ocio-tonemap/ocio/config.ocio"; exit 1; }

echo "== README blocks = tests/consumer"
python3 - "$src/README.md" "$here" <<'PY'
import re, sys
readme, here = sys.argv[1:3]
text = open(readme).read()
sec = text.split("## Use it from C++", 1)[1].split("\n## ", 1)[0]
blocks = dict((lang, body) for lang, body in re.findall(r"```(\w+)\n(.*?)```", sec, re.S)[::-1])
for lang, name in (("cmake", "CMakeLists.txt"), ("cpp", "example.cpp")):
    if blocks.get(lang) != open(f"{here}/{name}").read():
        sys.exit(f"FAIL: README's {lang} block under 'Use it from C++' differs from tests/consumer/{name}")
PY

echo "== consumer: find_package against the moved prefix"
gen=(); command -v ninja >/dev/null && gen=(-G Ninja)
launcher=(); command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S "$here" -B "$work/consumer" "${gen[@]}" "${launcher[@]}" -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_PREFIX_PATH="$prefix" > "$work/configure.log" 2>&1 || { cat "$work/configure.log"; exit 1; }
# No noise: CMake's own status lines only (Debian's Imath files report missing Python targets)
if grep -vE '^-- (The CXX compiler|Detecting|Check for working|Performing Test|Found Threads|Configuring done|Generating done|Build files)' \
     "$work/configure.log" | grep -q .; then
  echo "FAIL: find_package(ocio_tonemap) printed more than CMake's own lines:"; cat "$work/configure.log"; exit 1
fi
cmake --build "$work/consumer" >/dev/null
example="$work/consumer/example"

echo "== consumer: pkg-config"
pc=(env PKG_CONFIG_PATH="$prefix/lib/pkgconfig" pkg-config)
"${pc[@]}" --exists 'ocio_tonemap >= 0.2'
static=(); [[ -f "$prefix/lib/libocio_tonemap.a" ]] && static=(--static)
# shellcheck disable=SC2046
${CXX:-c++} -std=c++17 -O1 $("${pc[@]}" --cflags ocio_tonemap) "$here/example.cpp" -o "$work/example_pc" \
    $("${pc[@]}" "${static[@]}" --libs ocio_tonemap)
if [[ -f "$prefix/lib/libocio_tonemap.so" ]]; then
  export LD_LIBRARY_PATH="$prefix/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
fi

echo "== pixels: example against the installed CLI"
inputs=("$work/synthetic.pfm")
python3 "$here/pfm.py" synthetic "$work/synthetic.pfm"
real="$src/../shared/hdr/openexr-images/ScanLines/MtTamWest.exr"
if [[ -f "$real" ]] && command -v oiiotool >/dev/null; then
  # a 320 x 240 crop (sky, hills and shadows), as PFM for the example
  oiiotool "$real" --ch R,G,B --cut 320x240+600+200 -d float -o "$work/real.exr"
  python3 "$here/pfm.py" convert "$work/real.exr" "$work/real.pfm"
  inputs+=("$work/real.pfm")
else
  echo "(no ../shared/hdr or oiiotool: the real photograph is skipped)"
fi
cfg="$prefix/share/ocio-tonemap/ocio/config.ocio"
# A studio's rename in the installed copy only: the CLI then finds "Studio normalize" only if it
# reads the config beside itself (not the source tree's), and the library recognises the
# renamed look by its tag
sed -i -e 's/^    name: Normalize$/    name: Studio normalize/' -e 's/looks: Normalize}/looks: Studio normalize}/' "$cfg"
grep -q "name: Studio normalize" "$cfg"
for in in "${inputs[@]}"; do
  for look in "Photographic key 0.18" "Ward 1994" "Studio normalize" "Histogram adjustment"; do
    b=$(basename "$in" .pfm)_${look// /_}
    "$example" "$cfg" "$look" "$in" "$work/$b.example.pfm"
    "$work/example_pc" "$cfg" "$look" "$in" "$work/$b.pc.pfm" >/dev/null
    # (this OpenImageIO writes no PFM: the CLI writes float EXR)
    env -u OCIO "$prefix/bin/ocio-tonemap" apply "$in" -o "$work/$b.cli.exr" --engine ocio --look "$look" \
        --display linear --gamut none --depth float 2>/dev/null
    python3 "$here/pfm.py" compare "$work/$b.example.pfm" "$work/$b.cli.exr" 1e-5
    python3 "$here/pfm.py" compare "$work/$b.pc.pfm" "$work/$b.example.pfm" 0
  done
done

echo "== a look that is not ours"
if out=$("$example" "$cfg" "Not a look" "$work/synthetic.pfm" "$work/x.pfm" 2>&1); then
  echo "FAIL: an unknown look was accepted"; exit 1
fi
[[ $(printf '%s\n' "$out" | wc -l) -eq 1 && "$out" == *"Not a look"* ]] || { echo "FAIL: error not one line naming the look: $out"; exit 1; }
echo "$out"

echo "== a consumer's own find_package(OpenImageIO), before and after ours"
for order in after before; do
  own="$work/own_oiio_$order"
  mkdir -p "$own"
  cp "$here/example.cpp" "$own/"
  ours='find_package(ocio_tonemap 0.2 REQUIRED)' theirs='find_package(OpenImageIO CONFIG REQUIRED)'
  if [[ $order == after ]]; then first=$ours second=$theirs; else first=$theirs second=$ours; fi
  printf '%s\n' 'cmake_minimum_required(VERSION 3.16)' 'project(own_oiio LANGUAGES CXX)' "$first" "$second" \
    'add_executable(example example.cpp)' 'target_compile_features(example PRIVATE cxx_std_17)' \
    'target_link_libraries(example PRIVATE ocio_tonemap::ocio_tonemap OpenImageIO::OpenImageIO)' > "$own/CMakeLists.txt"
  cmake -S "$own" -B "$own/build" "${gen[@]}" "${launcher[@]}" -DCMAKE_BUILD_TYPE=Release \
        -DCMAKE_PREFIX_PATH="$prefix" > "$own/configure.log" 2>&1 || { cat "$own/configure.log"; echo "FAIL: own OpenImageIO $order ours"; exit 1; }
  if grep -iE 'warning|error|opencv' "$own/configure.log"; then
    echo "FAIL: configuring with the consumer's own OpenImageIO ($order ours) printed the above"; exit 1
  fi
  cmake --build "$own/build" >/dev/null || { echo "FAIL: the consumer with its own OpenImageIO ($order ours) does not build"; exit 1; }
  "$own/build/example" "$cfg" "Photographic key 0.18" "$work/synthetic.pfm" "$own/out.pfm"
  python3 "$here/pfm.py" compare "$own/out.pfm" "$work/synthetic_Photographic_key_0.18.example.pfm" 0
done
echo "PASS"
