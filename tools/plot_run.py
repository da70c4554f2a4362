#!/usr/bin/env python3
"""Plots omnibench runs: for every telemetry.csv under a folder written by `omni-bench run --out` or
`omni-bench paper --out`, a trajectory plot (true and odometry paths, cycle end points) and a wheel
plot (measured and set speeds, PWM), as PNG files beside it.

Usage: plot_run.py DIR   (omni-bench plot DIR calls this with Debian's python3 and matplotlib)
"""

import csv
import multiprocessing
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def save(fig, out):
    # Fixed margins (set by the callers) rather than tight_layout, and light PNG compression: each
    # would otherwise cost about as much as drawing the figure.
    fig.savefig(out, dpi=110, pil_kwargs={"compress_level": 3})


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise ValueError(f"{path}: no rows")
    # Numbers, save the text columns (segment_name); a tick without ground truth has its true
    # fields empty: NaN, which matplotlib leaves out of a line.
    text = {"segment_name"}
    columns = {key: [float(r[key]) if r[key] != "" else float("nan") for r in rows]
               for key in rows[0] if key not in text}
    return columns


def title_of(folder, root):
    rel = os.path.relpath(folder, root)
    return os.path.basename(os.path.abspath(root)) if rel == "." else rel


def plot_trajectory(cols, out, title):
    fig, ax = plt.subplots(figsize=(6, 6))
    if "true_x_m" in cols:
        ax.plot(cols["true_x_m"], cols["true_y_m"], color="tab:blue", label="ground truth")
    ax.plot(cols["odom_x_m"], cols["odom_y_m"], color="tab:orange", linestyle="--",
            label="odometry (encoders)")
    # Cycle ends: the last tick of each cycle (Fig. 7's marks on the floor).
    cycles = cols["cycle"]
    ends = [k for k in range(len(cycles) - 1) if cycles[k + 1] != cycles[k]] + [len(cycles) - 1]
    if len(ends) > 1:
        xs = [cols["true_x_m" if "true_x_m" in cols else "odom_x_m"][k] for k in ends]
        ys = [cols["true_y_m" if "true_y_m" in cols else "odom_y_m"][k] for k in ends]
        ax.scatter(xs, ys, color="tab:red", zorder=3, s=14, label="end of each cycle")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    ax.set_title(title)
    fig.subplots_adjust(left=0.13, right=0.97, bottom=0.09, top=0.94)
    save(fig, out)
    plt.close(fig)


def plot_wheels(cols, out, title):
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    t = cols["time_s"]
    colours = ["tab:blue", "tab:orange", "tab:green"]
    for i in range(3):
        top.plot(t, cols[f"measured_{i + 1}_rad_s"], color=colours[i], linewidth=0.9,
                 label=f"wheel {i + 1} measured")
        top.plot(t, cols[f"setpoint_{i + 1}_rad_s"], color=colours[i], linestyle=":",
                 linewidth=0.9)
        bottom.plot(t, cols[f"pwm_{i + 1}"], color=colours[i], linewidth=0.9,
                    label=f"wheel {i + 1}")
    top.set_ylabel("wheel speed [rad/s] (dotted: set)")
    top.grid(True, alpha=0.3)
    top.legend(loc="best", fontsize=8)
    top.set_title(title)
    bottom.set_ylabel("PWM [counts]")
    bottom.set_xlabel("time [s]")
    bottom.grid(True, alpha=0.3)
    fig.subplots_adjust(left=0.1, right=0.98, bottom=0.09, top=0.94, hspace=0.08)
    save(fig, out)
    plt.close(fig)


PLOTS = (("trajectory.png", plot_trajectory), ("wheels.png", plot_wheels))


def plot_folder(job):
    """Both plots of one run folder, each written to a temporary name and renamed."""
    folder, root = job
    cols = read(os.path.join(folder, "telemetry.csv"))
    title = title_of(folder, root)
    for name, plot in PLOTS:
        final = os.path.join(folder, name)
        temp = final + ".tmp.png"
        plot(cols, temp, title)
        os.replace(temp, final)
    return len(PLOTS)


def main(argv):
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    root = argv[1]
    if not os.path.isdir(root):
        print(f"plot_run.py: {root}: not a folder", file=sys.stderr)
        return 2
    jobs = [(folder, root) for folder, _, files in sorted(os.walk(root)) if "telemetry.csv" in files]
    if not jobs:
        print(f"plot_run.py: {root}: no telemetry.csv below it", file=sys.stderr)
        return 2
    # One folder per process: the figures are independent, and matplotlib is single-threaded.
    workers = min(len(jobs), len(os.sched_getaffinity(0)))
    if workers > 1:
        with multiprocessing.get_context("fork").Pool(workers) as pool:
            written = sum(pool.map(plot_folder, jobs, chunksize=1))
    else:
        written = sum(map(plot_folder, jobs))
    print(f"wrote {written} plots under {root}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
