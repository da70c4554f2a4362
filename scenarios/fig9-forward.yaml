name: fig9-forward
description: >
  Paper section 5.3 and Fig. 9: wheel speeds (0, 10, -10) rad/s, the paper's "forward" (-x of the
  body frame, docs/kinematics.md), until 2.5 m along the direction of travel: the lateral drift and
  the two driven wheels' speeds.
notes: >
  The drift comes from the robot as built (robots/paper.yaml: wheel 2's radius 1.3 % over nominal
  and wheel 3's as much under, their motor constants 1.4 % above and below, an instance fitted to
  this drift and Table 2 together). The PI holds the measured wheel speeds equal, so the robot's
  own odometry sees little of it: it takes every wheel as nominal (`omni-bench budget fig9-forward`
  gives its whole error to the geometry); the true trajectory shows it.
robot: paper
sequence:
  - {name: forward, command: wheel_speeds, values: [0, 10, -10], until: {distance_m: 2.7, timeout_s: 20}}
metrics:
  drift: {at_distance_m: 2.5}
