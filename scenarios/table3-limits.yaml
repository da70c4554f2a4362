name: table3-limits
description: >
  Paper Table 3: full PWM on wheels 2 and 3 (linear) and on all three (spin) for the top speeds;
  the same runs closed loop under the PI for the accelerations.
notes: >
  Acceleration is defined as 0.9 v_top / t_90, where t_90 is the time from the command until the
  speed first reaches 90 % of its final value, in a closed-loop step to wheel speeds of 19 rad/s
  (just under the 19.2 rad/s that full PWM gives on the floor). Under the PI the run-up is limited
  by the integrator, not by the motors (full PWM gives 1.45 m/s^2 and 18.5 rad/s^2 by the same
  definition) or the traction: this is the reading of the paper's figures that fits them.
robot: paper
cases:
  - name: linear-open-loop
    sequence: [{name: full-pwm, command: raw_pwm, values: [0, 255, -255], until: {duration_s: 4}}]
  - name: spin-open-loop
    sequence: [{name: full-pwm, command: raw_pwm, values: [255, 255, 255], until: {duration_s: 4}}]
  - name: linear-pi
    sequence: [{name: step, command: wheel_speeds, values: [0, 19, -19], until: {duration_s: 4}}]
  - name: spin-pi
    sequence: [{name: step, command: wheel_speeds, values: [19, 19, 19], until: {duration_s: 4}}]
metrics:
  speed_limits: true
