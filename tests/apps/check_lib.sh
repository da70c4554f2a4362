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
