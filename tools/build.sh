#!/usr/bin/env bash
# Configure and build kron in build/ (Release, ccache when available).
set -euo pipefail
cd "$(dirname "$0")/.."
log=$(mktemp)
trap 'rm -f "$log"' EXIT
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > "$log" 2>&1 || { cat "$log"; exit 1; }
cmake --build build -j"$(nproc)" >> "$log" 2>&1 || { tail -n 80 "$log"; exit 1; }
echo "build: build/bin/kron and build/lib/kron/plugins/ are ready"
