#!/usr/bin/env bash
# The README's second command: install what is missing, build, and run the whole test
# suite (GoogleTest through ctest, plus the install test of an outside plugin).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
bash tools/build.sh
cd build
ctest --output-on-failure -j"$(nproc)"
