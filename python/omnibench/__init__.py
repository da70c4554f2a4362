"""omnibench: a simulator and test bench for three-omni-wheel robots, from Python.

The C++ core (omnibench._core) runs the same simulator, firmware core and scenario runner as the
omni-bench command line, so a run here gives the numbers `omni-bench run` gives, bit for bit.
docs/python.md has the whole API; omnibench.gym has a Gymnasium environment.
"""

import os as _os
import typing as _typing

try:
    import numpy as _np
except ImportError as _error:  # the core's own message would only say "initialization failed"
    raise ImportError("omnibench needs NumPy (Debian: python3-numpy; or pip install numpy)") from _error

# An installed wheel carries the shipped robots and scenarios beside the module; a build tree's
# module finds them in its source tree, and $OMNI_DATA_DIR overrides both.
_here = _os.path.dirname(_os.path.abspath(__file__))
if "OMNI_DATA_DIR" not in _os.environ and _os.path.isdir(_os.path.join(_here, "data", "scenarios")):
    _os.environ["OMNI_DATA_DIR"] = _os.path.join(_here, "data")

from ._core import (  # noqa: E402
    ConfigError,
    FileError,
    Mode,
    OmnibenchWarning,
    RobotConfig,
    Run,
    Scenario,
    SimRobot,
    run,
    sweep,
)

__version__ = "0.1.0"

__all__ = [
    "ConfigError",
    "FileError",
    "Mode",
    "OmnibenchWarning",
    "RobotConfig",
    "Run",
    "Scenario",
    "SimRobot",
    "run",
    "sweep",
    "ticks_frame",
]

# The names of a 3-vector field's columns in ticks_frame.
_POSE = ("x", "y", "theta")
_TWIST = ("vx", "vy", "omega")


def ticks_frame(ticks: _typing.Any) -> _typing.Any:
    """Rows of ticks (Run.ticks(case), or either array SimRobot.advance returns) as a pandas
    DataFrame, a column per number: a 3-vector field becomes three columns, NAME_x, NAME_y,
    NAME_theta for a pose (odometry, pose, true_pose), NAME_vx, NAME_vy, NAME_omega for a twist,
    NAME_1 to NAME_3 for one value per wheel. Raises ImportError when pandas is not installed."""
    try:
        import pandas  # type: ignore[import-untyped]
    except ImportError as error:
        raise ImportError("ticks_frame needs pandas (Debian: python3-pandas; or pip install pandas)") from error
    names = getattr(getattr(ticks, "dtype", None), "names", None)
    if not names:
        raise TypeError("ticks_frame(ticks): give rows with named fields (Run.ticks(case), or an array "
                        f"SimRobot.advance returns), not {type(ticks).__name__}")
    columns: dict[str, _typing.Any] = {}
    for name in names:
        values = ticks[name]
        if values.ndim == 1:
            columns[name] = values
            continue
        if "pose" in name or name == "odometry":
            suffixes: tuple[str, ...] = _POSE
        elif "twist" in name:
            suffixes = _TWIST
        else:
            suffixes = tuple(str(i + 1) for i in range(values.shape[1]))
        for i, suffix in enumerate(suffixes):
            columns[f"{name}_{suffix}"] = _np.ascontiguousarray(values[:, i])
    return pandas.DataFrame(columns)
