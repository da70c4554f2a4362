#!/usr/bin/env python3
"""tools/plot_budget.py on folders of its own making: a budget of two cases (one with a share that
is not a number, as a zero total gives), a folder without budget.json, one whose budget.json has no
cases and one that is not JSON; the figure is written whole or not at all.
Usage: budget_plot_test.py DATA_DIR WORK_DIR"""
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import check_support  # noqa: E402  (beside this file)

data, work = sys.argv[1], sys.argv[2]
script = os.path.join(data, "tools", "plot_budget.py")
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
check = check_support.Checks()


def folder(name):
    return check_support.fresh_folder(work, name)


def part(p, h):
    return {"x_m": 0.0, "y_m": 0.0, "position_m": 0.0, "theta_deg": 0.0, "position_share": p, "heading_share": h}


def case(name, geometry, heading):
    both = {"removed_alone": part(geometry, heading), "kept_alone": part(geometry, heading)}
    small = {"removed_alone": part(0.01, 0.0), "kept_alone": part(0.02, 0.0)}
    return {"case": name, "duration_s": 5.0, "path_m": 2.7,
            "total": {"x_m": 0.1, "y_m": 0.2, "position_m": 0.2236, "theta_deg": -8.9},
            "integration": part(0.0, 0.0), "slip": part(0.01, 0.0),
            "causes": {"quantisation": small, "timing": small, "geometry": both},
            "remainder": {"removed_alone": part(0.0, 0.0), "kept_alone": part(-0.01, 0.0)},
            "apart": {"tracking": {}, "path_vs_commanded": {}}}


def run(path):
    return subprocess.run([sys.executable, script, path], capture_output=True, text=True)


good = folder("good")
with open(os.path.join(good, "budget.json"), "w") as f:
    json.dump({"scenario": "s", "robot": "r", "seed": 1,
               "cases": [case("a", 0.97, 1.0), case("b", 0.9, None)]}, f)
r = run(good)
png = os.path.join(good, "budget.png")
check("a budget of two cases is drawn", r.returncode == 0 and os.path.exists(png))
with open(png, "rb") as f:
    check("as a PNG", f.read(8) == PNG_SIGNATURE)
check("no temporary file left", not any(n.endswith(".tmp.png") for n in os.listdir(good)))

for name, text in (("empty", None), ("nocases", json.dumps({"cases": []})), ("broken", "{not json")):
    where = folder(name)
    if text is not None:
        with open(os.path.join(where, "budget.json"), "w") as f:
            f.write(text)
    r = run(where)
    check(f"{name}: refused with exit 2 naming budget.json",
          r.returncode == 2 and "budget.json" in r.stderr)
    check(f"{name}: no figure", not os.path.exists(os.path.join(where, "budget.png")))

sys.exit(1 if check.failed else 0)
