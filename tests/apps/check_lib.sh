# Shared by the cross-process test scripts: check NAME COMMAND... counts and prints one result; and
# the private network namespace's loopback with multicast routed on it.
passed=0
failed=0
check() {
  local name=$1
  shift
  if "$@"; then echo "ok: $name"; passed=$((passed + 1)); else echo "FAILED: $name"; failed=$((failed + 1)); fi
}
setup_loopback_multicast() {
  ip link set lo up && ip route add 224.0.0.0/4 dev lo || { echo "cannot set up loopback multicast"; exit 1; }
}
# The start of a test on the bus: start_bus_test BIN_DIR DATA_DIR WORK_DIR sets bin, data and work
# (emptied), the loopback multicast, and url, the LCM provider on it.
start_bus_test() {
  bin=$1
  data=$2
  work=$3
  rm -rf "$work" && mkdir -p "$work"
  setup_loopback_multicast
  url="udpm://239.255.76.67:7667?ttl=0"
}
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null; wait "$p" 2>/dev/null; done; }
trap cleanup EXIT
# The hardware path's port vanishes and comes back: pull_port FW_PID BRIDGE_PID FIRMWARE_ARGS...
# kills the firmware behind the port, checks the bridge survives, starts the firmware again with
# FIRMWARE_ARGS (omni-fake-firmware's), runs fig9-forward through the bridge (robot name hw), checks
# it completes, stops the bridge and checks it counted the reconnect.
pull_port() {
  local fw=$1 bridge=$2
  shift 2
  kill "$fw"; wait "$fw" 2>/dev/null
  sleep 1.0
  check "the bridge survives the port vanishing" kill -0 "$bridge"
  "$bin/omni-fake-firmware" --link "$work/tty" "$@" 2>"$work/fw2.log" &
  pids+=($!)
  sleep 1.0
  "$bin/omni-bench" run fig9-forward --link lcm --name hw --lcm-url "$url" --link-timeout 1 \
    > "$work/run2.out" 2>"$work/run2.err"
  check "after the port came back a run completes again" test $? -eq 0
  kill -INT "$bridge"; wait "$bridge" 2>/dev/null
  check "the bridge counted a reconnect" grep -q "1 reconnects" "$work/bridge.log"
}
# same_metrics A.json B.json: the two metrics.json are equal but for "firmware" (what ran it, which
# is meant to differ between a run in process and over LCM, or a run and its recording).
same_metrics() {
  python3 - "$1" "$2" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
for d in (a, b):
    d.pop("firmware", None)
sys.exit(0 if a == b else 1)
PY
}
