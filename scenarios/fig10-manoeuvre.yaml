name: fig10-manoeuvre
description: >
  Paper section 5.4 and Fig. 10: 1 m/s in the direction 65 deg, no turn commanded, until 4 m along
  x: the actual direction of travel, its error, the y reached and the drift from the straight line.
notes: >
  Commanded in the robot's own frame (body_twist), as the triangle of Table 2 is: the robot has no
  heading sensor. The robot does turn a little on the way (its wheels run at three different speeds
  and its wheels and motors are not quite equal), so the direction is measured from start to
  x = 4 m, on the floor.
robot: paper
sequence:
  - {name: diagonal, command: body_twist, speed_mps: 1.0, direction_deg: 65, until: {x_m: 4.05, timeout_s: 30}}
metrics:
  direction: {at_x_m: 4.0}
