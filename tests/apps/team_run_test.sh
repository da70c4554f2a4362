#!/usr/bin/env bash
# A team's scenario from the command line (docs/scenarios.md, "Teams"): omni-bench run team-cross
# --check passes its bands and writes a folder per robot (ball-push, a robot with a kicker, its); the folder's scenario.yaml reruns to the
# same numbers, also for a member of its own robot file (kept in the folder); a team's sweep
# summarises the team's metrics and keeps the robot files too; a team over a link and a bad team
# file are refused, naming why, and leave no folder.
# Usage: team_run_test.sh BIN_DIR SOURCE_DIR WORK_DIR
set -uo pipefail
bench="$1/omni-bench"
src=$2
work=$3
rm -rf "$work" && mkdir -p "$work"
source "$src/tests/apps/check_lib.sh"
passed=0
failed=0

"$bench" run team-cross --check --out "$work/cross" > "$work/cross.out" 2> "$work/cross.err"
check "run team-cross --check passes its bands" test $? -eq 0
check "the check judged the team's two bands" grep -q "check: 2 bands, 0 outside" "$work/cross.out"
for robot in north southwest southeast; do
  check "$robot has its folder: the robot that ran and its telemetry" \
    test -s "$work/cross/$robot/robot.yaml" -a -s "$work/cross/$robot/telemetry.csv"
done
"$bench" run team-cross --json > "$work/a.json" 2> /dev/null
"$bench" run "$work/cross/scenario.yaml" --json > "$work/b.json" 2> "$work/b.err"
check "the folder's scenario.yaml reruns to the same numbers" \
  python3 "$src/tests/golden/compare.py" "$work/a.json" "$work/b.json"

# A robot with a kicker (robots/paper-kicker.yaml) pushes the ball and kicks it: its bands hold,
# its folder's robot.yaml keeps the kicker, and the folder reruns to the same numbers.
"$bench" run ball-push --check --out "$work/push" > "$work/push.out" 2> "$work/push.err"
check "run ball-push --check passes its bands" test $? -eq 0
check "the check judged its six bands" grep -q "check: 6 bands, 0 outside" "$work/push.out"
check "the robot that ran has its kicker" grep -q "^kicker:" "$work/push/robot.yaml"
check "its scenario.yaml keeps the kick" grep -q "kick: true" "$work/push/scenario.yaml"
"$bench" run ball-push --json > "$work/p1.json" 2> /dev/null
"$bench" run "$work/push/scenario.yaml" --json > "$work/p2.json" 2> "$work/p2.err"
check "ball-push's folder reruns to the same numbers" \
  python3 "$src/tests/golden/compare.py" "$work/p1.json" "$work/p2.json"

# A team of two makes: the second robot its own file (its wheels 2 mm smaller in radius), kept in the folder.
mkdir -p "$work/mine"
sed -e 's/^  wheel_radius_m: 0.051/  wheel_radius_m: 0.049/' "$src/robots/paper.yaml" > "$work/mine/small.yaml"
check "the test's robot file differs from the paper's" grep -q "wheel_radius_m: 0.049" "$work/mine/small.yaml"
cat > "$work/mine/pair.yaml" <<'YAML'
name: pair
robot: paper
team:
  - name: big
    start_pose: {x_m: 0, y_m: 0, theta_deg: 0}
  - name: small
    robot: small.yaml
    start_pose: {x_m: 0, y_m: 1, theta_deg: 0}
sequence:
  - {command: body_twist, values: [0.4, 0, 0], until: {duration_s: 2}}
YAML
"$bench" run "$work/mine/pair.yaml" --out "$work/pair" --json > "$work/pair.json" 2> "$work/pair.err"
check "a team of two robot files runs" test $? -eq 0
check "the second's robot file is kept in its folder" grep -q "wheel_radius_m: 0.049" "$work/pair/small/robot-file.yaml"
check "and named by the folder's scenario.yaml" grep -q 'robot: "small/robot-file.yaml"' "$work/pair/scenario.yaml"
"$bench" run "$work/pair/scenario.yaml" --json > "$work/pair-again.json" 2> "$work/pair-again.err"
check "the folder reruns to the same numbers" python3 "$src/tests/golden/compare.py" "$work/pair.json" "$work/pair-again.json"
check "the two makes drove apart differently: their energies differ" python3 - "$work/pair.json" <<'PY'
import json, sys
cases = {c["name"]: c["metrics"] for c in json.load(open(sys.argv[1]))["cases"]}
print(cases["big"]["energy_j"], cases["small"]["energy_j"])
sys.exit(0 if cases["big"]["energy_j"] != cases["small"]["energy_j"] else 1)
PY

refused() {  # WHAT PATTERN COMMAND...
  local what=$1 pattern=$2
  shift 2
  "$@" > /dev/null 2> "$work/refused.err"
  local rc=$?
  check "$what: refused (exit $rc)" test $rc -ne 0
  check "$what: saying why" grep -q "$pattern" "$work/refused.err"
}
refused "a team over LCM with no world on the bus" "no robot answered on north/STATUS" \
  "$bench" run team-cross --link lcm --lcm-url memq:// --link-timeout 0.2 --out "$work/lcm"
check "and no folder is left" test ! -e "$work/lcm"
# A team's sweep: each run its whole team in a world of its own; the team's metrics summarised too.
"$bench" sweep team-cross --runs 3 --jobs 2 --out "$work/sweep" --json > "$work/sweep.json" 2> "$work/sweep.err"
check "sweep team-cross runs" test $? -eq 0
check "its summaries hold the team's and every robot's" python3 - "$work/sweep.json" <<'PY'
import json, sys
names = {s["name"] for s in json.load(open(sys.argv[1]))["summaries"]}
want = {"team/least_separation_m", "team/robot_contacts.count", "north/duration_s", "southeast/energy_j"}
print(sorted(want - names))
sys.exit(0 if want <= names else 1)
PY
check "its runs.csv has a column of the team's" grep -q "team/least_separation_m" "$work/sweep/runs.csv"
"$bench" sweep "$work/mine/pair.yaml" --runs 2 --out "$work/pair-sweep" > /dev/null 2> "$work/pair-sweep.err"
check "a team of two robot files sweeps" test $? -eq 0
check "the sweep folder keeps the second's robot file" \
  grep -q "wheel_radius_m: 0.049" "$work/pair-sweep/small/robot-file.yaml"
check "and its scenario.yaml names it" grep -q 'robot: "small/robot-file.yaml"' "$work/pair-sweep/scenario.yaml"
refused "a team's sweep over LCM" "a team's sweep runs in process only" "$bench" sweep team-cross --runs 2 --link lcm
sed -e 's/theta_deg: 0}$/theta_deg: 400}/' "$work/mine/pair.yaml" > "$work/mine/bad.yaml"
refused "a bad start pose" "bad.yaml:5:.*team\[0\].start_pose.theta_deg = 400" \
  "$bench" run "$work/mine/bad.yaml" --out "$work/bad"
check "and no folder is left" test ! -e "$work/bad"
# Members that cannot share a world, found before anything is written (run and sweep alike).
sed -e 's/^    robot: small.yaml/    robot: nosuch.yaml/' "$work/mine/pair.yaml" > "$work/mine/norobot.yaml"
refused "a member's robot file that is not there" "norobot.yaml: team\[1\] (small).robot: 'nosuch.yaml' names no robot file" \
  "$bench" run "$work/mine/norobot.yaml" --out "$work/norobot"
check "and no folder is left" test ! -e "$work/norobot"
sed -e 's/^  physics_dt_s: .*/  physics_dt_s: 0.0005/' "$work/mine/small.yaml" > "$work/mine/fine.yaml"
check "the test's fine-stepped robot differs" grep -q "physics_dt_s: 0.0005" "$work/mine/fine.yaml"
sed -e 's/^    robot: small.yaml/    robot: fine.yaml/' "$work/mine/pair.yaml" > "$work/mine/steps.yaml"
refused "members of two physics steps" "steps.yaml: team\[1\] (small): its robot's sim.physics_dt_s (0.0005 s)" \
  "$bench" run "$work/mine/steps.yaml" --out "$work/steps"
check "and no folder is left" test ! -e "$work/steps"
"$bench" sweep "$work/mine/steps.yaml" --runs 4 --jobs 2 --out "$work/steps-sweep" > /dev/null 2> "$work/refused.err"
check "sweeping them is refused as a bad input (exit 2, not a crash)" test $? -eq 2
check "saying why" grep -q "a team steps together" "$work/refused.err"
check "and no folder is left" test ! -e "$work/steps-sweep"
sed -e 's/y_m: 1, theta_deg: 0}/y_m: 0.2, theta_deg: 0}/' "$work/mine/pair.yaml" > "$work/mine/overlap.yaml"
refused "robots that start overlapping" "team\[1\] (small).start_pose: 0.2 m from team\[0\]'s centre" \
  "$bench" run "$work/mine/overlap.yaml"
{ cat "$work/mine/pair.yaml"; echo "ball: {x_m: 0.05, y_m: 0}"; } > "$work/mine/ball-inside.yaml"
refused "a ball that starts inside a robot" "ball-inside.yaml: ball: the ball at (0.05, 0) m is 0.05 m from team\[0\]'s centre" \
  "$bench" run "$work/mine/ball-inside.yaml"
# A member's own robot file is read for what it left to the defaults and what is unlikely in it,
# as the scenario's robot is (found by the new-user trial: a coarse encoder said nothing).
sed -e "s/^  pulses_per_motor_rev: .*/  pulses_per_motor_rev: 1/" "$work/mine/small.yaml" > "$work/mine/coarse.yaml"
check "the test's coarse robot differs" grep -q "pulses_per_motor_rev: 1$" "$work/mine/coarse.yaml"
sed -e 's/^    robot: small.yaml/    robot: coarse.yaml/' "$work/mine/pair.yaml" > "$work/mine/coarse-pair.yaml"
"$bench" run "$work/mine/coarse-pair.yaml" > /dev/null 2> "$work/coarse.err"
check "a member's own robot file's warnings are said" grep -q "warning: .*coarse.yaml: encoder: at the motor.s top speed" "$work/coarse.err"

# A robot's record of a team's run is not a robot's run of its own: analyze, fit and budget say so.
refused "analyze of a member's telemetry" "a robot's record of a team's run" \
  "$bench" analyze "$work/cross/north/telemetry.csv"
refused "fit on a member's telemetry" "a robot's record of a team's run" \
  "$bench" fit --record "$work/cross/north/telemetry.csv" --free traction.mu --out "$work/fit"
check "and no folder is left" test ! -e "$work/fit"
refused "budget of a team's scenario" "omni-bench budget takes a robot's scenario, not a team's" \
  "$bench" budget team-cross --out "$work/budget"
check "and no folder is left" test ! -e "$work/budget"
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
