"""The examples under examples/python/ run as their docstrings say, and print what they claim."""

import os
import re
import subprocess
import sys

import pytest


def run_example(source_dir, tmp_path, name, *args):
    done = subprocess.run([sys.executable, str(source_dir / "examples" / "python" / name), *args],
                          capture_output=True, text=True, cwd=tmp_path, env=os.environ.copy(), timeout=240)
    assert done.returncode == 0, done.stderr
    return done.stdout


def test_tune_pi_finds_gains_that_beat_the_papers(source_dir, tmp_path):
    out = run_example(source_dir, tmp_path, "tune_pi.py", "--evaluations", "30")
    costs = [float(c) for c in re.findall(r"cost (\d+\.\d+)", out)]
    assert len(costs) == 4, out  # Table 1's three pairs, then the tuned one
    assert costs[-1] <= min(costs[:3]), out  # started from Kp 0.1 Ki 0.3, it can only improve
    assert re.search(r"tuned \((\d+) runs\): Kp ", out)


def test_sweep_plot_draws_its_figure(source_dir, tmp_path):
    out = run_example(source_dir, tmp_path, "sweep_plot.py", "--runs", "16", "--out", "s.png")
    assert "default/cycle_error.true.mean_cm: 16 runs" in out
    png = (tmp_path / "s.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 10000
    assert not list(tmp_path.glob("*.tmp.png"))


@pytest.mark.parametrize("frames", [False, True])
def test_random_rollout_runs_its_episodes(source_dir, tmp_path, frames):
    args = ["--episodes", "2"] + (["--frames", "f.png"] if frames else [])
    out = run_example(source_dir, tmp_path, "random_rollout.py", *args)
    assert len(re.findall(r"^episode \d: \d+ steps", out, re.M)) == 2, out
    assert (tmp_path / "f.png").exists() == frames
