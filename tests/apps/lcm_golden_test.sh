#!/usr/bin/env bash
# Every shipped scenario over LCM in lockstep against omni-sim gives the stored in-process table
# (tests/golden/) bit for bit. Runs in a private network namespace (ctest: unshare -n).
# Usage: lcm_golden_test.sh BIN_DIR DATA_DIR WORK_DIR
set -uo pipefail

source "$(dirname "${BASH_SOURCE[0]}")/check_lib.sh"
start_bus_test "$1" "$2" "$3"

# No --robot-config: omni-sim's default robot must be the bench's (robots/paper.yaml); the built-in
# perfect robot once stood in for it under the same name and gave 0.001 m of Fig. 9 drift for 0.130.
"$bin/omni-sim" --lockstep --name g --lcm-url "$url" 2>"$work/sim.log" &
pids+=($!)
sleep 0.3
OMNI_GOLDEN_LINK="--link lcm --lockstep --name g --lcm-url $url --link-timeout 3" \
  bash "$data/tests/golden/run_all.sh" "$bin" "$data/tests/golden" "$work/runs"
