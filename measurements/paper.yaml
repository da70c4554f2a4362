# The paper's own measurements of its robot, as a measurements file (docs/scenarios.md,
# "Measurements"): what `omni-bench paper --measured` puts beside the simulator's numbers and what
# `omni-bench fit --measured` fits the robot's tolerances to (docs/paper-results.md).
source: >
  the paper's Table 2 (each cycle's end-point error, a tape on the floor) and Fig. 9 (a drift of
  0.15 m towards y at x = 2.5 m, read off its trajectory plot)
series:
  table2.cycle_error_cm: [3.75, 3.5, 3.25, 4.5, 4, 3.75, 3.9, 3, 3.25, 4.25]
values:
  fig9.drift_y_m: 0.15
resolution:
  table2.cycle_error_cm: 0.25   # the table's values are read to a quarter of a centimetre
  fig9.drift_y_m: 0.01          # given to the centimetre
