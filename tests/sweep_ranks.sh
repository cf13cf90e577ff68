#!/usr/bin/env bash
# kron sweep on the command line: networks/ieee37/sweep.toml with one job, two jobs and
# (when kron has MPI) two ranks gives one table, row for row and bit for bit but for the
# wall-time columns; --resume after a sweep killed mid-way completes it to the same table,
# and refuses a table of another sweep; --case N writes the results folder of row N.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
kron=$1
sweep="$root/networks/ieee37/sweep.toml"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# The table without wall_s and simulate_s (its last two columns).
strip() { cut -d, -f1-14 "$1/cases.csv"; }
"$kron" sweep "$sweep" --out "$work/one" --quiet > /dev/null
[ "$(wc -l < "$work/one/cases.csv")" -eq 433 ] || { echo "sweep: not 432 rows"; exit 1; }
if grep -v ',ok,' "$work/one/cases.csv" | tail -n +2 | grep -q .; then
  echo "sweep: a case is not ok"; exit 1
fi
"$kron" sweep "$sweep" --out "$work/two" --jobs 2 --quiet > /dev/null
cmp <(strip "$work/one") <(strip "$work/two") || { echo "sweep: --jobs 2 differs"; exit 1; }
ranks="no MPI"
if grep -q '"mpi_built_in": true' "$work/one/sweep.json"; then
  # OpenMPI refuses root unless told; CI runs as root. Under LeakSanitizer
  # (tools/sanitize.sh) the ranks check memory errors but not leaks: OpenMPI keeps what its
  # dlopened components allocate to the end, where LSan can no longer name them (the runs
  # above check kron's own code for leaks, on the same cases).
  OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 \
    ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0" \
    mpirun --oversubscribe -n 2 "$kron" sweep "$sweep" --out "$work/mpi" --quiet > /dev/null
  cmp <(strip "$work/one") <(strip "$work/mpi") || { echo "sweep: 2 MPI ranks differ"; exit 1; }
  ranks="2 MPI ranks"
fi
# A sweep killed after 100 cases: its table holds their rows (the last one cut short).
mkdir -p "$work/resume"
cp "$work/one/sweep.json" "$work/resume/"
head -c "$(head -n 101 "$work/one/cases.csv" | wc -c)" "$work/one/cases.csv" > "$work/resume/cases.csv"
printf '100,0.6' >> "$work/resume/cases.csv"  # an unfinished line: no row, dropped
"$kron" sweep "$sweep" --out "$work/resume" --resume --quiet | grep -q "432 cases (332 to run)" ||
  { echo "sweep: --resume did not run the 332 missing cases"; exit 1; }
cmp <(strip "$work/one") <(strip "$work/resume") || { echo "sweep: the resumed table differs"; exit 1; }
# Another sweep's table is refused.
sed 's/values = \[1.0, 5.0, 25.0\]/values = [1.0, 5.0]/' "$sweep" > "$root/networks/ieee37/.other_sweep.toml"
trap 'rm -rf "$work" "$root/networks/ieee37/.other_sweep.toml"' EXIT
if "$kron" sweep "$root/networks/ieee37/.other_sweep.toml" --out "$work/one" --resume 2> "$work/err"; then
  echo "sweep: --resume accepted another sweep's table"; exit 1
fi
grep -q "refusing to resume it" "$work/err" || { cat "$work/err"; exit 1; }
# One case alone: its results folder, and its row as in the table.
"$kron" sweep "$sweep" --case 217 --out "$work/case" > /dev/null
[ -s "$work/case/timeseries.csv" ] && [ -s "$work/case/summary.json" ]
cmp <(tail -n 1 "$work/case/case.csv" | cut -d, -f1-14) <(strip "$work/one" | sed -n 219p) ||
  { echo "sweep: --case 217 differs from row 217"; exit 1; }
echo "sweep: 432 cases identical with 1 job, 2 jobs, $ranks, resumed and alone"
