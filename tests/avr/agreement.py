#!/usr/bin/env python3
"""The sketch's own binary in the loop against the host build of the same firmware core, on every
shipped scenario: `omni-bench run S --json` with --link avr and with the built-in simulator (same
robot, same seed), every metric compared within its tolerance (docs/arduino.md, "Agreement"), and
the largest difference of each metric printed. With --reach M, every case on the board and on
the host must also have reached its goals: no segment timed out, and the final pose estimate (the
robot's own, for an onboard tracker) within M metres of the last goal (a goto's tolerance).
--skip-case NAME leaves out the cases of that name in every scenario, --skip-case SCENARIO:NAME
in that scenario only.
Usage: agreement.py [--reach M] [--skip-case [SCENARIO:]NAME]... BIN_DIR SCENARIO..."""
import json
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

PERIOD_S = 0.015  # the shipped scenarios' firmware period (table1 runs every case at it)


def tolerance(name, host):
    """Allowed |avr - host| for a metric, and the rule in words. The time rules come from the host
    itself: delaying its PWM by the 2.4 ms the emulated board takes from the counters' read to the
    PWM's write (0.4 ms of boot phase and 2.0 ms of float math, board.tick_cycles_mean) moves its
    true-speed step times by up to 3 periods and its measured-speed threshold times (counts a
    period, 0.76 rad/s steps, met by a slow approach) by up to 12."""
    floors = {"_rad_s2": 0.05, "_rad_s": 0.1, "_n_s": 0.01, "_cm": 0.2, "_m": 0.005, "_deg": 0.5,
              "_mps2": 0.01, "_mps": 0.005, "_pct": 1.0, "_j": 0.0}
    for suffix, floor in floors.items():
        if name.endswith(suffix):
            return 0.10 * abs(host) + floor, "10 %" + (f" + {floor} {suffix[1:]}" if floor else "")
    if name.startswith("step.true.") and name.endswith("_s"):
        return 3 * PERIOD_S, "3 periods"
    if (name.startswith("step.measured.") or name.startswith("reactivity.")) and name.endswith("_s"):
        return 12 * PERIOD_S, "12 periods (quantised speed)"
    if name.endswith("_s"):
        return 0.10 * abs(host) + 2 * PERIOD_S, "10 % + 2 periods"
    return 0.10 * abs(host), "10 %"


def run(bin_dir, scenario, link):
    cmd = [os.path.join(bin_dir, "omni-bench"), "run", scenario, "--json"] + (["--link", "avr"] if link else [])
    out = subprocess.run(cmd, capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"FAILED: {' '.join(cmd)} exited {out.returncode}: {out.stderr.strip()[-400:]}")
    return json.loads(out.stdout)


def reached(scenario, where, case, reach_m):
    """Failures of a case that did not reach its goals (segments timed out, or the final estimate
    farther than reach_m from the last goal), printed."""
    m = case["metrics"]
    failures = 0
    if not case.get("complete", False) or m.get("segments_timed_out", 1) != 0:
        print(f"FAILED: {scenario} {case['name']} on the {where}: complete {case.get('complete')}, "
              f"{m.get('segments_timed_out')} segments timed out ({case.get('reasons')})")
        failures += 1
    error = m.get("tracking.estimate.final_position_error_m")
    if not isinstance(error, (int, float)) or not error <= reach_m:
        print(f"FAILED: {scenario} {case['name']} on the {where}: final estimate {error} m from the "
              f"goal, allowed {reach_m} m")
        failures += 1
    else:
        print(f"{scenario} {case['name']} on the {where}: goals reached, final estimate "
              f"{error:.4g} m from the last (allowed {reach_m})")
    return failures


def main(bin_dir, scenarios, reach_m=None, skip_cases=()):
    with ThreadPoolExecutor(max_workers=2) as pool:
        jobs = {(s, link): pool.submit(run, bin_dir, s, link) for s in scenarios for link in (True, False)}
        results = {k: v.result() for k, v in jobs.items()}
    failures = 0
    worst = {}
    if reach_m is not None:
        for (s, link), result in sorted(results.items()):
            for case in result["cases"]:
                failures += reached(s, "board" if link else "host", case, reach_m)
    for s in scenarios:
        def kept(c):
            return c["name"] not in skip_cases and f"{s}:{c['name']}" not in skip_cases
        avr = {c["name"]: c["metrics"] for c in results[(s, True)]["cases"] if kept(c)}
        host = {c["name"]: c["metrics"] for c in results[(s, False)]["cases"] if kept(c)}
        if set(avr) != set(host):
            print(f"FAILED: {s}: cases {sorted(avr)} against {sorted(host)}")
            failures += 1
            continue
        for case, metrics in host.items():
            for name, h in metrics.items():
                a = avr[case].get(name)
                if name.startswith("board.") or not isinstance(h, (int, float)) or isinstance(h, bool):
                    continue
                if not isinstance(a, (int, float)):
                    print(f"FAILED: {s} {case} {name}: {a} on the board, {h} in the host build")
                    failures += 1
                    continue
                tol, rule = tolerance(name, h)
                diff = abs(a - h)
                key = f"{s} {name}"
                if key not in worst or diff > worst[key][0]:
                    worst[key] = (diff, case, a, h, rule)
                if diff > tol + 1e-12:
                    print(f"FAILED: {s} {case} {name}: board {a:.6g}, host {h:.6g}: "
                          f"{diff:.3g} apart, allowed {tol:.3g} ({rule})")
                    failures += 1
    print(f"{'metric':58s} {'largest difference':>18s}  case: board / host  (rule)")
    for key, (diff, case, a, h, rule) in sorted(worst.items()):
        if diff > 0:
            print(f"{key:58s} {diff:18.4g}  {case}: {a:.5g} / {h:.5g}  ({rule})")
    checked = len(worst)
    print(f"{checked} metrics compared over {len(scenarios)} scenarios; {failures} outside")
    print(f"{1 if failures == 0 else 0} passed, {1 if failures else 0} failed")
    return 0 if failures == 0 else 1


if __name__ == "__main__":
    args = sys.argv[1:]
    reach = None
    skip = []
    while args[:1] in (["--reach"], ["--skip-case"]):
        if args[0] == "--reach":
            reach = float(args[1])
        else:
            skip.append(args[1])
        args = args[2:]
    sys.exit(main(args[0], args[1:], reach, tuple(skip)))
