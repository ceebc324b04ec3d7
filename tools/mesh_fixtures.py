#!/usr/bin/env python3
"""The project's own collision meshes for the mesh tests (tests/mesh_*.rs): one dense,
non-convex link shape written in four formats, and a flat mesh.

The link is a surface of revolution about z: two joint housings (spheres of radius 0.06 m at
z = 0 and z = 0.25 m) joined by a neck of radius 0.035 m, moved off the axis by (0.01, -0.02, 0)
m. Its hull has hundreds of facets; the neck makes it non-convex. Written as

- tests/fixtures/meshes/link_binary.stl  binary STL (m)
- tests/fixtures/meshes/link_ascii.stl   ASCII STL (m)
- tests/fixtures/meshes/link.obj         Wavefront OBJ (m)
- tests/fixtures/meshes/link_mm.dae      COLLADA 1.4 in millimetres with <unit meter="0.001">
- tests/fixtures/meshes/flat.stl         ASCII STL of a square in the plane z = 0 (refused)

and tests/fixtures/meshes/link_vertices.json: the vertices (m) and triangles every reader must
give. The standard library and numpy (e.g. the .venv of `make python-deps`); run from the
repository root:

    .venv/bin/python tools/mesh_fixtures.py
"""

import json
import struct
from pathlib import Path

import numpy as np

OUT = Path("tests/fixtures/meshes")
SEGMENTS = 24  # around z
RINGS = 16  # from pole to pole
OFFSET = np.array([0.01, -0.02, 0.0])
R_HOUSING, R_NECK, LENGTH = 0.06, 0.035, 0.25


def radius(z):
    """Largest radius of the two spheres and the neck at height z (m)."""
    r = 0.0
    for centre in (0.0, LENGTH):
        d = R_HOUSING**2 - (z - centre) ** 2
        if d > 0:
            r = max(r, np.sqrt(d))
    if 0.0 <= z <= LENGTH:
        r = max(r, R_NECK)
    return r


def link_mesh():
    """Vertices (m) and outward triangles of the link."""
    z_low, z_high = -R_HOUSING, LENGTH + R_HOUSING
    # heights denser at the housings: uniform in a parameter, pole to pole
    zs = z_low + (z_high - z_low) * (1 - np.cos(np.linspace(0, np.pi, RINGS + 1))) / 2
    vertices = [np.array([0.0, 0.0, z_low]) + OFFSET]
    for z in zs[1:-1]:
        r = radius(z)
        for k in range(SEGMENTS):
            a = 2 * np.pi * k / SEGMENTS
            vertices.append(np.array([r * np.cos(a), r * np.sin(a), z]) + OFFSET)
    vertices.append(np.array([0.0, 0.0, z_high]) + OFFSET)
    top = len(vertices) - 1
    triangles = []

    def ring(i, k):
        return 1 + i * SEGMENTS + k % SEGMENTS

    for k in range(SEGMENTS):
        triangles.append((0, ring(0, k + 1), ring(0, k)))
    for i in range(RINGS - 2):
        for k in range(SEGMENTS):
            a, b = ring(i, k), ring(i, k + 1)
            c, d = ring(i + 1, k), ring(i + 1, k + 1)
            triangles.append((a, b, d))
            triangles.append((a, d, c))
    for k in range(SEGMENTS):
        triangles.append((top, ring(RINGS - 2, k), ring(RINGS - 2, k + 1)))
    return np.array(vertices), triangles


def normal(v, t):
    n = np.cross(v[t[1]] - v[t[0]], v[t[2]] - v[t[0]])
    return n / np.linalg.norm(n)


def write_binary_stl(path, v, tris):
    with open(path, "wb") as f:
        f.write(b"toppath test link (tools/mesh_fixtures.py)".ljust(80, b" "))
        f.write(struct.pack("<I", len(tris)))
        for t in tris:
            f.write(struct.pack("<3f", *normal(v, t)))
            for i in t:
                f.write(struct.pack("<3f", *v[i]))
            f.write(struct.pack("<H", 0))


def write_ascii_stl(path, v, tris, name="link"):
    lines = [f"solid {name}"]
    for t in tris:
        n = normal(v, t)
        lines.append(f"  facet normal {n[0]:.6g} {n[1]:.6g} {n[2]:.6g}")
        lines.append("    outer loop")
        for i in t:
            lines.append(f"      vertex {v[i][0]:.9g} {v[i][1]:.9g} {v[i][2]:.9g}")
        lines.append("    endloop")
        lines.append("  endfacet")
    lines.append(f"endsolid {name}")
    path.write_text("\n".join(lines) + "\n")


def write_obj(path, v, tris):
    lines = ["# toppath test link (tools/mesh_fixtures.py), metres", "o link"]
    lines += [f"v {p[0]:.9g} {p[1]:.9g} {p[2]:.9g}" for p in v]
    lines += [f"f {t[0] + 1} {t[1] + 1} {t[2] + 1}" for t in tris]
    path.write_text("\n".join(lines) + "\n")


def write_dae_mm(path, v, tris):
    positions = " ".join(f"{c * 1000:.9g}" for p in v for c in p)
    indices = " ".join(str(i) for t in tris for i in t)
    path.write_text(
        f"""<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset>
    <contributor><authoring_tool>tools/mesh_fixtures.py</authoring_tool></contributor>
    <unit name="millimeter" meter="0.001"/>
    <up_axis>Z_UP</up_axis>
  </asset>
  <library_geometries>
    <geometry id="link-mesh" name="link">
      <mesh>
        <source id="link-positions">
          <float_array id="link-positions-array" count="{3 * len(v)}">{positions}</float_array>
          <technique_common>
            <accessor source="#link-positions-array" count="{len(v)}" stride="3">
              <param name="X" type="float"/>
              <param name="Y" type="float"/>
              <param name="Z" type="float"/>
            </accessor>
          </technique_common>
        </source>
        <vertices id="link-vertices">
          <input semantic="POSITION" source="#link-positions"/>
        </vertices>
        <triangles count="{len(tris)}">
          <input semantic="VERTEX" source="#link-vertices" offset="0"/>
          <p>{indices}</p>
        </triangles>
      </mesh>
    </geometry>
  </library_geometries>
  <library_visual_scenes>
    <visual_scene id="Scene" name="Scene">
      <node id="link" name="link" type="NODE">
        <instance_geometry url="#link-mesh" name="link"/>
      </node>
    </visual_scene>
  </library_visual_scenes>
  <scene>
    <instance_visual_scene url="#Scene"/>
  </scene>
</COLLADA>
"""
    )


def main():
    OUT.mkdir(parents=True, exist_ok=True)
    v, tris = link_mesh()
    write_binary_stl(OUT / "link_binary.stl", v, tris)
    write_ascii_stl(OUT / "link_ascii.stl", v, tris)
    write_obj(OUT / "link.obj", v, tris)
    write_dae_mm(OUT / "link_mm.dae", v, tris)
    square = np.array([[0, 0, 0], [0.1, 0, 0], [0.1, 0.1, 0], [0, 0.1, 0]], dtype=float)
    write_ascii_stl(OUT / "flat.stl", square, [(0, 1, 2), (0, 2, 3)], name="flat")
    # the reference the readers are compared with: vertices as float32 (what STL stores)
    (OUT / "link_vertices.json").write_text(
        json.dumps(
            {
                "source": "tools/mesh_fixtures.py",
                "vertices_m": [[float(np.float32(c)) for c in p] for p in v],
                "triangles": [list(t) for t in tris],
            }
        )
    )
    print(f"{len(v)} vertices, {len(tris)} triangles -> {OUT}")


if __name__ == "__main__":
    main()
