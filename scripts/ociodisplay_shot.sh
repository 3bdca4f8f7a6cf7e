#!/usr/bin/env bash
# Opens IN with Debian's ociodisplay (OCIO 2.1) under Xvfb, with our config and VIEW as the
# default view (OCIO_ACTIVE_VIEWS), and writes a screenshot of the screen to OUT.png.
# With STEPS (an integer), first presses Ctrl+Up (or Ctrl+Down when negative) |STEPS| times:
# ociodisplay's exposure control, +1/4 stop per press in scene-linear (tests/py/x11_keys.py).
# usage: scripts/ociodisplay_shot.sh IN.exr OUT.png "Photographic key 0.18" [STEPS]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
in="$1" out="$2" view="$3" steps="${4:-0}"
for tool in Xvfb ociodisplay xwd /usr/bin/convert; do
  command -v "$tool" >/dev/null || { echo "missing $tool (apt-get install xvfb x11-apps imagemagick opencolorio-tools)"; exit 77; }
done
if [[ "$steps" != 0 ]] && ! python3 -c "import ctypes.util, sys; sys.exit(not ctypes.util.find_library('Xtst'))"; then
  echo "missing libXtst (apt-get install libxtst6): cannot press ociodisplay's exposure keys"; exit 77
fi
# A free display number
n=90
while [[ -e /tmp/.X$n-lock ]]; do n=$((n + 1)); done
Xvfb ":$n" -screen 0 800x600x24 -nolisten tcp >/dev/null 2>&1 &
xpid=$!
trap 'kill $xpid $vpid 2>/dev/null || true' EXIT
vpid=""
for _ in $(seq 50); do DISPLAY=":$n" xwd -root -silent >/dev/null 2>&1 && break; sleep 0.1; done
DISPLAY=":$n" OCIO="$root/ocio/config.ocio" OCIO_ACTIVE_DISPLAYS=sRGB OCIO_ACTIVE_VIEWS="$view" \
  ociodisplay "$in" >/dev/null 2>&1 &
vpid=$!
tmp="$(mktemp -d)"
# Wait until the window shows something, then take the shot
for _ in $(seq 100); do
  sleep 0.2
  DISPLAY=":$n" xwd -root -silent > "$tmp/shot.xwd" 2>/dev/null || continue
  /usr/bin/convert "$tmp/shot.xwd" "$tmp/shot.png"
  if [[ "$(/usr/bin/convert "$tmp/shot.png" -format '%[fx:mean]' info:)" != 0 ]]; then
    sleep 1  # let the first frame settle
    if [[ "$steps" != 0 ]]; then
      key=Up; [[ "$steps" -lt 0 ]] && key=Down
      DISPLAY=":$n" python3 "$root/tests/py/x11_keys.py" 100 100 "${steps#-}" "$key" Control_L
      sleep 2  # each press rebuilds the shader; let the last frame draw
    fi
    DISPLAY=":$n" xwd -root -silent > "$tmp/shot.xwd"
    /usr/bin/convert "$tmp/shot.xwd" "$out"
    rm -rf "$tmp"
    exit 0
  fi
done
echo "ociodisplay showed nothing within 20 s"
exit 1
