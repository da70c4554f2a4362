#!/usr/bin/env bash
# A team's world over real UDP multicast, in a private network namespace (ctest runs this under
# `unshare -n`): omni-sim --world serves team-cross's three robots in one world.
#   1. omni-bench run over LCM in lockstep gives the in-process metrics exactly, and its run folder
#      records each member's robot as the robot described itself.
#   2. In real time the run completes within its bands.
#   3. Refusals: a member driven alone, a world that is not a team's, a team on emulated boards.
# Usage: lcm_team_world_test.sh BIN_DIR DATA_DIR WORK_DIR
set -uo pipefail

source "$(dirname "${BASH_SOURCE[0]}")/check_lib.sh"
start_bus_test "$1" "$2" "$3"

# 1. Lockstep equals in-process.
"$bin/omni-sim" --world team-cross --lockstep --name field --lcm-url "$url" 2>"$work/sim.log" &
pids+=($!)
"$bin/omni-bench" run team-cross --json --out "$work/direct-run" > "$work/direct.json"
"$bin/omni-bench" run team-cross --json --link lcm --name field --lockstep --lcm-url "$url" \
  --link-timeout 3 --out "$work/lcm-run" > "$work/lcm.json" 2>"$work/lcm.err"
status=$?
check "a team's lockstep run over LCM exits 0" test $status -eq 0
[[ $status -eq 0 ]] || { echo "its stderr:"; cat "$work/lcm.err"; echo "omni-sim's:"; cat "$work/sim.log"; }
check "its metrics equal the in-process metrics" same_metrics "$work/direct.json" "$work/lcm.json"
check "the report says the world served it" grep -q '"firmware": "a team.s world on the bus, served by omni-sim --world' "$work/lcm.json"
members=$(python3 -c "import json,sys; print(' '.join(c['name'] for c in json.load(open(sys.argv[1]))['cases'] if c['name'] != 'team'))" "$work/direct.json")
check "the team has its three members" test "$(wc -w <<<"$members")" -eq 3
for member in $members; do
  check "member $member's telemetry is the in-process run's" cmp -s "$work/direct-run/$member/telemetry.csv" "$work/lcm-run/$member/telemetry.csv"
  check "member $member's robot.yaml (as the robot described itself) is the in-process run's" \
    cmp -s "$work/direct-run/$member/robot.yaml" "$work/lcm-run/$member/robot.yaml"
done
check "the world's members are named in omni-sim's start line" grep -q "field/" "$work/sim.log"

# A member is never driven alone.
"$bin/omni-bench" run fig9-forward --link lcm --name field/north --lockstep --lcm-url "$url" \
  --link-timeout 2 > /dev/null 2>"$work/alone.err"
check "a member run alone is refused" test $? -ne 0
check "the refusal says it is a member of the world" grep -q "is a member of the team's world 'field'" "$work/alone.err"
# A robot's run given the world's name, not a member's: no robot answers to it, and the refusal
# names the members heard on the bus, as --name takes them.
"$bin/omni-bench" run fig9-forward --link lcm --name field --lockstep --lcm-url "$url" \
  --link-timeout 1.5 > /dev/null 2>"$work/world-name.err"
check "a run on the world's name is refused" test $? -ne 0
check "the refusal names the members heard on the bus" \
  grep -q "robots heard on the bus, by the name to give: field/north, field/southeast, field/southwest" "$work/world-name.err"
kill "${pids[-1]}"; wait "${pids[-1]}" 2>/dev/null
check "omni-sim --world stopped cleanly" grep -q "stopped after" "$work/sim.log"

# 2. Real time: the world ticks by the wall clock and the run holds its bands.
"$bin/omni-sim" --world team-cross --lcm-url "$url" 2>"$work/sim-rt.log" &
pids+=($!)
"$bin/omni-bench" run team-cross --check --link lcm --lcm-url "$url" --link-timeout 3 \
  > "$work/rt.out" 2>"$work/rt.err"
status=$?
check "a team's real-time run over LCM holds its bands" test $status -eq 0
[[ $status -eq 0 ]] || { echo "its stderr:"; cat "$work/rt.err"; cat "$work/rt.out"; echo "omni-sim's:"; cat "$work/sim-rt.log"; }
kill -INT "${pids[-1]}"; wait "${pids[-1]}" 2>/dev/null
check "omni-sim --world said its real-time pace" grep -q "steps with a tick began after their instants" "$work/sim-rt.log"

# The world stops mid-run: the bench stops within its link timeout and writes what it has.
"$bin/omni-sim" --world team-cross --lcm-url "$url" 2>"$work/sim-gone.log" &
gone=$!
pids+=($gone)
( sleep 3; kill -INT "$gone" ) &
"$bin/omni-bench" run team-cross --link lcm --lcm-url "$url" --link-timeout 1 --out "$work/gone" \
  > "$work/gone.out" 2>"$work/gone.err"
check "a run whose world stops exits 1" test $? -eq 1
check "it says the world stopped answering" grep -q "did not answer within" "$work/gone.err"
check "and writes what it has, marked INCOMPLETE" bash -c "test -e '$work/gone/INCOMPLETE' && test -s '$work/gone/metrics.json' && test -s '$work/gone/north/telemetry.csv'"
wait "$gone" 2>/dev/null

# 3. Refusals.
"$bin/omni-sim" --world fig9-forward --lcm-url "$url" --duration 1 2>"$work/notteam.err"
check "a world that is not a team's is refused" test $? -ne 0
check "naming the file and what is missing" grep -q "fig9-forward.yaml: not a team's scenario" "$work/notteam.err"
"$bin/omni-sim" --world team-cross --seed 3 --lcm-url "$url" --duration 1 2>"$work/seed.err"
check "--world with --seed is refused" test $? -ne 0
"$bin/omni-bench" run team-cross --link avr > /dev/null 2>"$work/avr.err"
check "a team on emulated boards is refused" bash -c "test $? -ne 0 && grep -q 'not on emulated boards' '$work/avr.err'"

echo "$passed passed, $failed failed"
[[ $failed -eq 0 ]]
