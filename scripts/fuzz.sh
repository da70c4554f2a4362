#!/usr/bin/env bash
# Builds the libFuzzer targets (the fuzz preset: clang, ASan + UBSan) and runs each for SECONDS
# (default 60), two at a time, from the committed seeds in fuzz/corpus/ (and the shipped robots/
# and scenarios/ for the file loaders). Prints executions per target and in all; exits 1 on any
# crash, leak or broken invariant, leaving the input that found it in build/fuzz/findings/.
# Usage: scripts/fuzz.sh [SECONDS] [TARGET...]            # CI: 60 s a target
#        scripts/fuzz.sh --budget SECONDS [--keep] [TARGET...]
#   --budget: SECONDS of fuzzing in all, shared equally by the targets (the campaign);
#   --keep:   afterwards merge what each target's corpus grew, minimised, into fuzz/corpus/<target>.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=60
budget=""
keep=false
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --budget) budget=$2; shift 2 ;;
    --keep) keep=true; shift ;;
    [0-9]*) seconds=$1; shift ;;
    *) targets+=("$1"); shift ;;
  esac
done
if [ ${#targets[@]} -eq 0 ]; then
  targets=(fuzz_robot_file fuzz_scenario_file fuzz_serial_codec fuzz_lcm_command fuzz_lcm_log
           fuzz_telemetry_csv fuzz_lcm_session fuzz_robot_session fuzz_bridge_session fuzz_metrics)
fi
if [ -n "$budget" ]; then
  # Two at a time: each target gets 2 x budget / targets of wall time.
  seconds=$(( 2 * budget / ${#targets[@]} ))
fi
bash scripts/build.sh fuzz
out=build/fuzz/findings
rm -rf "$out" build/fuzz/work && mkdir -p "$out" build/fuzz/work

run_one() {
  local t=$1 seconds=$2 out=$3
  local work=build/fuzz/work/$t
  mkdir -p "$work"
  local seeds=()
  [ -d "fuzz/corpus/$t" ] && seeds+=("fuzz/corpus/$t")
  [ "$t" = fuzz_robot_file ] && seeds+=(robots)
  [ "$t" = fuzz_scenario_file ] && seeds+=(scenarios)
  if build/fuzz/fuzz/"$t" "$work" "${seeds[@]}" -max_total_time="$seconds" -timeout=10 \
       -rss_limit_mb=2048 -artifact_prefix="$out/$t-" -print_final_stats=1 >"$out/$t.log" 2>&1; then
    local runs
    runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$out/$t.log" | grep -o '[0-9]*$')
    echo "$t: ${runs:-?} executions in ${seconds} s, no finding, corpus $(ls "$work" | wc -l) inputs"
  else
    echo "$t: FINDING (see $out/$t.log)"; tail -30 "$out/$t.log"; return 1
  fi
}
export -f run_one
start=$(date +%s)
status=0
printf '%s\n' "${targets[@]}" | xargs -P 2 -I{} bash -c "run_one {} $seconds $out" || status=1
total=$(cat "$out"/*.log | grep -o 'stat::number_of_executed_units: *[0-9]*' | grep -o '[0-9]*$' |
        paste -sd+ | bc)
echo "in all: ${total:-0} executions in $(( $(date +%s) - start )) s of wall time"
if $keep && [ "$status" -eq 0 ]; then
  for t in "${targets[@]}"; do
    mkdir -p "fuzz/corpus/$t"
    build/fuzz/fuzz/"$t" -merge=1 "fuzz/corpus/$t" "build/fuzz/work/$t" >/dev/null 2>&1
    echo "fuzz/corpus/$t: $(ls "fuzz/corpus/$t" | wc -l) seeds"
  done
fi
exit $status
