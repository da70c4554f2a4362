name: fig9-drift
description: >
  The paper's Fig. 9 run (wheel speeds 0, 10, -10 rad/s until 2.5 m along the direction of travel),
  gated on the robot's drift: at most 20 cm sideways on the floor, and at most 15 deg of heading
  change, by the time it is 2.5 m along.
robot: paper
sequence:
  - {name: forward, command: wheel_speeds, values: [0, 10, -10], until: {distance_m: 2.7, timeout_s: 20}}
metrics:
  drift: {at_distance_m: 2.5}
expect:
  drift.true.lateral_m: [-0.2, 0.2]
  drift.true.heading_change_deg: [-15, 15]
  p95: {drift.true.lateral_m: [-0.2, 0.2]}   # a sweep's: omnibench_add_scenario_test(... RUNS 8)
