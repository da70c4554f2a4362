#!/usr/bin/env bash
# omni-view under Xvfb: it starts, runs a scenario for a few seconds and writes a screenshot; the
# image is not blank and the robot is drawn where its pose says (the pixel at its projected position
# has the robot's colour). Also attached to omni-sim over LCM and replaying an LCM log.
# Usage: viewer_test.sh BIN_DIR DATA_DIR WORK_DIR   (ctest runs it under unshare -n)
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/check_lib.sh"
start_bus_test "$1" "$2" "$3"
view() { timeout 120 xvfb-run -a -s "-screen 0 1280x800x24" "$bin/omni-view" "$@"; }

check_image() {  # check_image PNG MIN_TICKS: not blank, robot colour at its projected pixel
  /usr/bin/python3 - "$1" "$2" <<'PY'
import json, sys
import matplotlib.image as mpimg
png, min_ticks = sys.argv[1], int(sys.argv[2])
img = (mpimg.imread(png)[:, :, :3] * 255).round().astype(int)
meta = json.load(open(png + ".json"))
h, w, _ = img.shape
assert (w, h) == (meta["width"], meta["height"]), "size"
colours = len({tuple(p) for p in img.reshape(-1, 3)[::7]})
assert colours > 20, f"blank: {colours} colours"
assert meta["ticks"] >= min_ticks, f"only {meta['ticks']} ticks shown"
# The projection, worked here from its parameters (docs/viewer.md), not taken from the viewer.
x, y, _ = meta["robot_pose"]
p = meta["projection"]
rx, ry, rw, rh = p["region_px"]
px = rx + rw / 2 + (x - p["centre_m"][0]) * p["pixels_per_m"]
py = ry + rh / 2 - (y - p["centre_m"][1]) * p["pixels_per_m"]
assert abs(px - meta["robot_pixel"][0]) < 0.5 and abs(py - meta["robot_pixel"][1]) < 0.5, "projection"
got = img[int(round(py)), int(round(px))]
want = meta["robot_colour"]
assert all(abs(int(a) - int(b)) <= 8 for a, b in zip(got, want)), f"pixel {px:.0f},{py:.0f} is {list(got)}, robot is {want}"
# And just outside the body (0.3 m away, beyond its 0.15 m radius) it is not the robot's colour.
off = img[int(round(py)), int(round(px + 0.3 * p["pixels_per_m"]))]
assert any(abs(int(a) - int(b)) > 8 for a, b in zip(off, want)), "the robot is everywhere"
print(f"{png}: {colours} colours, {meta['ticks']} ticks, robot at ({px:.0f}, {py:.0f}) = {list(got)}")
PY
}

# 1. The in-process simulator running fig9 with the view fixed on the origin: the robot has left it.
view --sim --scenario fig9-forward --no-follow --frames 150 --screenshot "$work/sim.png" >"$work/sim.log" 2>&1
check "omni-view --sim exits 0" test $? -eq 0
check "the screenshot shows the robot where it is" check_image "$work/sim.png" 30
check "the robot has moved off the origin" /usr/bin/python3 -c "
import json; m = json.load(open('$work/sim.png.json')); assert abs(m['robot_pose'][0]) > 0.05, m['robot_pose']"

# 2. Attached to omni-sim over LCM, driving it by teleop is not needed: it shows what comes.
"$bin/omni-sim" --realtime --name v --lcm-url "$url" 2>"$work/omni-sim.log" &
pids+=($!)
sleep 0.3
view --link lcm --name v --lcm-url "$url" --frames 60 --screenshot "$work/lcm.png" >"$work/lcm.log" 2>&1
check "omni-view --link lcm exits 0" test $? -eq 0
check "the bus view shows the robot" check_image "$work/lcm.png" 10

# 2b. A lockstep robot advances only when asked: the view asks, at the wall clock's pace.
"$bin/omni-sim" --lockstep --name ls --lcm-url "$url" 2>"$work/omni-sim-ls.log" &
pids+=($!)
sleep 0.3
view --link lcm --name ls --lcm-url "$url" --frames 60 --screenshot "$work/lockstep.png" >"$work/lockstep.log" 2>&1
check "omni-view steps a lockstep robot" check_image "$work/lockstep.png" 10

# 3. A recorded log.
view --log "$data/fuzz/corpus/fuzz_lcm_log/run.lcmlog" --name r --frames 60 --screenshot "$work/log.png" >"$work/log.log" 2>&1
check "omni-view --log exits 0" test $? -eq 0
check "the log view shows the robot" check_image "$work/log.png" 20

# 4. Bad input.
check "an unknown scenario is exit 2 naming it" bash -c \
  "timeout 20 '$bin/omni-view' --sim --scenario nowhere 2>&1 >/dev/null | grep -q nowhere; test \${PIPESTATUS[0]} -eq 2"
check "--screenshot without --frames is exit 2" bash -c \
  "timeout 20 '$bin/omni-view' --screenshot x.png 2>/dev/null; test \$? -eq 2"
echo "$passed passed, $failed failed"
test "$failed" -eq 0
