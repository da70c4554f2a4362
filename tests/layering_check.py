#!/usr/bin/env python3
"""The layering of docs/architecture (DESIGN's table), checked on every source file: each part
includes only the headers of what it may use, so a bench file that includes a plant header, or
plant code that includes LCM, fails here (ctest: unit.layering). Usage: layering_check.py SOURCE_DIR"""
import os
import re
import sys

# The unit a file belongs to: include/omni/<part>/<name> or src/<part>/<name>; link is split into
# the targets CMakeLists.txt builds from it.
LINK_UNITS = {
    "robot_link": "link", "pacer": "link", "odometry_tracker": "link",
    "sim_link": "sim_link",
    "lcm_codec": "lcm_link", "lcm_link": "lcm_link", "log_replay": "lcm_link",
    "robot_server": "lcm_link", "lcm_bus": "lcm_link",
    "serial_bridge": "serial_bridge",
    "sim_node": "sim_node", "world_node": "sim_node", "bus_wait": "sim_node",
}

# What each unit may include (itself always). The generated LCM types are "lcmtypes".
BASE = {"core", "firmware", "motion"}
ALLOWED = {
    "core": {"core", "firmware"},  # the odometry's step is the firmware's (dead_reckoning.hpp)
    "firmware": {"firmware", "motion"},  # the motion modes run omni::motion's Follower
    "motion": {"motion"},
    "plant": BASE | {"plant"},
    "link": BASE | {"link"},
    "sim_link": BASE | {"link", "plant"},
    "lcm_link": BASE | {"link", "lcmtypes"},
    "serial_bridge": BASE | {"link", "lcm_link", "lcmtypes"},
    "sim_node": BASE | {"link", "lcm_link", "sim_link", "plant", "lcmtypes"},
    "bench": BASE | {"link", "bench"},
    "paths": {"paths"},  # where the shipped files are: the standard library only
    "ondemand": {"ondemand"},  # LCM, NLopt and simavr by dlopen: their headers only
    "config": BASE | {"link", "plant", "bench", "config", "paths"},
    "avr": BASE | {"link", "sim_link", "plant", "avr", "paths"},
    "rig": BASE | {"link", "sim_link", "lcm_link", "plant", "bench", "config", "rig", "lcmtypes", "avr"},
    "fit": BASE | {"link", "sim_link", "plant", "bench", "config", "rig", "fit"},
    "view": BASE | {"link", "sim_link", "lcm_link", "plant", "bench", "config", "rig", "view",
                    "lcmtypes"},
    # omni-bench's command line as a library (its sources are the app's, in apps/omni-bench).
    "cli": BASE | {"link", "sim_link", "lcm_link", "plant", "bench", "config", "rig", "fit",
                   "lcmtypes", "paths", "cli"},
}
# Third-party headers, and the units that may include them.
SYSTEM = {
    "box2d/": {"plant"},
    "simavr/": {"avr", "ondemand"},
    "lcm/": {"lcm_link", "serial_bridge", "sim_node", "rig", "view", "ondemand"},
    "yaml-cpp/": {"config"},
    "Eigen/": {"core", "plant", "link", "bench", "config", "rig", "view", "sim_link", "lcm_link",
               "sim_node", "fit"},
}

INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]')


def unit_of_header(path):
    """The unit of an included omni header ("omni/<part>/<name>.hpp" or "omni/<type>_t.hpp")."""
    parts = path.split("/")
    if len(parts) == 2 and parts[1].endswith("_t.hpp"):
        return "lcmtypes"
    if len(parts) < 3:
        return None
    part = parts[1]
    if part == "link":
        return LINK_UNITS.get(os.path.splitext(parts[2])[0], "link?")
    return part


def unit_of_file(root, path):
    rel = os.path.relpath(path, root).split(os.sep)
    if rel[0] == "include" and len(rel) >= 4:
        part, name = rel[2], rel[3]
    elif rel[0] == "src" and len(rel) >= 3:
        part, name = rel[1], rel[2]
    else:
        return None
    if part == "link":
        return LINK_UNITS.get(os.path.splitext(name)[0], "link?")
    return part


def main(root):
    problems = []
    for top in ("include", "src"):
        for folder, _, files in os.walk(os.path.join(root, top)):
            for name in files:
                if not name.endswith((".hpp", ".cpp", ".h")):
                    continue
                path = os.path.join(folder, name)
                unit = unit_of_file(root, path)
                if unit is None:
                    continue
                if unit not in ALLOWED:
                    problems.append(f"{path}: part '{unit}' is not in the layering table")
                    continue
                with open(path, encoding="utf-8") as f:
                    for number, line in enumerate(f, 1):
                        m = INCLUDE.match(line)
                        if not m:
                            continue
                        header = m.group(1)
                        if header.startswith("omni/"):
                            dep = unit_of_header(header)
                            if dep is not None and dep != unit and dep not in ALLOWED[unit]:
                                problems.append(f"{path}:{number}: {unit} may not include {header} ({dep})")
                        for prefix, users in SYSTEM.items():
                            if header.startswith(prefix) and unit not in users:
                                problems.append(f"{path}:{number}: {unit} may not include {header}")
    for p in problems:
        print(p)
    print(f"layering: {len(problems)} problem(s)")
    return 1 if problems else 0


def self_test():
    """The check can fail: a bench file that includes a plant header and LCM, in a tree of its own."""
    import tempfile
    with tempfile.TemporaryDirectory() as root:
        os.makedirs(os.path.join(root, "src", "bench"))
        with open(os.path.join(root, "src", "bench", "bad.cpp"), "w") as f:
            f.write('#include "omni/plant/sim_robot.hpp"\n#include <lcm/lcm-cpp.hpp>\n'
                    '#include "omni/link/robot_link.hpp"\n')
        if main(root) != 1:
            print("self-test: a bench file including plant and LCM was not caught")
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(self_test() or main(sys.argv[1]))
