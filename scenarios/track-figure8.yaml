name: track-figure8
description: >
  Beyond the paper: a figure-eight 1.6 m long and 0.8 m wide from the start (the right lobe first),
  one lap from rest to rest at 0.3 m/s with the heading held, tracked by the bench on the robot's
  odometry.
notes: >
  The curve is p(phi) = a (sin phi, sin(2 phi) / 2) with a = 0.8 m, run at a constant speed along
  its arc length (docs/motion.md).
robot: paper
sequence:
  - {name: lap, figure8: {size_m: 1.6, speed_mps: 0.3, laps: 1}, until: {timeout_s: 40}}
