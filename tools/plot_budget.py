#!/usr/bin/env python3
"""Plots an `omni-bench budget --out DIR` folder: DIR/budget.png, for every case of budget.json a row
of two bar charts, the share of the odometry's final position error and of its heading error that
each part of the split carries (integration, slip, quantisation, timing, geometry, remainder), each
cause with two bars: removed alone from the total (what the total loses) and kept alone (what it
adds to the ideal odometry). Shares are signed: a part that cancels some of the others is below 0;
the parts of either way sum to 100 %.

Usage: plot_budget.py DIR   (with Debian's python3 and matplotlib)
"""

import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import plot_run  # noqa: E402  (beside this file: save)

PARTS = ("integration", "slip", "quantisation", "timing", "geometry", "remainder")
WAYS = (("removed_alone", "removed alone", "tab:blue"), ("kept_alone", "kept alone", "tab:orange"))
SHARES = (("position_share", "position"), ("heading_share", "heading"))


class BadFolder(Exception):
    """A budget folder that cannot be drawn: the message names what and why."""


def part_of(case, part, way):
    """A part's entry for a way: integration and slip are the same both ways."""
    if part in ("integration", "slip"):
        return case[part]
    if part == "remainder":
        return case["remainder"][way]
    return case["causes"][part][way]


def share(entry, key):
    value = entry.get(key)
    return 0.0 if value is None or not math.isfinite(value) else 100.0 * value


def plot(budget, out):
    cases = budget.get("cases")
    if not cases:
        raise BadFolder("budget.json: no cases")
    height_in = 3.4 * len(cases)
    fig, axes = plt.subplots(len(cases), 2, figsize=(11, height_in), squeeze=False)
    # Margins in inches: a title above, an axis label below.
    fig.subplots_adjust(left=0.12, right=0.98, top=1.0 - 0.55 / height_in, bottom=0.55 / height_in,
                        hspace=0.6, wspace=0.3)
    fig.suptitle(f"odometry budget: {budget.get('scenario', '?')} on {budget.get('robot', '?')}, "
                 f"seed {budget.get('seed', '?')}")
    for row, case in enumerate(cases):
        total = case["total"]
        for col, (key, label) in enumerate(SHARES):
            ax = axes[row][col]
            for k, (way, way_label, colour) in enumerate(WAYS):
                values = [share(part_of(case, p, way), key) for p in PARTS]
                positions = [i + (k - 0.5) * 0.38 for i in range(len(PARTS))]
                ax.barh(positions, values, height=0.36, color=colour, label=way_label)
            ax.set_yticks(range(len(PARTS)))
            ax.set_yticklabels(PARTS)
            ax.invert_yaxis()
            ax.axvline(0.0, color="black", linewidth=0.8)
            ax.set_xlabel(f"share of the {label} error, %")
            size = (f"{total['position_m']:.4f} m" if key == "position_share"
                    else f"{total['theta_deg']:.3f} deg")
            ax.set_title(f"case {case['case']}: {label} error {size}", fontsize=10)
            ax.grid(axis="x", alpha=0.3)
            if row == 0 and col == 1:
                ax.legend(fontsize=8, loc="lower right")
    plot_run.save(fig, out)
    plt.close(fig)


def main(argv):
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    folder = argv[1]
    path = os.path.join(folder, "budget.json")
    try:
        with open(path) as f:
            budget = json.load(f)
    except (OSError, ValueError) as e:
        print(f"plot_budget.py: {path}: {e}", file=sys.stderr)
        return 2
    out = os.path.join(folder, "budget.png")
    temp = out + ".tmp.png"
    try:
        plot(budget, temp)
        os.replace(temp, out)
    except (BadFolder, KeyError) as e:
        print(f"plot_budget.py: {path}: {e}", file=sys.stderr)
        return 2
    finally:
        if os.path.exists(temp):
            os.remove(temp)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
