#!/usr/bin/env bash
# Every shipped scenario's metrics, in process, against the table stored in tests/golden/ (taken
# before the architecture work of 2026-12: a refactor or a speed-up must leave every number as it
# was; a bug fix that moves one regenerates the table on purpose, the reason in the commit).
# Usage: run_all.sh BIN_DIR GOLDEN_DIR WORK_DIR [--update]
#   With --update, writes the stored table instead of comparing.
# Extra link options (e.g. --link lcm --lockstep --name t --lcm-url URL) come from $OMNI_GOLDEN_LINK.
set -uo pipefail
bin=$1
golden=$2
work=$3
update=${4:-}
mkdir -p "$work"
read -r -a link <<< "${OMNI_GOLDEN_LINK:-}"
status=0
# name seed: each scenario at its own seed, and fig9 and table2 at another; the motion scenarios
# since they were added (2026-12-16); umbmark-omni since it was (2026-12-17).
runs=(
  "fig10-manoeuvre -" "fig9-forward -" "fig9-forward 3" "sec42-kinematics -"
  "table1-pi-tuning -" "table2-repeatability -" "table2-repeatability 7" "table3-limits -"
  "goto-square -" "track-circle -" "track-figure8 -" "intercept-ball -" "umbmark-omni -"
)
# A team's scenario runs in process only so far (since 2026-12-17); ball-push since the kicker
# (2026-12-18).
if [[ ${#link[@]} -eq 0 ]]; then
  runs+=("team-cross -" "ball-push -")
fi
for entry in "${runs[@]}"; do
  read -r name seed <<< "$entry"
  seed_args=()
  file="$name"
  if [[ "$seed" != "-" ]]; then
    seed_args=(--seed "$seed")
    file="$name-seed$seed"
  fi
  out="$work/$file.json"
  if ! "$bin/omni-bench" run "$name" "${seed_args[@]}" --json "${link[@]}" > "$out" 2>"$work/$file.err"; then
    echo "FAILED: omni-bench run $name ${seed_args[*]} ${link[*]} exited non-zero:"; cat "$work/$file.err"
    status=1
    continue
  fi
  if [[ "$update" == "--update" ]]; then
    # The stored table is numbers: the firmware's description differs by link (in process, over
    # LCM), and the same table serves both.
    python3 -c 'import json, sys; d = json.load(open(sys.argv[1])); d.pop("firmware", None); json.dump(d, open(sys.argv[2], "w"), indent=2, sort_keys=True); open(sys.argv[2], "a").write("\n")' "$out" "$golden/$file.json"
  elif python3 "$golden/compare.py" "$golden/$file.json" "$out"; then
    echo "ok: $file"
  else
    echo "FAILED: $file differs from the stored table"
    status=1
  fi
done
# A sweep's summaries (sd, percentiles) over seeded robot instances, in process only (over LCM a
# sweep runs one run at a time, which the runs above already compare).
if [[ ${#link[@]} -eq 0 ]]; then
  sweep_out="$work/sweep-table2.json"
  "$bin/omni-bench" sweep table2-repeatability --runs 6 --jobs 2 --json > "$sweep_out" 2>/dev/null
  if [[ "$update" == "--update" ]]; then
    cp "$sweep_out" "$golden/sweep-table2.json"
  elif python3 "$golden/compare.py" "$golden/sweep-table2.json" "$sweep_out"; then
    echo "ok: sweep-table2"
  else
    echo "FAILED: sweep-table2 differs from the stored table"
    status=1
  fi
fi
exit $status
