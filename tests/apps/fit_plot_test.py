#!/usr/bin/env python3
"""tools/plot_fit.py on fit folders of its own making: a fit.json with a record and a validation
record, a replay CSV with more rows than a figure draws, a folder with no fit.json, one with no
replay, a CSV that lacks a column and one left from an earlier fit.
Usage: fit_plot_test.py DATA_DIR WORK_DIR"""
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import check_support  # noqa: E402  (beside this file)

data, work = sys.argv[1], sys.argv[2]
script = os.path.join(data, "tools", "plot_fit.py")
sys.path.insert(0, os.path.join(data, "tools"))
import plot_fit  # noqa: E402

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
HEADER = ("time_s,segment,w1_recorded_rad_s,w2_recorded_rad_s,w3_recorded_rad_s,w1_before_rad_s,"
          "w2_before_rad_s,w3_before_rad_s,w1_after_rad_s,w2_after_rad_s,w3_after_rad_s,x_recorded_m,"
          "y_recorded_m,x_before_m,y_before_m,x_after_m,y_after_m")

check = check_support.Checks()


def folder(name):
    return check_support.fresh_folder(work, name)


def write_fit(where, records=1, validation=0):
    entry = {"source": "runs/step/telemetry.csv", "samples": 10, "rms_before": 12.5, "rms_after": 0.25}
    fit = {"parameters": [{"key": "chassis.yaw_inertia_kg_m2", "unit": "kg m^2", "start": 0.028,
                           "value": 0.035, "standard_error": 2e-5, "identified": True, "why_not": ""}],
           "records": [entry] * records, "validation": [dict(entry, source="runs/check/telemetry.csv")] * validation}
    with open(os.path.join(where, "fit.json"), "w") as f:
        json.dump(fit, f)


def write_csv(path, rows, header=HEADER):
    """A record of four segments (the last unnamed), the robot driving along x: recorded speed
    k / rows, before 10 % low, after 1 % low; the path x = k mm, y = 0."""
    with open(path, "w") as f:
        f.write(header + "\n")
        for k in range(rows):
            segment = ("\"step, wheel 1\"", "twist", "stop", "")[k * 4 // rows]
            s = k / rows
            speeds = [s] * 3 + [0.9 * s] * 3 + [0.99 * s] * 3
            x = k * 1e-3
            fields = [f"{k * 0.01}", segment] + [f"{v}" for v in speeds] + [f"{x}", "0", f"{0.9 * x}", "0",
                                                                           f"{0.99 * x}", "0"]
            if header != HEADER:  # a header short of a column: the row too
                fields.pop()
            f.write(",".join(fields) + "\n")


def run(where):
    return subprocess.run(["/usr/bin/python3", script, where], capture_output=True, text=True)


def pngs(where):
    return sorted(name for name in os.listdir(where) if name.endswith(".png"))


# A fit of one record, one validation record: the record long enough to be thinned.
good = folder("good")
write_fit(good, records=1, validation=1)
rows = 3 * plot_fit.MAX_POINTS + 1
write_csv(os.path.join(good, "replay-1.csv"), rows)
write_csv(os.path.join(good, "validate-1.csv"), 200)
cols = plot_fit.read(os.path.join(good, "replay-1.csv"))
check("a long record is thinned to at most MAX_POINTS (+1 for the last tick)",
      len(cols["time_s"]) <= plot_fit.MAX_POINTS + 1)
check("the last tick is kept", cols["x_recorded_m"][-1] == (rows - 1) * 1e-3)
check("the text column is left out", "segment" not in cols)
starts = cols["_segment_starts"]
# Four segments (the last one unnamed): three changes, the first at the first tick of the second.
first_twist = min(k for k in range(rows) if k * 4 // rows == 1)
check(f"the segment changes come from every row ({starts})",
      len(starts) == 3 and starts[0] == first_twist * 0.01)
title = plot_fit.title_of("record", 1, {"source": "runs/step/telemetry.csv", "rms_before": 12.5,
                                        "rms_after": 0.25})
check(f"the title names the record and its residuals ({title!r})",
      title == "record 1: runs/step/telemetry.csv\nRMS residual before 12.5, after 0.25")
result = run(good)
check(f"a fit folder is drawn (exit {result.returncode}, {result.stderr.strip()!r})",
      result.returncode == 0 and "wrote 2 plots" in result.stdout)
check(f"fit-1.png and validate-1.png, and nothing else ({pngs(good)})",
      pngs(good) == ["fit-1.png", "validate-1.png"])
for name in ("fit-1.png", "validate-1.png"):
    path = os.path.join(good, name)
    with open(path, "rb") as f:
        head = f.read(8)
    check(f"{name} is a PNG", head == PNG_SIGNATURE and os.path.getsize(path) > 1000)

# A folder with no fit.json: refused, named.
bare = folder("no fit json")
write_csv(os.path.join(bare, "replay-1.csv"), 50)
result = run(bare)
check(f"a folder without fit.json exits 2 naming it ({result.stderr.strip()!r})",
      result.returncode == 2 and bare in result.stderr and "fit.json" in result.stderr)
check("and draws nothing", pngs(bare) == [])
result = run(os.path.join(work, "nowhere"))
check(f"a folder that is not there exits 2 ({result.stderr.strip()!r})",
      result.returncode == 2 and "nowhere" in result.stderr)

# A measured-only fit: fit.json, no replay.
measured = folder("measured")
write_fit(measured, records=0)
result = run(measured)
check(f"a fit with no replay says so and exits 0 ({result.stdout.strip()!r})",
      result.returncode == 0 and "no replay to draw" in result.stdout and pngs(measured) == [])

# A CSV short of a column: refused, the file and the column named, no figure at all (the good
# replay beside it neither), nothing half-written.
short = folder("short")
write_fit(short, records=2)
write_csv(os.path.join(short, "replay-1.csv"), 50)
write_csv(os.path.join(short, "replay-2.csv"), 50, header=HEADER.rsplit(",", 1)[0])
result = run(short)
check(f"a CSV lacking a column exits 2 naming the file and the column ({result.stderr.strip()!r})",
      result.returncode == 2 and "replay-2.csv" in result.stderr and "y_after_m" in result.stderr)
check(f"and leaves no PNG, nor a temporary one ({os.listdir(short)})",
      not any(".png" in name for name in os.listdir(short)))

# A CSV of a record fit.json does not have (left by an earlier fit of more records): refused.
stale = folder("stale")
write_fit(stale, records=1)
write_csv(os.path.join(stale, "replay-1.csv"), 50)
write_csv(os.path.join(stale, "replay-2.csv"), 50)
result = run(stale)
check(f"a CSV with no record in fit.json exits 2 naming it ({result.stderr.strip()!r})",
      result.returncode == 2 and "replay-2.csv" in result.stderr and pngs(stale) == [])
print(f"{check.failed} failed")
sys.exit(1 if check.failed else 0)
