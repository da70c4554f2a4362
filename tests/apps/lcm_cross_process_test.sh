#!/usr/bin/env bash
# Cross-process tests over real UDP multicast, each in a private network namespace (ctest runs this
# under `unshare -n`) so that parallel runs cannot hear each other and nothing leaves the machine.
#   1. omni-bench over LCM in lockstep against omni-sim gives the in-process numbers exactly.
#   1b. A real-time run recorded by lcm-logger, analysed, gives the live run's metrics exactly.
#   2. A robot that vanishes mid-run: the bench stops within its link timeout, writes what it has
#      with an INCOMPLETE mark and exits non-zero.
#   3. Ctrl-C does the same.
# Usage: lcm_cross_process_test.sh BIN_DIR DATA_DIR WORK_DIR
set -uo pipefail

source "$(dirname "${BASH_SOURCE[0]}")/check_lib.sh"
start_bus_test "$1" "$2" "$3"

# 1. Lockstep equals in-process.
"$bin/omni-sim" --lockstep --name t --lcm-url "$url" --robot-config "$data/robots/paper.yaml" \
  2>"$work/sim.log" &
pids+=($!)
"$bin/omni-bench" run fig9-forward --json > "$work/direct.json"
"$bin/omni-bench" run fig9-forward --json --link lcm --name t --lockstep --lcm-url "$url" \
  --link-timeout 3 --out "$work/lcm-run" > "$work/lcm.json" 2>"$work/lcm.err"
status=$?
check "lockstep run exits 0" test $status -eq 0
[[ $status -eq 0 ]] || { echo "its stderr:"; cat "$work/lcm.err"; echo "omni-sim's:"; cat "$work/sim.log"; }
check "lockstep metrics equal the in-process metrics" same_metrics "$work/direct.json" "$work/lcm.json"
check "lockstep run wrote telemetry" test -s "$work/lcm-run/telemetry.csv"
# Every case resets the robot to the case's seed, condition, period and gains: a scenario of six
# cases (lifted and on the floor, three gain pairs) and a sweep over seeds match in-process too.
"$bin/omni-bench" run table1-pi-tuning --json > "$work/direct-t1.json"
"$bin/omni-bench" run table1-pi-tuning --json --link lcm --name t --lockstep --lcm-url "$url" \
  --link-timeout 3 > "$work/lcm-t1.json" 2>"$work/lcm-t1.err"
check "multi-case lockstep run exits 0" test $? -eq 0
check "multi-case lockstep metrics equal the in-process metrics" same_metrics "$work/direct-t1.json" "$work/lcm-t1.json"
"$bin/omni-bench" sweep fig9-forward --runs 3 --json > "$work/direct-sweep.json" 2>/dev/null
"$bin/omni-bench" sweep fig9-forward --runs 3 --json --link lcm --name t --lockstep \
  --lcm-url "$url" --link-timeout 3 > "$work/lcm-sweep.json" 2>"$work/lcm-sweep.err"
check "sweep over LCM exits 0" test $? -eq 0
# The same statistics; only the command that reruns a run names the robot on the bus.
same_sweep() {
  python3 - "$1" "$2" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
want = "omni-bench run fig9-forward --link lcm --name t"
assert b["rerun"].startswith(want) and b["rerun"].endswith(" --lockstep"), b["rerun"]
def plain(j):
    j.pop("rerun")
    for s in j["summaries"]:
        for k in ("min_run", "max_run"):
            s[k].pop("command")
    return j
sys.exit(0 if plain(a) == plain(b) else 1)
PY
}
check "sweep over LCM equals the in-process sweep" same_sweep "$work/direct-sweep.json" "$work/lcm-sweep.json"
check "sweep over LCM refuses --jobs 2" bash -c \
  "'$bin/omni-bench' sweep fig9-forward --runs 2 --jobs 2 --link lcm --name t --lcm-url '$url' 2>&1 >/dev/null | grep -q 'jobs 1'"
check "no robot answering is a clear error" bash -c \
  "! '$bin/omni-bench' run fig9-forward --link lcm --name nobody --lcm-url '$url' --link-timeout 0.3 2>'$work/nobody.err' && grep -q 'nobody/STATUS' '$work/nobody.err'"

# 1b. A real-time run recorded by the real lcm-logger gives the same metrics when analysed
# afterwards. (A lockstep run bursts faster than lcm-logger 1.3.1's 30-message queue drains on a
# loaded machine; analyze refuses such a recording, as the last check here shows.)
"$bin/omni-sim" --realtime --name rec --lcm-url "$url" --robot-config "$data/robots/paper.yaml" \
  2>"$work/sim-rec.log" &
pids+=($!)
lcm-logger --lcm-url="$url" -c 'rec/.*' -f "$work/run.lcmlog" 2>"$work/logger.log" &
logger=$!
pids+=($logger)
sleep 1.5  # lcm-logger must be listening before the run's first command
# --link-timeout 3: at the end of a full ctest -j2, among hundreds of short test processes, the
# first telemetry once took over 1 s to reach the bench (2026-12-17, twice in a row).
"$bin/omni-bench" run fig9-forward --json --link lcm --name rec --lcm-url "$url" \
  --link-timeout 3 > "$work/live.json" 2>"$work/live.err"
[[ -s "$work/live.json" ]] && grep -q '"complete": true' "$work/live.json" || { echo "the live run said:"; cat "$work/live.err"; }
sleep 0.3
kill -INT "$logger"; wait "$logger" 2>/dev/null
"$bin/omni-bench" analyze "$work/run.lcmlog" --scenario fig9-forward --name rec --json \
  > "$work/replay.json" 2>"$work/replay.err"
status=$?
check "analyze of the lcm-logger recording exits 0" test $status -eq 0
[[ $status -eq 0 ]] || { echo "analyze said:"; cat "$work/replay.err"; echo "lcm-logger said:"; cat "$work/logger.log"; }
check "analyze gives the live run's metrics" same_metrics "$work/live.json" "$work/replay.json"
check "a log without a run's start is refused" bash -c \
  "! '$bin/omni-bench' analyze '$work/run.lcmlog' --scenario fig9-forward --name nobody 2>'$work/nobody-log.err' && grep -q 'after a run' '$work/nobody-log.err'"

# 2. The robot vanishes mid-run (real time: fig9 takes ~5 s of wall time).
"$bin/omni-sim" --realtime --name rt --lcm-url "$url" --robot-config "$data/robots/paper.yaml" \
  2>"$work/sim-rt.log" &
rt=$!
pids+=($rt)
sleep 0.3
( sleep 1.5; kill "$rt" ) &
start=$(date +%s.%N)
"$bin/omni-bench" run fig9-forward --link lcm --name rt --lcm-url "$url" --link-timeout 0.5 \
  --out "$work/lost-run" > "$work/lost.out" 2>"$work/lost.err"
status=$?
took=$(echo "$(date +%s.%N) - $start" | bc)
check "lost link exits 1" test "$status" -eq 1
check "lost link stops within the timeout (took ${took} s)" bash -c "echo '$took < 3.0' | bc | grep -q 1"
check "lost link leaves an INCOMPLETE mark" test -f "$work/lost-run/INCOMPLETE"
check "lost link still writes the metrics of what ran" grep -q '"complete": false' "$work/lost-run/metrics.json"
check "lost link says so" grep -q "incomplete" "$work/lost.err"
check "lost link leaves no half-written file" bash -c "test -z \"\$(find '$work/lost-run' -name '*.tmp')\""

# 1c. Identity: the robot on the bus is the robot in the report.
cat > "$work/mine.yaml" <<YAML
name: mine
geometry: {wheel_radius_m: 0.03, base_radius_m: 0.09}
firmware: {period_s: 0.01}
YAML
cat > "$work/six-volt.yaml" <<YAML
name: paper-6v
sim: {battery_v: 6.0}
YAML
cat > "$work/mine-drive.yaml" <<YAML
name: mine-drive
description: one second forward on the user's robot
robot: $work/mine.yaml
sequence:
  - {command: body_twist, values: [0.2, 0, 0], until: {duration_s: 1}}
YAML
"$bin/omni-sim" --lockstep --name other --lcm-url "$url" 2>"$work/sim-other.log" &
pids+=($!)
"$bin/omni-sim" --lockstep --name six --lcm-url "$url" --robot-config "$work/six-volt.yaml" 2>"$work/sim-six.log" &
pids+=($!)
"$bin/omni-sim" --realtime --name rtid --lcm-url "$url" 2>"$work/sim-rtid.log" &
pids+=($!)
sleep 0.3
"$bin/omni-bench" run "$work/mine-drive.yaml" --link lcm --name other --lockstep --lcm-url "$url" \
  --out "$work/wrong-robot" > /dev/null 2>"$work/wrong-robot.err"
check "another robot on the bus is refused with exit 2" test $? -eq 2
check "the refusal names both periods" grep -q "firmware.period_s 0.015 s (the scenario's robot: 0.01 s)" "$work/wrong-robot.err"
check "the refusal names both wheel radii" grep -q "wheel_radius_m 0.051 m (the scenario's robot: 0.03 m)" "$work/wrong-robot.err"
check "a refused run writes no metrics" test ! -e "$work/wrong-robot/metrics.json"
"$bin/omni-bench" run fig9-forward --link lcm --name six --lockstep --lcm-url "$url" \
  --out "$work/six-run" > /dev/null 2>"$work/six.err"
check "another configuration of the same robot runs (exit 0)" test $? -eq 0
check "and warns naming the key that differs" grep -q "warning: .*another configuration.*sim.battery_v" "$work/six.err"
check "the run folder's robot.yaml is the robot that ran (6 V)" grep -q "battery_v: 6$" "$work/six-run/robot.yaml"
check "and says where it comes from" bash -c "head -1 '$work/six-run/robot.yaml' | grep -q omni-sim"
"$bin/omni-bench" run fig9-forward --link lcm --name rtid --lockstep --lcm-url "$url" > /dev/null 2>"$work/flag1.err"
check "a lockstep bench on a real-time robot is exit 2" test $? -eq 2
check "and is told to drop --lockstep" grep -q "drop --lockstep" "$work/flag1.err"
"$bin/omni-bench" run fig9-forward --link lcm --name six --lcm-url "$url" > /dev/null 2>"$work/flag2.err"
check "a real-time bench on a lockstep robot is exit 2" test $? -eq 2
check "and is told to pass --lockstep" grep -q "pass --lockstep" "$work/flag2.err"
"$bin/omni-bench" run fig9-forward --link lcm --name rtid --lcm-url "$url" --out "$work/two-a-run" --force \
  > /dev/null 2>"$work/two-a.err" &
first=$!
# The second starts once the first is driving (its telemetry has rows), not after a fixed wait: on a
# loaded machine the first had not yet sent a command 0.5 s on, and the two then took turns.
for _ in $(seq 200); do
  [[ $(wc -l < "$work/two-a-run/telemetry.csv.tmp" 2>/dev/null || echo 0) -ge 3 ]] && break
  sleep 0.05
done
"$bin/omni-bench" run fig9-forward --link lcm --name rtid --lcm-url "$url" > /dev/null 2>"$work/two-b.err"
second=$?
wait "$first"
first=$?
check "two benches on one robot: the second is refused, the first runs on (exit $first, $second)" bash -c "test $first -eq 0 && test $second -eq 2"
check "and the second is told why" grep -q "is being driven by another bench" "$work/two-b.err"

# 2b. Real time follows the robot's period: a case at 30 ms against a robot started at 15 ms plays
# its 3 s of robot time in 3 s of wall time (the pace was once fixed at start-up: 2x too fast).
cat > "$work/pace30.yaml" <<YAML
name: pace30
description: three seconds at a 30 ms firmware period
robot: $data/robots/paper.yaml
cases:
  - {name: slow, period_s: 0.03}
sequence:
  - {command: wheel_speeds, values: [0, 5, -5], until: {duration_s: 3}}
YAML
"$bin/omni-sim" --realtime --name pace --lcm-url "$url" 2>"$work/sim-pace.log" &
pids+=($!)
# lcm-logger stamps every telemetry with the wall clock as it arrives: the pace is the span of the
# run's ticks in wall time against their span in robot time, whatever the start-up cost.
lcm-logger --lcm-url="$url" -c 'pace/TELEMETRY' -f "$work/pace.lcmlog" 2>"$work/pace-logger.log" &
pace_logger=$!
pids+=($pace_logger)
sleep 1.0
"$bin/omni-bench" run "$work/pace30.yaml" --json --link lcm --name pace --lcm-url "$url" \
  --link-timeout 3 > "$work/pace.json" 2>"$work/pace.err"
status=$?
[[ $status -eq 0 ]] || { echo "the paced run said:"; cat "$work/pace.err"; }
sleep 0.2
kill -INT "$pace_logger"; wait "$pace_logger" 2>/dev/null
check "the 30 ms real-time run exits 0" test "$status" -eq 0
pace=$(/usr/bin/python3 - "$work/pace.json" "$work/pace.lcmlog" <<'PY'
import json, struct, sys
ticks = round(json.load(open(sys.argv[1]))["cases"][0]["metrics"]["duration_s"] / 0.03) + 1
data = open(sys.argv[2], "rb").read()
stamps, pos = [], 0
while pos + 28 <= len(data):  # lcm-logger's events: sync, number, utime, channel and data lengths
    sync, _, utime, clen, dlen = struct.unpack(">IqqII", data[pos:pos + 28])
    if sync != 0xEDA1DA01:
        break
    stamps.append(utime)
    pos += 28 + clen + dlen
run = stamps[-ticks:]  # the run's ticks are the last ones; those before the reset came at 15 ms
wall = (run[-1] - run[0]) * 1e-6
robot = (len(run) - 1) * 0.03
print(f"{wall / robot:.4f} {wall:.3f} {robot:.3f}")
PY
)
read -r ratio pace_wall pace_robot <<< "$pace"
check "3 s at 30 ms take 3 s of wall time within 5 % (robot ${pace_robot} s, wall ${pace_wall} s)" \
  bash -c "echo '$ratio >= 0.95 && $ratio <= 1.05' | bc | grep -q 1"

# 3. Ctrl-C: the bench stops the robot, writes what ran with the INCOMPLETE mark, exits 1.
"$bin/omni-sim" --realtime --name ci --lcm-url "$url" 2>"$work/sim-ci.log" &
pids+=($!)
sleep 0.3
"$bin/omni-bench" run fig9-forward --link lcm --name ci --lcm-url "$url" --out "$work/int-run" \
  > "$work/int.out" 2>"$work/int.err" &
bench=$!
sleep 1.0
kill -INT "$bench"
wait "$bench"
status=$?
check "interrupted run exits 1" test "$status" -eq 1
check "interrupted run leaves an INCOMPLETE mark" test -f "$work/int-run/INCOMPLETE"
check "interrupted run says why" grep -q "interrupted" "$work/int.err"
check "interrupted run leaves complete files, none half-written" bash -c \
  "test -s '$work/int-run/telemetry.csv' && test -s '$work/int-run/metrics.json' && test -z \"\$(find '$work/int-run' -name '*.tmp')\""

echo "$passed passed, $failed failed"
test "$failed" -eq 0
