#!/usr/bin/env python3
"""A sweep from Python, plotted: Table 2's repeatability over many seeds.

Runs table2-repeatability (the paper's triangle, ten cycles) for --runs seeds on every core, as
`omni-bench sweep` does, and draws the spread over the runs of each run's mean and largest true
cycle error (where the robot ends each lap against where it started, Table 2's measure) as
histograms (matplotlib, written to --out).

Usage: python3 examples/python/sweep_plot.py [--runs 200] [--out table2-sweep.png]
"""

import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import omnibench  # noqa: E402


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=200)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--out", default="table2-sweep.png")
    args = parser.parse_args()

    result = omnibench.sweep("table2-repeatability", runs=args.runs, seed=args.seed, jobs=os.cpu_count() or 1)
    columns = result["columns"]
    values = result["values"]
    wanted = ["default/cycle_error.true.mean_cm", "default/cycle_error.true.max_cm"]
    missing = [c for c in wanted if c not in columns]
    if missing:
        print(f"sweep_plot: no column {missing} in this sweep; its columns: {columns}", file=sys.stderr)
        return 1
    figure, axes = plt.subplots(1, 2, figsize=(10, 4))
    for axis, column, unit in zip(axes, wanted, ("cm", "cm")):
        data = values[:, columns.index(column)]
        data = data[np.isfinite(data)]
        axis.hist(data, bins=30, color="#3a6ea5")
        axis.set_xlabel(f"{column.split('/', 1)[1]} ({unit})".replace("_cm", ""))
        axis.set_ylabel("runs")
        axis.set_title(f"mean {data.mean():.4g}, sd {data.std(ddof=1):.3g} {unit}")
        print(f"{column}: {len(data)} runs, mean {data.mean():.6g} {unit}, sd {data.std(ddof=1):.6g} {unit}")
    figure.suptitle(f"table2-repeatability, {args.runs} seeds from {args.seed}")
    figure.tight_layout()
    temp = args.out + ".tmp.png"
    figure.savefig(temp, dpi=100)
    os.replace(temp, args.out)  # never half a file under the name
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
