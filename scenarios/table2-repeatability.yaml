name: table2-repeatability
description: >
  Paper Table 2 and Fig. 6: ten cycles of a triangle at 1 m/s in the world directions 0, 120 and
  240 deg with the heading held, and the distance from each cycle's start to its end.
notes: >
  The paper gives neither the leg length nor the pauses. Chosen here: a triangle with 1 m sides,
  each leg at 1 m/s until the robot's odometry has gone 1 m, then a 1.0 s stop (the robot coasts on
  a little while the motors brake). Each cycle draws the battery voltage
  (N(12 V, 0.1 V)) and every leg each wheel's rolling resistance (N(1, 0.04) times nominal) from
  the seed. The paper measured with a tape on the floor: the true end points are the comparison.
robot: paper
cycles: 10
variation: {battery_sd_v: 0.1, rolling_resistance_sd: 0.04}
sequence:
  - {name: leg-0, command: world_twist, speed_mps: 1.0, direction_deg: 0, until: {distance_m: 1.0, timeout_s: 10}}
  - {name: pause-0, command: stop, until: {duration_s: 1.0}}
  - {name: leg-120, command: world_twist, speed_mps: 1.0, direction_deg: 120, until: {distance_m: 1.0, timeout_s: 10}}
  - {name: pause-120, command: stop, until: {duration_s: 1.0}}
  - {name: leg-240, command: world_twist, speed_mps: 1.0, direction_deg: 240, until: {distance_m: 1.0, timeout_s: 10}}
  - {name: pause-240, command: stop, until: {duration_s: 1.0}}
metrics:
  cycle_error: true
