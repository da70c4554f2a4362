name: soak
description: >
  For the soak test: a short triangle at 10 % loss of commands and of telemetry, run over and over.
robot: paper
cycles: 2
faults: {command_loss_pct: 10, telemetry_loss_pct: 10}
sequence:
  - {name: leg-0, command: world_twist, speed_mps: 0.6, direction_deg: 0, until: {duration_s: 1.0}}
  - {name: leg-120, command: world_twist, speed_mps: 0.6, direction_deg: 120, until: {duration_s: 1.0}}
  - {name: leg-240, command: world_twist, speed_mps: 0.6, direction_deg: 240, until: {duration_s: 1.0}}
  - {name: pause, command: stop, until: {duration_s: 0.5}}
metrics:
  cycle_error: true
