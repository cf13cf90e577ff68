#!/usr/bin/env bash
# Every shipped scenario (networks/**/*.toml but the sweeps) run twice gives byte-identical
# timeseries.csv: no uninitialized value, no dependence on addresses or thread timing.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
kron=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
n=0
while IFS= read -r scenario; do
  grep -q '^format = "kron-sweep/1"' "$scenario" && continue  # sweeps: tests/sweep_ranks.sh
  name=$(basename "$scenario" .toml)
  for run in a b; do
    "$kron" simulate "$scenario" --out "$work/$name.$run" --quiet > /dev/null 2>&1
  done
  if ! cmp -s "$work/$name.a/timeseries.csv" "$work/$name.b/timeseries.csv"; then
    echo "determinism: $scenario: the two runs' timeseries.csv differ"
    cmp "$work/$name.a/timeseries.csv" "$work/$name.b/timeseries.csv" || true
    exit 1
  fi
  n=$((n + 1))
done < <(find "$root/networks" -name '*.toml' | LC_ALL=C sort)
[ "$n" -gt 0 ] || { echo "determinism: no scenario found"; exit 1; }
echo "determinism: $n scenarios, two runs each, identical timeseries.csv"
