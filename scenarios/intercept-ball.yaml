name: intercept-ball
description: >
  Beyond the paper: a scripted ball rolls at 0.35 m/s across a 3 m x 2 m field, bouncing off its
  sides; the robot plans to be where the ball will be, at rest, when it gets there (the earliest
  such time under its limits), and the segment ends when the robot's odometry is within 2 cm of it.
notes: >
  The ball is a point with no physics. The meeting point is planned again from the odometry when
  the robot falls motion.replan_threshold_m behind its plan (robots/paper.yaml: 0.3 m), and when its
  plan has run out without the ball (it came late and the ball went on).
robot: paper
sequence:
  - name: catch
    intercept:
      target: {x_m: 1.2, y_m: 0.6, vx_mps: 0.25, vy_mps: -0.25,
               bounds: {x_min_m: -1.5, x_max_m: 1.5, y_min_m: -1, y_max_m: 1}}
    tolerance: {position_m: 0.02, heading_deg: 5}
    until: {timeout_s: 20}
  - {name: rest, command: stop, until: {duration_s: 0.5}}
