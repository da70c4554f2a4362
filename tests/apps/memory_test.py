#!/usr/bin/env python3
"""A long simulated run in constant memory: `omni-bench run --out` of HOURS of robot time (a square
of twists, forward and back), `omni-bench analyze` and `omni-bench plot` of it, each a child
process whose peak resident memory (getrusage: the largest child's so far, an upper bound for each)
must stay under LIMIT_MB. A run once held every tick: 383 MB for 1 h, 1.55 GB
for 5 h. Usage: memory_test.py BIN_DIR WORK_DIR HOURS LIMIT_MB"""
import os
import resource
import shutil
import subprocess
import sys

bin_dir, work, hours, limit_mb = sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4])
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
cycles = max(1, round(hours * 3600 / 6.0))  # 6 s a cycle
scenario = os.path.join(work, "long.yaml")
with open(scenario, "w") as f:
    f.write(f"name: long\ndescription: {hours} h forward and back\nrobot: paper\ncycles: {cycles}\n"
            "sequence:\n"
            "  - {command: body_twist, values: [0.3, 0, 0], until: {duration_s: 3}}\n"
            "  - {command: body_twist, values: [-0.3, 0, 0], until: {duration_s: 3}}\n"
            "metrics: {cycle_error: true}\n")


def peak_mb_of(args):
    """Runs args as a child and returns its peak RSS in MB (each child waited for alone)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    done = subprocess.run(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if done.returncode != 0:
        print(f"FAILED: {' '.join(args)} exited {done.returncode}: {done.stderr}")
        sys.exit(1)
    after = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    return max(before, after) / 1024.0  # ru_maxrss is in KiB on Linux


failed = 0
out = os.path.join(work, "out")
run_mb = peak_mb_of([os.path.join(bin_dir, "omni-bench"), "run", scenario, "--out", out])
rows = sum(1 for _ in open(os.path.join(out, "telemetry.csv"))) - 1
ok = run_mb < limit_mb
print(f"{'ok' if ok else 'FAILED'}: run of {hours} h ({rows} ticks): peak {run_mb:.1f} MB (limit {limit_mb} MB)")
failed += 0 if ok else 1
ok = rows >= hours * 3600 / 0.015
print(f"{'ok' if ok else 'FAILED'}: every tick is in telemetry.csv ({rows})")
failed += 0 if ok else 1
analyze_mb = peak_mb_of([os.path.join(bin_dir, "omni-bench"), "analyze",
                         os.path.join(out, "telemetry.csv")])
ok = analyze_mb < limit_mb
print(f"{'ok' if ok else 'FAILED'}: analyze of it: peak {analyze_mb:.1f} MB (it once held every row: 516 MB for 1 h)")
failed += 0 if ok else 1
plot_mb = peak_mb_of([os.path.join(bin_dir, "omni-bench"), "plot", out])
ok = plot_mb < max(limit_mb, 250.0)  # matplotlib itself takes ~100 MB
print(f"{'ok' if ok else 'FAILED'}: plot of it: peak {plot_mb:.1f} MB")
failed += 0 if ok else 1
shutil.rmtree(work, ignore_errors=True)  # hundreds of MB of CSV
sys.exit(1 if failed else 0)
