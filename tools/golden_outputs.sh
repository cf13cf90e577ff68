#!/usr/bin/env bash
# Every output of the IEEE 37 studies, with the machine-dependent figures (wall times,
# memory) taken out, into one folder: run it before and after a refactor and compare
# the two folders byte for byte (diff -r).
#   tools/golden_outputs.sh OUT_DIR [KRON_BINARY]
set -euo pipefail
out=${1:?usage: tools/golden_outputs.sh OUT_DIR [KRON_BINARY]}
root="$(cd "$(dirname "$0")/.." && pwd)"
kron=${2:-$root/build/bin/kron}
mkdir -p "$out"
# The lines and keys that depend on the machine, not on the numerics.
strip_text() { grep -v -e '^solver: .* s (steady state' -e '^wrote ' || true; }
strip_json() {
  python3 -c 'import json, sys
j = json.load(sys.stdin)
for k in ("wall_s", "steady_s", "setup_s", "peak_rss_mb"):
    j.get("solver", {}).pop(k, None)
print(json.dumps(j, indent=2))'
}
for scenario in "$root"/networks/ieee37/*.toml "$root"/tests/golden/*/scenario.toml; do
  name=$(basename "$(dirname "$scenario")")_$(basename "$scenario" .toml)
  dir="$out/$name"
  mkdir -p "$dir/run"
  "$kron" simulate "$scenario" --out "$dir/run" | strip_text > "$dir/simulate.txt"
  strip_json < "$dir/run/summary.json" > "$dir/summary.json" && rm "$dir/run/summary.json"
  "$kron" steady "$scenario" > "$dir/steady.txt" 2>&1 || true
  "$kron" steady "$scenario" --json > "$dir/steady.json" 2>&1 || true
  "$kron" analyze "$scenario" > "$dir/analyze.txt" 2>&1 || true
  "$kron" analyze "$scenario" --json > "$dir/analyze.json" 2>&1 || true
  if grep -q '^\[dispatch\]' "$scenario"; then
    "$kron" dispatch "$scenario" > "$dir/dispatch.txt" 2>&1 || true
    "$kron" dispatch "$scenario" --json > "$dir/dispatch.json" 2>&1 || true
  fi
done
echo "golden outputs in $out"
