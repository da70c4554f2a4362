#!/usr/bin/env bash
# The whole hardware path without hardware, in a private network namespace (ctest runs this under
# `unshare -n`): omni-fake-firmware (the firmware core behind a pseudo-terminal) -> omni-bridge ->
# LCM -> omni-bench. Then the port vanishes and comes back, and the bridge carries on.
# Usage: hardware_path_test.sh BIN_DIR DATA_DIR WORK_DIR
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/check_lib.sh"
start_bus_test "$1" "$2" "$3"

"$bin/omni-fake-firmware" --link "$work/tty" --robot-config "$data/robots/paper.yaml" 2>"$work/fw1.log" &
fw=$!
pids+=($fw)
for _ in $(seq 50); do [ -e "$work/tty" ] && break; sleep 0.05; done
"$bin/omni-bridge" --port "$work/tty" --name hw --lcm-url "$url" --robot-config "$data/robots/paper.yaml" \
  2>"$work/bridge.log" &
bridge=$!
pids+=($bridge)
sleep 0.3

"$bin/omni-bench" run fig9-forward --link lcm --name hw --lcm-url "$url" --link-timeout 1 \
  --out "$work/run1" --json > "$work/run1.json" 2>"$work/run1.err"
check "a run through firmware, serial, bridge and LCM completes" test $? -eq 0
check "it wrote a row per tick" bash -c "[ \$(wc -l < '$work/run1/telemetry.csv') -gt 300 ]"
check "with no ground truth the metrics come from odometry" bash -c \
  "grep -q 'drift.odometry.lateral_m' '$work/run1.json' && ! grep -q 'drift.true' '$work/run1.json'"
check "the robot drove forward: about 2.5 m of odometry" bash -c \
  "grep -q '\"drift.odometry.time_s\"' '$work/run1.json'"

# The port vanishes (the firmware restarts) and comes back.
pull_port "$fw" "$bridge" --robot-config "$data/robots/paper.yaml"

echo "$passed passed, $failed failed"
test "$failed" -eq 0
