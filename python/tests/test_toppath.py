"""The Python package against the Rust API (the `toppath` CLI of the same checkout), its
exceptions, misuse, threads, and toppra in the same process.

Run by `make python-test` (part of `make test`), which installs the package into the project's
virtual environment and sets TOPPATH_BIN to the CLI that `cargo test` built.
"""

import csv
import json
import math
import os
import subprocess
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import toppath

REPO = Path(__file__).resolve().parents[2]
SCENARIOS = REPO / "scenarios"
QA = np.array([-0.9, 0.2, 0.0, -1.8, 0.0, 2.0, 0.785])
QB = np.array([0.9, 0.2, 0.0, -1.8, 0.0, 2.0, 0.785])


def toppath_cli():
    """The CLI of this checkout: TOPPATH_BIN, else cargo's test build."""
    given = os.environ.get("TOPPATH_BIN")
    path = Path(given) if given else REPO / "target" / "debug" / "toppath"
    assert path.is_file(), f"no toppath CLI at {path}: build it (cargo build) or set TOPPATH_BIN"
    return path


def cli_solve(scenario, out):
    """result.json and the motion CSVs of `toppath solve`."""
    subprocess.run(
        [str(toppath_cli()), "solve", str(scenario), "-o", str(out), "--quiet"], check=True
    )
    return json.loads((out / "result.json").read_text())


def read_motion_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], np.array([[float(x) for x in row] for row in rows[1:]])


@pytest.fixture(scope="module")
def box_conveyor():
    return toppath.Scenario.from_file(SCENARIOS / "box_conveyor.toml").solve()


@pytest.mark.parametrize("name", ["box_conveyor", "two_robots", "ur5_free_space"])
def test_results_equal_the_rust_api(tmp_path, name):
    """Status, T (1e-12 relative), iterations and the sampled motion (to round-off) equal the
    CLI's result.json and motion CSV."""
    reference = cli_solve(SCENARIOS / f"{name}.toml", tmp_path)
    result = toppath.Scenario.from_file(SCENARIOS / f"{name}.toml").solve()
    assert len(result.robots) == len(reference["robots"])
    for robot, ref in zip(result.robots, reference["robots"]):
        assert robot.name == ref["name"]
        assert robot.status.name == ref["status"]
        assert robot.duration == pytest.approx(ref["T"], rel=1e-12)
        assert robot.iterations == ref["iterations"]
        ours = json.loads(robot.result_json)
        assert ours["T"] == pytest.approx(ref["T"], rel=1e-12)
        # The grid values of the timing at the nodes, to round-off (Ipopt's MUMPS ordering is
        # not deterministic in the last bits from run to run).
        assert ours["grid"].keys() == ref["grid"].keys()
        for key, values in ref["grid"].items():
            np.testing.assert_allclose(ours["grid"][key], values, rtol=1e-12, atol=1e-15)
        for mine, theirs in zip(ours["clearances"], ref["clearances"]):
            assert mine["min_distance"] == pytest.approx(theirs["min_distance"], rel=1e-9)
        header, table = read_motion_csv(tmp_path / f"{robot.name}.csv")
        rate = 1.0 / (table[1, 0] - table[0, 0])
        motion = robot.sample(round(rate))
        dof = len(ref["joints"])
        assert motion["q"].shape == (table.shape[0], dof)
        # The CSV's numbers read back as the f64 written: equal to round-off (Ipopt's MUMPS
        # ordering varies in the last bits from run to run).
        for key, column in {"t": 0, "s": 1, "sdot": 2}.items():
            np.testing.assert_allclose(motion[key], table[:, column], rtol=1e-12, atol=1e-12)
        for k, key in enumerate(["q", "qdot", "qddot", "tau"]):
            block = table[:, 3 + k * dof : 3 + (k + 1) * dof]
            np.testing.assert_allclose(motion[key], block, rtol=1e-12, atol=1e-12)
        assert header[0].startswith("t")


def test_box_conveyor_is_certified_and_clear(box_conveyor):
    robot = box_conveyor.robot("panda")
    assert box_conveyor.certified
    assert robot.status == toppath.Status.Certified
    assert robot.min_clearance >= 0.01 - 1e-4
    assert robot.duration > robot.free_space_duration
    assert json.loads(box_conveyor.to_json())["robots"][0]["name"] == "panda"
    with pytest.raises(KeyError):
        box_conveyor.robot("no such robot")


def test_input_errors_name_the_file_line_and_field(tmp_path):
    with pytest.raises(toppath.InvalidInput, match=r"<string>:\d+"):
        toppath.Scenario.from_string("version = 1\n[[robots]]\nname = 3\n")
    missing = tmp_path / "missing.toml"
    with pytest.raises(toppath.InvalidInput, match="missing.toml"):
        toppath.Scenario.from_file(missing)
    text = (SCENARIOS / "box_conveyor.toml").read_text().replace("intervals = 50", "intervals = 1")
    with pytest.raises(toppath.InvalidInput, match=r"problem\.intervals") as caught:
        toppath.Scenario.from_string(text, base_dir=SCENARIOS, file_label="box.toml")
    assert isinstance(caught.value, toppath.Error)
    scenario = toppath.Scenario.from_file(SCENARIOS / "box_conveyor.toml")
    for setter, value in [("set_eps", -1.0), ("set_intervals", 0), ("set_gamma_t", math.nan)]:
        with pytest.raises(toppath.InvalidInput):
            getattr(scenario, setter)(value)


def test_a_motion_that_is_not_certified_is_not_handed_out():
    scenario = toppath.Scenario.from_file(SCENARIOS / "box_conveyor.toml")
    scenario.set_eps(0.5)  # the box is within 0.5 m of the start configuration at t = 0
    robot = scenario.solve().robots[0]
    assert robot.status == toppath.Status.CannotBeAvoided
    assert "cannot be avoided" in robot.message
    with pytest.raises(toppath.NotCertified):
        robot.sample(100.0)


def test_free_space_errors():
    panda = toppath.Robot.panda()
    path = toppath.JointPath.line(QA, QB)
    weak = toppath.Limits.from_robot(panda, torque=np.full(7, 0.1))
    with pytest.raises(toppath.Infeasible, match="gravity"):
        toppath.solve_free_space(panda, path, weak)
    limits = toppath.Limits.from_robot(panda)
    with pytest.raises(toppath.SolverFailed, match="max_iterations"):
        toppath.solve_free_space(panda, path, limits, backend="ipopt", max_iterations=2)
    with pytest.raises(toppath.InvalidInput, match="backend"):
        toppath.solve_free_space(panda, path, limits, backend="ma97")
    with pytest.raises(toppath.InvalidInput, match="intervals|grid"):
        toppath.solve_free_space(panda, path, limits, intervals=0)


def test_misuse_raises_exceptions_not_crashes():
    panda = toppath.Robot.panda()
    with pytest.raises(toppath.InvalidInput, match=r"start\[2\]"):
        toppath.JointPath.line(np.array([0.0, 0.0, math.nan, 0, 0, 0, 0]), QB)
    with pytest.raises(toppath.InvalidInput, match="7"):
        toppath.JointPath.line(QA, QB[:6])
    with pytest.raises(TypeError):
        toppath.JointPath.line("not an array", QB)
    with pytest.raises(TypeError):
        toppath.JointPath.line(np.zeros((2, 7)), QB)
    with pytest.raises(toppath.InvalidInput, match="velocity"):
        toppath.Limits.from_robot(panda, velocity=np.ones(3))
    with pytest.raises(TypeError):
        toppath.solve_free_space("panda", toppath.JointPath.line(QA, QB), None)
    line6 = toppath.JointPath.line(QA[:6], QB[:6])
    with pytest.raises(toppath.InvalidInput, match="joints"):
        toppath.solve_free_space(panda, line6, toppath.Limits.from_robot(panda))
    solution = toppath.solve_free_space(
        panda, toppath.JointPath.line(QA, QB), toppath.Limits.from_robot(panda)
    )
    for rate in (0.0, -5.0, math.nan, math.inf):
        with pytest.raises(toppath.InvalidInput):
            solution.sample(rate)
    with pytest.raises(toppath.InvalidInput, match="waypoints"):
        toppath.JointPath.spline(np.zeros((1, 7)))
    with pytest.raises(toppath.InvalidInput):
        panda.inverse_dynamics(QA, QA, QA[:3])


def test_free_space_beside_toppra_at_400_intervals():
    """Same robot dynamics (toppath's RNEA given to toppra), path (the toppath path object) and
    limits: T within 0.2 % (the two discretisations differ; on this path by about 2e-8)."""
    toppra_algo = pytest.importorskip("toppra.algorithm")
    constraint = pytest.importorskip("toppra.constraint")
    panda = toppath.Robot.panda()
    limits = toppath.Limits.from_robot(panda)
    path = toppath.JointPath.line(QA, QB)
    ours = toppath.solve_free_space(panda, path, limits, intervals=400)
    torque, velocity = np.array(limits.torque), np.array(limits.velocity)
    instance = toppra_algo.TOPPRA(
        [
            constraint.JointVelocityConstraint(np.vstack([-velocity, velocity]).T),
            constraint.JointTorqueConstraint(
                panda.inverse_dynamics, np.vstack([-torque, torque]).T, np.zeros(7)
            ),
        ],
        path,  # toppra takes a toppath path as it is
        gridpoints=np.linspace(0.0, 1.0, 401),
        solver_wrapper="seidel",
        parametrizer="ParametrizeConstAccel",
    )
    theirs = instance.compute_trajectory(0.0, 0.0)
    assert theirs is not None
    assert ours.certified
    assert ours.duration == pytest.approx(theirs.duration, rel=2e-3)


def test_a_path_evaluates_like_a_toppra_path():
    middle = 0.5 * (QA + QB) + 0.1
    spline = toppath.JointPath.spline(np.vstack([QA, middle, QB]))
    ss = np.linspace(0.0, 1.0, 11)
    q, dq, ddq = (spline(ss, order) for order in (0, 1, 2))
    assert q.shape == dq.shape == ddq.shape == (11, 7)
    np.testing.assert_allclose(spline(0.0), QA, atol=1e-12)
    np.testing.assert_allclose(q[-1], QB, atol=1e-12)
    h = 1e-6
    np.testing.assert_allclose(dq[5], (spline(0.5 + h) - spline(0.5 - h)) / (2 * h), atol=1e-6)
    np.testing.assert_array_equal(spline.path_interval, [0.0, 1.0])
    with pytest.raises(toppath.InvalidInput, match="order"):
        spline(0.5, 3)
    with pytest.raises(toppath.InvalidInput, match="s = 2"):
        spline(2.0)


def test_backends_agree_and_the_spline_path_solves():
    panda = toppath.Robot.panda()
    limits = toppath.Limits.from_robot(panda)
    path = toppath.JointPath.line(QA, QB)
    durations = [
        toppath.solve_free_space(panda, path, limits, intervals=50, backend=b).duration
        for b in ("reachability", "ipopt", "clarabel")
    ]
    assert max(durations) - min(durations) <= 1e-7 * durations[0]
    middle = 0.5 * (QA + QB) + np.array([0.0, 0.2, 0.0, 0.1, 0.0, 0.0, 0.0])
    spline = toppath.JointPath.spline(np.vstack([QA, middle, QB]))
    solution = toppath.solve_free_space(panda, spline, limits, intervals=100)
    motion = solution.sample(1000.0)
    np.testing.assert_allclose(motion["q"][0], QA, atol=1e-12)
    np.testing.assert_allclose(motion["q"][-1], QB, atol=1e-9)
    assert np.all(np.abs(motion["qdot"]) <= np.array(limits.velocity) * (1 + 1e-4))


def test_solves_release_the_gil_and_run_from_threads():
    scenario = toppath.Scenario.from_file(SCENARIOS / "box_conveyor.toml")
    expected = scenario.solve().robots[0].duration
    counter = {"n": 0, "run": True}

    def count():
        while counter["run"]:
            counter["n"] += 1

    counting = threading.Thread(target=count)
    counting.start()
    time.sleep(0.01)
    before = counter["n"]
    result = scenario.solve()
    during = counter["n"] - before
    counter["run"] = False
    counting.join()
    assert result.robots[0].duration == expected
    # With the GIL held by the solve, the counting thread would not run meanwhile.
    assert during > 10_000, during
    durations = []

    def solve():
        durations.append(toppath.Scenario.from_file(SCENARIOS / "box_conveyor.toml").solve().robots[0].duration)

    threads = [threading.Thread(target=solve) for _ in range(3)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert durations == [expected] * 3


def test_the_readme_quick_start_runs():
    """The README's Python quick start, run as written (from the repository's root)."""
    readme = (REPO / "README.md").read_text()
    start = readme.index("```python\n") + len("```python\n")
    code = readme[start : readme.index("```", start)]
    cwd = os.getcwd()
    try:
        os.chdir(REPO)
        namespace = {}
        exec(compile(code, "README.md", "exec"), namespace)
    finally:
        os.chdir(cwd)
    assert namespace["robot"].status == toppath.Status.Certified


def test_outputs_are_written_or_an_output_error_names_the_folder(tmp_path, box_conveyor):
    written = box_conveyor.write(tmp_path / "out")
    names = sorted(Path(p).name for p in written)
    assert "result.json" in names and "panda.csv" in names
    assert json.loads((tmp_path / "out" / "result.json").read_text())["certified"]
    blocker = tmp_path / "a file"
    blocker.write_text("not a folder")
    with pytest.raises(toppath.OutputError, match="a file") as caught:
        box_conveyor.write(blocker / "out")
    assert isinstance(caught.value, toppath.Error)


def test_a_cartesian_line_stays_on_its_line():
    panda = toppath.Robot.panda()
    start = panda.frame_pose(QA, "panda_link7")
    end = start.copy()
    end[:3, 3] += np.array([0.0, 0.15, -0.05])
    path = toppath.JointPath.cartesian_line(panda, "panda_link7", start, end, QA, "fixed")
    for s in np.linspace(0.0, 1.0, 21):
        placement = panda.frame_pose(path(s), "panda_link7")
        expected = start[:3, 3] + s * (end[:3, 3] - start[:3, 3])
        np.testing.assert_allclose(placement[:3, 3], expected, atol=1e-6)
        np.testing.assert_allclose(placement[:3, :3], start[:3, :3], atol=1e-6)
    solution = toppath.solve_free_space(panda, path, toppath.Limits.from_robot(panda))
    assert solution.certified and solution.duration > 0
    with pytest.raises(toppath.InvalidInput, match="no such frame"):
        toppath.JointPath.cartesian_line(panda, "hand", start, end, QA)
    with pytest.raises(toppath.InvalidInput, match="4x4"):
        toppath.JointPath.cartesian_line(panda, "panda_link7", start[:3], end, QA)


def test_samples_follow_the_rust_timing_to_round_off(tmp_path, box_conveyor):
    """The sampled s, sdot and q against the CLI's timing at full precision (result.json's grid:
    nodes s_k, b_k = sdot_k^2, times t_k; constant path acceleration per interval) and the joint
    line q(s) = qa + s (qb - qa): equal to round-off."""
    grid = cli_solve(SCENARIOS / "box_conveyor.toml", tmp_path)["robots"][0]["grid"]
    s_k, b_k, t_k = (np.array(grid[key], float) for key in ("s", "b", "t"))
    motion = box_conveyor.robots[0].sample(1000.0)
    k = np.clip(np.searchsorted(t_k, motion["t"], side="right") - 1, 0, len(s_k) - 2)
    a = (b_k[k + 1] - b_k[k]) / (2.0 * (s_k[k + 1] - s_k[k]))
    tau = motion["t"] - t_k[k]
    sdot0 = np.sqrt(b_k[k])
    s = np.minimum(s_k[k] + sdot0 * tau + 0.5 * a * tau**2, 1.0)
    np.testing.assert_allclose(motion["s"], s, rtol=0, atol=1e-12)
    sdot = np.maximum(sdot0 + a * tau, 0.0)
    np.testing.assert_allclose(motion["sdot"], sdot, rtol=0, atol=1e-12)
    q = QA[None, :] + motion["s"][:, None] * (QB - QA)[None, :]
    np.testing.assert_allclose(motion["q"], q, rtol=0, atol=1e-12)


def test_the_free_space_solver_can_be_chosen():
    scenario = toppath.Scenario.from_file(SCENARIOS / "ur5_free_space.toml")
    by = {name: scenario.solve(solver=name).robots[0] for name in ("ipopt", "reachability", "clarabel")}
    default = scenario.solve().robots[0]
    # The default goes with solver.backend = "native_then_ipopt": the reachability profile,
    # provably optimal here.
    assert default.duration == by["reachability"].duration and default.iterations == 0
    for name, robot in by.items():
        assert robot.status == toppath.Status.Certified, name
        assert robot.duration == pytest.approx(default.duration, rel=1e-7), name
    assert by["reachability"].iterations == 0 and by["ipopt"].iterations > 0
    with pytest.raises(toppath.InvalidInput, match="solver"):
        scenario.solve(solver="ma97")


def test_shipped_scenarios_read_in_toml_1_0():
    """Every shipped scenario file parses with Python's TOML 1.0 reader (tomllib), not only
    with toppath's (TOML 1.1 allows inline tables over several lines; 1.0 does not)."""
    import tomllib

    files = sorted(SCENARIOS.glob("*.toml"))
    assert len(files) >= 5
    for f in files:
        with open(f, "rb") as fh:
            doc = tomllib.load(fh)
        assert doc["version"] == 1, f
        assert doc["robots"], f
