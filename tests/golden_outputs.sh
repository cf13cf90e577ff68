#!/usr/bin/env bash
# Every output of the IEEE 37 studies (tools/golden_outputs.sh), byte for byte against
# tests/golden/ieee37_outputs.sha256: a refactor that changes none of the numbers keeps
# them all. After an intended change, tools/golden_outputs.sh --hashes writes it anew.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
kron=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
bash "$root/tools/golden_outputs.sh" "$work/out" "$kron" > /dev/null
cd "$work/out"
if ! sha256sum --quiet -c "$root/tests/golden/ieee37_outputs.sha256"; then
  echo "golden outputs differ (above); compare with tools/golden_outputs.sh DIR on the commit before"
  exit 1
fi
find . -type f | LC_ALL=C sort > "$work/files"
sed 's/^[0-9a-f]*  //' "$root/tests/golden/ieee37_outputs.sha256" > "$work/expected"
diff "$work/expected" "$work/files" || { echo "golden outputs: other files than recorded"; exit 1; }
echo "golden outputs: $(wc -l < "$work/files") files identical"
