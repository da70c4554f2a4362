#!/usr/bin/env bash
# Measures what a second sweep thread buys: interleaved pairs of
#   omni-bench sweep SCENARIO --runs RUNS --jobs 1   and   --jobs 2
# each pair's wall times, CPU times and the time the hypervisor took from this machine's CPUs
# while it ran (steal, from /proc/stat; zero on bare metal), the speed-up, and whether the two
# outputs agree (they must: results do not depend on --jobs). docs/performance.md.
#
#   bash scripts/sweep-speedup.sh [RUNS] [PAIRS] [SCENARIO]    # defaults: 1000 2 table2-repeatability
#   OMNI_BENCH=path/to/omni-bench picks another build.
set -euo pipefail

runs=${1:-1000}
pairs=${2:-2}
scenario=${3:-table2-repeatability}
for n in "$runs" "$pairs"; do
  if ! [[ "$n" =~ ^[1-9][0-9]*$ ]]; then
    echo "sweep-speedup.sh: RUNS and PAIRS must be positive integers, got '$n'" >&2
    exit 2
  fi
done

root=$(cd "$(dirname "$0")/.." && pwd)
bench=${OMNI_BENCH:-$root/build/release/bin/omni-bench}   # the release build unless told
if [[ ! -x "$bench" ]]; then
  echo "sweep-speedup.sh: $bench not found; build first (bash scripts/build.sh release) or set OMNI_BENCH" >&2
  exit 2
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

steal_ticks() { awk '/^cpu /{print $9}' /proc/stat; }
tick_hz=$(getconf CLK_TCK)

# one_run JOBS: prints "wall_s cpu_s steal_s" and leaves the summary in $work/out_JOBS.txt.
one_run() {
  local jobs=$1 s0 s1 t0 t1
  s0=$(steal_ticks)
  t0=$(date +%s.%N)
  /usr/bin/time -f "%U %S" -o "$work/time_$jobs" \
    "$bench" sweep "$scenario" --runs "$runs" --jobs "$jobs" --out "$work/sweep_$jobs" --force \
    > "$work/out_$jobs.txt" 2> /dev/null
  t1=$(date +%s.%N)
  s1=$(steal_ticks)
  awk -v t0="$t0" -v t1="$t1" -v st=$((s1 - s0)) -v hz="$tick_hz" '
    {printf "%.2f %.2f %.2f\n", t1 - t0, $1 + $2, st / hz}' "$work/time_$jobs"
}

echo "omni-bench sweep $scenario --runs $runs, $pairs interleaved pair(s), $(nproc) CPU(s)"
printf '%-5s %-5s %9s %9s %9s\n' pair jobs "wall s" "cpu s" "steal s"
for ((p = 1; p <= pairs; ++p)); do
  read -r w1 c1 st1 < <(one_run 1)
  printf '%-5s %-5s %9s %9s %9s\n' "$p" 1 "$w1" "$c1" "$st1"
  read -r w2 c2 st2 < <(one_run 2)
  printf '%-5s %-5s %9s %9s %9s\n' "$p" 2 "$w2" "$c2" "$st2"
  # The same but for the folder each names (its rerun-as-it-ran line).
  if ! cmp -s <(sed "s#$work/sweep_1#DIR#" "$work/out_1.txt") <(sed "s#$work/sweep_2#DIR#" "$work/out_2.txt"); then
    echo "sweep-speedup.sh: pair $p: the --jobs 1 and --jobs 2 summaries differ" >&2
    exit 1
  fi
  awk -v w1="$w1" -v w2="$w2" -v st2="$st2" -v p="$p" 'BEGIN {
    printf "pair %s: speed-up %.2fx wall; summaries identical", p, w1 / w2
    if (st2 > 0.05 * w2) printf "; the host took %.1f s of CPU during --jobs 2", st2
    printf "\n" }'
done
