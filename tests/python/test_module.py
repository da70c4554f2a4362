"""omnibench's module against the command line: the same runs to the same numbers, bit for bit;
its arrays' shapes, types and units; its errors in the command line's words."""

import json
import math
import pathlib
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

import omnibench
from conftest import run_cli


def shipped_scenarios(source_dir: pathlib.Path) -> list[str]:
    return sorted(p.stem for p in (source_dir / "scenarios").glob("*.yaml"))


def test_every_shipped_scenario_is_listed(source_dir):
    names = shipped_scenarios(source_dir)
    assert len(names) >= 12, names  # the shipped set at the time of writing: none may go missing
    assert "table1-pi-tuning" in names and "team-cross" in names


def same_number(a, b) -> bool:
    """JSON's null is the module's NaN; every other number must be the same double."""
    if b is None:
        return isinstance(a, float) and math.isnan(a)
    return float(a) == float(b) and not math.isnan(float(a))


@pytest.mark.parametrize("seed", [None, 5])
def test_a_run_of_every_shipped_scenario_equals_the_cli(omni_bench, source_dir, seed):
    for name in shipped_scenarios(source_dir):
        args = ["run", name, "--json"] + ([] if seed is None else ["--seed", str(seed)])
        cli_text = run_cli(omni_bench, *args, check=False).stdout
        cli = json.loads(cli_text)
        run = omnibench.run(name, seed=seed)
        # metrics.json's whole text, byte for byte.
        assert run.to_json() == cli_text, name
        # And the metrics as the dict gives them, each the same double.
        cases = {c["name"]: c for c in cli["cases"]}
        assert list(run.metrics) == [c["name"] for c in cli["cases"]], name
        for case, values in run.metrics.items():
            assert sorted(values) == sorted(cases[case]["metrics"]), (name, case)
            for metric, value in values.items():
                assert same_number(value, cases[case]["metrics"][metric]), (name, case, metric, value)
            for metric, series in run.series[case].items():
                assert len(series) == len(cases[case]["series"][metric])
                assert all(same_number(a, b) for a, b in zip(series, cases[case]["series"][metric]))
        assert run.seed == cli["seed"]
        assert run.complete == cli["complete"]


def test_a_run_on_another_robot_equals_the_cli_with_robot_config(omni_bench, tmp_path, source_dir):
    robot = tmp_path / "heavy.yaml"
    robot.write_text((source_dir / "robots" / "paper.yaml").read_text().replace("name: paper", "name: heavy", 1))
    cli_text = run_cli(omni_bench, "run", "fig9-forward", "--robot-config", str(robot), "--json").stdout
    assert omnibench.run("fig9-forward", robot=str(robot)).to_json() == cli_text
    assert omnibench.run("fig9-forward", robot=omnibench.RobotConfig.load(str(robot))).to_json() == cli_text


def test_a_sweep_equals_the_clis_runs_csv(omni_bench, tmp_path):
    out = tmp_path / "sweep"
    run_cli(omni_bench, "sweep", "table2-repeatability", "--runs", "12", "--seed", "3", "--jobs", "2", "--out", str(out))
    lines = (out / "runs.csv").read_text().splitlines()
    header = lines[0].split(",")
    rows = [line.split(",") for line in lines[1:]]
    ours = omnibench.sweep("table2-repeatability", runs=12, seed=3, jobs=2)
    assert ours["values"].shape == (12, len(ours["columns"]))
    for column in ours["columns"]:
        k = header.index(column)
        j = ours["columns"].index(column)
        for i, row in enumerate(rows):
            cell = row[k]
            if cell == "":
                assert math.isnan(ours["values"][i, j]), (column, i)
            else:
                assert ours["values"][i, j] == float(cell), (column, i)
    assert [int(r[header.index("seed")]) for r in rows] == list(ours["seeds"])
    # The statistics are sweep.json's, each the same double, and name the runs to rerun.
    plan = json.loads((out / "sweep.json").read_text())
    assert len(plan["summaries"]) == len(ours["summary"]) > 5
    for theirs in plan["summaries"]:
        mine = ours["summary"][theirs["name"]]
        for key in ("count", "mean", "sd", "min", "p5", "p50", "p95", "max"):
            assert mine[key] == theirs[key], (theirs["name"], key)
        assert mine["max_run"] == theirs["max_run"]["run"] and mine["max_seed"] == theirs["max_run"]["seed"]
        assert mine["min_run"] == theirs["min_run"]["run"] and mine["min_seed"] == theirs["min_run"]["seed"]
    assert {u["name"]: u["reason"] for u in plan["unmeasured"]} == ours["unmeasured"]
    assert len(ours["reasons"]) == 12
    # Nothing depends on the threads or the batching.
    one = omnibench.sweep("table2-repeatability", runs=12, seed=3, jobs=1, batch=1)
    assert np.array_equal(one["values"], ours["values"], equal_nan=True)
    assert ours["complete"].all() and ours["incomplete_runs"] == 0


def test_advance_gives_a_row_per_tick_in_si_units():
    config = omnibench.RobotConfig.load("paper")
    robot = omnibench.SimRobot(config, seed=2)
    assert robot.ticks == 1 and robot.time_s == 0.0
    assert robot.send(omnibench.Mode.BODY_TWIST, (0.3, 0.0, 0.0))
    telemetry, truth = robot.advance(100)
    assert telemetry.shape == (100,) and truth.shape == (100,)
    assert telemetry["counts"].dtype == np.int32 and telemetry["counts"].shape == (100, 3)
    assert telemetry["pwm"].dtype == np.int16 and telemetry["measured_rad_s"].dtype == np.float64
    assert truth["pose"].shape == (100, 3) and truth["energy_j"].dtype == np.float64
    # One row per firmware period, in seconds; sequence numbers one apart.
    assert np.allclose(np.diff(telemetry["time_s"]), config.period_s, atol=1e-6)
    assert np.array_equal(np.diff(telemetry["sequence"]), np.ones(99, dtype=np.uint32))
    assert robot.ticks == 101 and robot.time_s == pytest.approx(100 * config.period_s, abs=1e-6)
    # One command only: the watchdog stops the robot 0.5 s after it.
    assert telemetry["mode"][5] == int(omnibench.Mode.BODY_TWIST) and not telemetry["watchdog_tripped"][5]
    assert telemetry["watchdog_tripped"][-1] and (telemetry["pwm"][-1] == 0).all()
    # Fed every tick, 0.3 m/s forward for 6 s: the wheels settle at v cos(30 deg) / r (wheels 2
    # and 3; wheel 1 is across the motion), the robot goes forward, and the odometry follows.
    rows = []
    for _ in range(400):
        robot.send(omnibench.Mode.BODY_TWIST, (0.3, 0.0, 0.0))
        rows.append(robot.advance(1))
    telemetry = np.concatenate([t for t, _ in rows])
    truth = np.concatenate([g for _, g in rows])
    settled = telemetry["time_s"] > telemetry["time_s"][-1] - 1.0
    expected = 0.3 * math.cos(math.radians(30)) / config.wheel_radius_m
    speeds = abs(truth["wheel_speed_rad_s"][settled])
    assert speeds[:, 0].max() < 0.1 * expected
    assert speeds[:, 1].mean() == pytest.approx(expected, rel=0.05)
    assert speeds[:, 2].mean() == pytest.approx(expected, rel=0.05)
    vx = truth["twist_B"][settled][:, 0].mean()
    assert vx == pytest.approx(0.3, rel=0.05)
    x_m = truth["pose"][-1, 0]
    assert 0.5 < x_m < 0.3 * telemetry["time_s"][-1], x_m
    assert abs(telemetry["odometry"][-1, 0] - x_m) < 0.03 * x_m
    assert robot.odometry == tuple(telemetry["odometry"][-1])


def test_the_same_seed_gives_the_same_ticks_and_another_seed_other_ones():
    config = omnibench.RobotConfig.load("paper")

    def drive(seed):
        robot = omnibench.SimRobot(config, seed=seed)
        rows = []
        for _ in range(30):
            robot.send(omnibench.Mode.WHEEL_SPEEDS, (5.0, -5.0, 2.0))
            rows.append(robot.advance(10))
        return np.concatenate([t for t, _ in rows]), np.concatenate([g for _, g in rows])

    t1, g1 = drive(7)
    t2, g2 = drive(7)
    t3, g3 = drive(8)
    assert t1.tobytes() == t2.tobytes() and g1.tobytes() == g2.tobytes()
    assert g1.tobytes() != g3.tobytes()


def test_advance_tick_and_advance_are_the_same_loop():
    config = omnibench.RobotConfig.load("paper")
    a = omnibench.SimRobot(config, seed=4)
    b = omnibench.SimRobot(config, seed=4)
    a.send(omnibench.Mode.BODY_TWIST, (0.2, 0.1, 0.5))
    b.send(omnibench.Mode.BODY_TWIST, (0.2, 0.1, 0.5))
    telemetry, truth = a.advance(50)
    for _ in range(50):
        b.advance_tick()
    assert b.telemetry.tobytes() == telemetry[-1].tobytes()
    assert b.truth.tobytes() == truth[-1].tobytes()
    c = omnibench.SimRobot(config, seed=4)
    c.send(omnibench.Mode.BODY_TWIST, (0.2, 0.1, 0.5))
    c.skip(49)
    assert c.ticks == 50 and c.advance(1)[0][0].tobytes() == telemetry[-1].tobytes()
    assert c.odometry == b.odometry


def test_gains_and_conditions_change_the_run_and_are_checked():
    config = omnibench.RobotConfig.load("paper")

    def final_speed(**change):
        robot = omnibench.SimRobot(config, seed=1)
        if "gains" in change:
            robot.set_gains(*change["gains"])
        if "battery_v" in change:
            robot.set_conditions(battery_v=change["battery_v"])
        robot.send(omnibench.Mode.RAW_PWM, (150.0, 150.0, 150.0))
        telemetry, _ = robot.advance(20)
        robot.send(omnibench.Mode.WHEEL_SPEEDS, (8.0, 8.0, 8.0))
        telemetry, _ = robot.advance(5)
        return telemetry["pwm"][-1].copy(), telemetry["battery_v"][-1]

    pwm, volts = final_speed()
    other_pwm, _ = final_speed(gains=(5.0, 0.5))
    assert not np.array_equal(pwm, other_pwm)
    _, low = final_speed(battery_v=9.0)
    assert volts == pytest.approx(12.0, abs=0.5) and low == pytest.approx(9.0, abs=0.5)
    robot = omnibench.SimRobot(config)
    with pytest.raises(ValueError, match=r"set_gains\(kp=-1, ki=0.3\): each gain must be finite, in \[0, 1000\]"):
        robot.set_gains(-1.0, 0.3)
    with pytest.raises(ValueError, match=r"battery_v=.*\[0, 100\] V"):
        robot.set_conditions(battery_v=float("nan"))
    with pytest.raises(ValueError, match=r"n_ticks is -1"):
        robot.advance(-1)
    assert not robot.send(omnibench.Mode.WHEEL_SPEEDS, (float("nan"), 0.0, 0.0))


def test_a_kept_runs_ticks_are_its_telemetry(omni_bench, tmp_path):
    run = omnibench.run("fig9-forward", keep_ticks=True)
    ticks = run.ticks(run.case_names[0])
    assert ticks.shape[0] > 100 and ticks["has_truth"].all()
    out = tmp_path / "run"
    run_cli(omni_bench, "run", "fig9-forward", "--out", str(out))
    csv = (out / "telemetry.csv").read_text().splitlines()
    header = csv[0].split(",")
    assert len(csv) - 1 == ticks.shape[0]
    last = csv[-1].split(",")
    assert float(last[header.index("time_s")]) == ticks["t_s"][-1]
    assert float(last[header.index("true_x_m")]) == ticks["true_pose"][-1, 0]
    assert int(last[header.index("counts_1")]) == ticks["counts"][-1, 0]
    with pytest.raises(KeyError, match="no case 'nope'"):
        run.ticks("nope")
    with pytest.raises(ValueError, match="keep_ticks=True"):
        omnibench.run("fig9-forward").ticks(run.case_names[0])


def cli_error(omni_bench, *args) -> str:
    done = run_cli(omni_bench, *args, check=False)
    assert done.returncode == 2, done
    message = done.stderr.strip().splitlines()[-1]
    assert message.startswith("omni-bench: ")
    return message[len("omni-bench: "):]


def test_a_bad_scenario_file_is_the_clis_error(omni_bench, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(textwrap.dedent("""\
        name: bad
        robot: paper
        sequence:
          - {twist: [0.3, 0, 0], duration_s: -2}
        """))
    message = cli_error(omni_bench, "run", str(bad))
    with pytest.raises(omnibench.FileError) as error:
        omnibench.Scenario.load(str(bad))
    assert str(error.value) == message
    assert str(bad) in message and ":4:" in message
    with pytest.raises(omnibench.FileError) as error:
        omnibench.run(str(bad))
    assert str(error.value) == message
    assert isinstance(error.value, ValueError)


def test_a_bad_robot_file_is_the_clis_error(omni_bench, tmp_path, source_dir):
    robot = tmp_path / "robot.yaml"
    text = (source_dir / "robots" / "paper.yaml").read_text()
    assert "period_s: 0.015" in text
    robot.write_text(text.replace("period_s: 0.015", "period_s: -1", 1))
    message = cli_error(omni_bench, "run", "fig9-forward", "--robot-config", str(robot))
    with pytest.raises(omnibench.FileError) as error:
        omnibench.RobotConfig.load(str(robot))
    assert str(error.value) == message and "period_s" in message
    with pytest.raises(omnibench.FileError, match="no such scenario file"):
        omnibench.Scenario.load("no-such-scenario")
    with pytest.raises(omnibench.FileError):
        omnibench.RobotConfig.load(str(tmp_path / "missing.yaml"))


def test_sweep_arguments_are_checked():
    with pytest.raises(ValueError, match=r"runs=0"):
        omnibench.sweep("fig9-forward", runs=0)
    with pytest.raises(ValueError, match=r"jobs=0"):
        omnibench.sweep("fig9-forward", runs=2, jobs=0)


def test_a_scenario_and_robot_say_what_they_are():
    scenario = omnibench.Scenario.load("team-cross")
    assert scenario.is_team and scenario.case_names[-1] == "team"
    assert scenario.robot.name == "paper" and scenario.robot.period_s == 0.015
    table1 = omnibench.Scenario.load("table1-pi-tuning")
    assert not table1.is_team and len(table1.case_names) == 6
    assert "name: \"table1-pi-tuning\"" in table1.to_yaml()


def test_ticks_become_a_data_frame_a_column_per_number():
    run = omnibench.run("fig9-forward", keep_ticks=True)
    ticks = run.ticks(run.case_names[0])
    frame = omnibench.ticks_frame(ticks)
    assert len(frame) == ticks.shape[0]
    assert {"t_s", "counts_1", "counts_3", "odometry_theta", "true_pose_x", "true_twist_B_omega"} <= set(frame.columns)
    assert (frame["true_pose_x"].to_numpy() == ticks["true_pose"][:, 0]).all()
    assert (frame["counts_2"].to_numpy() == ticks["counts"][:, 1]).all()
    robot = omnibench.SimRobot(omnibench.RobotConfig.load("paper"))
    telemetry, truth = robot.advance(5)
    assert list(omnibench.ticks_frame(truth).columns[:4]) == ["time_s", "pose_x", "pose_y", "pose_theta"]


def test_render_draws_the_floor_as_the_viewer_does():
    assert omnibench._core.has_view
    config = omnibench.RobotConfig.load("paper")
    robot = omnibench.SimRobot(config, seed=1, record_view=True)
    plain = omnibench.SimRobot(config, seed=1)
    for r in (robot, plain):
        for _ in range(200):
            r.send(omnibench.Mode.BODY_TWIST, (0.3, 0.0, 0.0))
            r.advance_tick()
    scale = 100.0
    image = robot.render(320, 200, centre=(0.0, 0.0), pixels_per_m=scale, goal=(-1.0, 0.5))
    assert image.shape == (200, 320, 3) and image.dtype == np.uint8
    x, y, _ = robot.truth["pose"]

    def pixel(x_m, y_m):
        return tuple(image[int(100 - y_m * scale), int(160 + x_m * scale)])

    assert pixel(x, y) == (255, 140, 0)           # the robot's body where it truly is
    assert pixel(-1.0 + 0.005, 0.5 + 0.005) == (235, 235, 235)  # the goal's cross
    assert tuple(image[2, 2]) == (24, 26, 30)     # the floor
    colours = {tuple(c) for c in image.reshape(-1, 3)}
    assert (80, 220, 100) in colours              # the true trace
    unrecorded = {tuple(c) for c in plain.render(320, 200, centre=(0.0, 0.0), pixels_per_m=scale).reshape(-1, 3)}
    assert (80, 220, 100) not in unrecorded and (255, 140, 0) in unrecorded
    # The same state renders to the same bytes; the recording changes no number of the run.
    assert robot.render(320, 200, centre=(0.0, 0.0), pixels_per_m=scale, goal=(-1.0, 0.5)).tobytes() == image.tobytes()
    assert robot.truth.tobytes() == plain.truth.tobytes()
    with pytest.raises(ValueError, match=r"\[16, 4096\]"):
        robot.render(8, 8)


def cli_says(omni_bench, *args) -> list[str]:
    """What omni-bench says on stderr about a run (after its name), progress lines left out."""
    done = run_cli(omni_bench, *args, check=False)
    return [line[len("omni-bench: "):] for line in done.stderr.splitlines()
            if line.startswith("omni-bench: ") and ("warning:" in line or "defaults" in line)]


def test_what_the_cli_warns_of_python_warns_of_in_the_same_words(omni_bench, tmp_path, source_dir):
    robot = tmp_path / "sparse.yaml"  # a robot file that leaves keys to the defaults
    robot.write_text("name: sparse\ngeometry: {wheel_radius_m: 0.03, base_radius_m: 0.09}\n")
    fast = tmp_path / "fast.yaml"  # a twist beyond what its wheels can do
    fast.write_text(textwrap.dedent("""\
        name: fast
        robot: paper
        sequence:
          - {command: body_twist, values: [2.0, 0, 0], until: {duration_s: 1}}
        """))
    for scenario, robot_args in ((fast, []), ("fig9-forward", ["--robot-config", str(robot)])):
        said = cli_says(omni_bench, "run", str(scenario), "--json", *robot_args)
        assert said, (scenario, "the CLI says something of this run")
        with pytest.warns(omnibench.OmnibenchWarning) as caught:
            omnibench.run(str(scenario), robot=str(robot) if robot_args else None)
        assert [str(w.message) for w in caught] == said
    assert omnibench.RobotConfig.load(robot).warnings == cli_says(omni_bench, "run", "fig9-forward", "--json",
                                                                  "--robot-config", str(robot))
    with pytest.warns(omnibench.OmnibenchWarning, match="defaults"):
        omnibench.SimRobot(omnibench.RobotConfig.load(robot))
    assert omnibench.RobotConfig.load("paper").warnings == []


def test_paths_are_strs_or_pathlib_paths(omni_bench, source_dir):
    scenario = source_dir / "scenarios" / "fig9-forward.yaml"
    robot = source_dir / "robots" / "paper.yaml"
    assert omnibench.RobotConfig.load(robot).path == str(robot)
    assert omnibench.Scenario.load(scenario).name == "fig9-forward"
    expected = omnibench.run("fig9-forward").to_json()
    assert omnibench.run(scenario, robot=robot).to_json() == expected
    assert omnibench.sweep(scenario, runs=2, robot=robot)["values"].shape[0] == 2
    with pytest.raises(TypeError, match=r"robot: give a path \(a str or a pathlib.Path\), not int"):
        omnibench.run("fig9-forward", robot=123)
    with pytest.raises(TypeError, match=r"RobotConfig.load\(path\): give a path"):
        omnibench.RobotConfig.load(1.5)


def test_a_missing_robot_is_named(tmp_path):
    with pytest.raises(omnibench.FileError, match=r"^'nosuch': no such robot file, nor a shipped robot"):
        omnibench.RobotConfig.load("nosuch")
    with pytest.raises(omnibench.FileError, match=r"nosuch.yaml"):
        omnibench.RobotConfig.load("nosuch.yaml")


def test_ctrl_c_stops_a_long_advance_or_skip(tmp_path):
    script = tmp_path / "long.py"
    script.write_text(textwrap.dedent("""\
        import sys, omnibench
        robot = omnibench.SimRobot(omnibench.RobotConfig.load("paper"))
        print("started", flush=True)
        try:
            getattr(robot, sys.argv[1])(10**9)
        except KeyboardInterrupt:
            print("interrupted after", robot.ticks, "ticks", flush=True)
        """))
    for method in ("skip",):  # advance(10**9) would not fit in memory: skip is its loop, keeping no row
        child = subprocess.Popen([sys.executable, str(script), method], stdout=subprocess.PIPE, text=True)
        assert child.stdout.readline().strip() == "started"
        time.sleep(0.5)
        child.send_signal(signal.SIGINT)
        out, _ = child.communicate(timeout=10)
        assert child.returncode == 0 and "interrupted after" in out, out


def test_ticks_frame_refuses_what_is_not_rows():
    with pytest.raises(TypeError, match="named fields"):
        omnibench.ticks_frame([1, 2, 3])
    with pytest.raises(TypeError, match="named fields"):
        omnibench.ticks_frame(np.zeros(3))
