name: excitation
description: >
  Wheel-speed steps one wheel at a time, then twists that drive and turn the chassis: a record that
  tells each wheel's motor, the gearbox friction and the yaw inertia apart (tests of omni-bench fit).
sequence:
  - {command: wheel_speeds, values: [12, 0, 0], until: {duration_s: 1.2}}
  - {command: wheel_speeds, values: [0, -12, 0], until: {duration_s: 1.2}}
  - {command: wheel_speeds, values: [0, 0, 12], until: {duration_s: 1.2}}
  - {command: stop, until: {duration_s: 0.5}}
  - {command: body_twist, values: [0.4, 0, 0], until: {duration_s: 1.5}}
  - {command: body_twist, values: [0, 0, 3], until: {duration_s: 1.5}}
  - {command: body_twist, values: [-0.2, 0.3, -2], until: {duration_s: 1.5}}
  - {command: stop, until: {duration_s: 1.0}}
