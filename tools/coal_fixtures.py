#!/usr/bin/env python3
"""Reference distances between convex polyhedra from coal 3.0.3 (PyPI `coal`), for
tests/geometry_coal.rs.

Random pairs of boxes and convex hulls of random points, with random rigid poses, about half of
them separated and half overlapping (fixed seed). For every pair the fixture stores the shapes in
their own frames (boxes by half extents in m, hulls by their generating points in m), the two
poses (rotation matrix row-major, translation in m) and coal's signed distance (m; negative is
coal's EPA penetration depth) with its nearest points.

Run from the repository root:  python3 tools/coal_fixtures.py
Writes tests/fixtures/coal_distances.json.
"""

import json

import coal
import numpy as np

SEED = 20130506
PAIRS = 48


def random_rotation(rng):
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    w, x, y, z = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def random_shape(rng):
    if rng.random() < 0.4:
        half = rng.uniform(0.05, 0.3, size=3)
        return {"kind": "box", "half_extents": half.tolist()}, coal.Box(*(2.0 * half))
    n = int(rng.integers(6, 15))
    pts = rng.uniform(-0.25, 0.25, size=(n, 3))
    vec = coal.StdVec_Vec3s()
    for p in pts:
        vec.append(p)
    hull = coal.Convex.convexHull(vec, False, None)
    return {"kind": "hull", "points": pts.tolist()}, hull


def transform(rot, trans):
    t = coal.Transform3s()
    t.setRotation(rot)
    t.setTranslation(trans)
    return t


def main():
    rng = np.random.default_rng(SEED)
    cases = []
    for i in range(PAIRS):
        sa, ga = random_shape(rng)
        sb, gb = random_shape(rng)
        ra, rb = random_rotation(rng), random_rotation(rng)
        ta = rng.uniform(-0.5, 0.5, size=3)
        # Even cases: far enough apart to be separated most of the time; odd: overlapping often.
        direction = rng.normal(size=3)
        direction /= np.linalg.norm(direction)
        gap = rng.uniform(0.45, 0.9) if i % 2 == 0 else rng.uniform(0.0, 0.15)
        tb = ta + gap * direction
        req = coal.DistanceRequest()
        req.enable_signed_distance = True
        req.abs_err = 0.0
        req.rel_err = 0.0
        req.gjk_tolerance = 1e-12
        req.epa_tolerance = 1e-10
        res = coal.DistanceResult()
        d = coal.distance(ga, transform(ra, ta), gb, transform(rb, tb), req, res)
        cases.append(
            {
                "shape_a": sa,
                "pose_a": {"rotation": ra.flatten().tolist(), "translation": ta.tolist()},
                "shape_b": sb,
                "pose_b": {"rotation": rb.flatten().tolist(), "translation": tb.tolist()},
                "distance": float(d),
                "nearest_a": np.asarray(res.getNearestPoint1()).tolist(),
                "nearest_b": np.asarray(res.getNearestPoint2()).tolist(),
            }
        )
    out = {
        "source": "coal 3.0.3 (PyPI coal), tools/coal_fixtures.py, seed %d" % SEED,
        "units": "m; rotations row-major; negative distance = coal EPA penetration depth",
        "cases": cases,
    }
    with open("tests/fixtures/coal_distances.json", "w") as f:
        json.dump(out, f, indent=1)
    sep = sum(1 for c in cases if c["distance"] > 0)
    print("wrote %d cases (%d separated, %d overlapping)" % (len(cases), sep, len(cases) - sep))


if __name__ == "__main__":
    main()
