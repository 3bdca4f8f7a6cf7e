#!/usr/bin/env bash
# Writes the OCIO 2.5+ merge kit into OUT (scripts/ociom.py): NAME.ociom, its input config and
# ocio-tonemap/, for `ociomergeconfigs NAME.ociom --out config.ocio` in OUT.
# usage: scripts/ociom.sh OUT     (OTM_BUILD: the build folder [build], OTM_VENV [build/venv])
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${OTM_BUILD:-$root/build}"
venv="${OTM_VENV:-$build/venv}"
[[ $# -eq 1 ]] || { echo "usage: scripts/ociom.sh OUT" >&2; exit 2; }
[[ -x "$build/bin/ocio-tonemap" ]] || { echo "ociom.sh: $build/bin/ocio-tonemap: not built" >&2; exit 1; }
[[ -x "$venv/bin/python" ]] || { echo "ociom.sh: $venv: no venv with the OpenColorIO wheel (scripts/setup.sh --venv)" >&2; exit 1; }
export OCIO_LOGGING_LEVEL="${OCIO_LOGGING_LEVEL:-none}"  # the ACES configs' inactive-display warnings
tmp="$(mktemp -d "${TMPDIR:-/tmp}/otm-ociom.XXXXXX")"
trap 'rm -rf "$tmp"' EXIT
"$venv/bin/python" -c "import PyOpenColorIO as O; print(O.Config.CreateFromFile('ocio://studio-config-v1.0.0_aces-v1.3_ocio-v2.1').serialize())" > "$tmp/studio21.ocio"
"$build/bin/ocio-tonemap" -q make-config "$tmp/merged" --base "$tmp/studio21.ocio" >/dev/null
"$venv/bin/python" "$root/scripts/ociom.py" "$tmp/merged" "$1"
