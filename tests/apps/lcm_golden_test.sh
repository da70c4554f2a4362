#!/usr/bin/env bash
# Every shipped scenario over LCM in lockstep against omni-sim gives the stored in-process table
# (tests/golden/) bit for bit. Runs in a private network namespace (ctest: unshare -n).
# Usage: lcm_golden_test.sh BIN_DIR DATA_DIR WORK_DIR
set -uo pipefail

source "$(dirname "${BASH_SOURCE[0]}")/check_lib.sh"
start_bus_test "$1" "$2" "$3"

"$bin/omni-sim" --lockstep --name g --lcm-url "$url" --robot-config "$data/robots/paper.yaml" \
  2>"$work/sim.log" &
pids+=($!)
sleep 0.3
OMNI_GOLDEN_LINK="--link lcm --lockstep --name g --lcm-url $url --link-timeout 3" \
  bash "$data/tests/golden/run_all.sh" "$bin" "$data/tests/golden" "$work/runs"
