name: goto-square
description: >
  Beyond the paper (its future work, "follow complex trajectories"): the four corners of a 1 m
  square and back to the start, each a time-optimal move to rest with the heading held at 0, planned
  and tracked by the bench, on the robot's own odometry (case odometry) and on an overhead camera
  fused with it (case camera, as RoboCup SSL vision), and planned and tracked by the robot's firmware
  itself on the same odometry (case onboard: the same numbers as case odometry); then a full turn on
  the spot by its heading.
notes: >
  Each goto ends when its plan has run out and the pose estimate is within 1 cm and 1 deg of the
  corner (timeout 20 s). The camera samples the floor truth at 60 Hz with 3 mm and 0.5 deg of noise,
  30 ms late, 1 % of frames lost (SSL-like; the paper's robot has no camera). The plans keep to 70 % of Table 3's limits (robots/paper.yaml, motion.margin).
  The tracking metrics compare the floor (ground truth) with each plan's straight path; what the
  estimate believes is in tracking.estimate.*.
robot: paper
cases:
  - {name: odometry, pose_source: odometry}
  - {name: camera, pose_source: camera}
  - {name: onboard, tracker: robot}
camera: {rate_hz: 60, position_sd_m: 0.003, heading_sd_deg: 0.5, latency_s: 0.03, drop_pct: 1, gain: 0.2}
sequence:
  - {name: corner 1, goto: {x_m: 1, y_m: 0, theta_deg: 0}, until: {timeout_s: 20}}
  - {name: corner 2, goto: {x_m: 1, y_m: 1, theta_deg: 0}, until: {timeout_s: 20}}
  - {name: corner 3, goto: {x_m: 0, y_m: 1, theta_deg: 0}, until: {timeout_s: 20}}
  - {name: home, goto: {x_m: 0, y_m: 0, theta_deg: 0}, until: {timeout_s: 20}}
  - {name: full turn, command: body_twist, values: [0, 0, 2], until: {theta_deg: 360, timeout_s: 10}}
  - {name: rest, command: stop, until: {duration_s: 0.5}}
