name: table1-pi-tuning
description: >
  Paper Table 1: a 15 rad/s step on every wheel with Kp 0.1 and Ki 0.1, 0.3, 0.5, on a stand (the
  paper's "no load") and on the floor ("load", where equal wheel speeds spin the robot in place).
  Rise time (10-90 %), overshoot and settling time of wheel 1's measured speed, as the paper measured
  them from the encoder; the true wheel speed beside it.
notes: >
  The paper does not say how the wheels were loaded; here all three wheels get the step, so on the
  floor the robot turns on the spot at r 15 / R = 5.9 rad/s. Settling band 5 % (one encoder count
  is 5 % of 15 rad/s at T = 15 ms, so a 2 % band on the measured speed is never met).
robot: paper
cases:
  - {name: 0.1-0.1.lifted, kp: 0.1, ki: 0.1, lifted: true}
  - {name: 0.1-0.3.lifted, kp: 0.1, ki: 0.3, lifted: true}
  - {name: 0.1-0.5.lifted, kp: 0.1, ki: 0.5, lifted: true}
  - {name: 0.1-0.1.ground, kp: 0.1, ki: 0.1, lifted: false}
  - {name: 0.1-0.3.ground, kp: 0.1, ki: 0.3, lifted: false}
  - {name: 0.1-0.5.ground, kp: 0.1, ki: 0.5, lifted: false}
sequence:
  - {name: step, command: wheel_speeds, values: [15, 15, 15], until: {duration_s: 10}}
metrics:
  step_response: {wheel: 1, settle_band_pct: 5}
