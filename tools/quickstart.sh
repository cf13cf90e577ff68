#!/usr/bin/env bash
# The README's first command: install the dependencies, build, and run the IEEE 37
# primary-control study (steady state, then a 10 s simulation and its plot).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
bash tools/build.sh
echo
echo "== kron steady networks/ieee37/primary.toml (synchronized state, Theorem 3.2) =="
build/bin/kron steady networks/ieee37/primary.toml | head -n 3
echo
echo "== kron simulate networks/ieee37/primary.toml --out results/ieee37-primary =="
build/bin/kron simulate networks/ieee37/primary.toml --out results/ieee37-primary
tools/plot results/ieee37-primary --out results/ieee37-primary/plot.png \
  --title "IEEE 37 feeder, 16 droop inverters: flat start, +20 % load at t = 5 s"
