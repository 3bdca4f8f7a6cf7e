#!/usr/bin/env bash
# The main job: install, build, then every operator on every built-in scene -> out/.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/setup.sh"
"$root/build/bin/ocio-tonemap" demo --out "$root/out"
