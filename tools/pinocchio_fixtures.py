#!/usr/bin/env python3
"""Reference fixtures for toppath's kinematics and dynamics, computed with Pinocchio.

Writes tests/fixtures/pinocchio_<robot>.json for
  - robots/panda.urdf            (the project's Panda; chain panda_link0 -> panda_link7, the two
                                  finger joints locked at 0 by pinocchio.buildReducedModel),
  - ../shared/robots/ur5_robot.urdf (third-party UR5 description; chain base_link -> wrist_3_link),
  - robots/ur5.urdf              (the project's UR5-class arm from the DH table).
At N_SAMPLES random configurations (uniform within the position limits; velocities and
accelerations uniform in [-2, 2]) with a fixed seed, each fixture holds: the world placement of
every body frame (link), RNEA torques with gravity (0, 0, -9.81) and without gravity, the mass
matrix (CRBA, symmetrised), and the world-aligned Jacobian of one frame.

Run from the repository root:  python3 tools/pinocchio_fixtures.py
Needs: pip install pin  (tested with pinocchio 4.1.0). The tests need no Python: the JSON files
are committed. Paths written into the fixtures are relative to the repository root.
"""

import json
import os
import sys

import numpy as np
import pinocchio as pin

SEED = 20130701
N_SAMPLES = 25
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

ROBOTS = [
    {
        "name": "panda",
        "urdf": "robots/panda.urdf",
        "base": "panda_link0",
        "tip": "panda_link7",
        "locked": {"panda_finger_joint1": 0.0, "panda_finger_joint2": 0.0},
        "jacobian_frame": "panda_hand_tcp",
    },
    {
        "name": "ur5_shared",
        "urdf": "../shared/robots/ur5_robot.urdf",
        "base": "base_link",
        "tip": "wrist_3_link",
        "locked": {},
        "jacobian_frame": "tool0",
    },
    {
        "name": "ur5_dh",
        "urdf": "robots/ur5.urdf",
        "base": "base_link",
        "tip": "wrist_3_link",
        "locked": {},
        "jacobian_frame": "tool0",
    },
]


def build(spec):
    full = pin.buildModelFromUrdf(os.path.join(ROOT, spec["urdf"]))
    if not spec["locked"]:
        return full
    q_ref = pin.neutral(full)
    lock_ids = []
    for name, value in spec["locked"].items():
        jid = full.getJointId(name)
        assert jid < full.njoints, name
        q_ref[full.joints[jid].idx_q] = value
        lock_ids.append(jid)
    return pin.buildReducedModel(full, lock_ids, q_ref)


def main():
    rng = np.random.default_rng(SEED)
    for spec in ROBOTS:
        model = build(spec)
        data = model.createData()
        model_ng = model.copy()
        model_ng.gravity.linear = np.zeros(3)
        data_ng = model_ng.createData()
        assert np.allclose(model.gravity.linear, [0, 0, -9.81])
        joint_names = [model.names[i] for i in range(1, model.njoints)]
        body_frames = [f.name for f in model.frames if f.type == pin.FrameType.BODY]
        jac_fid = model.getFrameId(spec["jacobian_frame"])
        lo, hi = model.lowerPositionLimit, model.upperPositionLimit
        samples = []
        for _ in range(N_SAMPLES):
            q = rng.uniform(lo, hi)
            v = rng.uniform(-2.0, 2.0, model.nv)
            a = rng.uniform(-2.0, 2.0, model.nv)
            tau = pin.rnea(model, data, q, v, a).copy()
            tau_ng = pin.rnea(model_ng, data_ng, q, v, a).copy()
            m = pin.crba(model, data, q).copy()
            m = np.triu(m) + np.triu(m, 1).T
            pin.framesForwardKinematics(model, data, q)
            frames = {}
            for name in body_frames:
                placement = data.oMf[model.getFrameId(name)]
                frames[name] = {
                    "translation": placement.translation.tolist(),
                    "rotation": placement.rotation.tolist(),
                }
            jac = pin.computeFrameJacobian(
                model, data, q, jac_fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
            )
            samples.append(
                {
                    "q": q.tolist(),
                    "v": v.tolist(),
                    "a": a.tolist(),
                    "tau": tau.tolist(),
                    "tau_without_gravity": tau_ng.tolist(),
                    "mass_matrix": m.tolist(),
                    "frames": frames,
                    "jacobian": jac.tolist(),
                }
            )
        out = {
            "generator": "tools/pinocchio_fixtures.py",
            "pinocchio_version": pin.__version__,
            "seed": SEED,
            "robot": spec["name"],
            "urdf": spec["urdf"],
            "base": spec["base"],
            "tip": spec["tip"],
            "locked": spec["locked"],
            "gravity": model.gravity.linear.tolist(),
            "joint_names": joint_names,
            "jacobian_frame": spec["jacobian_frame"],
            "jacobian_convention": "LOCAL_WORLD_ALIGNED, rows: linear (3) then angular (3)",
            "samples": samples,
        }
        path = os.path.join(ROOT, "tests", "fixtures", f"pinocchio_{spec['name']}.json")
        with open(path, "w") as f:
            json.dump(out, f, indent=1)
            f.write("\n")
        print(f"wrote {os.path.relpath(path, ROOT)}: {model.nq} dof, {len(body_frames)} frames, "
              f"{N_SAMPLES} samples", file=sys.stderr)


if __name__ == "__main__":
    main()
