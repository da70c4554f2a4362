#!/usr/bin/env python3
"""Plots omnibench runs: for every telemetry.csv under a folder written by `omni-bench run --out` or
`omni-bench paper --out`, a trajectory plot (true and odometry paths, cycle end points; for motion
segments the reference path, its goals, an intercept's target, start and heading marks), a wheel
plot (measured and set speeds, PWM) and, for a run with motion segments, a pose plot (x, y and
heading against time: truth, estimate, reference), as PNG files beside it.

Usage: plot_run.py DIR   (omni-bench plot DIR calls this with Debian's python3 and matplotlib)
"""

import csv
import json
import math
import multiprocessing
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.patches  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402


def save(fig, out):
    # Fixed margins (set by the callers) rather than tight_layout, and light PNG compression: each
    # would otherwise cost about as much as drawing the figure.
    fig.savefig(out, dpi=110, pil_kwargs={"compress_level": 3})


# Columns that hold text, not numbers.
TEXT_COLUMNS = {"segment_name"}
# Points drawn per line at most: a long run is thinned to this many evenly spaced ticks (a figure
# cannot show more), so that plotting an hour takes the memory of a minute.
MAX_POINTS = 20000


def read(path):
    """The columns of a telemetry.csv as lists of floats (text columns dropped), every k-th row for
    a long run, plus the rows where the cycle changes (kept whatever k)."""
    with open(path, newline="") as f:
        rows = sum(1 for _ in f) - 1
    if rows <= 0:
        raise ValueError(f"{path}: no rows")
    stride = max(1, -(-rows // MAX_POINTS))
    cols = None
    cycle_ends = []  # (x, y) of the last tick of each cycle
    segment_starts = []  # (time, name) where a segment starts: its first tick, every cycle
    last = None
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        keep = [i for i, name in enumerate(header) if name not in TEXT_COLUMNS]
        cols = {header[i]: [] for i in keep}
        at = {name: i for i, name in enumerate(header)}
        xi = at.get("true_x_m", at["odom_x_m"])
        yi = at.get("true_y_m", at["odom_y_m"])
        ci = at["cycle"]
        si, ni, ti = at.get("segment"), at.get("segment_name"), at["time_s"]
        for k, row in enumerate(reader):
            if last is not None and row[ci] != last[ci]:
                cycle_ends.append((float(last[xi]), float(last[yi])))
            if si is not None and (last is None or row[si] != last[si] or row[ci] != last[ci]):
                segment_starts.append((float(row[ti]), row[ni] if ni is not None else ""))
            last = row
            if k % stride == 0 or k == rows - 1:
                for i in keep:  # an empty field (a motion column off its segments) is no number
                    cols[header[i]].append(float(row[i]) if row[i] != "" else math.nan)
        if last is not None:
            cycle_ends.append((float(last[xi]), float(last[yi])))
    cols["_cycle_ends"] = cycle_ends
    cols["_segment_starts"] = segment_starts
    return cols


def arena_of(folder):
    """The walls and obstacles of the robot that ran: the arena of robot.yaml beside the run (or one
    folder up), as omni::config::to_yaml writes it: lists of {x_m, y_m, half_width_m,
    half_height_m, angle_deg} boxes and {x_m, y_m, radius_m} circles."""
    path = beside(folder, "robot.yaml")
    if path is None:
        return [], []
    boxes, circles = [], []
    section = None
    with open(path) as f:
        for line in f:
            stripped = line.strip()
            if stripped.startswith("boxes:"):
                section = boxes
            elif stripped.startswith("circles:"):
                section = circles
            elif stripped.startswith("- {") and section is not None:
                fields = dict(re.findall(r"(\w+):\s*([-+0-9.eE]+)", stripped))
                section.append({k: float(v) for k, v in fields.items()})
            elif not line.startswith("    ") and not line.startswith("  boxes") and \
                    not line.startswith("  circles"):
                section = None if not line.startswith("arena:") else section
    return boxes, circles


def draw_arena(ax, folder):
    boxes, circles = arena_of(folder)
    first = True
    for b in boxes:
        w, h = 2 * b.get("half_width_m", 0.0), 2 * b.get("half_height_m", 0.0)
        angle = b.get("angle_deg", 0.0)
        # The rectangle's corner before the turn about its centre.
        rect = matplotlib.patches.Rectangle(
            (b.get("x_m", 0.0) - w / 2, b.get("y_m", 0.0) - h / 2), w, h, angle=angle,
            rotation_point="center", facecolor="0.55", edgecolor="0.3",
            label="walls" if first else None, zorder=1)
        ax.add_patch(rect)
        first = False
    for c in circles:
        ax.add_patch(matplotlib.patches.Circle(
            (c.get("x_m", 0.0), c.get("y_m", 0.0)), c.get("radius_m", 0.0), facecolor="0.55",
            edgecolor="0.3", label="walls" if first else None, zorder=1))
        first = False


def beside(folder, name):
    """folder/name, or the same one folder up (a case of a run of several), or None."""
    for where in (folder, os.path.dirname(folder)):
        path = os.path.join(where, name)
        if os.path.exists(path):
            return path
    return None


def case_folder_name(name):
    """The folder of a case (bench::case_folder_name): '/', '\\' and control characters as '_'."""
    out = "".join("_" if ch in "/\\" or ord(ch) < 0x20 or ord(ch) == 0x7F else ch for ch in name)
    return "_" + out if out in (".", "..") else out


def title_of(folder, root):
    """What ran: the scenario, its case, the robot and the seed, from the run folder's files."""
    rel = os.path.relpath(folder, root)
    fallback = os.path.basename(os.path.abspath(root)) if rel == "." else rel
    metrics_path = beside(folder, "metrics.json")
    robot_path = beside(folder, "robot.yaml")
    if metrics_path is None:
        return fallback
    try:
        with open(metrics_path) as f:
            metrics = json.load(f)
    except (OSError, ValueError):
        return fallback
    title = str(metrics.get("scenario", fallback))
    cases = metrics.get("cases", [])
    case_name = None
    if len(cases) > 1:  # a case folder: DIR/CASE, its name with '/' and the like as '_'
        here = os.path.basename(os.path.normpath(folder))
        case_name = next((c.get("name") for c in cases if case_folder_name(str(c.get("name"))) == here), here)
        title += " / " + case_name
    # Who tracked the motion segments, and on what pose: a second line.
    tracked = ""
    for case in cases:
        if (case_name is None or case.get("name") == case_name) and "tracker" in case:
            source = case.get("pose_source", "?")
            pose = "the robot's own odometry" if source == "odometry" else source + " fused with odometry"
            tracked = f"\nmotion tracked by the {case['tracker']}, on {pose}"
            break
    if robot_path is not None:
        with open(robot_path) as f:
            for line in f:
                if line.startswith("name:"):
                    title += ", robot " + line[5:].strip().strip('"')
                    break
    if "seed" in metrics:
        title += f", seed {metrics['seed']}"
    if os.path.exists(os.path.join(os.path.dirname(metrics_path), "INCOMPLETE")):
        title += " (INCOMPLETE)"
    return title + tracked


def top_for(title):
    """Where the axes end at the top: lower for a title of two lines."""
    return 0.94 - 0.035 * title.count("\n")


# A trajectory smaller than this across is drawn in a window this wide about its centre: a robot on
# a stand (Table 1's lifted cases) or one that barely moved shows as a dot, not as encoder noise
# blown up to fill the figure.
MIN_SPAN_M = 0.5


def has_motion(cols):
    return "ref_x_m" in cols and any(not math.isnan(v) for v in cols["ref_x_m"])


def draw_motion(ax, cols):
    """The reference path of the motion segments (NaN between them leaves gaps), where each ends
    (its goal), an intercept's target, the start, and the true heading every so often."""
    if not has_motion(cols):
        return
    ax.plot(cols["ref_x_m"], cols["ref_y_m"], color="black", linestyle=":", linewidth=1.2,
            label="reference")
    # The tracker's pose where it is not the odometry (a camera fused with it).
    if any(abs(e - o) > 1e-6 for e, o in zip(cols["est_x_m"], cols["odom_x_m"]) if not math.isnan(e)):
        ax.plot(cols["est_x_m"], cols["est_y_m"], color="tab:purple", linewidth=0.9,
                label="estimate (camera + odometry)")
    seg = cols["segment"]
    goals = [(cols["ref_x_m"][k], cols["ref_y_m"][k]) for k in range(len(seg))
             if not math.isnan(cols["ref_x_m"][k])
             and (k + 1 == len(seg) or seg[k + 1] != seg[k] or math.isnan(cols["ref_x_m"][k + 1]))]
    if goals:
        ax.scatter([g[0] for g in goals], [g[1] for g in goals], marker="x", color="black", s=30,
                   zorder=4, label="where each reference ends")
    if any(not math.isnan(v) for v in cols.get("target_x_m", [])):
        ax.plot(cols["target_x_m"], cols["target_y_m"], color="tab:green", linewidth=1.0,
                label="target")
    x, y = (cols["true_x_m"], cols["true_y_m"]) if "true_x_m" in cols else (cols["odom_x_m"], cols["odom_y_m"])
    theta = cols["true_theta_rad"] if "true_theta_rad" in cols else cols["odom_theta_rad"]
    ax.scatter([x[0]], [y[0]], marker="o", facecolors="none", edgecolors="tab:green", s=60, zorder=4,
               label="start")
    step = max(1, len(x) // 25)
    ax.quiver(x[::step], y[::step], [math.cos(a) for a in theta[::step]],
              [math.sin(a) for a in theta[::step]], color="tab:blue", alpha=0.5, width=0.003,
              scale=30, zorder=2, label="heading (x of the body)")


def plot_pose(cols, out, title, folder):
    """x, y and heading against time: truth (where simulated), the tracker's estimate, the
    reference; grey lines where a segment starts."""
    fig, axes = plt.subplots(3, 1, figsize=(9.5, 7), sharex=True)
    t = cols["time_s"]
    for ax, key, label, scale in ((axes[0], "x", "x [m]", 1.0), (axes[1], "y", "y [m]", 1.0),
                                  (axes[2], "theta", "heading [deg]", 180.0 / math.pi)):
        unit = "rad" if key == "theta" else "m"
        if f"true_{key}_{unit}" in cols:
            ax.plot(t, [v * scale for v in cols[f"true_{key}_{unit}"]], color="tab:blue",
                    linewidth=0.9, label="ground truth")
        camera = any(abs(e - o) > 1e-6 for e, o in zip(cols["est_x_m"], cols["odom_x_m"]) if not math.isnan(e))
        ax.plot(t, [v * scale for v in cols[f"est_{key}_{unit}"]], color="tab:orange",
                linestyle="--", linewidth=0.9,
                label="estimate (camera + odometry)" if camera else "estimate (odometry)")
        ax.plot(t, [v * scale for v in cols[f"ref_{key}_{unit}"]], color="black", linestyle=":",
                linewidth=1.1, label="reference")
        if key != "theta" and any(not math.isnan(v) for v in cols.get(f"target_{key}_m", [])):
            ax.plot(t, cols[f"target_{key}_m"], color="tab:green", linewidth=0.9, label="target")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    named = cols.get("_segment_starts", [])
    starts = [s for s, _ in named[1:]]
    for ax in axes:
        ax.vlines(starts, 0, 1, transform=ax.get_xaxis_transform(), colors="0.8", linewidth=0.6,
                  zorder=0)
    # Each segment's name where it starts, along the top (a long run of many cycles: the first 40).
    labelled = len(named) <= 40 and any(name for _, name in named)
    if labelled:
        for start, name in named:
            if name:
                axes[0].text(start, 1.01, name, transform=axes[0].get_xaxis_transform(), rotation=45,
                             fontsize=6.5, color="0.35", ha="left", va="bottom")
    axes[0].legend(loc="upper left", bbox_to_anchor=(1.0, 1.0), fontsize=8, frameon=False)
    axes[0].set_title(title, pad=38 if labelled else 6)
    axes[2].set_xlabel("time [s] (grey lines: a segment starts, named at the top)" if labelled
                       else "time [s] (grey lines: a segment starts)")
    fig.subplots_adjust(left=0.09, right=0.8, bottom=0.08, top=top_for(title) - (0.05 if labelled else 0.0),
                        hspace=0.08)
    save(fig, out)
    plt.close(fig)


def plot_trajectory(cols, out, title, folder):
    fig, ax = plt.subplots(figsize=(6, 6))
    draw_arena(ax, folder)
    xs_all, ys_all = [], []
    if "true_x_m" in cols:
        ax.plot(cols["true_x_m"], cols["true_y_m"], color="tab:blue", label="ground truth")
        xs_all += cols["true_x_m"]
        ys_all += cols["true_y_m"]
    ax.plot(cols["odom_x_m"], cols["odom_y_m"], color="tab:orange", linestyle="--",
            label="odometry (encoders)")
    xs_all += cols["odom_x_m"]
    ys_all += cols["odom_y_m"]
    draw_motion(ax, cols)
    # Cycle ends: the last tick of each cycle (Fig. 7's marks on the floor).
    ends = cols["_cycle_ends"]
    if len(ends) > 1:
        ax.scatter([e[0] for e in ends], [e[1] for e in ends], color="tab:red", zorder=3, s=14,
                   label="end of each cycle")
    span = max(max(xs_all) - min(xs_all), max(ys_all) - min(ys_all))
    if span < MIN_SPAN_M:
        cx = (max(xs_all) + min(xs_all)) / 2
        cy = (max(ys_all) + min(ys_all)) / 2
        ax.set_xlim(cx - MIN_SPAN_M / 2, cx + MIN_SPAN_M / 2)
        ax.set_ylim(cy - MIN_SPAN_M / 2, cy + MIN_SPAN_M / 2)
        ax.text(0.5, 0.06, f"the robot moved {span * 1000:.1f} mm in all (on a stand?)",
                transform=ax.transAxes, ha="center", fontsize=8, color="0.3")
    ax.ticklabel_format(useOffset=False, style="plain")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_aspect("equal", adjustable="datalim" if span >= MIN_SPAN_M else "box")
    ax.grid(True, alpha=0.3)
    # Below the floor, not on it: "best" still lands on a path that fills the square (a user's).
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=2, fontsize=8, frameon=False)
    ax.set_title(title, fontsize=10)
    fig.subplots_adjust(left=0.13, right=0.97, bottom=0.2, top=top_for(title))
    save(fig, out)
    plt.close(fig)


def plot_wheels(cols, out, title, folder):
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(9.5, 6), sharex=True)
    t = cols["time_s"]
    colours = ["tab:blue", "tab:orange", "tab:green"]
    for i in range(3):
        top.plot(t, cols[f"measured_{i + 1}_rad_s"], color=colours[i], linewidth=0.9,
                 label=f"wheel {i + 1} measured")
        top.plot(t, cols[f"setpoint_{i + 1}_rad_s"], color=colours[i], linestyle=":",
                 linewidth=0.9)
        bottom.plot(t, cols[f"pwm_{i + 1}"], color=colours[i], linewidth=0.9,
                    label=f"wheel {i + 1}")
    # Where each segment starts (a change of the segment index): light lines across both plots, one
    # collection an axis (a line artist a start: the plot of 5 h, 6 000 segments, peaked at 328 MB;
    # one collection: 199 MB).
    segments = cols["segment"]
    starts = [t[k] for k in range(1, len(segments))
              if segments[k] != segments[k - 1] or cols["cycle"][k] != cols["cycle"][k - 1]]
    for axis in (top, bottom):
        axis.vlines(starts, 0, 1, transform=axis.get_xaxis_transform(), colors="0.8",
                    linewidth=0.6, zorder=0)
    top.set_ylabel("wheel speed [rad/s] (dotted: set)")
    top.grid(True, alpha=0.3)
    top.legend(loc="upper left", bbox_to_anchor=(1.0, 1.0), fontsize=8, frameon=False)
    top.set_title(title)
    bottom.set_ylabel("PWM [counts]")
    bottom.set_xlabel("time [s] (grey lines: a segment starts)")
    bottom.grid(True, alpha=0.3)
    fig.subplots_adjust(left=0.09, right=0.8, bottom=0.09, top=top_for(title), hspace=0.08)
    save(fig, out)
    plt.close(fig)


PLOTS = (("trajectory.png", plot_trajectory), ("wheels.png", plot_wheels))
MOTION_PLOTS = (("pose.png", plot_pose),)


def plot_folder(job):
    """The plots of one run folder (pose.png too with motion segments), each written to a temporary
    name and renamed. Returns how many."""
    folder, root = job
    cols = read(os.path.join(folder, "telemetry.csv"))
    title = title_of(folder, root)
    plots = PLOTS + (MOTION_PLOTS if has_motion(cols) else ())
    for name, plot in plots:
        final = os.path.join(folder, name)
        temp = final + ".tmp.png"
        plot(cols, temp, title, folder)
        os.replace(temp, final)
    return len(plots)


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
        sweep = os.path.exists(os.path.join(root, "sweep.json"))
        print(f"plot_run.py: {root}: no telemetry.csv below it" +
              ("; a sweep's folder keeps a row per run, not its ticks: rerun one with --out (the "
               "command in sweep.json, or omni-bench run DIR/scenario.yaml --seed SEED) and plot that folder"
               if sweep else ""), file=sys.stderr)
        return 2
    # One folder per process: the figures are independent, and matplotlib is single-threaded.
    workers = min(len(jobs), len(os.sched_getaffinity(0)))
    written = 0
    folders = 0

    def progress(n):
        nonlocal written, folders
        written += n
        folders += 1
        if len(jobs) > 1 or sys.stderr.isatty():
            end = "\n" if not sys.stderr.isatty() or folders == len(jobs) else ""
            print(f"\rplot: {folders} / {len(jobs)} run folders", end=end, file=sys.stderr, flush=True)

    if workers > 1:
        with multiprocessing.get_context("fork").Pool(workers) as pool:
            for n in pool.imap_unordered(plot_folder, jobs, chunksize=1):
                progress(n)
    else:
        for job in jobs:
            progress(plot_folder(job))
    print(f"wrote {written} plot{'' if written == 1 else 's'} under {root}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
