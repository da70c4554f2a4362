#!/usr/bin/env python3
"""A random policy in the Gymnasium environment omnibench/GoalReach-v0.

Rolls out --episodes episodes of uniformly random body twists, each seeded, and prints each
episode's length, return and how close the robot came to its goal; with --frames, also draws the
last frame of the first episode (render_mode="rgb_array") to a PNG.

Usage: python3 examples/python/random_rollout.py [--episodes 5] [--frames rollout.png]
"""

import argparse
import sys

import gymnasium
import numpy as np

import omnibench.gym  # noqa: F401  (registers omnibench/GoalReach-v0)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=5)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--frames", help="write the first episode's last frame here (PNG)")
    args = parser.parse_args()

    env = gymnasium.make("omnibench/GoalReach-v0", render_mode="rgb_array" if args.frames else None)
    env.action_space.seed(args.seed)
    for episode in range(args.episodes):
        obs, info = env.reset(seed=args.seed + episode)
        closest = info["distance_m"]
        total, steps = 0.0, 0
        while True:
            obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
            total += reward
            steps += 1
            closest = min(closest, info["distance_m"])
            if terminated or truncated:
                break
        print(f"episode {episode}: {steps} steps ({info['time_s']:.2f} s), return {total:+.4f}, "
              f"goal {np.round(info['goal'], 3)}, closest {closest:.3f} m, "
              f"{'reached' if info['is_success'] else 'not reached'}")
        if args.frames and episode == 0:
            import matplotlib

            matplotlib.use("Agg")
            import matplotlib.pyplot as plt

            plt.imsave(args.frames, env.render())
            print(f"wrote {args.frames}")
    env.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
