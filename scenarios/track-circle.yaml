name: track-circle
description: >
  Beyond the paper: a circle of radius 0.5 m, counterclockwise from the start with the heading held,
  one lap from rest to rest at 0.3 m/s and at 0.6 m/s, tracked by the bench on the robot's odometry
  and (the camera cases) on an overhead camera fused with it, and at 0.3 m/s by the robot's firmware
  itself on its own odometry (case 0.3 m/s onboard),
  scored as Palacin et al. (Sensors 2021) score three-wheel omni robots: RMS and largest distance
  from the path, RMS heading error.
notes: >
  The speed is reached at 70 % of Table 3's acceleration and kept along the arc; the pull toward
  the centre (v^2 / r: 0.18 and 0.72 m/s^2) is the tracker's to follow.
robot: paper
cases:
  - name: 0.3 m/s
    sequence:
      - {name: lap, circle: {radius_m: 0.5, speed_mps: 0.3, laps: 1}, until: {timeout_s: 30}}
  - name: 0.6 m/s
    sequence:
      - {name: lap, circle: {radius_m: 0.5, speed_mps: 0.6, laps: 1}, until: {timeout_s: 30}}
  - name: 0.3 m/s onboard
    tracker: robot
    sequence:
      - {name: lap, circle: {radius_m: 0.5, speed_mps: 0.3, laps: 1}, until: {timeout_s: 30}}
  - name: 0.3 m/s camera
    pose_source: camera
    sequence:
      - {name: lap, circle: {radius_m: 0.5, speed_mps: 0.3, laps: 1}, until: {timeout_s: 30}}
  - name: 0.6 m/s camera
    pose_source: camera
    sequence:
      - {name: lap, circle: {radius_m: 0.5, speed_mps: 0.6, laps: 1}, until: {timeout_s: 30}}
camera: {rate_hz: 60, position_sd_m: 0.003, heading_sd_deg: 0.5, latency_s: 0.03, drop_pct: 1, gain: 0.2}
