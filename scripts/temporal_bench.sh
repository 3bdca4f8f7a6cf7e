#!/usr/bin/env bash
# Temporal adaptation, measured (docs/shots.md): flicker, ramp lag and cut settling of per-frame,
# causal and centered adaptation against pfstmo_reinhard02 --temporal-coherent, on a generated
# shot (scripts/temporal_shot.py: 150 frames, 256x144, 24 fps; a blinking, moving light; a
# two-stop ramp; a four-stop cut). Optionally (--throughput N) the time of
# `apply SEQ --temporal centered|causal` on N 1920x1080 half-float EXR frames against
# `oiiotool` copying the same frames, side by side, all cores.
#
# usage: scripts/temporal_bench.sh [BUILD_DIR] [--throughput N]
#   needs: BUILD_DIR/bin/ocio-tonemap, BUILD_DIR/venv (numpy; scripts/setup.sh --venv),
#          pfstools (pfsin, pfstmo_reinhard02, pfsout), oiiotool for --throughput
set -euo pipefail
build=${1:-build}
[[ ${1:-} == --* ]] && build=build
throughput=0
for ((i = 1; i <= $#; i++)); do
  if [[ ${!i} == --throughput ]]; then j=$((i + 1)); throughput=${!j}; fi
done
here=$(cd "$(dirname "$0")" && pwd)
cli=$(cd "$build" && pwd)/bin/ocio-tonemap
py=$(cd "$build" && pwd)/venv/bin/python
work=$(cd "$build" && pwd)/temporal-bench
rm -rf "$work" && mkdir -p "$work"
cd "$work"

echo "== the shot: $work/shot.####.pfm" >&2
"$py" "$here/temporal_shot.py" make .

echo "== ocio-tonemap: analyze once, plan per mode (Reinhard key 0.18, defaults)" >&2
"$cli" -q analyze shot.####.pfm --stats-dir stats
stops() {  # PLAN KEY: one value per frame
  "$py" -c 'import json,sys; [print(repr(f[sys.argv[2]]["scale_stops"])) for f in json.load(open(sys.argv[1]))["frames"]]' "$1" "$2"
}
for mode in none causal centered; do
  "$cli" -q plan stats -o "plan-$mode.json" --temporal "$mode"
  stops "plan-$mode.json" planned > "$mode.txt"
done
stops plan-none.json target > target.txt

echo "== the rendered frames carry the planned exposure (centered, from the output's grey patch)" >&2
"$cli" -q apply shot.####.pfm --temporal centered --display linear -o out.####.exr
mkdir -p pfm && pfsin out.%04d.exr --frames 1:150 2> /dev/null | pfsout pfm/out.%04d.pfm  # (pfsinexr warns of our attributes)
"$py" "$here/temporal_shot.py" patch shot.csv pfm/out.%04d.pfm 0 > centered-rendered.txt
"$py" - <<'EOF'
import numpy as np
a, b = np.loadtxt("centered.txt"), np.loadtxt("centered-rendered.txt")
print("rendered vs planned exposure (centered): max |difference| %.2g stops" % np.max(np.abs(a - b)))
EOF

echo "== pfstools: pfstmo_reinhard02 per frame and --temporal-coherent (key 0.18)" >&2
mkdir -p pfs pfs-tc
pfsin shot.%04d.pfm --frames 1:150 | pfstmo_reinhard02 --key 0.18 | pfsout pfs/out.%04d.pfm
pfsin shot.%04d.pfm --frames 1:150 | pfstmo_reinhard02 --key 0.18 --temporal-coherent | pfsout pfs-tc/out.%04d.pfm
"$py" "$here/temporal_shot.py" patch shot.csv pfs/out.%04d.pfm 0 > pfs.txt
"$py" "$here/temporal_shot.py" patch shot.csv pfs-tc/out.%04d.pfm 0 > pfs-tc.txt

echo
"$py" "$here/temporal_shot.py" figures "per frame (--temporal none)=none.txt" "causal=causal.txt" \
  "centered=centered.txt" "pfstmo_reinhard02 per frame=pfs.txt" "pfstmo_reinhard02 --temporal-coherent=pfs-tc.txt"
"$py" - <<'EOF'
import numpy as np
t = np.loadtxt("target.txt")
d = np.abs(np.diff(t))
cut = 120  # index of frame 121 in the differences (frame 121 - frame 120)
print()
print("largest frame-to-frame jump of the exposure target without a cut: %.2f stops; at the cut: %.2f stops"
      % (np.max(np.delete(d, cut - 1)), d[cut - 1]))
EOF

if ((throughput > 0)); then
  echo "== throughput: $throughput frames of 1920x1080 half EXR" >&2
  mkdir -p hd
  for ((f = 1; f <= throughput; f++)); do
    src=$(printf 'shot.%04d.pfm' $(( (f - 1) % 150 + 1 )))
    oiiotool "$src" --resize 1920x1080 -d half -o "$(printf 'hd/shot.%04d.exr' "$f")"
  done
  # wall and CPU (user + sys) seconds of a command
  t() { /usr/bin/time -f "%e %U %S" -o "$work/time.txt" "$@" > /dev/null; awk '{ printf "%.2f %.2f\n", $1, $2 + $3 }' "$work/time.txt"; }
  read -r copy_w copy_c < <(t oiiotool --frames "1-$throughput" hd/shot.#.exr -o hd/copy.#.exr)
  read -r cen_w cen_c < <(t "$cli" -q apply hd/shot.####.exr --temporal centered -o hd/centered.####.exr)
  read -r cau_w cau_c < <(t "$cli" -q apply hd/shot.####.exr --temporal causal -o hd/causal.####.exr)
  read -r copy2_w copy2_c < <(t oiiotool --frames "1-$throughput" hd/shot.#.exr -o hd/copy.#.exr)
  # the better oiiotool run of the two (the machine may be shared)
  if (( $(echo "$copy2_w < $copy_w" | bc) )); then copy_w=$copy2_w copy_c=$copy2_c; fi
  r() { printf "%.2f" "$(echo "scale=4; $1 / $2" | bc)"; }
  printf '\n| %d frames 1920x1080 half EXR, %d cores | wall s | vs oiiotool | CPU s | vs oiiotool |\n|---|---|---|---|---|\n' \
    "$throughput" "$(nproc)"
  printf '| oiiotool copy (best of 2) | %s | 1.00 | %s | 1.00 |\n' "$copy_w" "$copy_c"
  printf '| apply --temporal causal (one pass) | %s | %s | %s | %s |\n' "$cau_w" "$(r "$cau_w" "$copy_w")" "$cau_c" "$(r "$cau_c" "$copy_c")"
  printf '| apply --temporal centered (two passes) | %s | %s | %s | %s |\n' "$cen_w" "$(r "$cen_w" "$copy_w")" "$cen_c" "$(r "$cen_c" "$copy_c")"
fi
