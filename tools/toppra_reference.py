#!/usr/bin/env python3
"""Reference durations of the free-space box_conveyor problem computed with toppra.

Scenario: ../shared/scenarios/box_conveyor.md without the box. Franka Panda, chain panda_link0 ..
panda_link7 with the two finger joints locked at 0 (their subtree lumped into link 7), joint
straight line qa -> qb, rest to rest, |tau_i| <= effort_i, |qdot_i| <= velocity_i (URDF),
gravity 9.81 m/s^2 along -z.

Dynamics come from pinocchio (PyPI `pin`) through toppra's JointTorqueConstraint; the path is a
straight line in joint space given to toppra as a custom geometric path (exact q' and q'' = 0).
The duration is that of toppra's constant-acceleration parametrizer (exact interval times
2 ds / (sdot_k + sdot_k+1) for the solved grid velocities). Several grids and both of toppra's discretisation schemes are written so that the discretisation
error of the reference can be judged.

Usage: python3 tools/toppra_reference.py  (writes tests/fixtures/toppra_box_conveyor.json)
Requires: pip install pin toppra numpy
"""
import json
import os
import sys

import numpy as np
import pinocchio as pin
import toppra as ta
import toppra.algorithm as algo
import toppra.constraint as constraint
from toppra.interpolator import AbstractGeometricPath

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
URDF = os.path.join(REPO, "..", "shared", "robots", "panda.urdf")
OUT = os.path.join(REPO, "tests", "fixtures", "toppra_box_conveyor.json")

QA = np.array([-0.9, 0.2, 0.0, -1.8, 0.0, 2.0, 0.785])
QB = np.array([0.9, 0.2, 0.0, -1.8, 0.0, 2.0, 0.785])


class JointLine(AbstractGeometricPath):
    """q(s) = qa + s (qb - qa), s in [0, 1]."""

    def __init__(self, qa, qb):
        self.qa, self.qb = np.asarray(qa, float), np.asarray(qb, float)

    def __call__(self, ss, order=0):
        scalar = np.isscalar(ss) or np.ndim(ss) == 0
        ss = np.atleast_1d(np.asarray(ss, float))
        d = self.qb - self.qa
        if order == 0:
            out = self.qa[None, :] + ss[:, None] * d[None, :]
        elif order == 1:
            out = np.repeat(d[None, :], len(ss), axis=0)
        else:
            out = np.zeros((len(ss), len(d)))
        return out[0] if scalar else out

    @property
    def dof(self):
        return len(self.qa)

    @property
    def path_interval(self):
        return np.array([0.0, 1.0])

    @property
    def waypoints(self):
        return None


def reduced_panda():
    full = pin.buildModelFromUrdf(URDF)
    lock = [full.getJointId(n) for n in ("panda_finger_joint1", "panda_finger_joint2")]
    model = pin.buildReducedModel(full, lock, pin.neutral(full))
    model.gravity.linear = np.array([0.0, 0.0, -9.81])
    return model


def main():
    model = reduced_panda()
    data = model.createData()
    assert model.nq == 7, model.nq
    effort = np.array(model.effortLimit)
    velocity = np.array(model.velocityLimit)

    def inv_dyn(q, qd, qdd):
        return pin.rnea(model, data, np.asarray(q), np.asarray(qd), np.asarray(qdd)).copy()

    tau_lim = np.vstack([-effort, effort]).T
    vlim = np.vstack([-velocity, velocity]).T
    path = JointLine(QA, QB)

    results = []
    for scheme_name, scheme in (
        ("collocation", constraint.DiscretizationType.Collocation),
        ("interpolation", constraint.DiscretizationType.Interpolation),
    ):
        for points in (1000, 2000, 4000):
            pc_vel = constraint.JointVelocityConstraint(vlim)
            pc_tau = constraint.JointTorqueConstraint(inv_dyn, tau_lim, np.zeros(7), discretization_scheme=scheme)
            instance = algo.TOPPRA(
                [pc_vel, pc_tau],
                path,
                gridpoints=np.linspace(0.0, 1.0, points),
                solver_wrapper="seidel",
                parametrizer="ParametrizeConstAccel",
            )
            traj = instance.compute_trajectory(0.0, 0.0)
            if traj is None:
                sys.exit(f"toppra failed for {scheme_name} with {points} grid points")
            results.append({"scheme": scheme_name, "grid_points": points, "duration": float(traj.duration)})
            print(f"{scheme_name:14s} {points:5d} points: T = {traj.duration:.6f} s")

    reference = next(r for r in results if r["scheme"] == "collocation" and r["grid_points"] == 1000)
    fixture = {
        "source": "tools/toppra_reference.py",
        "toppra_version": ta.__version__ if hasattr(ta, "__version__") else "0.6.10",
        "pinocchio_version": pin.__version__,
        "robot": "../shared/robots/panda.urdf, chain panda_link0..panda_link7, fingers locked at 0",
        "qa": QA.tolist(),
        "qb": QB.tolist(),
        "effort": effort.tolist(),
        "velocity": velocity.tolist(),
        "gravity": [0.0, 0.0, -9.81],
        "duration": reference["duration"],
        "duration_note": "toppra TOPPRA, JointTorqueConstraint (collocation) + JointVelocityConstraint, 1000 grid points",
        "all": results,
    }
    os.makedirs(os.path.dirname(OUT), exist_ok=True)
    with open(OUT, "w") as f:
        json.dump(fixture, f, indent=2)
        f.write("\n")
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
