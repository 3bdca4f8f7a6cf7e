#!/usr/bin/env bash
# Quality against speed: TMQI of every operator of ours and of pfstmo's on the real images, with
# the time each takes at 4K; writes docs/quality.md and docs/quality.png (scripts/quality.py).
# usage: scripts/quality.sh [--quick]    (about 5 minutes on 2 cores; --quick: one image, one run)
# Needs ../shared/hdr (the real images); pfstools' operators where installed (setup.sh --test).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
if [[ ! -d ../shared/hdr/openexr-images ]]; then
  echo "quality.sh: ../shared/hdr/openexr-images is absent: nothing to score" >&2
  exit 1
fi
bash scripts/setup.sh --test
if [[ ! -x build/plot-venv/bin/python ]]; then
  python3 -m venv build/plot-venv
  build/plot-venv/bin/pip install -q --disable-pip-version-check matplotlib
fi
build/plot-venv/bin/python scripts/quality.py "$root/build/bin/ocio-tonemap" "$(cd ../shared/hdr/openexr-images && pwd)" \
  build/quality docs/quality.md docs/quality.png "$@"
echo "wrote docs/quality.md, docs/quality.png"
