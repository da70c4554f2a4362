name: fig10-manoeuvre
description: >
  Paper section 5.4 and Fig. 10: 1 m/s in the world direction 65 deg, heading held, until 4 m along
  x: the actual direction of travel, its error, the y reached and the drift from the straight line.
robot: paper
sequence:
  - {name: diagonal, command: world_twist, speed_mps: 1.0, direction_deg: 65, until: {x_m: 4.05, timeout_s: 30}}
metrics:
  direction: {at_x_m: 4.0}
