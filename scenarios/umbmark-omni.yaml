name: umbmark-omni
description: >
  Odometry calibration, UMBmark's way (Borenstein 1996) for a three-wheel omni robot: a 2 m square
  five times clockwise and five counter-clockwise, heading held, then five full turns on the spot
  each way and one straight line of 2 m; every leg a goto on the robot's own odometry. The return
  errors (each run's end minus its start, on the floor) are what `omni-bench calibrate` fits.
notes: >
  Each run starts where the one before ended, as a robot that is not put back on its mark. The
  squares' return errors measure the differences between the wheels' effective radii (clockwise and
  counter-clockwise miss on opposite sides), the turns the effective base radius, the line the
  common scale that no closed path shows. A goto stops within its tolerance (1 cm, 1 deg) of the
  target by the odometry. `omni-bench calibrate --side M` runs it with a square of another side
  (docs/kinematics.md).
robot: paper
cycles: 5
cases:
  - name: cw
    sequence:
      - {name: leg 1, goto: {x_m: 2, y_m: 0, theta_deg: 0}, until: {timeout_s: 30}}
      - {name: leg 2, goto: {x_m: 2, y_m: -2, theta_deg: 0}, until: {timeout_s: 30}}
      - {name: leg 3, goto: {x_m: 0, y_m: -2, theta_deg: 0}, until: {timeout_s: 30}}
      - {name: leg 4, goto: {x_m: 0, y_m: 0, theta_deg: 0}, until: {timeout_s: 30}}
      - {name: rest, command: stop, until: {duration_s: 0.5}}
  - name: ccw
    sequence:
      - {name: leg 1, goto: {x_m: 2, y_m: 0, theta_deg: 0}, until: {timeout_s: 30}}
      - {name: leg 2, goto: {x_m: 2, y_m: 2, theta_deg: 0}, until: {timeout_s: 30}}
      - {name: leg 3, goto: {x_m: 0, y_m: 2, theta_deg: 0}, until: {timeout_s: 30}}
      - {name: leg 4, goto: {x_m: 0, y_m: 0, theta_deg: 0}, until: {timeout_s: 30}}
      - {name: rest, command: stop, until: {duration_s: 0.5}}
  - name: spin-cw
    sequence:
      - {name: quarter 1, goto: {x_m: 0, y_m: 0, theta_deg: -90}, until: {timeout_s: 30}}
      - {name: quarter 2, goto: {x_m: 0, y_m: 0, theta_deg: 180}, until: {timeout_s: 30}}
      - {name: quarter 3, goto: {x_m: 0, y_m: 0, theta_deg: 90}, until: {timeout_s: 30}}
      - {name: quarter 4, goto: {x_m: 0, y_m: 0, theta_deg: 0}, until: {timeout_s: 30}}
      - {name: rest, command: stop, until: {duration_s: 0.5}}
  - name: spin-ccw
    sequence:
      - {name: quarter 1, goto: {x_m: 0, y_m: 0, theta_deg: 90}, until: {timeout_s: 30}}
      - {name: quarter 2, goto: {x_m: 0, y_m: 0, theta_deg: 180}, until: {timeout_s: 30}}
      - {name: quarter 3, goto: {x_m: 0, y_m: 0, theta_deg: -90}, until: {timeout_s: 30}}
      - {name: quarter 4, goto: {x_m: 0, y_m: 0, theta_deg: 0}, until: {timeout_s: 30}}
      - {name: rest, command: stop, until: {duration_s: 0.5}}
  - name: line
    cycles: 1
    sequence:
      - {name: out, goto: {x_m: 2, y_m: 0, theta_deg: 0}, until: {timeout_s: 30}}
      - {name: rest, command: stop, until: {duration_s: 0.5}}
metrics:
  return_error: true
