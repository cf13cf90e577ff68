#!/usr/bin/env bash
# Run every fuzz harness of tests/fuzz for SECONDS (default 60) from its seed corpus in
# tests/fuzz/corpus/<harness> (new inputs go to a scratch copy, not into the repository),
# and print each one's executions. Stops at the first crash, leak or timeout (10 s), with
# the reproducer libFuzzer writes (crash-*, leak-*, timeout-* in the scratch folder).
# The mutations follow the seed FUZZ_SEED (default 1); with RUNS, each harness stops after
# that many inputs, so that a run is the same on every machine fast enough (CI's).
#   bash tools/fuzz.sh [SECONDS] [BUILD] [RUNS]   (BUILD: a KRON_FUZZ=ON build, tools/sanitize.sh)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
seconds=${1:-60}
build=${2:-$root/build-sanitize}
runs=${3:-}
[ -d "$build/tests/fuzz" ] || { echo "fuzz: no fuzz build in $build (run tools/sanitize.sh)"; exit 1; }
build=$(cd "$build" && pwd)  # the harnesses run from a scratch folder
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-use_tls=0:print_suppressions=0:suppressions=$root/tools/lsan.supp}
printf "%-24s %12s %10s\n" harness executions exec/s
for corpus in "$root"/tests/fuzz/corpus/*/; do
  name=$(basename "$corpus")
  mkdir -p "$work/$name"
  cp "$corpus"/* "$work/$name/"
  log="$work/$name.log"
  if ! (cd "$work" && "$build/bin/$name" -max_total_time="$seconds" -timeout=10 \
          -rss_limit_mb=2048 -print_final_stats=1 -seed="${FUZZ_SEED:-1}" ${runs:+-runs=$runs} \
          "$work/$name" > "$log" 2>&1); then
    tail -n 40 "$log"
    ls "$work" | grep -E '^(crash|leak|timeout|oom)-' || true
    echo "fuzz: $name found a problem (above)"
    exit 1
  fi
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$')
  rate=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | grep -o '[0-9]*$')
  printf "%-24s %12s %10s\n" "$name" "$execs" "$rate"
done
