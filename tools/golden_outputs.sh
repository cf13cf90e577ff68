#!/usr/bin/env bash
# Every output of the IEEE 37 studies, with the machine-dependent figures (wall times,
# memory) and the checkout's path taken out, into one folder: run it before and after a
# refactor and compare the two folders byte for byte (diff -r). tests/golden_outputs.sh
# checks them against tests/golden/ieee37_outputs.sha256; after an intended change of
# the numbers, write that file anew with --hashes:
#   tools/golden_outputs.sh OUT_DIR [KRON_BINARY]
#   tools/golden_outputs.sh --hashes   (rewrites tests/golden/ieee37_outputs.sha256)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
if [ "${1:-}" = "--hashes" ]; then
  tmp=$(mktemp -d)
  trap 'rm -rf "$tmp"' EXIT
  bash "$0" "$tmp/out" > /dev/null
  (cd "$tmp/out" && find . -type f | LC_ALL=C sort | xargs sha256sum) > "$root/tests/golden/ieee37_outputs.sha256"
  echo "wrote tests/golden/ieee37_outputs.sha256"
  exit 0
fi
out=${1:?usage: tools/golden_outputs.sh OUT_DIR [KRON_BINARY] | --hashes}
kron=${2:-$root/build/bin/kron}
mkdir -p "$out"
# The lines and keys that depend on the machine, not on the numerics.
strip_text() { grep -v -e '^solver: .* s (steady state' -e '^wrote ' || true; }
strip_json() {
  python3 -c 'import json, sys
j = json.load(sys.stdin)
for k in ("wall_s", "steady_s", "setup_s", "residual_s", "jacobian_s", "factor_s", "solve_s",
          "peak_rss_mb"):
    j.get("solver", {}).pop(k, None)
print(json.dumps(j, indent=2))'
}
for scenario in "$root"/networks/ieee37/*.toml "$root"/tests/golden/*/scenario.toml; do
  grep -q '^format = "kron-sweep/1"' "$scenario" && continue  # a sweep, not a scenario
  name=$(basename "$(dirname "$scenario")")_$(basename "$scenario" .toml)
  dir="$out/$name"
  mkdir -p "$dir/run"
  "$kron" simulate "$scenario" --out "$dir/run" 2>&1 | strip_text > "$dir/simulate.txt"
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
# Paths of this checkout, as <root>: the outputs do not depend on where it is.
find "$out" -type f -exec sed -i "s|$root|<root>|g" {} +
echo "golden outputs in $out"
