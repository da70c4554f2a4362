#!/usr/bin/env bash
# omni-view under Xvfb: it starts, runs a scenario for a few seconds and writes a screenshot; the
# image is not blank and the robot is drawn where its pose says (the pixel at its projected position
# has the robot's colour). A team's scenario: every member and the ball drawn where they are, each
# member in its own colour; its world standing for teleop, and served on the bus (omni-sim --world) with
# its ball. Two robots on the bus watched at once. A user's own scenario file on its own robot file: the list selects it,
# the sliders start at that robot's gains, and its arena wall is drawn where the file puts it. Also
# attached to omni-sim over LCM (real time and lockstep) and replaying an LCM log.
# Usage: viewer_test.sh BIN_DIR DATA_DIR WORK_DIR   (ctest runs it under unshare -n)
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/check_lib.sh"
start_bus_test "$1" "$2" "$3"
# The checks' shared reading of a screenshot (viewer_png.py, beside this script).
export PYTHONPATH="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)${PYTHONPATH:+:$PYTHONPATH}"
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

# 1. The in-process simulator with the view fixed on the origin: the robot has left it. It drives
# 0.6 m and stops, so that however slowly a loaded machine draws the 150 frames (the view is paced
# by the wall clock) it stays in the window: fig9-forward's 2.5 m left it on one such run.
cat >"$work/short.yaml" <<'YAML'
name: short
sequence:
  - {command: body_twist, values: [-0.4, 0, 0], until: {distance_m: 0.6}}
  - {command: stop, until: {duration_s: 600}}
YAML
view --sim --scenario "$work/short.yaml" --no-follow --frames 150 --screenshot "$work/sim.png" >"$work/sim.log" 2>&1
check "omni-view --sim exits 0" test $? -eq 0
check "the screenshot shows the robot where it is" check_image "$work/sim.png" 60
check "the robot has moved off the origin" /usr/bin/python3 -c "
import json; m = json.load(open('$work/sim.png.json')); assert abs(m['robot_pose'][0]) > 0.05, m['robot_pose']"

# 1b. A user's scenario file naming its own robot file (a wall 1 m below the origin, other gains).
cat >"$work/walled.yaml" <<'YAML'
name: walled
firmware: {kp: 0.2, ki: 0.4}
arena:
  boxes:
    - {x_m: 0, y_m: -1.0, half_width_m: 1.5, half_height_m: 0.05, angle_deg: 0}
YAML
cat >"$work/square.yaml" <<'YAML'
name: square
robot: walled.yaml
sequence:
  - {command: world_twist, speed_mps: 0.3, direction_deg: 0, until: {distance_m: 0.3, timeout_s: 5}}
  - {command: world_twist, speed_mps: 0.3, direction_deg: 90, until: {distance_m: 0.3, timeout_s: 5}}
  - {command: world_twist, speed_mps: 0.3, direction_deg: 180, until: {distance_m: 0.3, timeout_s: 5}}
  - {command: world_twist, speed_mps: 0.3, direction_deg: 270, until: {distance_m: 0.3, timeout_s: 5}}
YAML
view --sim --scenario "$work/square.yaml" --no-follow --frames 120 --screenshot "$work/square.png" >"$work/square.log" 2>&1
check "omni-view --sim --scenario FILE exits 0" test $? -eq 0
check "the square's screenshot shows the robot where it is" check_image "$work/square.png" 30
check "the list selects the user's scenario, the sliders hold its robot's gains" /usr/bin/python3 -c "
import json; m = json.load(open('$work/square.png.json'))
assert m['scenario_path'] == '$work/square.yaml' and m['scenario'].startswith('square'), (m['scenario'], m['scenario_path'])
g = m['gains']; assert g['known'] and abs(g['kp'] - 0.2) < 1e-6 and abs(g['ki'] - 0.4) < 1e-6, g"
check "the robot file's wall is drawn where it stands" /usr/bin/python3 - "$work/square.png" <<'PY'
import sys
from viewer_png import load, near, projector
img, m = load(sys.argv[1])
pixel = projector(m)
want = m["wall_colour"]
is_wall = lambda c: near(c, want)
for x in (-1.2, 0.0, 1.2):  # along the wall, from the file: y = -1.0, 3 m long
    px, py = pixel(x, -1.0)
    assert is_wall(img[py, px]), f"({x}, -1.0) at {px},{py} is {list(img[py, px])}, the wall is {want}"
px, py = pixel(0.0, -1.2)  # 0.15 m beyond its 0.05 m half height: floor
assert not is_wall(img[py, px]), f"the floor at {px},{py} has the wall's colour"
print(f"wall at y = -1.0 m drawn at row {pixel(0, -1.0)[1]}")
PY

# 2. Attached to omni-sim over LCM, driving it by teleop is not needed: it shows what comes.
"$bin/omni-sim" --realtime --name v --lcm-url "$url" 2>"$work/omni-sim.log" &
pids+=($!)
sleep 0.3
view --link lcm --name v --lcm-url "$url" --frames 60 --screenshot "$work/lcm.png" >"$work/lcm.log" 2>&1
check "omni-view --link lcm exits 0" test $? -eq 0
check "the bus view shows the robot" check_image "$work/lcm.png" 10
check "the sliders hold the gains omni-sim sends" /usr/bin/python3 -c "
import json; g = json.load(open('$work/lcm.png.json'))['gains']
assert g['known'] and abs(g['kp'] - 0.1) < 1e-6 and abs(g['ki'] - 0.3) < 1e-6, g"

# 2b. A lockstep robot advances only when asked: the view asks, at the wall clock's pace.
"$bin/omni-sim" --lockstep --name ls --lcm-url "$url" 2>"$work/omni-sim-ls.log" &
pids+=($!)
sleep 0.3
view --link lcm --name ls --lcm-url "$url" --frames 60 --screenshot "$work/lockstep.png" >"$work/lockstep.log" 2>&1
check "omni-view steps a lockstep robot" check_image "$work/lockstep.png" 10

# 2c. Several robots on the bus watched at once (--name twice): each drawn in its own colour where
# its pose says (two omni-sim, real time, started 1.2 m apart).
printf 'sim:\n  start_pose: {x_m: -0.6, y_m: 0.3, theta_deg: 0}\n' >"$work/left.yaml"
printf 'sim:\n  start_pose: {x_m: 0.6, y_m: -0.3, theta_deg: 90}\n' >"$work/right.yaml"
"$bin/omni-sim" --realtime --name left --robot-config "$work/left.yaml" --lcm-url "$url" 2>"$work/omni-sim-left.log" &
pids+=($!)
"$bin/omni-sim" --realtime --name right --robot-config "$work/right.yaml" --lcm-url "$url" 2>"$work/omni-sim-right.log" &
pids+=($!)
sleep 0.3
view --link lcm --name left --name right --lcm-url "$url" --no-follow --frames 60 --screenshot "$work/two.png" >"$work/two.log" 2>&1
check "omni-view --link lcm --name a --name b exits 0" test $? -eq 0
check "the bus view of two robots shows each in its colour where it is" /usr/bin/python3 - "$work/two.png" <<'PY'
import sys
from viewer_png import members_where
members_where(sys.argv[1], ["left", "right"], [(-0.6, 0.3), (0.6, -0.3)])
PY

# 3. A recorded log.
view --log "$data/fuzz/corpus/fuzz_lcm_log/run.lcmlog" --name r --frames 60 --screenshot "$work/log.png" >"$work/log.log" 2>&1
check "omni-view --log exits 0" test $? -eq 0
check "the log view shows the robot" check_image "$work/log.png" 20

# 4. A team in one world: every member drawn in its own colour where its pose says, the ball too,
# and the selected member's on the panel; then the same world standing for teleop (--team).
cat >"$work/team.yaml" <<'YAML'
name: trio
robot: paper
team:
  - name: striker
    start_pose: {x_m: -1.2, y_m: 0, theta_deg: 0}
    sequence:
      - {command: body_twist, values: [0.4, 0, 0], until: {duration_s: 1.5}}
      - {command: stop, until: {duration_s: 600}}
  - name: keeper
    start_pose: {x_m: 1.0, y_m: 0.8, theta_deg: 90}
  - name: wing
    start_pose: {x_m: 0, y_m: -0.8, theta_deg: 0}
    sequence:
      - {command: body_twist, values: [0, 0.3, 0], until: {duration_s: 1}}
      - {command: stop, until: {duration_s: 600}}
ball: {x_m: -0.7, y_m: 0}
sequence:
  - {command: stop, until: {duration_s: 600}}
YAML
check_team() {  # check_team PNG: every member's colour at its pixel, the ball's at its, all apart
  /usr/bin/python3 - "$1" <<'PY'
import sys
from viewer_png import load, near, projector
png = sys.argv[1]
img, m = load(png)
pixel = projector(m)
members = m["members"]
assert len(members) == 3, [x["name"] for x in members]
assert [x["name"] for x in members] == ["striker", "keeper", "wing"], members
colours = [tuple(x["colour"]) for x in members]
assert len(set(colours)) == 3, colours
for x in members:
    assert x["ticks"] > 10, x
    px, py = pixel(x["pose"][0], x["pose"][1])
    got = img[py, px]
    assert near(got, x["colour"]), f"{x['name']} at {px},{py} is {list(got)}, its colour {x['colour']}"
    for other in colours:  # no other member's colour at its centre
        if other != tuple(x["colour"]):
            assert not near(got, other), x["name"]
ball = m.get("ball")
assert ball, "no ball in the screenshot's record"
bx, by = pixel(*ball["position"])
assert near(img[by, bx], ball["colour"]), f"the ball at {bx},{by} is {list(img[by, bx])}, its colour {ball['colour']}"
print(png, [(x["name"], x["ticks"]) for x in members], "ball", ball["position"])
PY
}
# At 4x real time: 150 frames drawn as fast as Xvfb takes them (about 110 a second here) are then
# 5 s of the robots' time or more, past the striker's push (it reaches the ball at about 1.4 s).
view --sim --scenario "$work/team.yaml" --speed 4 --no-follow --frames 150 --screenshot "$work/team.png" >"$work/team.log" 2>&1
check "omni-view --sim --scenario TEAM exits 0" test $? -eq 0
check "the team's screenshot shows every robot and the ball where they are" check_team "$work/team.png"
check "the team's movers moved, the striker pushed the ball, their true paths are drawn" /usr/bin/python3 -c "
import json; m = json.load(open('$work/team.png.json')); s, k, w = m['members']
assert s['pose'][0] > -1.0 and w['pose'][1] > -0.77, (s['pose'], w['pose'])  # omni-bench run: -0.856, -0.714
assert abs(k['pose'][0] - 1.0) < 1e-3 and abs(k['pose'][1] - 0.8) < 1e-3, k['pose']
assert m['ball']['position'][0] > -0.65, m['ball']
assert s['truth_points'] > 10 and s['odometry_points'] > 10 and m['ball']['path_points'] > 2, m
assert m['selected'] == 0 and m['robot_colour'] == s['colour'], m['selected']"
view --sim --team "$work/team.yaml" --no-follow --frames 30 --screenshot "$work/stand.png" >"$work/stand.log" 2>&1
check "omni-view --sim --team FILE exits 0" test $? -eq 0
check "the standing team's screenshot shows every robot and the ball" check_team "$work/stand.png"
check "the standing team is at its start poses" /usr/bin/python3 -c "
import json; m = json.load(open('$work/stand.png.json')); s, k, w = m['members']
assert abs(s['pose'][0] + 1.2) < 1e-3 and abs(w['pose'][1] + 0.8) < 1e-3, (s['pose'], w['pose'])
assert abs(m['ball']['position'][0] + 0.7) < 1e-6, m['ball']"

# 4b. The same team's world served on the bus (omni-sim --world, real time, no bench driving it),
# its three members watched at once: each in its colour where it stands, and the world's ball, read
# from the world's world_t, where the file puts it.
"$bin/omni-sim" --world "$work/team.yaml" --name field --lcm-url "$url" 2>"$work/omni-sim-world.log" &
pids+=($!)
sleep 0.5
view --link lcm --name field/striker --name field/keeper --name field/wing --lcm-url "$url" --no-follow \
  --frames 60 --screenshot "$work/world.png" >"$work/world.log" 2>&1
check "omni-view watching a world's three members on the bus exits 0" test $? -eq 0
check "the bus view of a team's world shows its members and its ball where they stand" /usr/bin/python3 - "$work/world.png" <<'PY'
import sys
from viewer_png import members_where, near
img, m, pixel = members_where(sys.argv[1], ["field/striker", "field/keeper", "field/wing"],
                              [(-1.2, 0.0), (1.0, 0.8), (0.0, -0.8)])
ball = m.get("ball")
assert ball, "no ball in the screenshot's record"
assert abs(ball["position"][0] + 0.7) < 1e-3 and abs(ball["position"][1]) < 1e-3, ball
bx, by = pixel(*ball["position"])
assert near(img[by, bx], ball["colour"]), f"the ball at {bx},{by} is {list(img[by, bx])}"
print("ball", ball["position"])
PY

# 5. Bad input.
check "a scenario over --link lcm is exit 2 saying in process only" bash -c \
  "timeout 20 '$bin/omni-view' --link lcm --name x --scenario team-cross 2>&1 >/dev/null | grep -q 'in process only'; test \${PIPESTATUS[0]} -eq 2"
check "--team over --log is exit 2 saying in process only" bash -c \
  "timeout 20 '$bin/omni-view' --log '$work/team.yaml' --team team-cross 2>&1 >/dev/null | grep -q 'in process only'; test \${PIPESTATUS[0]} -eq 2"
check "--log with two --name is exit 2" bash -c \
  "timeout 20 '$bin/omni-view' --log '$work/team.yaml' --name a --name b 2>&1 >/dev/null | grep -q 'one robot'; test \${PIPESTATUS[0]} -eq 2"
check "--team of a robot's scenario is exit 2 saying it is no team's" bash -c \
  "timeout 20 '$bin/omni-view' --sim --team fig9-forward 2>&1 >/dev/null | grep -q 'not a team'; test \${PIPESTATUS[0]} -eq 2"
check "an unknown scenario is exit 2 naming it" bash -c \
  "timeout 20 '$bin/omni-view' --sim --scenario nowhere 2>&1 >/dev/null | grep -q nowhere; test \${PIPESTATUS[0]} -eq 2"
check "--screenshot without --frames is exit 2" bash -c \
  "timeout 20 '$bin/omni-view' --screenshot x.png 2>/dev/null; test \$? -eq 2"
echo "$passed passed, $failed failed"
test "$failed" -eq 0
