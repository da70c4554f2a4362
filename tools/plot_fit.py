#!/usr/bin/env python3
"""Plots an `omni-bench fit --out DIR` folder before and after: for every replay-<k>.csv (record k
of fit.json's "records") a fit-<k>.png, and for every validate-<k>.csv (record k of its
"validation") a validate-<k>.png, beside them. Each has the three wheels' speeds against time and
the path from the encoder counts: recorded, replayed at the start values (before) and at the fitted
values (after), titled with the record and its RMS residual before and after.

Usage: plot_fit.py DIR   (with Debian's python3 and matplotlib)
"""

import csv
import json
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import plot_run  # noqa: E402  (beside this file: save, MAX_POINTS, MIN_SPAN_M, top_for)

MAX_POINTS = plot_run.MAX_POINTS
MIN_SPAN_M = plot_run.MIN_SPAN_M

WHEELS = (1, 2, 3)
CASES = ("recorded", "before", "after")
# The columns a replay CSV must have (the C++ side writes exactly these, in this order).
COLUMNS = (["time_s", "segment"]
           + [f"w{w}_{case}_rad_s" for case in CASES for w in WHEELS]
           + [f"{axis}_{case}_m" for case in CASES for axis in ("x", "y")])
TEXT_COLUMNS = {"segment"}
# The CSVs of a fit folder, the fit.json array that describes each, and the PNG each gives.
KINDS = (("replay", "records", "fit", "record"),
         ("validate", "validation", "validate", "validation record"))
WHEEL_COLOURS = {1: "tab:blue", 2: "tab:orange", 3: "tab:green"}
PATH_COLOUR = "tab:red"
# How long a record's source may be in a title before it is cut from the left.
MAX_SOURCE_CHARS = 70


class BadFolder(Exception):
    """A fit folder, or a file in it, that cannot be drawn: the message names what and why."""


def read(path):
    """The columns of a replay CSV as lists of floats (an empty field is NaN), every k-th row of a
    long record (and its last), plus the times where the segment changes, from every row."""
    with open(path, newline="") as f:
        rows = sum(1 for _ in f) - 1
    if rows <= 0:
        raise BadFolder(f"{path}: no rows")
    stride = max(1, -(-rows // MAX_POINTS))
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        at = {name: i for i, name in enumerate(header)}
        for name in COLUMNS:
            if name not in at:
                raise BadFolder(f"{path}: no column {name}")
        numeric = [name for name in COLUMNS if name not in TEXT_COLUMNS]
        cols = {name: [] for name in numeric}
        segment_starts = []  # times where the segment changes (not the first)
        si, ti = at["segment"], at["time_s"]
        last_segment = None
        for k, row in enumerate(reader):
            line = k + 2
            if len(row) != len(header):
                raise BadFolder(f"{path}: line {line} has {len(row)} fields, the header {len(header)}")
            if last_segment is not None and row[si] != last_segment:
                segment_starts.append(number(row[ti], path, line, "time_s"))
            last_segment = row[si]
            if k % stride == 0 or k == rows - 1:
                for name in numeric:
                    cols[name].append(number(row[at[name]], path, line, name))
    cols["_segment_starts"] = segment_starts
    return cols


def number(text, path, line, column):
    if text == "":
        return math.nan
    try:
        return float(text)
    except ValueError:
        raise BadFolder(f"{path}: line {line}, column {column}: {text!r} is no number") from None


def read_fit(folder):
    path = os.path.join(folder, "fit.json")
    if not os.path.exists(path):
        raise BadFolder(f"{folder}: no fit.json (not a folder written by omni-bench fit --out)")
    try:
        with open(path) as f:
            fit = json.load(f)
    except (OSError, ValueError) as e:
        raise BadFolder(f"{path}: {e}") from None
    if not isinstance(fit, dict):
        raise BadFolder(f"{path}: not a JSON object")
    return fit


def replays_of(folder, fit):
    """(csv path, png path, title) of each replay CSV in the folder, in record order. A CSV without
    its record in fit.json (one left from an earlier fit) is refused."""
    jobs = []
    names = os.listdir(folder)
    for stem, array, png, what in KINDS:
        entries = fit.get(array) or []
        found = sorted((int(m.group(1)), name) for name in names
                       for m in [re.fullmatch(stem + r"-([0-9]+)\.csv", name)] if m)
        for k, name in found:
            if not 1 <= k <= len(entries) or not isinstance(entries[k - 1], dict):
                raise BadFolder(f"{os.path.join(folder, name)}: fit.json's \"{array}\" has no "
                                f"record {k} ({len(entries)} in all): a CSV from an earlier fit?")
            jobs.append((os.path.join(folder, name), os.path.join(folder, f"{png}-{k}.png"),
                         title_of(what, k, entries[k - 1])))
    return jobs


def title_of(what, k, entry):
    """'record 2: runs/step/telemetry.csv' and, below, its RMS residual before and after."""
    source = str(entry.get("source", "?"))
    if len(source) > MAX_SOURCE_CHARS:
        source = "..." + source[-(MAX_SOURCE_CHARS - 3):]
    return (f"{what} {k}: {source}\nRMS residual before {rms(entry.get('rms_before'))}, "
            f"after {rms(entry.get('rms_after'))}")


def rms(value):
    return f"{value:.4g}" if isinstance(value, (int, float)) and not isinstance(value, bool) else "?"


def plot_replay(cols, out, title):
    """Four panels: wheels 1, 2 and 3 against time on the left, the path on the right."""
    fig = plt.figure(figsize=(12, 7.5))
    grid = fig.add_gridspec(3, 2, width_ratios=(1.6, 1.0))
    wheel_axes = [fig.add_subplot(grid[0, 0])]
    wheel_axes += [fig.add_subplot(grid[i, 0], sharex=wheel_axes[0]) for i in (1, 2)]
    path_ax = fig.add_subplot(grid[:, 1])
    t = cols["time_s"]
    for ax, w in zip(wheel_axes, WHEELS):
        # The recorded line is wider, under the others: a good fit's "after" lies along its middle.
        ax.plot(t, cols[f"w{w}_recorded_rad_s"], color="black", linewidth=1.6, label="recorded")
        ax.plot(t, cols[f"w{w}_before_rad_s"], color="0.5", linestyle="--", linewidth=0.9,
                label="before (start values)")
        ax.plot(t, cols[f"w{w}_after_rad_s"], color=WHEEL_COLOURS[w], linewidth=0.9,
                label="after (fitted values)")
        ax.vlines(cols["_segment_starts"], 0, 1, transform=ax.get_xaxis_transform(), colors="0.8",
                  linewidth=0.6, zorder=0)
        ax.set_ylabel(f"wheel {w} [rad/s]")
        ax.grid(True, alpha=0.3)
    wheel_axes[0].legend(loc="best", fontsize=7)
    for ax in wheel_axes[:-1]:
        ax.tick_params(labelbottom=False)
    wheel_axes[-1].set_xlabel("time [s] (encoder-measured speeds; grey lines: a segment starts)")
    draw_path(path_ax, cols)
    fig.suptitle(title, fontsize=10)
    fig.subplots_adjust(left=0.07, right=0.98, bottom=0.08, top=plot_run.top_for(title),
                        wspace=0.18, hspace=0.08)
    plot_run.save(fig, out)
    plt.close(fig)


def draw_path(ax, cols):
    """x against y from the encoder counts through the nominal odometry, equal aspect; a path
    shorter than MIN_SPAN_M across (a robot on a stand) in a window that wide."""
    ax.plot(cols["x_recorded_m"], cols["y_recorded_m"], color="black", linewidth=1.6,
            label="recorded")
    ax.plot(cols["x_before_m"], cols["y_before_m"], color="0.5", linestyle="--", linewidth=0.9,
            label="before (start values)")
    ax.plot(cols["x_after_m"], cols["y_after_m"], color=PATH_COLOUR, linewidth=0.9,
            label="after (fitted values)")
    ax.scatter(cols["x_recorded_m"][:1], cols["y_recorded_m"][:1], marker="o", facecolors="none",
               edgecolors="tab:green", s=60, zorder=4, label="start")
    xs = [v for case in CASES for v in cols[f"x_{case}_m"] if not math.isnan(v)]
    ys = [v for case in CASES for v in cols[f"y_{case}_m"] if not math.isnan(v)]
    span = max(max(xs) - min(xs), max(ys) - min(ys)) if xs and ys else 0.0
    if span < MIN_SPAN_M:
        cx = (max(xs) + min(xs)) / 2 if xs else 0.0
        cy = (max(ys) + min(ys)) / 2 if ys else 0.0
        ax.set_xlim(cx - MIN_SPAN_M / 2, cx + MIN_SPAN_M / 2)
        ax.set_ylim(cy - MIN_SPAN_M / 2, cy + MIN_SPAN_M / 2)
        ax.text(0.5, 0.06, f"the paths span {span * 1000:.1f} mm (on a stand?)",
                transform=ax.transAxes, ha="center", fontsize=8, color="0.3")
    ax.ticklabel_format(useOffset=False, style="plain")
    ax.set_aspect("equal", adjustable="datalim" if span >= MIN_SPAN_M else "box")
    ax.set_xlabel("x [m] (odometry from the encoder counts)")
    ax.set_ylabel("y [m]")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=7)


def plot_folder(folder):
    """The figures of a fit folder; returns how many (0: a fit with no replay CSVs). Every CSV is
    read before any figure is drawn, so a bad one leaves no PNG; each PNG is written to a temporary
    name and renamed."""
    fit = read_fit(folder)
    jobs = [(read(path), out, title) for path, out, title in replays_of(folder, fit)]
    for cols, out, title in jobs:
        temp = out + ".tmp.png"
        try:
            plot_replay(cols, temp, title)
            os.replace(temp, out)
        finally:
            if os.path.exists(temp):
                os.remove(temp)
    return len(jobs)


def main(argv):
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    folder = argv[1]
    if not os.path.isdir(folder):
        print(f"plot_fit.py: {folder}: not a folder", file=sys.stderr)
        return 2
    try:
        written = plot_folder(folder)
    except BadFolder as e:
        print(f"plot_fit.py: {e}", file=sys.stderr)
        return 2
    if written == 0:
        print(f"plot_fit.py: {folder}: no replay to draw (no replay-<k>.csv beside fit.json)")
    else:
        print(f"wrote {written} plot{'' if written == 1 else 's'} in {folder}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
