#!/usr/bin/env bash
# What the auto policy's local-adaptation rule chooses on the built-in sunlit interior and on every
# EXR under ../shared/hdr (the images it was tuned on): a Markdown table on stdout (docs/local.md).
# Needs build/bin/ocio-tonemap (scripts/test.sh or cmake --build build).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cli="$root/build/bin/ocio-tonemap"
shared="${1:-$root/../shared/hdr}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
"$cli" scenes -o "$tmp" --size 640x480 >/dev/null
files=("$tmp/sunlit_interior.exr")
if [ -d "$shared" ]; then
  while IFS= read -r f; do files+=("$f"); done < <(find "$shared" -name '*.exr' | sort)
fi
echo "| image | operator | p1..p99 (stops) | crushed by the global curve | local |"
echo "|---|---|---|---|---|"
for f in "${files[@]}"; do
  name="${f#"$shared"/}"
  [ "$f" = "$tmp/sunlit_interior.exr" ] && name="built-in sunlit_interior (640x480)"
  if ! out="$("$cli" analyze --json "$f" 2>/dev/null)"; then
    echo "| $name | (not read) | | | |"
    continue
  fi
  python3 -c '
import json, sys
j = json.loads(sys.argv[2]); r = j["recommendation"]
d = {x["name"]: x for x in r["decisions"]}
crushed = j.get("local_crushed_fraction")
print("| %s | %s | %.1f | %s | %s |" % (sys.argv[1], r["operator"], j.get("local_range_stops") or 0,
      "%.1f %%" % (100 * crushed) if crushed is not None else "-", d["local"]["value"] if "local" in d else "-"))
' "$name" "$out"
done
