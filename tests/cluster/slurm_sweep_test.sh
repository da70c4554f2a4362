#!/usr/bin/env bash
# On a single-node Slurm (scripts/slurm-local.sh): a job array of 4 shards of a sweep, each taking
# its shard from SLURM_ARRAY_TASK_ID, and a merge job that waits for the array
# (--dependency=afterok); the merged folder is the unsharded sweep's, byte for byte.
# Usage: slurm_sweep_test.sh BIN_DIR SOURCE_DIR WORK_DIR
set -uo pipefail
bin=$1
src=$2
work=$3
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAILED: $*"; exit 1; }
if [[ $(id -u) -ne 0 ]]; then
  echo "not root: slurmd and munged run as root here; skipped"
  exit 77
fi
env_line=$(bash "$src/scripts/slurm-local.sh" start "$work/slurm") || fail "the local Slurm did not start"
eval "$env_line"
trap 'bash "$src/scripts/slurm-local.sh" stop "$work/slurm"' EXIT
bench="$bin/omni-bench"
scenario=table2-repeatability
runs=12

"$bench" sweep $scenario --runs $runs --jobs 2 --out "$work/whole" > /dev/null 2>&1 || fail "the unsharded sweep failed"

cat > "$work/shard.sbatch" <<EOF
#!/bin/bash
#SBATCH --array=0-3
#SBATCH --cpus-per-task=1
#SBATCH --output=$work/shard-%a.out
"$bench" sweep $scenario --runs $runs --jobs 1 --out "$work/shards/\$SLURM_ARRAY_TASK_ID" --resume
EOF
array=$(sbatch --parsable "$work/shard.sbatch") || fail "sbatch of the array failed"
merge=$(sbatch --parsable --dependency=afterok:"$array" --output="$work/merge.out" \
          --wrap "\"$bench\" merge $work/shards/0 $work/shards/1 $work/shards/2 $work/shards/3 --out $work/merged") ||
  fail "sbatch of the merge failed"
echo "submitted array $array and merge $merge"
for _ in $(seq 600); do
  [[ -z $(squeue -h -j "$array,$merge" 2>/dev/null) ]] && break
  sleep 0.5
done
[[ -z $(squeue -h -j "$array,$merge" 2>/dev/null) ]] || { squeue; fail "the jobs did not end in 300 s"; }
for i in 0 1 2 3; do
  grep -q "shard $i/4 from SLURM_ARRAY_TASK_ID=$i, SLURM_ARRAY_TASK_COUNT=4" "$work/shard-$i.out" ||
    { cat "$work/shard-$i.out"; fail "task $i does not say its shard from Slurm's variables"; }
done
[[ -f $work/merged/sweep.json ]] || { cat "$work/merge.out"; fail "the merge job wrote no sweep.json"; }
for f in sweep.json runs.csv scenario.yaml robot.yaml; do
  cmp -s "$work/whole/$f" "$work/merged/$f" || { diff "$work/whole/$f" "$work/merged/$f" | head; fail "$f differs"; }
done
echo "ok: a Slurm array of 4 shards and a dependent merge give the unsharded sweep byte for byte"
