name: table3-limits
description: >
  Paper Table 3: full PWM on wheels 2 and 3 (linear) and on all three (spin) for the top speeds;
  the same runs closed loop under the PI for the accelerations.
notes: >
  Each row pair of the paper's Table 3 comes from one drive "with the maximum linear velocity and
  acceleration". Top speeds come from full PWM (the paper's "rated voltage"); accelerations from the
  same drives made through the firmware's PI, which is asked for the motor's no-load speed at 12 V,
  20.4 rad/s, more than the wheels reach on the floor, so the loop ends at full PWM and at the same
  top speeds. Acceleration is 0.9 v_top / t_90, t_90 the time from the command to the first tick at
  90 % of v_top. The result depends on the setpoint asked (19 rad/s, which the wheels reach, gives
  0.83 m/s^2 and 5.50 rad/s^2; 22 rad/s gives 0.93 and 7.3): docs/paper-results.md has the table.
  Full PWM from rest gives 1.45 m/s^2 and 18.5 rad/s^2 by the same definition, far above the
  paper's numbers, so these are read as the PI's run-up.
robot: paper
cases:
  - name: linear-open-loop
    sequence: [{name: full-pwm, command: raw_pwm, values: [0, 255, -255], until: {duration_s: 4}}]
  - name: spin-open-loop
    sequence: [{name: full-pwm, command: raw_pwm, values: [255, 255, 255], until: {duration_s: 4}}]
  - name: linear-pi
    sequence: [{name: step, command: wheel_speeds, values: [0, 20.4, -20.4], until: {duration_s: 4}}]
  - name: spin-pi
    sequence: [{name: step, command: wheel_speeds, values: [20.4, 20.4, 20.4], until: {duration_s: 4}}]
metrics:
  speed_limits: true
