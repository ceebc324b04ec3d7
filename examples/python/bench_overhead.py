"""Overhead of a Python solve over the Rust solve: the wall time of `Scenario.solve()` seen from
Python minus the solve's own wall time measured in Rust (`result.json`'s `total_seconds`), and
the same for `solve_free_space`, median of REPEATS runs.

    python examples/python/bench_overhead.py [--repeats 21]
"""

import argparse
import json
import os
import platform
import statistics
import time

import numpy as np

import toppath

QA = np.array([-0.9, 0.2, 0.0, -1.8, 0.0, 2.0, 0.785])
QB = np.array([0.9, 0.2, 0.0, -1.8, 0.0, 2.0, 0.785])


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeats", type=int, default=21)
    args = parser.parse_args()
    print(f"machine: {platform.processor() or platform.machine()}; load {os.getloadavg()}")

    print("\n| solve | Python wall (ms) | Rust wall (ms) | overhead (ms) |\n|---|---:|---:|---:|")
    for name in ("box_conveyor", "ur5_free_space"):
        scenario = toppath.Scenario.from_file(f"scenarios/{name}.toml")
        walls, rusts = [], []
        for _ in range(args.repeats):
            started = time.perf_counter()
            result = scenario.solve()
            walls.append(time.perf_counter() - started)
            rusts.append(json.loads(result.to_json())["total_seconds"])
        overhead = statistics.median(w - r for w, r in zip(walls, rusts))
        print(f"| scenario {name} | {1e3 * statistics.median(walls):.3f} | "
              f"{1e3 * statistics.median(rusts):.3f} | {1e3 * overhead:.3f} |")

    panda = toppath.Robot.panda()
    path = toppath.JointPath.line(QA, QB)
    limits = toppath.Limits.from_robot(panda)
    walls, rusts = [], []
    for _ in range(args.repeats):
        started = time.perf_counter()
        solution = toppath.solve_free_space(panda, path, limits, intervals=400)
        walls.append(time.perf_counter() - started)
        rusts.append(solution.total_seconds)
    overhead = statistics.median(w - r for w, r in zip(walls, rusts))
    print(f"| solve_free_space N = 400 | {1e3 * statistics.median(walls):.3f} | "
          f"{1e3 * statistics.median(rusts):.3f} | {1e3 * overhead:.3f} |")


if __name__ == "__main__":
    main()
