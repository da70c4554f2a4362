#!/usr/bin/env bash
# Every shipped scenario swept with its runs batched in one Box2D world per thread (--batch 3, one
# thread) gives the sweep.json a world per run gives (--batch 1, two threads), byte for byte (a
# team's runs, each its team in a world of its own, on one thread and on two); and
# a robot with walls (each run in a world of its own, stepped with the others) the same.
# Usage: batch_sweep_test.sh BIN_DIR SOURCE_DIR WORK_DIR
set -uo pipefail
bin=$1
src=$2
work=$3
rm -rf "$work" && mkdir -p "$work"
status=0
compare() {  # NAME ARGS...
  local name=$1
  shift
  if ! "$bin/omni-bench" sweep "$@" --runs 3 --jobs 2 --batch 1 --json > "$work/$name-1.json" 2>"$work/$name.err" ||
     ! "$bin/omni-bench" sweep "$@" --runs 3 --jobs 1 --batch 3 --json > "$work/$name-3.json" 2>>"$work/$name.err"; then
    echo "FAILED: omni-bench sweep $* exited non-zero:"; cat "$work/$name.err"; status=1; return
  fi
  if cmp -s "$work/$name-1.json" "$work/$name-3.json"; then
    echo "ok: $name ($(wc -c < "$work/$name-1.json") bytes)"
  else
    echo "FAILED: $name: batched and unbatched sweeps differ"; diff "$work/$name-1.json" "$work/$name-3.json" | head -20
    status=1
  fi
}
for f in "$src"/scenarios/*.yaml; do
  name=$(basename "$f" .yaml)
  compare "$name" "$name"
done
# Walls the robot of table2 drives near: a box across its path and a post.
cp "$src/robots/paper.yaml" "$work/walled.yaml"
python3 - "$work/walled.yaml" <<'PY'
import sys
p = sys.argv[1]
s = open(p).read()
walls = ("  boxes:\n    - {x_m: -0.45, y_m: 0.0, half_width_m: 0.05, half_height_m: 1.0}\n"
         "  circles:\n    - {x_m: 0.3, y_m: 0.6, radius_m: 0.05}\n")
assert "  boxes: []\n  circles: []\n" in s, "robots/paper.yaml: its arena is no longer an empty boxes/circles pair"
open(p, "w").write(s.replace("  boxes: []\n  circles: []\n", walls, 1))
PY
compare walled table2-repeatability --robot-config "$work/walled.yaml"
exit $status
