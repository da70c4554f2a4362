name: ball-push
description: >
  One robot of the paper's make with a kicker (robots/paper-kicker.yaml), its front (-x_B) against
  a ball, pushes the ball 2 m along the world's x at 0.5 m/s, kicks it on along the same line
  while still pushing, and stops while the ball rolls out. A team of one robot: a ball needs a
  team's world.
notes: >
  The push is a path to a point 4 m on, holding the heading, on the overhead camera (pose_source:
  camera): the paper robot as built veers (Fig. 9), which its odometry does not see, and a ball on
  the chassis' round front follows the heading the robot truly has (driven by a world twist on its
  odometry alone, the robot turned 7 deg in 2 m and the kicked ball ended 0.93 m off the line).
  The push ends when the odometry's x passes 2 m; then 4 ticks of the same direction ask for a
  kick, which the firmware fires at the first (its kicker charged from the start); then a stop of
  6 s while the ball rolls.
robot: paper-kicker
pose_source: camera
team:
  - name: pusher
    start_pose: {x_m: 0, y_m: 0, theta_deg: 180}
    sequence:
      - {name: push, path: {waypoints: [[4.19, 0]], speed_mps: 0.5}, until: {x_m: 2.0}}
      - {name: kick, command: world_twist, speed_mps: 0.5, direction_deg: 0, kick: true, until: {duration_s: 0.06}}
      - {name: rest, command: stop, until: {duration_s: 6}}
    # One kick fired (the request held for 4 ticks, the recharge is 2 s).
    expect:
      kicks: [1, 1]
ball: {x_m: 0.19, y_m: 0}
# Measured 2026-12-18 (seed 1): the ball's path 8.226 m (the 2 m push, then 6.2 m rolled after the
# kick), ending at (8.416, -0.037) m, one touch and one kick. The bands: the kicked ball's roll
# grows with the square of its speed (0.5 + 1.74 m/s), so a 10 % slower kick would roll 1.2 m
# less; 0.3 m across is 2 deg off the line over the 8.4 m.
team_expect:
  ball.kicks: [1, 1]
  ball.touches: [1, 1]
  ball.distance_m: [7, 9.5]
  ball.end.x_m: [7.2, 9.7]
  ball.end.y_m: [-0.3, 0.3]
