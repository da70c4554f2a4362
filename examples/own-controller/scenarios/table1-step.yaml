name: table1-step
description: >
  The paper's Table 1 step (15 rad/s on every wheel, on a stand and on the floor), gated: a
  controller must rise within 1 s and settle within 1.5 s, with at most 10 % overshoot (the
  paper's PI at its chosen Kp 0.1, Ki 0.3 takes 3.4 s and 5.8 s to do so on the stand). With the
  velocity feedforward carrying the steady-state PWM, Ki 0.05 is enough: at Ki 0.3 the integral
  that builds up during the fast rise overshoots 11.7 %.
robot: paper
cases:
  - {name: lifted, kp: 0.1, ki: 0.05, lifted: true}
  - {name: ground, kp: 0.1, ki: 0.05, lifted: false}
sequence:
  - {name: step, command: wheel_speeds, values: [15, 15, 15], until: {duration_s: 10}}
metrics:
  step_response: {wheel: 1, settle_band_pct: 5}
expect:
  step.measured.rise_time_s: [0, 1.0]
  step.measured.settling_time_s: [0, 1.5]
  step.measured.overshoot_pct: [0, 10]
