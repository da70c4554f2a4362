#!/usr/bin/env python3
"""Tune the wheel PI against the paper's Table 1 with SciPy's minimize.

Table 1 steps every wheel to 15 rad/s and reads wheel 1's rise time, overshoot and settling time
from its encoder (scenarios/table1-pi-tuning.yaml runs the paper's three gain pairs). Here the
same step runs on the floor for each (Kp, Ki) Nelder-Mead asks for, as a one-case scenario of its
own, and the cost is the settling time plus a second per 10 % of overshoot: the bench's own step
response metrics (docs/metrics.md), so the tuned gains mean what Table 1's do.

Usage: python3 examples/python/tune_pi.py [--robot paper] [--evaluations 60]
"""

import argparse
import math
import os
import sys
import tempfile

from scipy.optimize import minimize

import omnibench

SCENARIO = """\
name: pi-candidate
robot: {robot}
cases:
  - {{name: candidate, kp: {kp!r}, ki: {ki!r}, lifted: false}}
sequence:
  - {{name: step, command: wheel_speeds, values: [15, 15, 15], until: {{duration_s: 6}}}}
metrics:
  step_response: {{wheel: 1, settle_band_pct: 5}}
"""


def step_metrics(folder: str, robot: str, kp: float, ki: float) -> dict[str, float]:
    path = os.path.join(folder, "candidate.yaml")
    with open(path, "w") as f:
        f.write(SCENARIO.format(robot=robot, kp=kp, ki=ki))
    return omnibench.run(path).metrics["candidate"]


def cost(m: dict[str, float]) -> float:
    settling = m["step.measured.settling_time_s"]
    overshoot = m["step.measured.overshoot_pct"]
    if math.isnan(settling):
        return 100.0  # never settles within the run
    return settling + overshoot / 10.0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robot", default="paper", help="a shipped robot's name or a robot file's path")
    parser.add_argument("--evaluations", type=int, default=60, help="Nelder-Mead's budget of runs")
    args = parser.parse_args()
    robot = os.path.abspath(args.robot) if os.path.exists(args.robot) else args.robot

    table1 = omnibench.run("table1-pi-tuning").metrics
    print("Table 1 on the floor (the paper's gains):")
    for ki in ("0.1", "0.3", "0.5"):
        m = table1[f"0.1-{ki}.ground"]
        print(f"  Kp 0.1 Ki {ki}: rise {m['step.measured.rise_time_s']:.3f} s, overshoot "
              f"{m['step.measured.overshoot_pct']:.2f} %, settling {m['step.measured.settling_time_s']:.3f} s, "
              f"cost {cost(m):.3f}")

    with tempfile.TemporaryDirectory() as folder:
        def objective(x):
            kp, ki = float(x[0]), float(x[1])
            if not (0.0 <= kp <= 5.0 and 0.0 <= ki <= 5.0):
                return 100.0
            return cost(step_metrics(folder, robot, kp, ki))

        result = minimize(objective, x0=[0.1, 0.3], method="Nelder-Mead",
                          options={"maxfev": args.evaluations, "xatol": 1e-3, "fatol": 1e-3,
                                   "initial_simplex": [[0.1, 0.3], [0.3, 0.3], [0.1, 0.6]]})
        kp, ki = (float(v) for v in result.x)
        m = step_metrics(folder, robot, kp, ki)
    print(f"tuned ({result.nfev} runs): Kp {kp:.4f} Ki {ki:.4f}: rise {m['step.measured.rise_time_s']:.3f} s, "
          f"overshoot {m['step.measured.overshoot_pct']:.2f} %, settling {m['step.measured.settling_time_s']:.3f} s, "
          f"cost {cost(m):.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
