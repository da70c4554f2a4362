name: sec42-kinematics
description: >
  Paper section 4.2: wheel speeds from the inverse kinematics for body twist (0.5 m/s, 0, 0) at
  heading 0, and the twist recovered from them by the forward kinematics.
robot: paper
kinematics_check: {vx: 0.5, vy: 0, omega: 0, theta_deg: 0}
