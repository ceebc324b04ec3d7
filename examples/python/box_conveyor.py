"""The box_conveyor scenario from Python: status, T, clearance, and a plot of the joint-1
torque of the certified motion against its limit.

    python examples/python/box_conveyor.py [--scenario scenarios/box_conveyor.toml]
                                           [--out out/box_conveyor_tau1.png]
"""

import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import toppath  # noqa: E402


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--scenario", default="scenarios/box_conveyor.toml")
    parser.add_argument("--out", default="out/box_conveyor_tau1.png")
    args = parser.parse_args()

    result = toppath.Scenario.from_file(args.scenario).solve()
    robot = result.robots[0]
    print(f"{robot.name}: {robot.status}, T = {robot.duration:.4f} s, "
          f"{robot.iterations} iterations, clearance {robot.min_clearance:.5f} m")
    if robot.status != toppath.Status.Certified:
        raise SystemExit(f"not certified: {robot.message}")
    motion = robot.sample(1000.0)
    limit = toppath.Limits.from_robot(toppath.Robot.panda()).torque[0]
    fig, ax = plt.subplots(figsize=(7, 3.5))
    ax.plot(motion["t"], motion["tau"][:, 0], label="joint 1 torque")
    for sign in (1, -1):
        ax.axhline(sign * limit, color="grey", linestyle=":")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("tau_1 (N m)")
    ax.set_title(f"box_conveyor: T = {robot.duration:.4f} s, certified")
    ax.legend()
    fig.tight_layout()
    fig.savefig(args.out, dpi=100)
    print(f"wrote {args.out}")
    assert np.all(np.abs(motion["tau"][:, 0]) <= limit * (1 + 1e-4))


if __name__ == "__main__":
    main()
