#!/usr/bin/env python3
"""What Python costs on top of the simulator (docs/python.md, "Performance"), measured in one run:

- advance(n): the time per tick beyond skip(n), the same C++ loop keeping no row; and
  advance_tick() called from Python per tick, beyond the same;
- Gymnasium steps per second of omnibench/GoalReach-v0 on one thread;
- a sweep of table2-repeatability from Python against `omni-bench sweep` of the same runs
  (the same threads, the same machine, one after the other).

Usage: PYTHONPATH=build/release/python python3 benchmarks/python_benchmark.py [OMNI_BENCH] [--runs N]
"""

import argparse
import os
import subprocess
import sys
import tempfile
import time

import gymnasium
import numpy as np

import omnibench
import omnibench.gym  # noqa: F401  (registers the environments)


def best_of(repeats, fn):
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("omni_bench", nargs="?", default="build/release/bin/omni-bench")
    parser.add_argument("--runs", type=int, default=1000, help="runs of the sweep (default 1000)")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    args = parser.parse_args()

    config = omnibench.RobotConfig.load("paper")
    n = 20000

    def fresh():
        robot = omnibench.SimRobot(config, seed=1)
        robot.send(omnibench.Mode.WHEEL_SPEEDS, (0.0, 10.0, -10.0))
        robot.skip(200)  # past the run-up; the watchdog then stops it, the same for every loop
        return robot

    robots = [fresh() for _ in range(3)]
    t_skip = best_of(3, lambda: fresh().skip(n))
    t_advance = best_of(3, lambda: fresh().advance(n))

    def ticks_from_python():
        robot = fresh()
        for _ in range(n):
            robot.advance_tick()

    t_python = best_of(3, ticks_from_python)
    del robots
    per = lambda t: t / n * 1e6  # noqa: E731
    print(f"skip(n):          {per(t_skip):7.3f} us per tick (the C++ loop, no row kept)")
    print(f"advance(n):       {per(t_advance):7.3f} us per tick: {per(t_advance - t_skip):+.3f} us over skip")
    print(f"advance_tick():   {per(t_python):7.3f} us per tick: {per(t_python - t_skip):+.3f} us over skip")

    env = gymnasium.make("omnibench/GoalReach-v0")
    env.reset(seed=0)
    action = np.array([0.5, 0.2, 0.1], dtype=np.float32)
    steps = 5000

    def gym_steps():
        env.reset(seed=0)
        for _ in range(steps):
            _, _, terminated, truncated, _ = env.step(action)
            if terminated or truncated:
                env.reset()

    t_gym = best_of(3, gym_steps)
    print(f"gymnasium step:   {steps / t_gym:7.0f} steps per second ({t_gym / steps * 1e6:.1f} us a step)")

    t0 = time.perf_counter()
    result = omnibench.sweep("table2-repeatability", runs=args.runs, seed=1, jobs=args.jobs)
    t_py = time.perf_counter() - t0
    assert result["values"].shape[0] == args.runs
    with tempfile.TemporaryDirectory() as out:
        t0 = time.perf_counter()
        subprocess.run([args.omni_bench, "sweep", "table2-repeatability", "--runs", str(args.runs), "--seed", "1",
                        "--jobs", str(args.jobs), "--out", os.path.join(out, "s")], check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        t_cli = time.perf_counter() - t0
    print(f"sweep of {args.runs} runs, {args.jobs} threads: Python {t_py:.2f} s, omni-bench {t_cli:.2f} s: "
          f"ratio {t_py / t_cli:.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
