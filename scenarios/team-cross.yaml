name: team-cross
description: >
  Three robots of the paper's make at the corners of a triangle 1 m from its centre, each facing
  the centre, cross it one after another: each waits its turn (2.5 s apart), drives 2 m straight
  through the centre at 0.5 m/s, and stops. The team's metrics say how close they came
  (least_separation_m) and whether they touched (robot_contacts.count).
notes: >
  A plain timing, not a planner: the turns 2.5 s apart keep each robot out of the centre while
  another crosses it. No robot sees the others.
robot: paper
team:
  - name: north
    start_pose: {x_m: 0, y_m: 1, theta_deg: -90}
    sequence:
      - {name: cross, command: body_twist, values: [0.5, 0, 0], until: {duration_s: 4}}
      - {name: rest, command: stop, until: {duration_s: 5.5}}
  - name: southwest
    start_pose: {x_m: -0.8660254, y_m: -0.5, theta_deg: 30}
    sequence:
      - {name: wait, command: stop, until: {duration_s: 2.5}}
      - {name: cross, command: body_twist, values: [0.5, 0, 0], until: {duration_s: 4}}
      - {name: rest, command: stop, until: {duration_s: 3}}
  - name: southeast
    start_pose: {x_m: 0.8660254, y_m: -0.5, theta_deg: 150}
    sequence:
      - {name: wait, command: stop, until: {duration_s: 5}}
      - {name: cross, command: body_twist, values: [0.5, 0, 0], until: {duration_s: 4}}
      - {name: rest, command: stop, until: {duration_s: 0.5}}
# The stated separation: 0.27 m measured (2026-12-17); a band of 0.2 m leaves room for the robots'
# spread of make, never for a touch.
team_expect:
  least_separation_m: [0.2, 10]
  robot_contacts.count: [0, 0]
