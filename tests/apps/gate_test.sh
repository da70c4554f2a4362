#!/usr/bin/env bash
# A scenario's expect: bands as a CI gate (docs/scenarios.md, "Expectations"): run --check exits 0
# inside every band, 1 outside one or with a metric that has no number, 2 for a band on a metric the
# scenario does not give; sweep --check judges a statistic; run, sweep and paper --junit write
# reports that xmllint validates against tests/apps/junit.xsd.
# Usage: gate_test.sh XMLLINT BIN_DIR SOURCE_DIR WORK_DIR
set -uo pipefail
xmllint=$1
bench="$2/omni-bench"
src=$3
work=$4
if ! [ -x "$xmllint" ]; then
  echo "xmllint is missing (bash scripts/setup.sh installs libxml2-utils): not run"
  exit 77
fi
rm -rf "$work" && mkdir -p "$work"
status=0
fail() { echo "FAILED: $*"; status=1; }
ok() { echo "ok: $*"; }

# fig9-forward with bands: its true drift is 0.149 m, its odometry's -0.052 m.
scenario() {  # NAME BANDS...
  local name=$1
  shift
  sed -e "s/^name: fig9-forward/name: $name/" -e 's/^robot: paper/robot: paper/' "$src/scenarios/fig9-forward.yaml" \
    > "$work/$name.yaml"
  printf 'expect:\n' >> "$work/$name.yaml"
  for band in "$@"; do printf '  %s\n' "$band" >> "$work/$name.yaml"; done
}
scenario inside "drift.true.lateral_m: [0.1, 0.2]" "duration_s: [0, 60]" "p95: {drift.true.lateral_m: [0.1, 0.2]}"
scenario outside "drift.true.lateral_m: [0.1, 0.2]" "drift.odometry.lateral_m: [0, 0.02]"
scenario unmeasured "step.true.rise_time_s: [0, 1]"
scenario unknown "cycle_error.true.mean_cm: [0, 4.5]"
# A band whose metric the run leaves without a number: the drift is read at 9 m, never reached.
sed -e 's/at_distance_m: 2.5/at_distance_m: 9/' "$work/inside.yaml" | sed -e 's/^name: inside/name: never/' > "$work/never.yaml"

expect_exit() {  # WANT WHAT COMMAND...
  local want=$1 what=$2
  shift 2
  "$@" > "$work/out.txt" 2> "$work/err.txt"
  local got=$?
  if [ "$got" -eq "$want" ]; then ok "$what: exit $got"; else fail "$what: exit $got, wanted $want"; cat "$work/err.txt"; fi
}
expect_exit 0 "run --check, inside every band" "$bench" run "$work/inside.yaml" --check --junit "$work/inside.xml"
grep -q "check: 2 bands, 0 outside" "$work/out.txt" || fail "the inside run does not say its bands"
expect_exit 1 "run --check, outside one band" "$bench" run "$work/outside.yaml" --check --junit "$work/outside.xml"
grep -q "FAILED case default: drift.odometry.lateral_m = " "$work/out.txt" || fail "the failed band is not printed"
expect_exit 0 "run without --check, outside one band" "$bench" run "$work/outside.yaml"
expect_exit 1 "run --check, a metric without a number" "$bench" run "$work/never.yaml" --check
grep -q "no number" "$work/out.txt" || fail "the band without a number does not say why"
expect_exit 2 "a band on a metric the scenario does not give" "$bench" run "$work/unknown.yaml" --check
grep -q "expect.cycle_error.true.mean_cm: not a metric of case default" "$work/err.txt" || fail "the unknown metric is not named"
expect_exit 2 "a band on a metric of a family the scenario has not asked for" "$bench" run "$work/unmeasured.yaml" --check
expect_exit 2 "run --check on a scenario without bands" "$bench" run fig9-forward --check
grep -q "no expect: bands" "$work/err.txt" || fail "--check without bands does not say so"
expect_exit 0 "sweep --check, a statistic inside its band" "$bench" sweep "$work/inside.yaml" --runs 3 --check \
  --junit "$work/sweep.xml"
grep -q "check: 1 band, 0 outside" "$work/out.txt" || fail "the sweep does not say its band"
expect_exit 0 "paper --junit" "$bench" paper --junit "$work/paper.xml"

for report in inside outside sweep paper; do
  if "$xmllint" --noout --schema "$src/tests/apps/junit.xsd" "$work/$report.xml" 2> "$work/xmllint.txt"; then
    ok "$report.xml is a valid JUnit report"
  else
    fail "$report.xml is not a valid JUnit report: $(cat "$work/xmllint.txt")"
  fi
done
# Only a sweep's bands, judged by run --check: said, with the command that judges them; a statistic
# not known is named with the known ones.
scenario sweeponly "p95: {drift.true.lateral_m: [0.1, 0.2]}"
expect_exit 2 "run --check on a scenario with only a sweep's bands" "$bench" run "$work/sweeponly.yaml" --check
grep -q "its bands are a sweep's statistics: judge them with sweep --check" "$work/err.txt" || fail "the sweep-only bands are not said"
scenario p99 "p99: {drift.true.lateral_m: [0.1, 0.2]}"
expect_exit 2 "a statistic not known" "$bench" run "$work/p99.yaml" --check
grep -q "p99 is not a sweep statistic (they are count mean sd min p5 p50 p95 max)" "$work/err.txt" || fail "the unknown statistic is not named"

# A motion scenario's tracking metrics take bands too (found by a new user's trial: refused).
cat > "$work/goto.yaml" <<'EOF2'
name: goto-gate
robot: paper
sequence:
  - {name: corner, goto: {x_m: 0.5, y_m: 0, theta_deg: 0}, until: {timeout_s: 20}}
expect:
  tracking.estimate.final_position_error_m: [0, 0.02]
  tracking.time_s: [0, 20]
EOF2
expect_exit 0 "run --check, bands on a goto's tracking" "$bench" run "$work/goto.yaml" --check
grep -q "check: 2 bands, 0 outside" "$work/out.txt" || fail "the goto's tracking bands are not judged"
# A refused run removes an earlier report at --junit, so that a CI shows no stale pass; a report
# goes into a folder made for it.
cp "$work/inside.xml" "$work/stale.xml"
expect_exit 2 "a refused run with --junit" "$bench" run "$work/unknown.yaml" --check --junit "$work/stale.xml"
[ -e "$work/stale.xml" ] && fail "the refused run left the earlier report at --junit"
expect_exit 0 "--junit into a folder not there yet" "$bench" run "$work/inside.yaml" --check --junit "$work/new/dir/r.xml"
[ -s "$work/new/dir/r.xml" ] || fail "no report in the new folder"
expect_exit 2 "--junit naming a folder" "$bench" run "$work/inside.yaml" --check --junit "$work/new"
grep -q -- "--junit $work/new: is a folder" "$work/err.txt" || fail "--junit naming a folder is not said"

grep -q 'failures="1"' "$work/outside.xml" || fail "outside.xml does not count its failure"
grep -q '<failure message="case default: drift.odometry.lateral_m' "$work/outside.xml" || fail "outside.xml has no failure message"
exit $status
