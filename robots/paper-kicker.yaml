# The paper's robot (robots/paper.yaml, number for number) with a kicker at its front, -x_B: what
# the scenarios with a ball drive (ball-push). Every key, its range and where its value comes
# from: docs/robot-config.md.
name: paper-kicker

geometry:                        # what the firmware and the odometry believe (paper section 3.1)
  wheel_radius_m: 0.051
  base_radius_m: 0.13
  wheel_angles_deg: [0, 120, 240]

chassis:
  mass_kg: 3.0                   # three acrylic decks, three gear motors, 4" omni wheels, battery
  yaw_inertia_kg_m2: 0.028
  com_offset_m: [0, 0]
  collision_radius_m: 0.16

motor:                           # 12 V gear motor, referred to the wheel shaft
  torque_constant_nm_per_a: 0.54
  resistance_ohm: 8.0            # stall 1.5 A at 12 V
  gear_ratio: 50
  efficiency: 0.7
  coulomb_friction_nm: 0.02
  viscous_friction_nm_s: 0.0013  # with the above: no-load 20.4 rad/s, stall 0.55 N m
  wheel_inertia_kg_m2: 0.00266   # the rotor reflected through the gearbox dominates
  current_limit_a: 2.0
  driver_drop_v: 0.0
  pwm_full_scale: 255
  zero_pwm: brake                # the bridge shorts the motor at PWM 0 (slow decay)

traction:
  mu: 0.5
  rolling_resistance: 0.06
  roller_resistance: 0.005

encoder:
  pulses_per_motor_rev: 11       # x 50 gear ratio = 550 counts per wheel turn
  quadrature: false
  missed_edge_probability: 0
  spurious_edge_probability: 0

firmware:                        # the paper's chosen tuning (Table 1)
  period_s: 0.015
  kp: 0.1
  ki: 0.3
  cut_at_zero_setpoint: true
  pwm_limit: 255
  command_timeout_s: 0.5
  max_wheel_speed_rad_s: 30
  wheel_controller: pi           # the paper's PI (docs/own-controller.md for one's own)
  body_controller: track
  controller_params: {}

tolerances:                      # this robot as built: wheel 2 0.66 mm larger in radius, wheel 3 as
  wheel_radius_scale: [1.0, 1.013, 0.987]     # much smaller, their motors' constants 1.4 % either
  motor_constant_scale: [1.0, 1.014, 0.986]   # side; fitted to Table 2 + Fig. 9 by omni-bench fit
                                              # (docs/paper-results.md, "The robot as built")
  resistance_scale: [1.0, 1.0, 1.0]
  mount_offset_deg: [0, 0, 0]
  base_radius_scale: 1.0         # the wheel contacts where the drawing has them
  wheel_radius_sd: 0             # seeded variation on top, for sweeps
  motor_constant_sd: 0
  resistance_sd: 0
  mount_offset_sd_deg: 0

sim:
  physics_dt_s: 0.001
  battery_v: 12.0
  lifted: false
  seed: 1
  start_pose: {x_m: 0, y_m: 0, theta_deg: 0}

arena:                           # an open floor
  boxes: []
  circles: []

motion:                          # what the bench's tracker keeps to (docs/motion.md)
  top_speed_mps: 1.13            # Table 3, first method
  top_acceleration_mps2: 0.869
  top_turn_rate_rad_s: 7.5
  top_angular_acceleration_rad_s2: 6.63
  margin: 0.3                    # plans use 70 % of each: headroom for corrections
  k_position_per_s: 1            # the wheels' PI (Table 1) rises in about 1 s: a gentle loop
  k_heading_per_s: 1
  lead_s: 0.6                    # feedforward taken this far ahead, for the PI's lag
  replan_threshold_m: 0.3

kicker:                          # a solenoid at the front, -x_B (docs/simulator.md, "A kicker")
  impulse_n_s: 0.08              # 1.74 m/s more for the SSL's 46 g ball
  recharge_s: 2                  # the capacitor's charge between kicks
  reach_m: 0.02                  # the ball's surface at most 2 cm ahead of the chassis' circle
  width_m: 0.08                  # and its centre within 4 cm of the robot's front axis
