#!/usr/bin/env python3
"""tools/plot_run.py on a run folder of its own making: a robot with walls, a telemetry.csv with a
text column and more rows than a figure draws. Usage: plot_test.py DATA_DIR WORK_DIR"""
import os
import sys

data, work = sys.argv[1], sys.argv[2]
sys.path.insert(0, os.path.join(data, "tools"))
import plot_run  # noqa: E402

os.makedirs(work, exist_ok=True)
with open(os.path.join(work, "robot.yaml"), "w") as f:
    f.write("# the robot that ran\nname: walled\narena:\n  boxes:\n"
            "    - {x_m: -1.2, y_m: 0, half_width_m: 0.05, half_height_m: 1, angle_deg: 30}\n"
            "  circles:\n    - {x_m: 0.5, y_m: 0.8, radius_m: 0.2}\n")
with open(os.path.join(work, "metrics.json"), "w") as f:
    f.write('{"scenario": "square", "seed": 7, "cases": [{"name": "default"}]}\n')
rows = 3 * plot_run.MAX_POINTS + 1
with open(os.path.join(work, "telemetry.csv"), "w") as f:
    f.write("time_s,cycle,segment,segment_name,odom_x_m,odom_y_m,measured_1_rad_s,setpoint_1_rad_s,"
            "pwm_1,measured_2_rad_s,setpoint_2_rad_s,pwm_2,measured_3_rad_s,setpoint_3_rad_s,pwm_3\n")
    for k in range(rows):
        cycle = k * 4 // rows  # four cycles
        f.write(f"{k * 0.015},{cycle},0,\"leg, one\",{k},{-k},0,0,0,0,0,0,0,0,0\n")

failed = 0


def check(name, ok):
    global failed
    print(("ok: " if ok else "FAILED: ") + name)
    failed += 0 if ok else 1


cols = plot_run.read(os.path.join(work, "telemetry.csv"))
check("a text column is left out", "segment_name" not in cols)
check("a long run is thinned to at most MAX_POINTS (+1 for the last tick)",
      len(cols["time_s"]) <= plot_run.MAX_POINTS + 1)
check("the last tick is kept", cols["odom_x_m"][-1] == rows - 1)
# The cycle ends come from every row, not the thinned ones: the last tick of each of four cycles.
ends = cols["_cycle_ends"]
check(f"four cycle ends ({len(ends)})", len(ends) == 4)
first_end = max(k for k in range(rows) if k * 4 // rows == 0)
check("the first cycle ends at its last tick", ends[0] == (first_end, -first_end))
starts = cols["_segment_starts"]
check(f"a segment starts every cycle, named from the text column ({starts[:2]})",
      len(starts) == 4 and starts[0] == (0.0, "leg, one") and starts[1][0] == (first_end + 1) * 0.015)
boxes, circles = plot_run.arena_of(work)
check("the wall is read", len(boxes) == 1 and boxes[0]["angle_deg"] == 30 and boxes[0]["x_m"] == -1.2)
check("the obstacle is read", len(circles) == 1 and circles[0]["radius_m"] == 0.2)
title = plot_run.title_of(work, work)
check(f"the title says what ran ({title})", title == "square, robot walled, seed 7")
check("both figures are drawn", plot_run.plot_folder((work, work)) == 2 and
      os.path.getsize(os.path.join(work, "trajectory.png")) > 1000)
check("a run with no motion segment has no pose.png", not os.path.exists(os.path.join(work, "pose.png")))

# A run with a motion segment between two others: its reference columns empty off it.
motion = os.path.join(work, "motion")
os.makedirs(motion, exist_ok=True)
with open(os.path.join(motion, "telemetry.csv"), "w") as f:
    f.write("time_s,cycle,segment,odom_x_m,odom_y_m,odom_theta_rad,measured_1_rad_s,setpoint_1_rad_s,"
            "pwm_1,measured_2_rad_s,setpoint_2_rad_s,pwm_2,measured_3_rad_s,setpoint_3_rad_s,pwm_3,"
            "ref_x_m,ref_y_m,ref_theta_rad,est_x_m,est_y_m,est_theta_rad,target_x_m,target_y_m\n")
    for k in range(300):
        seg = 0 if k < 50 else (1 if k < 250 else 2)
        ref = f"{k * 0.01},0,0,{k * 0.01},0,0," if seg == 1 else ",,,,,,"
        f.write(f"{k * 0.015},0,{seg},{k * 0.01},0,0,0,0,0,0,0,0,0,0,0,{ref},\n")
cols = plot_run.read(os.path.join(motion, "telemetry.csv"))
check("an empty motion field reads as no number", plot_run.math.isnan(cols["ref_x_m"][0]) and
      cols["ref_x_m"][100] == 1.0)
check("a run with a motion segment gets pose.png as well", plot_run.plot_folder((motion, work)) == 3 and
      os.path.getsize(os.path.join(motion, "pose.png")) > 1000)
# A scenario of two cases whose motion segments two trackers followed: each case's title says its.
two = os.path.join(work, "two")
for name in ("mine", "firmware"):
    os.makedirs(os.path.join(two, name), exist_ok=True)
with open(os.path.join(two, "metrics.json"), "w") as f:
    f.write('{"scenario": "laps", "seed": 2, "cases": ['
            '{"name": "mine", "tracker": "bench", "pose_source": "camera"},'
            '{"name": "firmware", "tracker": "robot", "pose_source": "odometry"}]}\n')
title = plot_run.title_of(os.path.join(two, "firmware"), two)
check(f"the title says the robot tracked ({title!r})",
      title == "laps / firmware, seed 2\nmotion tracked by the robot, on the robot's own odometry")
title = plot_run.title_of(os.path.join(two, "mine"), two)
check(f"the title says the bench tracked on the camera ({title!r})",
      title == "laps / mine, seed 2\nmotion tracked by the bench, on camera fused with odometry")
os.makedirs(os.path.join(two, "0.3 m_s"), exist_ok=True)
with open(os.path.join(two, "metrics.json"), "w") as f:
    f.write('{"scenario": "laps", "seed": 2, "cases": [{"name": "0.3 m/s"}, {"name": "b"}]}\n')
title = plot_run.title_of(os.path.join(two, "0.3 m_s"), two)
check(f"a case folder's title names its case ({title!r})", title == "laps / 0.3 m/s, seed 2")
print(f"{failed} failed")
sys.exit(1 if failed else 0)
