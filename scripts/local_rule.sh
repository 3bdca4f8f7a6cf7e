#!/usr/bin/env bash
# What the auto policy's local-adaptation and gradient-compression rules choose on the built-in
# sunlit interior and on every EXR under ../shared/hdr (the images they were tuned on): a Markdown
# table on stdout (docs/local.md), then, for each image where local adaptation is called for, the
# TMQI of dodging-and-burning (reinhard --local) and of gradient compression (fattal) side by side.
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
echo "| image | operator | p1..p99 (stops) | crushed by the global curve | crushed in cells of the local reach | local | gradient |"
echo "|---|---|---|---|---|---|---|"
local_files=()
local_chose=()
for f in "${files[@]}"; do
  name="${f#"$shared"/}"
  [ "$f" = "$tmp/sunlit_interior.exr" ] && name="built-in sunlit_interior (640x480)"
  if ! out="$("$cli" analyze --json "$f" 2>/dev/null)"; then
    echo "| $name | (not read) | | | | | |"
    continue
  fi
  row="$(python3 -c '
import json, sys
j = json.loads(sys.argv[2]); r = j["recommendation"]
d = {x["name"]: x for x in r["decisions"]}
pct = lambda k: "%.1f %%" % (100 * j[k]) if j.get(k) is not None else "-"
print("| %s | %s | %.1f | %s | %s | %s | %s |" % (sys.argv[1], r["operator"], j.get("local_range_stops") or 0,
      pct("local_crushed_fraction"), pct("gradient_wide_crushed_fraction"),
      d["local"]["value"] if "local" in d else "-", d["gradient"]["value"] if "gradient" in d else "-"))
' "$name" "$out")"
  echo "$row"
  # The operator the rules chose is the row's second column
  case "$row" in *"| yes | "*) local_files+=("$f"); local_chose+=("$(cut -d'|' -f3 <<<"$row" | tr -d ' ')");; esac
done
echo
echo "| image (local adaptation called for) | TMQI Q (S, N), reinhard --local | TMQI Q (S, N), fattal | the rule chose |"
echo "|---|---|---|---|"
q() { "$cli" score "$1" "$2" --json 2>/dev/null | python3 -c 'import json,sys; j = json.load(sys.stdin); print("%.4f (%.3f, %.3f)" % (j["tmqi"], j["structural_fidelity"], j["naturalness"]))'; }
for i in "${!local_files[@]}"; do
  f="${local_files[$i]}"
  name="${f#"$shared"/}"
  [ "$f" = "$tmp/sunlit_interior.exr" ] && name="built-in sunlit_interior (640x480)"
  "$cli" apply "$f" -o "$tmp/r.png" --operator reinhard --local >/dev/null 2>&1
  "$cli" apply "$f" -o "$tmp/f.png" --operator fattal >/dev/null 2>&1
  echo "| $name | $(q "$f" "$tmp/r.png") | $(q "$f" "$tmp/f.png") | ${local_chose[$i]} |"
done
