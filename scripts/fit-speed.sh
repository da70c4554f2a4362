#!/usr/bin/env bash
# Measures a fit of six values to three records (docs/performance.md, "Fitting"): a robot with
# hidden values runs tests/fit/excitation.yaml for CYCLES cycles (10 s each) at seeds 1, 2, 3; then
#   omni-bench fit --record r1 r2 r3 --free tolerances.motor_constant_scale motor.coulomb_friction_nm
#                  motor.viscous_friction_nm_s chassis.yaw_inertia_kg_m2 --robot-config robots/paper.yaml
# runs with --jobs 1 and with --jobs 2, each one's wall and CPU time, the speed-up, and whether the
# two fitted robots agree (they must: a fit does not depend on --jobs).
#
#   bash scripts/fit-speed.sh [CYCLES]      # default 2: three 20 s records
#   OMNI_BENCH=path/to/omni-bench picks another build.
set -euo pipefail

cycles=${1:-2}
if ! [[ "$cycles" =~ ^[1-9][0-9]*$ ]]; then
  echo "fit-speed.sh: CYCLES must be a positive integer, got '$cycles'" >&2
  exit 2
fi
root=$(cd "$(dirname "$0")/.." && pwd)
bench=${OMNI_BENCH:-$root/build/release/bin/omni-bench}
if [[ ! -x "$bench" ]]; then
  echo "fit-speed.sh: $bench not found; build first (bash scripts/build.sh release) or set OMNI_BENCH" >&2
  exit 2
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

sed -e 's/^name: .*/name: excitation-speed/' "$root/tests/fit/excitation.yaml" | grep -v '^cycles:' > "$work/scenario.yaml"
echo "cycles: $cycles" >> "$work/scenario.yaml"
cat > "$work/hidden.yaml" <<'ROBOT'
name: hidden
chassis: {yaw_inertia_kg_m2: 0.035}
motor: {coulomb_friction_nm: 0.03}
tolerances: {motor_constant_scale: [1.07, 0.95, 1.0]}
ROBOT
records=()
for seed in 1 2 3; do
  "$bench" run "$work/scenario.yaml" --robot-config "$work/hidden.yaml" --seed "$seed" --out "$work/r$seed" \
    > /dev/null 2> "$work/run.err" || { cat "$work/run.err" >&2; exit 1; }
  records+=("$work/r$seed/telemetry.csv")
done

# one_fit JOBS: prints "wall_s cpu_s evaluations" and leaves fit.json in $work/fit_JOBS.
one_fit() {
  local jobs=$1 t0 t1
  t0=$(date +%s.%N)
  /usr/bin/time -f "%U %S" -o "$work/time_$jobs" \
    "$bench" fit --record "${records[@]}" --free tolerances.motor_constant_scale motor.coulomb_friction_nm \
    motor.viscous_friction_nm_s chassis.yaw_inertia_kg_m2 --robot-config "$root/robots/paper.yaml" \
    --jobs "$jobs" --out "$work/fit_$jobs" --no-plots > "$work/out_$jobs.txt" 2> /dev/null
  t1=$(date +%s.%N)
  local evaluations
  evaluations=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['evaluations'])" "$work/fit_$jobs/fit.json")
  awk -v t0="$t0" -v t1="$t1" -v e="$evaluations" '{printf "%.2f %.2f %s\n", t1 - t0, $1 + $2, e}' "$work/time_$jobs"
}

echo "omni-bench fit: 6 values, 3 records of $((cycles * 10)) s, $(nproc) CPU(s)"
printf '%-5s %9s %9s %12s\n' jobs "wall s" "cpu s" evaluations
read -r w1 c1 e1 < <(one_fit 1)
printf '%-5s %9s %9s %12s\n' 1 "$w1" "$c1" "$e1"
read -r w2 c2 e2 < <(one_fit 2)
printf '%-5s %9s %9s %12s\n' 2 "$w2" "$c2" "$e2"
if ! cmp -s "$work/fit_1/robot.yaml" "$work/fit_2/robot.yaml"; then
  echo "fit-speed.sh: the --jobs 1 and --jobs 2 fitted robots differ" >&2
  exit 1
fi
awk -v w1="$w1" -v w2="$w2" 'BEGIN { printf "speed-up %.2fx wall; fitted robots identical\n", w1 / w2 }'
