#!/usr/bin/env bash
# A sweep split into shards and merged is the unsharded sweep, byte for byte (sweep.json, runs.csv,
# scenario.yaml, robot.yaml): K = 1, 2, 3, 7 for 10 runs, and 4 shards run by GNU parallel. A
# missing, doubled, foreign or unfinished shard is refused by name; a shard killed mid-sweep and
# resumed gives the same result (and is refused on another link); the Slurm and Kubernetes
# variables give the shard, and an array whose ids are not 0..COUNT-1 is refused; a run named as a
# min reruns to that number.
# Usage: shard_sweep_test.sh BIN_DIR WORK_DIR PARALLEL
set -uo pipefail
bin=$1
work=$2
parallel=$3
bench="$bin/omni-bench"
rm -rf "$work" && mkdir -p "$work"
status=0
fail() { echo "FAILED: $*"; status=1; }
scenario=table2-repeatability
runs=10

"$bench" sweep $scenario --runs $runs --jobs 2 --out "$work/whole" > /dev/null 2>"$work/whole.err" ||
  { cat "$work/whole.err"; fail "the unsharded sweep exited non-zero"; }
[[ $(wc -l < "$work/whole/runs.csv") -eq $((runs + 1)) ]] || fail "runs.csv holds not a header and $runs rows"

same_as_whole() {  # NAME DIR
  local f
  for f in sweep.json runs.csv scenario.yaml robot.yaml; do
    if ! cmp -s "$work/whole/$f" "$2/$f"; then
      fail "$1: $f differs from the unsharded sweep's"; diff "$work/whole/$f" "$2/$f" | head -8
      return
    fi
  done
  echo "ok: $1"
}

for k in 1 2 3 7; do
  dirs=()
  for ((i = 0; i < k; i++)); do
    "$bench" sweep $scenario --runs $runs --jobs 1 --shard "$i/$k" --out "$work/k$k/$i" > /dev/null 2>&1 ||
      fail "shard $i/$k exited non-zero"
    dirs+=("$work/k$k/$i")
  done
  # Given in another order than their indices: the merge orders them.
  "$bench" merge $(printf '%s\n' "${dirs[@]}" | sort -r) --out "$work/k$k/merged" > /dev/null 2>"$work/k$k.err" ||
    { cat "$work/k$k.err"; fail "merging $k shards exited non-zero"; }
  same_as_whole "$k shards merged" "$work/k$k/merged"
done

# GNU parallel runs the four shards, then one merge.
"$parallel" --halt now,fail=1 "$bench" sweep $scenario --runs $runs --jobs 1 --shard {}/4 --out "$work/gnu/{}" \
  ::: 0 1 2 3 > /dev/null 2>"$work/gnu.err" || { cat "$work/gnu.err"; fail "GNU parallel's shards failed"; }
"$bench" merge "$work"/gnu/{0,1,2,3} --out "$work/gnu/merged" > /dev/null 2>&1 || fail "merging parallel's shards failed"
same_as_whole "4 shards by GNU parallel" "$work/gnu/merged"

refused() {  # NAME WANT ARGS...: exit 2 and WANT in the message
  local name=$1 want=$2
  shift 2
  "$bench" "$@" > /dev/null 2>"$work/refused.err"
  local rc=$?
  if [[ $rc -ne 2 ]]; then
    fail "$name: exit $rc, not 2"
  elif ! grep -qF -- "$want" "$work/refused.err"; then
    fail "$name: the message does not say \"$want\":"; cat "$work/refused.err"
  else
    echo "ok: refused: $name"
  fi
}
refused "a missing shard" "shard 2/3 is missing (its runs 2, 5, 8 of 10)" merge "$work/k3/0" "$work/k3/1" --out "$work/bad1"
refused "a shard twice" "are both shard 1/3" merge "$work/k3/0" "$work/k3/1" "$work/k3/1" --out "$work/bad2"
"$bench" sweep $scenario --runs $runs --seed 5 --shard 2/3 --out "$work/other-seed" > /dev/null 2>&1
refused "another master seed's shard" "master_seed 1 vs 5" merge "$work/k3/0" "$work/k3/1" "$work/other-seed" --out "$work/bad3"
"$bench" sweep fig9-forward --runs $runs --shard 2/3 --out "$work/other-scenario" > /dev/null 2>&1
refused "another scenario's shard" "not a shard of the sweep of" merge "$work/k3/0" "$work/k3/1" "$work/other-scenario" --out "$work/bad4"
refused "shards of another count" "shard count 3 vs 2" merge "$work/k3/0" "$work/k3/1" "$work/k2/1" --out "$work/bad5"
refused "a folder that is not a sweep" "no such file (not a sweep's folder)" merge "$work/k3/0" "$work" --out "$work/bad6"
refused "more shards than runs" "use at most --runs shards" sweep $scenario --runs 3 --shard 0/4 --out "$work/bad7"
refused "a shard without --out" "give --out DIR" sweep $scenario --runs 3 --shard 0/2
refused "a bad --shard" "give I/K, shard I of K" sweep $scenario --runs 3 --shard 3/3 --out "$work/bad8"

# Killed mid-sweep (as a preempted task is), then resumed: the rows it kept, then the rest.
"$bench" sweep $scenario --runs 40 --jobs 1 --shard 1/2 --out "$work/killed" > /dev/null 2>&1 &
pid=$!
for _ in $(seq 200); do
  [[ -f $work/killed/runs.csv.partial && $(wc -l < "$work/killed/runs.csv.partial") -ge 4 ]] && break
  sleep 0.05
done
kill -9 $pid 2>/dev/null
wait $pid 2>/dev/null
if [[ -f $work/killed/runs.csv ]]; then
  fail "the killed shard finished before it was killed: the test killed nothing"
fi
printf '3,12' >> "$work/killed/runs.csv.partial"  # a row the kill cut in half
refused "a merge of an unfinished shard" "did not finish" merge "$work/killed" --out "$work/bad9"
"$bench" sweep $scenario --runs 40 --jobs 2 --shard 1/2 --out "$work/killed" --resume > /dev/null 2>"$work/resume.err" ||
  { cat "$work/resume.err"; fail "--resume exited non-zero"; }
grep -q "resuming: [0-9]* of the shard's 20 runs" "$work/resume.err" || { cat "$work/resume.err"; fail "--resume does not say what it kept"; }
"$bench" sweep $scenario --runs 40 --jobs 2 --shard 1/2 --out "$work/unkilled" > /dev/null 2>&1
for f in sweep.json runs.csv; do
  cmp -s "$work/killed/$f" "$work/unkilled/$f" && echo "ok: resumed $f" || fail "the resumed shard's $f differs"
done
refused "--resume of another sweep's folder" "its sweep is another one (runs 40 vs 30" \
  sweep $scenario --runs 30 --shard 1/2 --out "$work/killed" --resume
# The rest of a sweep runs on the robot its first runs ran on: another link is another sweep.
refused "--resume on another link" "its sweep is another one (link sim vs --link lcm --lcm-url memq://" \
  sweep $scenario --runs 40 --shard 1/2 --out "$work/killed" --resume --link lcm --lcm-url memq://

# An unfinished sweep's folder without --resume: refused, pointing at --resume (--force would lose it).
"$bench" sweep $scenario --runs 40 --jobs 1 --out "$work/stopped" > /dev/null 2>&1 &
pid=$!
for _ in $(seq 200); do
  [[ -f $work/stopped/runs.csv.partial && $(wc -l < "$work/stopped/runs.csv.partial") -ge 3 ]] && break
  sleep 0.05
done
kill -INT $pid
wait $pid
rc=$?
[[ $rc -eq 1 ]] && echo "ok: an interrupted sweep exits 1" || fail "an interrupted sweep exits $rc, not 1"
grep -q '"finished": false' "$work/stopped/sweep.json" || fail "the interrupted sweep's sweep.json does not say it did not finish"
refused "an unfinished sweep's folder without --resume" "holds a sweep that did not finish; --resume goes on with it" \
  sweep $scenario --runs 40 --jobs 1 --out "$work/stopped"
printf '9,1' >> "$work/stopped/runs.csv.partial"
"$bench" sweep $scenario --runs 40 --jobs 2 --out "$work/stopped" --resume > /dev/null 2>"$work/resume2.err" ||
  fail "--resume of the interrupted sweep failed"
grep -q "its last row was half-written" "$work/resume2.err" || fail "--resume does not say it dropped a half-written row"
"$bench" sweep $scenario --runs 40 --jobs 2 --out "$work/unstopped" > /dev/null 2>&1
cmp -s "$work/stopped/runs.csv" "$work/unstopped/runs.csv" && echo "ok: resumed after Ctrl-C" || fail "resumed after Ctrl-C differs"
# A refused merge makes no folder.
"$bench" merge "$work/k3/0" "$work/k3/1" --out "$work/never" > /dev/null 2>&1
[[ ! -e $work/never ]] && echo "ok: a refused merge leaves no folder" || fail "a refused merge left $work/never"

# The engines' variables.
SLURM_ARRAY_TASK_ID=1 SLURM_ARRAY_TASK_COUNT=3 SLURM_ARRAY_TASK_MIN=0 SLURM_ARRAY_TASK_MAX=2 \
  "$bench" sweep $scenario --runs $runs --jobs 1 --out "$work/slurm1" > /dev/null 2>"$work/slurm.err" || fail "a Slurm task's sweep failed"
grep -q "shard 1/3 from SLURM_ARRAY_TASK_ID=1" "$work/slurm.err" || fail "the Slurm shard is not said"
cmp -s "$work/slurm1/runs.csv" "$work/k3/1/runs.csv" && echo "ok: SLURM_ARRAY_TASK_ID" || fail "the Slurm task is not shard 1/3"
SLURM_ARRAY_TASK_ID=3 SLURM_ARRAY_TASK_COUNT=4 SLURM_ARRAY_TASK_MIN=1 SLURM_ARRAY_TASK_MAX=7 \
  refused "a non-contiguous array (--array=1,3,5,7)" "SLURM_ARRAY_TASK_MIN=1, SLURM_ARRAY_TASK_MAX=7: the array's ids are not 0..3" \
  sweep $scenario --runs $runs --out "$work/slurm2"
JOB_COMPLETION_INDEX=2 "$bench" sweep $scenario --runs $runs --jobs 1 --shards 3 --out "$work/k8s" > /dev/null 2>&1 ||
  fail "an Indexed Job's sweep failed"
cmp -s "$work/k8s/runs.csv" "$work/k3/2/runs.csv" && echo "ok: JOB_COMPLETION_INDEX" || fail "the Job's index 2 is not shard 2/3"
JOB_COMPLETION_INDEX=2 refused "JOB_COMPLETION_INDEX without --shards" "give --shards K" sweep $scenario --runs $runs --out "$work/k8s2"

# The run a summary names as its max reruns to that number.
python3 - "$work/whole/sweep.json" > "$work/rerun.txt" <<'PY' || fail "sweep.json names no extreme run"
import json, sys
s = next(x for x in json.load(open(sys.argv[1]))["summaries"] if x["name"] == "default/cycle_error.true.mean_cm")
print(s["max_run"]["seed"], repr(s["max"]), s["max_run"]["command"])
PY
read -r seed want command < "$work/rerun.txt"
[[ $command == "omni-bench run $scenario --seed $seed" ]] || fail "the rerun command is \"$command\""
got=$("$bench" run $scenario --seed "$seed" --json 2>/dev/null |
      python3 -c 'import json,sys; print(repr(json.load(sys.stdin)["cases"][0]["metrics"]["cycle_error.true.mean_cm"]))')
[[ $got == "$want" ]] && echo "ok: the max run reruns to $want" || fail "the max run reruns to $got, not $want"
exit $status
