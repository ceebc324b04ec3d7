"""toppath: time-optimal path following for robot arms with moving-obstacle avoidance.

Python bindings of the Rust library (Debrouwere et al., RoMoCo 2013, Algorithm I, with
certified motions). Units: seconds, metres, radians, newton metres.

    import toppath
    scenario = toppath.Scenario.from_file("scenarios/box_conveyor.toml")
    result = scenario.solve()
    robot = result.robots[0]
    print(robot.status, robot.duration)
    motion = robot.sample(1000.0)   # dict of NumPy arrays: t, s, sdot, q, qdot, qddot, tau

The lower level, for free-space work:

    panda = toppath.Robot.panda()
    path = toppath.JointPath.line(q_start, q_end)
    limits = toppath.Limits.from_robot(panda)
    solution = toppath.solve_free_space(panda, path, limits, intervals=400)
"""

from ._toppath import (
    Error,
    FreeSpaceResult,
    Infeasible,
    InvalidInput,
    JointPath,
    Limits,
    NotCertified,
    OutputError,
    Robot,
    RobotResult,
    Scenario,
    ScenarioResult,
    SolverFailed,
    Status,
    solve_free_space,
)

__all__ = [
    "Error",
    "FreeSpaceResult",
    "Infeasible",
    "InvalidInput",
    "JointPath",
    "Limits",
    "NotCertified",
    "OutputError",
    "Robot",
    "RobotResult",
    "Scenario",
    "ScenarioResult",
    "SolverFailed",
    "Status",
    "solve_free_space",
]
