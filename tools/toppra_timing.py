#!/usr/bin/env python3
"""Timing of toppra (PyPI `toppra`, TOPP-RA with the seidel solver) on the box_conveyor
free-space problem, to set beside toppath's native reachability solver.

Same robot, path, limits and boundary speeds as tools/toppra_reference.py (which see), on the
grids s_k = k / N with N = 50, 200, 1000 intervals, i.e. N + 1 toppra gridpoints, so that both
solvers work on the same nodes. toppra discretises differently (collocation: constraints at
the gridpoints only, for (u_i, x_i)), so its T differs from toppath's on the same N by the
discretisation; the timings compare the work, not the discretisation.

Phases timed (median of REPEATS runs each, wall clock, time.perf_counter):
  setup  constructing algo.TOPPRA: toppra evaluates its constraint parameters there (inverse
         dynamics through pinocchio at every gridpoint), like toppath's sampling + lowering;
  solve  compute_parameterization(0, 0): the backward (controllable sets) and forward passes,
         like toppath's reachability_profile;
  total  setup + compute_trajectory(0, 0) (solve plus the constant-acceleration parametrizer).

Usage: python3 tools/toppra_timing.py [--repeats R]
       (prints a table, writes tests/fixtures/toppra_timing.json)
Requires: pip install pin toppra numpy
"""
import argparse
import json
import os
import platform
import statistics
import sys
import time

import numpy as np
import toppra.algorithm as algo
import toppra.constraint as constraint

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from toppra_reference import QA, QB, JointLine, reduced_panda  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(os.path.dirname(HERE), "tests", "fixtures", "toppra_timing.json")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeats", type=int, default=11)
    args = parser.parse_args()

    import pinocchio as pin

    model = reduced_panda()
    data = model.createData()
    effort = np.array(model.effortLimit)
    velocity = np.array(model.velocityLimit)

    def inv_dyn(q, qd, qdd):
        return pin.rnea(model, data, np.asarray(q), np.asarray(qd), np.asarray(qdd)).copy()

    tau_lim = np.vstack([-effort, effort]).T
    vlim = np.vstack([-velocity, velocity]).T
    path = JointLine(QA, QB)

    def instance(n):
        pc_vel = constraint.JointVelocityConstraint(vlim)
        pc_tau = constraint.JointTorqueConstraint(
            inv_dyn,
            tau_lim,
            np.zeros(7),
            discretization_scheme=constraint.DiscretizationType.Collocation,
        )
        return algo.TOPPRA(
            [pc_vel, pc_tau],
            path,
            gridpoints=np.linspace(0.0, 1.0, n + 1),
            solver_wrapper="seidel",
            parametrizer="ParametrizeConstAccel",
        )

    rows = []
    print(f"toppra {get_version()} (seidel), box_conveyor free space, median of {args.repeats} runs")
    print(f"{'N':>6} {'gridpoints':>10} {'setup [ms]':>11} {'solve [ms]':>11} {'total [ms]':>11} {'T [s]':>10}")
    for n in (50, 200, 1000):
        setups, solves, totals = [], [], []
        duration = None
        for _ in range(args.repeats):
            t0 = time.perf_counter()
            inst = instance(n)
            t1 = time.perf_counter()
            inst.compute_parameterization(0.0, 0.0)
            t2 = time.perf_counter()
            setups.append(t1 - t0)
            solves.append(t2 - t1)
            t3 = time.perf_counter()
            inst2 = instance(n)
            traj = inst2.compute_trajectory(0.0, 0.0)
            t4 = time.perf_counter()
            if traj is None:
                sys.exit(f"toppra failed at N = {n}")
            totals.append(t4 - t3)
            duration = float(traj.duration)
        row = {
            "intervals": n,
            "gridpoints": n + 1,
            "setup_ms": 1e3 * statistics.median(setups),
            "solve_ms": 1e3 * statistics.median(solves),
            "total_ms": 1e3 * statistics.median(totals),
            "duration": duration,
        }
        rows.append(row)
        print(
            f"{n:>6} {n + 1:>10} {row['setup_ms']:>11.2f} {row['solve_ms']:>11.2f} "
            f"{row['total_ms']:>11.2f} {duration:>10.6f}"
        )

    fixture = {
        "source": "tools/toppra_timing.py",
        "toppra_version": get_version(),
        "pinocchio_version": pin.__version__,
        "python": platform.python_version(),
        "machine": platform.machine(),
        "processor": cpu_model(),
        "date": time.strftime("%Y-%m-%d"),
        "repeats": args.repeats,
        "solver_wrapper": "seidel",
        "scheme": "collocation",
        "note": "wall-clock medians; setup = constructing algo.TOPPRA (constraint parameters), "
        "solve = compute_parameterization, total = setup + compute_trajectory",
        "runs": rows,
    }
    os.makedirs(os.path.dirname(OUT), exist_ok=True)
    with open(OUT, "w") as f:
        json.dump(fixture, f, indent=2)
        f.write("\n")
    print(f"wrote {OUT}")


def get_version():
    try:
        from importlib.metadata import version

        return version("toppra")
    except Exception:  # pragma: no cover - metadata missing
        return "unknown"


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor()


if __name__ == "__main__":
    main()
