name: table2-repeatability
description: >
  Paper Table 2 and Fig. 6: ten cycles of a triangle at 1 m/s in the directions 0, 120 and 240 deg
  with no turn commanded, and the distance from each cycle's start to its end.
notes: >
  The paper gives neither the leg length nor the pauses. Chosen here: a triangle with 1 m sides,
  each leg at 1 m/s until the robot's odometry has gone 1 m, then a 1.0 s stop (the robot coasts on
  a little while the motors brake). Each cycle draws the battery voltage
  (N(12 V, 0.1 V)) and every leg each wheel's rolling resistance (N(1, 0.04) times nominal) from
  the seed. The paper measured with a tape on the floor: the true end points are the comparison.
  The legs are commanded in the robot's own frame (body_twist, turn rate 0), as a robot with no
  heading sensor runs the paper's cycle of (speed, direction) pairs: a robot that turned each
  leg's direction through its odometry heading (world_twist) misses by 7-13 cm in its first
  cycles even with perfect wheels, against the paper's 4.5 cm at most (docs/paper-results.md).
robot: paper
cycles: 10
variation: {battery_sd_v: 0.1, rolling_resistance_sd: 0.04}
sequence:
  - {name: leg-0, command: body_twist, speed_mps: 1.0, direction_deg: 0, until: {distance_m: 1.0, timeout_s: 10}}
  - {name: pause-0, command: stop, until: {duration_s: 1.0}}
  - {name: leg-120, command: body_twist, speed_mps: 1.0, direction_deg: 120, until: {distance_m: 1.0, timeout_s: 10}}
  - {name: pause-120, command: stop, until: {duration_s: 1.0}}
  - {name: leg-240, command: body_twist, speed_mps: 1.0, direction_deg: 240, until: {distance_m: 1.0, timeout_s: 10}}
  - {name: pause-240, command: stop, until: {duration_s: 1.0}}
metrics:
  cycle_error: true
