name: goto-onboard
description: >
  Two of goto-square's corners planned and tracked by the firmware itself (tracker robot: its goto
  mode on its own odometry), for avr.onboard_goto: the sketch's binary on the emulated board against
  the host build of the same firmware core.
notes: >
  Each goto ends when its plan has run out and the odometry is within 2 cm and 2 deg of the corner
  (timeout 20 s): at goto-square's 1 cm the last centimetre is a creep whose length differs by
  seconds between two runs a few microseconds apart in their PWM (docs/arduino.md, "Agreement").
robot: paper
tracker: robot
pose_source: odometry
sequence:
  - {name: corner 1, goto: {x_m: 1, y_m: 0, theta_deg: 0}, tolerance: {position_m: 0.02, heading_deg: 2}, until: {timeout_s: 20}}
  - {name: corner 2, goto: {x_m: 1, y_m: 1, theta_deg: 0}, tolerance: {position_m: 0.02, heading_deg: 2}, until: {timeout_s: 20}}
