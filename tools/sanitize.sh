#!/usr/bin/env bash
# CI's second job: the test suite built with AddressSanitizer and UndefinedBehaviorSanitizer
# (clang; every finding fatal), then every fuzz harness of tests/fuzz from its seed corpus
# for 20 000 inputs of seed 1 (the same inputs on every machine) or SECONDS (default 30),
# whichever ends first. Installs clang when it is missing. Longer campaigns: tools/fuzz.sh.
#   bash tools/sanitize.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-30}
bash tools/setup.sh
if ! command -v clang++ > /dev/null; then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -q
  $sudo apt-get install -y -q --no-install-recommends clang
fi
build=build-sanitize
CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DKRON_FUZZ=ON \
  -DKRON_PYTHON=OFF > "$build.log" 2>&1 || { cat "$build.log"; exit 1; }
cmake --build "$build" -j"$(nproc)" >> "$build.log" 2>&1 || { tail -n 80 "$build.log"; exit 1; }
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# use_tls=0 and the suppression: clang 14's LeakSanitizer crashes on the dynamic TLS of
# dlopen'ed plugins (tools/lsan.supp says why).
export LSAN_OPTIONS=use_tls=0:print_suppressions=0:suppressions=$PWD/tools/lsan.supp
# Not here: the install test (an outside project built with the system compiler) and the
# golden test (the bytes of gcc's Release build; clang's differ in the last digits).
(cd "$build" && ctest --output-on-failure -j"$(nproc)" -E 'install_outside_plugin|golden_outputs')
bash tools/fuzz.sh "$seconds" "$build" 20000
