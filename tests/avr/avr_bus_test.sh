#!/usr/bin/env bash
# The sketch's own binary on the bus, in a private network namespace (ctest runs this under
# `unshare -n`): omni-sim --avr in lockstep gives the in-process --link avr run's metrics exactly;
# and the hardware path with the emulated board behind a pseudo-terminal (omni-fake-firmware --avr
# -> omni-bridge -> LCM -> omni-bench) completes a run in real time, as the real robot would.
# Usage: avr_bus_test.sh BIN_DIR DATA_DIR WORK_DIR
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../apps/check_lib.sh"
start_bus_test "$1" "$2" "$3"

"$bin/omni-sim" --lockstep --avr built --name board --lcm-url "$url" 2>"$work/sim.log" &
sim=$!
pids+=($sim)
sleep 0.5
# A lockstep request waits --link-timeout for its reply: 3 s, as the other lockstep tests, since
# under a loaded CI the default 0.5 s once ran out on a reset (the stop-35 CI run).
"$bin/omni-bench" run fig9-forward --link lcm --lockstep --name board --lcm-url "$url" --seed 3 \
  --link-timeout 3 --json > "$work/lcm.json" 2>"$work/lcm.err"
rc=$?
[ $rc -eq 0 ] || cat "$work/lcm.err"
check "a lockstep run against omni-sim --avr completes" test $rc -eq 0
"$bin/omni-bench" run fig9-forward --link avr --seed 3 --json > "$work/inproc.json" 2>"$work/inproc.err"
check "the same run in process completes" test $? -eq 0
check "over LCM in lockstep it gives the in-process metrics exactly (the board.* ones stay in process)" \
  python3 - "$work/lcm.json" "$work/inproc.json" <<'PY'
import json, sys
a = json.load(open(sys.argv[1]))["cases"][0]["metrics"]
b = {k: v for k, v in json.load(open(sys.argv[2]))["cases"][0]["metrics"].items() if not k.startswith("board.")}
bad = [(k, a.get(k), v) for k, v in b.items() if a.get(k) != v]
print(bad[:5])
sys.exit(1 if bad or len(b) < 10 else 0)
PY
check "omni-sim says which firmware it runs" grep -q "emulated ATmega2560" "$work/sim.log"
# Four cases: four resets, each a fresh board booted from reset, as in process.
"$bin/omni-bench" run table3-limits --link lcm --lockstep --name board --lcm-url "$url" \
  --link-timeout 3 --json > "$work/lcm3.json" 2>"$work/lcm3.err" || cat "$work/lcm3.err"
"$bin/omni-bench" run table3-limits --link avr --json > "$work/inproc3.json" 2>"$work/inproc3.err"
check "a reset over the bus starts a fresh board: table3-limits' four cases equal the in-process ones" \
  python3 - "$work/lcm3.json" "$work/inproc3.json" <<'PY'
import json, sys
a = {c["name"]: c["metrics"] for c in json.load(open(sys.argv[1]))["cases"]}
b = {c["name"]: {k: v for k, v in c["metrics"].items() if not k.startswith("board.")}
     for c in json.load(open(sys.argv[2]))["cases"]}
bad = [(n, k) for n in b for k, v in b[n].items() if a.get(n, {}).get(k) != v]
print(len(b), "cases;", bad[:5])
sys.exit(1 if bad or len(b) != 4 else 0)
PY
kill "$sim"; wait "$sim" 2>/dev/null

"$bin/omni-fake-firmware" --link "$work/tty" --avr built --duration 40 2>"$work/fw.log" &
fw=$!
pids+=($fw)
for _ in $(seq 50); do [ -e "$work/tty" ] && break; sleep 0.05; done
"$bin/omni-bridge" --port "$work/tty" --name hw --lcm-url "$url" 2>"$work/bridge.log" &
bridge=$!
pids+=($bridge)
sleep 0.3
"$bin/omni-bench" run fig9-forward --link lcm --name hw --lcm-url "$url" --link-timeout 1 \
  --json > "$work/hw.json" 2>"$work/hw.err"
check "a real-time run through the emulated board, the pseudo-terminal, the bridge and LCM completes" \
  test $? -eq 0
check "its odometry saw the robot drive 2.5 m forward" python3 - "$work/hw.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))["cases"][0]["metrics"]
print(m.get("drift.at_distance_m"), m.get("drift.odometry.lateral_m"))
sys.exit(0 if m.get("drift.at_distance_m") == 2.5 and abs(m["drift.odometry.lateral_m"]) < 0.2 else 1)
PY
# The board's port vanishes and comes back (a USB cable pulled, a board that resets as its port
# opens): the new board boots from reset.
pull_port "$fw" "$bridge" --avr built --duration 40
# The frame in flight when the port vanished may be cut; no other.
check "the bridge read no bad frame from the board but the one the pulled port cut" \
  grep -Eq " [01] bad frames" "$work/bridge.log"

echo "$passed passed, $failed failed"
test "$failed" -eq 0
