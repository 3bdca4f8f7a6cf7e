#!/usr/bin/env bash
# Builds the release artefacts into dist/ (or the folder given), each named by the config's own
# name (plugin/src/naming.cpp: project and OCIO versions):
#   ocio-tonemap-config-vX_ocio-vY/           the folder config (make-config), OCIO 2.1+
#   ocio-tonemap-config-vX_ocio-vY.ocioz      the same as an OCIO config archive, OCIO 2.2+
#   <ACES config>_ocio-tonemap-vX/            our looks merged into the ACES 1.3 studio and CG
#                                             configs v1.0.0 (their OCIO 2.1 forms), OCIO 2.1+
#   <ACES config>_ocio-tonemap-vX.ocioz       the same archived, OCIO 2.2+
#   ocio-tonemap-config-vX_ocio-vY_ociom/     the merge kit for `ociomergeconfigs`, OCIO 2.5+
#                                             (scripts/ociom.sh)
#   <newest ACES config>_ocio-tonemap-vX/     the kit merged into ocio://studio-config-latest and
#                                             ocio://cg-config-latest, OCIO 2.6 (their profile)
#   <newest ACES config>_ocio-tonemap-vX.ocioz
#   *.tar.gz                                  each folder, reproducible (sorted, mtime 0)
#   SHA256SUMS                                of every file above (sha256sum -c SHA256SUMS)
# Needs build/bin/ocio-tonemap (scripts/setup.sh) and build/venv with the PyPI OpenColorIO wheel
# (scripts/setup.sh --venv): OCIO 2.1 has no archive writer, so the archives come from the
# wheel (scripts/archive.py), and the ACES base configs from the wheel's built-in registry.
#
# usage: scripts/release.sh [OUT]     (OTM_BUILD: the build folder [build], OTM_VENV [build/venv])
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${OTM_BUILD:-$root/build}"
venv="${OTM_VENV:-$build/venv}"
out="${1:-$root/dist}"
cli="$build/bin/ocio-tonemap"
py="$venv/bin/python"

die() { echo "release.sh: $*" >&2; exit 1; }
[[ -x "$cli" ]] || die "$cli: not built; run scripts/setup.sh"
[[ -x "$py" ]] || die "$venv: no venv with the OpenColorIO wheel; run scripts/setup.sh --venv"
# Replace only a previous release (or an empty folder), never anything else
if [[ -e "$out" ]]; then
  [[ -f "$out/SHA256SUMS" || -z "$(ls -A "$out")" ]] || die "$out: exists and is not a release folder (no SHA256SUMS); give another OUT"
fi

# The ACES configs' own inactive-display warnings, printed at every load, are not ours to fix
export OCIO_LOGGING_LEVEL="${OCIO_LOGGING_LEVEL:-none}"

stage="$(mktemp -d "${TMPDIR:-/tmp}/otm-release.XXXXXX")"
trap 'rm -rf "$stage"' EXIT
mkdir "$stage/dist" "$stage/bases"
dist="$stage/dist"

config_name() { sed -n 's/^name: //p' "$1/config.ocio"; }

# Moves the config folder $1 to dist/<its name> and archives it there; prints the name
place() {
  local name
  name="$(config_name "$1")"
  [[ -n "$name" ]] || die "$1/config.ocio has no name"
  mv "$1" "$dist/$name"
  "$py" "$root/scripts/archive.py" "$dist/$name/config.ocio" "$dist/$name.ocioz" || die "cannot archive $name"
  echo "$name"
}

"$cli" -q make-config "$stage/ours" >/dev/null
names=("$(place "$stage/ours")")

for base in studio-config-v1.0.0_aces-v1.3_ocio-v2.1 cg-config-v1.0.0_aces-v1.3_ocio-v2.1; do
  "$py" -c "import PyOpenColorIO as O; print(O.Config.CreateFromFile('ocio://$base').serialize())" \
    > "$stage/bases/$base.ocio"
  "$cli" -q make-config "$stage/merged" --base "$stage/bases/$base.ocio" >/dev/null
  names+=("$(place "$stage/merged")")
done

# The OCIO 2.5+ merge kit (scripts/ociom.sh), and with it the newest built-in ACES configs
OTM_BUILD="$build" OTM_VENV="$venv" "$root/scripts/ociom.sh" "$stage/ociom" >/dev/null
kit="$(basename "${names[0]}")_ociom"
cp -r "$stage/ociom" "$dist/$kit"
names+=("$kit")
version="${names[0]#ocio-tonemap-config-v}"
version="${version%%_*}"
for base in studio-config-latest cg-config-latest; do
  d="$stage/newest"
  rm -rf "$d"
  cp -r "$stage/ociom" "$d"
  kitfile="$(cd "$d" && ls -- *.ociom)"
  sed -i "s|base: ocio://studio-config-latest|base: ocio://$base|" "$d/$kitfile"
  (cd "$d" && "$venv/bin/ociomergeconfigs" "$kitfile" --out config.ocio --validate >/dev/null 2>&1) \
    || die "ociomergeconfigs failed on ocio://$base"
  rm "$d/$kitfile" "$d"/*_merge-input.ocio
  # The kit names its merge for studio-config-latest; for this base, the base's name and our suffix
  # (as make-config --base names it)
  "$py" - "$d/config.ocio" "$version" "ocio://$base" <<'PY'
import sys, PyOpenColorIO as O
c = O.Config.CreateFromFile(sys.argv[1])
c.setName(O.Config.CreateFromFile(sys.argv[3]).getName() + "_ocio-tonemap-v" + sys.argv[2])
open(sys.argv[1], "w").write(c.serialize())
PY
  names+=("$(place "$d")")
done

for n in "${names[@]}"; do
  tar --sort=name --mtime=@0 --owner=0 --group=0 --numeric-owner -C "$dist" -cf - "$n" | gzip -n > "$dist/$n.tar.gz"
done
(cd "$dist" && find . -type f ! -name SHA256SUMS -printf '%P\n' | LC_ALL=C sort | xargs -d '\n' sha256sum > SHA256SUMS)

rm -rf "$out"
mkdir -p "$(dirname "$out")"
mv "$dist" "$out"
echo "release.sh: wrote $out:"
(cd "$out" && shopt -s nullglob && printf '  %s\n' *.ocioz *.tar.gz *.ociom SHA256SUMS)
