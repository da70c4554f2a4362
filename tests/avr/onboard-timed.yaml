name: onboard-timed
description: >
  Every motion mode of the firmware (goto, path, circle, figure-eight) planned and tracked by the
  sketch itself (tracker robot, on its own odometry), each segment ended by its duration, for
  avr.onboard_modes: the sketch's binary on the emulated board against the host build of the same
  firmware core, compared at the same ticks.
notes: >
  Ended by duration, not by reaching a tolerance: a segment that ends on the first tick within its
  tolerance ends on whichever tick the last millimetre's creep (the encoder's one count a tick)
  happens to cross it, seconds apart between two builds whose PWM differs in a bit, and its metrics
  are taken at that tick (docs/arduino.md, "Agreement"). Here every metric is taken over the same
  ticks on both.
robot: paper
tracker: robot
pose_source: odometry
sequence:
  - {name: goto, goto: {x_m: 1, y_m: 0, theta_deg: 30}, until: {duration_s: 6}}
  - {name: path, path: {waypoints: [[1, 0.6], [0.4, 1], [0, 0.5]], speed_mps: 0.4, corner_speed_mps: 0.1}, until: {duration_s: 9}}
  - {name: circle, circle: {radius_m: 0.4, speed_mps: 0.3, laps: 1}, until: {duration_s: 10}}
  - {name: figure8, figure8: {size_m: 1.2, speed_mps: 0.3, laps: 1}, until: {duration_s: 14}}
