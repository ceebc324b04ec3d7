//! Mesh files and their conservative polyhedra: the four readers on the project's own link mesh
//! (tests/fixtures/meshes, written by tools/mesh_fixtures.py), scale, the errors of bad files,
//! and the bounding polyhedron's promises (every vertex inside, face budget, distances to
//! random convex shapes between the mesh hull's distance and that minus the reported Hausdorff
//! excess, with parry's own hull and GJK as the reference).

use std::path::{Path, PathBuf};

use nalgebra::Vector3;
use parry3d_f64::math::{Pose as GPose, Vector as GVec};
use parry3d_f64::shape::ConvexPolyhedron as ParryHull;
use toppath::geometry::{distance, ConvexPolyhedron, GeometryError};
use toppath::mesh::{load_mesh, MeshError, TriangleMesh};
use toppath::spatial::Pose;

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/meshes")
        .join(name)
}

fn one() -> Vector3<f64> {
    Vector3::new(1.0, 1.0, 1.0)
}

/// The reference vertices (m, float32 values) and triangles of tools/mesh_fixtures.py.
fn reference() -> (Vec<Vector3<f64>>, usize) {
    let text = std::fs::read_to_string(fixture("link_vertices.json")).unwrap();
    let doc: serde_json::Value = serde_json::from_str(&text).unwrap();
    let vertices = doc["vertices_m"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            let c: Vec<f64> = p
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect();
            Vector3::new(c[0], c[1], c[2])
        })
        .collect();
    (vertices, doc["triangles"].as_array().unwrap().len())
}

/// Every vertex of `a` is within `tol` of one of `b`, and the other way round.
fn same_point_sets(a: &[Vector3<f64>], b: &[Vector3<f64>], tol: f64) -> bool {
    let covered = |x: &[Vector3<f64>], y: &[Vector3<f64>]| {
        x.iter().all(|p| y.iter().any(|q| (p - q).norm() <= tol))
    };
    covered(a, b) && covered(b, a)
}

fn used_vertices(mesh: &TriangleMesh) -> Vec<Vector3<f64>> {
    mesh.triangles()
        .iter()
        .flat_map(|t| t.map(|i| mesh.vertices()[i as usize]))
        .collect()
}

#[test]
fn the_four_readers_give_the_same_link() {
    let (vertices, triangles) = reference();
    for (file, tol) in [
        ("link_binary.stl", 1e-12),
        ("link_ascii.stl", 1e-8),
        ("link.obj", 1e-8),
        // millimetres times the file's <unit meter="0.001">, in float32
        ("link_mm.dae", 1e-7),
    ] {
        let mesh = load_mesh(&fixture(file), &one()).unwrap();
        assert_eq!(mesh.triangles().len(), triangles, "{file}");
        assert!(
            same_point_sets(&used_vertices(&mesh), &vertices, tol),
            "{file}: vertices differ from tools/mesh_fixtures.py's by more than {tol} m"
        );
        assert_eq!(mesh.file(), fixture(file).as_path());
    }
}

#[test]
fn scale_multiplies_each_axis() {
    let plain = load_mesh(&fixture("link.obj"), &one()).unwrap();
    let scale = Vector3::new(2.0, 1.0, 0.5);
    let scaled = load_mesh(&fixture("link.obj"), &scale).unwrap();
    for (p, q) in plain.vertices().iter().zip(scaled.vertices()) {
        assert!((p.component_mul(&scale) - q).norm() < 1e-15);
    }
}

/// A temporary folder for bad files, removed at the end.
struct Scratch(PathBuf);

impl Scratch {
    fn new(tag: &str) -> Self {
        let dir = std::env::temp_dir().join(format!("toppath-mesh-{tag}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        Self(dir)
    }

    fn write(&self, name: &str, text: &str) -> PathBuf {
        let p = self.0.join(name);
        std::fs::write(&p, text).unwrap();
        p
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Which errors a case accepts.
type ErrorKind = fn(&MeshError) -> bool;

#[test]
fn bad_files_are_refused_with_their_name() {
    let dir = Scratch::new("bad");
    let missing = dir.0.join("missing.stl");
    let garbage = dir.write("garbage.stl", "solid x\n  facet normal oops\n");
    let unknown = dir.write("mesh.xyz", "1 2 3\n");
    let empty = dir.write("empty.obj", "# no faces\nv 0 0 0\nv 1 0 0\n");
    let cases: [(&Path, ErrorKind); 4] = [
        (&missing, |e| matches!(e, MeshError::Read { .. })),
        (&garbage, |e| {
            matches!(e, MeshError::Read { .. } | MeshError::Empty { .. })
        }),
        (&unknown, |e| matches!(e, MeshError::Read { .. })),
        (&empty, |e| matches!(e, MeshError::Empty { .. })),
    ];
    for (file, expected) in cases {
        let e = load_mesh(file, &one()).unwrap_err();
        assert!(expected(&e), "{}: {e:?}", file.display());
        let message = e.to_string();
        assert!(
            message.contains(&file.display().to_string()),
            "the message names the file: {message}"
        );
    }
}

#[test]
fn non_finite_vertices_and_scales_are_refused() {
    let dir = Scratch::new("nan");
    let nan = dir.write(
        "nan.obj",
        "v 0 0 0\nv 1 0 0\nv 0 nan 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\n",
    );
    match load_mesh(&nan, &one()) {
        Err(MeshError::NonFinite { file, vertex }) => {
            assert_eq!(file, nan);
            assert_eq!(vertex, 2);
        }
        // a reader that rejects the number itself names the file too
        Err(e @ MeshError::Read { .. }) => assert!(e.to_string().contains("nan.obj")),
        other => panic!("a NaN vertex must be refused: {other:?}"),
    }
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let e = load_mesh(&fixture("link.obj"), &Vector3::new(1.0, bad, 1.0)).unwrap_err();
        assert!(matches!(e, MeshError::InvalidScale { .. }), "{e:?}");
        assert!(e.to_string().contains("link.obj"));
    }
}

#[test]
fn a_flat_mesh_gives_no_body() {
    let mesh = load_mesh(&fixture("flat.stl"), &one()).unwrap();
    let e = mesh.bounding_polyhedron(16).unwrap_err();
    assert!(
        matches!(
            &e,
            MeshError::Shape {
                source: GeometryError::Flat { .. } | GeometryError::TooFewPoints { .. },
                ..
            }
        ),
        "{e:?}"
    );
    assert!(e.to_string().contains("flat.stl"), "{e}");
}

#[test]
fn the_bounding_polyhedron_contains_every_vertex_within_its_budget() {
    let mesh = load_mesh(&fixture("link_binary.stl"), &one()).unwrap();
    let mut previous_volume_excess = f64::INFINITY;
    for budget in [4, 5, 6, 8, 12, 16, 32, 64] {
        let b = mesh.bounding_polyhedron(budget).unwrap();
        assert!(
            b.hull_faces > 64,
            "the link's hull has {} facets",
            b.hull_faces
        );
        let p = &b.polyhedron;
        assert!(
            p.num_faces() <= budget,
            "{} faces > {budget}",
            p.num_faces()
        );
        for v in mesh.vertices() {
            let worst = p.halfspaces().max_violation(v);
            assert!(
                worst <= 1e-12,
                "budget {budget}: a vertex is {worst} m outside"
            );
        }
        assert!(b.hausdorff > 0.0 && b.hausdorff.is_finite());
        if budget >= 8 {
            assert!(
                b.volume_excess <= previous_volume_excess * 1.5 + 1e-9,
                "budget {budget}: volume excess {} after {previous_volume_excess}",
                b.volume_excess
            );
        }
        previous_volume_excess = b.volume_excess;
    }
    let fine = mesh.bounding_polyhedron(64).unwrap();
    assert!(
        fine.hausdorff < 0.01,
        "64 faces come within {} m of a link 0.12 m thick",
        fine.hausdorff
    );
    assert!(
        ConvexPolyhedron::bounding(mesh.vertices(), 3).is_err(),
        "a budget of 3 faces bounds nothing"
    );
}

/// A small xorshift generator: reproducible random shapes without a dependency.
struct Rng(u64);

impl Rng {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        lo + (hi - lo) * (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn glam(v: &Vector3<f64>) -> GVec {
    GVec::new(v.x, v.y, v.z)
}

#[test]
fn distances_to_random_convex_shapes_lie_within_the_reported_excess() {
    let mesh = load_mesh(&fixture("link_binary.stl"), &one()).unwrap();
    let points: Vec<GVec> = mesh.vertices().iter().map(glam).collect();
    let mesh_hull = ParryHull::from_convex_hull(&points).unwrap();
    let mut rng = Rng(0x5eed_2013);
    let mut separated = 0;
    for budget in [8, 16] {
        let b = mesh.bounding_polyhedron(budget).unwrap();
        for _ in 0..100 {
            // a random hull of 8 points, 2-6 cm across, placed around the link
            let centre = Vector3::new(
                rng.uniform(-0.15, 0.17),
                rng.uniform(-0.17, 0.15),
                rng.uniform(-0.15, 0.4),
            );
            let size = rng.uniform(0.02, 0.06);
            let shape: Vec<Vector3<f64>> = (0..8)
                .map(|_| {
                    centre
                        + size
                            * Vector3::new(
                                rng.uniform(-1.0, 1.0),
                                rng.uniform(-1.0, 1.0),
                                rng.uniform(-1.0, 1.0),
                            )
                })
                .collect();
            let other = ConvexPolyhedron::convex_hull(&shape).unwrap();
            let ours =
                distance(&b.polyhedron, &Pose::identity(), &other, &Pose::identity()).distance;
            let other_parry =
                ParryHull::from_convex_hull(&shape.iter().map(glam).collect::<Vec<_>>()).unwrap();
            let reference = parry3d_f64::query::distance(
                &GPose::IDENTITY,
                &mesh_hull,
                &GPose::IDENTITY,
                &other_parry,
            )
            .unwrap()
            .distance;
            if reference > 0.0 {
                separated += 1;
                // containment: never farther than the mesh hull; excess: never nearer than
                // the hull's distance minus the Hausdorff distance
                assert!(ours <= reference + 1e-9, "{ours} > mesh hull's {reference}");
                assert!(
                    ours.max(0.0) >= reference - b.hausdorff - 1e-9,
                    "{ours} < {reference} - {}",
                    b.hausdorff
                );
            } else {
                assert!(
                    ours <= 1e-9,
                    "the mesh hull touches, the polyhedron must too"
                );
            }
        }
    }
    assert!(separated >= 100, "{separated} of 200 pairs separated");
}
