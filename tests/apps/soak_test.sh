#!/usr/bin/env bash
# Soak: omni-sim and one omni-bench process over LCM in lockstep, a sweep of the soak scenario (10 %
# of commands and of telemetry lost) sized to take SECONDS of wall time (default 600). Checks:
# neither process crashes; omni-sim's resident memory stays flat (within 1 MiB of the sample after
# warm-up), omni-bench's grows by no more than the metrics it keeps for the sweep; every run complete; the counters add up (the telemetry loss rate the
# fault layer drew is 10 % within 3 sd, every loss after a run's start shows as a gap, nothing
# counted twice, the robot dropped no message).
# Usage: soak_test.sh BIN_DIR DATA_DIR WORK_DIR [SECONDS]   (ctest -L soak runs it in a netns)
set -uo pipefail
seconds=${4:-${OMNI_SOAK_S:-600}}
source "$(dirname "${BASH_SOURCE[0]}")/check_lib.sh"
start_bus_test "$1" "$2" "$3"

rss_kib() { awk '/VmRSS/ {print $2}' "/proc/$1/status" 2>/dev/null || echo 0; }

"$bin/omni-sim" --lockstep --name soak --lcm-url "$url" --robot-config "$data/robots/paper.yaml" \
  2>"$work/sim.log" &
sim=$!
pids+=($sim)
sleep 0.3
sweep() {  # sweep RUNS OUTDIR: the soak scenario over LCM, in this one bench process
  "$bin/omni-bench" sweep "$data/tests/apps/soak.yaml" --runs "$1" --link lcm --name soak \
    --lockstep --lcm-url "$url" --link-timeout 5 --out "$2"
}
# Calibrate: how many runs fill the time.
t0=$(date +%s.%N)
sweep 20 "$work/calibration" >/dev/null 2>&1
per_run=$(echo "($(date +%s.%N) - $t0) / 20" | bc -l)
runs=$(echo "$seconds / $per_run" | bc)
[ "$runs" -ge 5 ] || runs=5
echo "about ${per_run} s a run: ${runs} runs for ${seconds} s"
( exec "$bin/omni-bench" sweep "$data/tests/apps/soak.yaml" --runs "$runs" --link lcm --name soak \
    --lockstep --lcm-url "$url" --link-timeout 5 --out "$work/sweep" 2>"$work/bench.err" >"$work/bench.out" ) &
bench=$!
pids+=($bench)

warmup=$(( seconds / 10 < 30 ? seconds / 10 : 30 ))
sleep "$warmup"
t_first=$(date +%s.%N)
sim_rss0=$(rss_kib $sim); bench_rss0=$(rss_kib $bench)
echo "after ${warmup} s: omni-sim ${sim_rss0} KiB, omni-bench ${bench_rss0} KiB" | tee "$work/rss.log"
elapsed=$warmup
sim_rss1=$sim_rss0; bench_rss1=$bench_rss0
while kill -0 "$bench" 2>/dev/null; do
  sleep 10; elapsed=$(( elapsed + 10 ))
  if kill -0 "$bench" 2>/dev/null; then
    sim_rss1=$(rss_kib $sim); bench_rss1=$(rss_kib $bench); t_last=$(date +%s.%N)
    echo "at ${elapsed} s: omni-sim ${sim_rss1} KiB, omni-bench ${bench_rss1} KiB" >> "$work/rss.log"
  fi
done
wait "$bench"; status=$?
tail -3 "$work/rss.log"
check "the sweep of ${runs} runs exits 0 (about ${elapsed} s)" test "$status" -eq 0
check "omni-sim still running" kill -0 "$sim"
check "omni-sim memory flat (${sim_rss0} -> ${sim_rss1} KiB)" test $(( sim_rss1 - sim_rss0 )) -lt 1024
# The bench keeps every run's metrics for the sweep's percentiles (about 2.2 KiB a run of this
# scenario): that is its data, and it may grow by that much; anything more is a leak.
t_end=$(date +%s.%N)
window_runs=$(echo "$runs * (${t_last:-$t_first} - $t_first) / ($t_end - $t_first + $warmup)" | bc)
allowed=$(( 1024 + 3 * window_runs ))
check "omni-bench memory grows only by the metrics it keeps (${bench_rss0} -> ${bench_rss1} KiB over ~${window_runs} runs, allowed ${allowed} KiB)" \
  test $(( bench_rss1 - bench_rss0 )) -le "$allowed"
/usr/bin/python3 - "$work/sweep/sweep.json" >"$work/counters.log" <<'PY'
import json, sys, math
j = json.load(open(sys.argv[1]))
s = {x["name"].split("/", 1)[1]: x for x in j["summaries"]}
runs = j["runs"] - j["incomplete_runs"]
ticks = s["duration_s"]["mean"] / 0.015 * runs
lost = s["faults.telemetry_lost"]["mean"] * runs
sent = s["faults.commands_lost"]["mean"] * runs
rate = lost / ticks  # duration counts every tick, the lost ones too
sd = math.sqrt(0.1 * 0.9 / ticks)
print(f"complete runs {runs}, incomplete {j['incomplete_runs']}, ticks {ticks:.0f}, "
      f"telemetry lost {rate*100:.2f} % (10 +- {3*sd*100:.2f}), gaps {s['link.telemetry_gaps']['mean']:.1f} per run")
# Every loss after a run's first tick shows as a gap; the few before it only delay the start.
unseen = s["faults.telemetry_lost"]["mean"] - s["link.telemetry_gaps"]["mean"]
ok = j["incomplete_runs"] == 0 and abs(rate - 0.1) < 3 * sd + 1e-3 and 0 <= unseen <= 3
ok = ok and s["link.telemetry_stale"]["max"] == 0
sys.exit(0 if ok else 1)
PY
counters=$?
check "counters consistent: $(cat "$work/counters.log")" test "$counters" -eq 0
kill -INT "$sim"; wait "$sim"
check "omni-sim dropped no message" grep -q ', 0 messages dropped' "$work/sim.log"
echo "$passed passed, $failed failed"
test "$failed" -eq 0
