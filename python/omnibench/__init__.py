"""omnibench: a simulator and test bench for three-omni-wheel robots, from Python.

The C++ core (omnibench._core) runs the same simulator, firmware core and scenario runner as the
omni-bench command line, so a run here gives the numbers `omni-bench run` gives, bit for bit.
docs/python.md has the whole API; omnibench.gym has a Gymnasium environment.
"""

from __future__ import annotations

from ._core import (
    ConfigError,
    FileError,
    Mode,
    RobotConfig,
    Run,
    Scenario,
    SimRobot,
    run,
    sweep,
)

__all__ = [
    "ConfigError",
    "FileError",
    "Mode",
    "RobotConfig",
    "Run",
    "Scenario",
    "SimRobot",
    "run",
    "sweep",
]
