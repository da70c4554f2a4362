name: track-figure8
description: >
  Beyond the paper: a figure-eight 1.6 m long and 0.8 m wide from the start (the right lobe first),
  one lap from rest to rest at 0.3 m/s with the heading held, tracked by the bench on the robot's
  odometry, (case camera) on an overhead camera fused with it, and (case onboard) by the robot's
  firmware itself on its own odometry.
notes: >
  The curve is p(phi) = a (sin phi, sin(2 phi) / 2) with a = 0.8 m, run at a constant speed along
  its arc length (docs/motion.md).
robot: paper
cases:
  - {name: odometry, pose_source: odometry}
  - {name: camera, pose_source: camera}
  - {name: onboard, tracker: robot}
camera: {rate_hz: 60, position_sd_m: 0.003, heading_sd_deg: 0.5, latency_s: 0.03, drop_pct: 1, gain: 0.2}
sequence:
  - {name: lap, figure8: {size_m: 1.6, speed_mps: 0.3, laps: 1}, until: {timeout_s: 40}}
