#!/bin/bash
# Builds Radiance's pcond and pfilt (the authors' code of Ward Larson, Rushmeier & Piatko 1997's
# histogram adjustment; parity.pcond's oracle) from a Radiance source tree, into OUT/bin. Only the
# 18 files of src/common the two programs link; no SCons or CMake. Radiance is under its own
# licence (BSD-style, Radiance licence 2.0): it is built beside the project, never into it.
#   scripts/build_pcond.sh RADIANCE_SRC OUT      (RADIANCE_SRC: a checkout of github.com/NREL/Radiance)
# then: OTM_PCOND_DIR=OUT/bin ctest -R parity.pcond   (or cmake -DOTM_PCOND_DIR=OUT/bin)
set -euo pipefail
src=${1:?usage: build_pcond.sh RADIANCE_SRC OUT}
out=${2:?usage: build_pcond.sh RADIANCE_SRC OUT}
[ -f "$src/src/px/pcond.c" ] || { echo "build_pcond.sh: $src/src/px/pcond.c not found; expected a Radiance checkout" >&2; exit 1; }
mkdir -p "$out/obj" "$out/bin"
flags=(-O2 -Dlinux -D_FILE_OFFSET_BITS=64 -DNOSTEREO -I"$src/src/common" -I"$src/src/px")
objs=()
for f in badarg color eputs fgetval fputword fropen fvect getlibpath header image lamps lookup resolu rexpr \
         spec_rgb timegm words wputs; do
  gcc -c "${flags[@]}" "$src/src/common/$f.c" -o "$out/obj/$f.o"
  objs+=("$out/obj/$f.o")
done
ar rcs "$out/obj/librtrad.a" "${objs[@]}"
px=$src/src/px
gcc "${flags[@]}" -o "$out/bin/pcond" "$px/pcond.c" "$px/pcond2.c" "$px/pcond3.c" "$px/pcond4.c" "$px/warp3d.c" \
    "$out/obj/librtrad.a" -lm
gcc "${flags[@]}" -o "$out/bin/pfilt" "$px/pfilt.c" "$px/pf2.c" "$px/pf3.c" "$out/obj/librtrad.a" -lm 2>/dev/null
echo "built $out/bin/pcond and $out/bin/pfilt"
