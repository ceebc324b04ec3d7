"""Free-space time-optimal motion of the Panda along a joint line, solved by toppath and by
toppra in the same process (toppra takes toppath's path object and its torque constraint calls
toppath's RNEA), with a plot of both speed profiles.

    python examples/python/quick_start.py [--out out/quick_start.png]
"""

import argparse
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import toppra.algorithm as algo  # noqa: E402
import toppra.constraint as constraint  # noqa: E402

import toppath  # noqa: E402

QA = np.array([-0.9, 0.2, 0.0, -1.8, 0.0, 2.0, 0.785])
QB = np.array([0.9, 0.2, 0.0, -1.8, 0.0, 2.0, 0.785])
INTERVALS = 400


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--out", default="out/quick_start.png")
    args = parser.parse_args()

    # toppath: robot, path, limits, solve (four steps, like toppra's quick start).
    panda = toppath.Robot.panda()
    path = toppath.JointPath.line(QA, QB)
    limits = toppath.Limits.from_robot(panda)
    started = time.perf_counter()
    ours = toppath.solve_free_space(panda, path, limits, intervals=INTERVALS)
    ours_ms = 1e3 * (time.perf_counter() - started)

    torque, velocity = np.array(limits.torque), np.array(limits.velocity)
    started = time.perf_counter()
    instance = algo.TOPPRA(
        [
            constraint.JointVelocityConstraint(np.vstack([-velocity, velocity]).T),
            constraint.JointTorqueConstraint(
                panda.inverse_dynamics, np.vstack([-torque, torque]).T, np.zeros(7)
            ),
        ],
        path,  # toppra takes the toppath path as it is
        gridpoints=np.linspace(0.0, 1.0, INTERVALS + 1),
        solver_wrapper="seidel",
        parametrizer="ParametrizeConstAccel",
    )
    theirs = instance.compute_trajectory(0.0, 0.0)
    theirs_ms = 1e3 * (time.perf_counter() - started)

    print(f"toppath: T = {ours.duration:.6f} s ({ours.status}, certified {ours.certified}, "
          f"{ours_ms:.1f} ms)")
    print(f"toppra:  T = {theirs.duration:.6f} s ({theirs_ms:.1f} ms)")
    print(f"relative difference {(ours.duration - theirs.duration) / theirs.duration:+.2e}")

    motion = ours.sample(1000.0)
    ts = np.linspace(0.0, theirs.duration, 500)
    fig, (speed, torques) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    speed.plot(motion["t"], motion["sdot"], label="toppath")
    speed.plot(ts, theirs(ts, 1)[:, 0] / (QB[0] - QA[0]), "--", label="toppra")
    speed.set_ylabel("path speed sdot (1/s)")
    speed.legend()
    torques.plot(motion["t"], motion["tau"] / torque, linewidth=0.8)
    torques.set_ylabel("torque / limit")
    torques.set_xlabel("t (s)")
    fig.tight_layout()
    fig.savefig(args.out, dpi=100)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
