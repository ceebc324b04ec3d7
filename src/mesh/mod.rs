//! Collision meshes: mesh files read into triangle meshes, `package://` and `file://` names
//! resolved to files, and a mesh turned into the conservative convex polyhedron the dual
//! constraints use.
//!
//! | item | file | what |
//! |---|---|---|
//! | [`mesh_body`], [`MeshBody`], [`MeshSummary`] | `mod.rs` | a named mesh resolved, read and bounded: the polyhedron of a collision body |
//! | [`TriangleMesh`], [`load_mesh`] | `mod.rs` | STL (binary, ASCII), OBJ and COLLADA through `mesh-loader`; scale applied; empty and non-finite meshes refused |
//! | [`PackagePaths`], [`ResolvedFile`] | `package.rs` | `package://NAME/...` through given folders and `ROS_PACKAGE_PATH`; `file://` and relative names |
//! | [`MeshError`], [`ResolveError`] | `error.rs` | why a mesh or a name was refused, naming the file |
//!
//! Units: metres after `scale` (mesh files carry no unit, except COLLADA's `<unit meter>`,
//! which the reader applies).

mod error;
mod package;

use std::path::{Path, PathBuf};

use nalgebra::Vector3;

pub use error::{MeshError, ResolveError};
pub use package::{PackagePaths, ResolvedFile, ROS_PACKAGE_PATH};

use crate::geometry::{BoundingPolyhedron, ConvexPolyhedron};

/// A mesh that became the polyhedron of a collision body: where it came from and what the
/// polyhedron adds to it.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshSummary {
    /// The name as written (`package://...`, `file://...` or a path).
    pub name: String,
    /// The file it resolved to.
    pub file: ResolvedFile,
    /// The scale applied to its vertices (per axis).
    pub scale: Vector3<f64>,
    /// Triangles in the file.
    pub triangles: usize,
    /// Facets of the mesh's convex hull.
    pub hull_faces: usize,
    /// Faces of the polyhedron (at most the budget).
    pub faces: usize,
    /// Hausdorff distance between the polyhedron and the mesh's hull (m).
    pub hausdorff: f64,
    /// `volume(polyhedron) / volume(hull) − 1`.
    pub volume_excess: f64,
}

/// A collision body's polyhedron made from a mesh file, with its summary.
#[derive(Clone, Debug)]
pub struct MeshBody {
    /// Contains every vertex of the mesh; at most the budget of faces.
    pub polyhedron: ConvexPolyhedron,
    /// Where it came from and its excess.
    pub summary: MeshSummary,
}

/// The mesh that `name` names ([`PackagePaths::resolve`], relative names from `base`), read
/// with `scale` and bounded by a polyhedron of at most `max_faces` faces
/// ([`TriangleMesh::bounding_polyhedron`]).
///
/// # Errors
/// Every [`MeshError`]: the name does not resolve, the file cannot be read, is empty,
/// non-finite or flat, the scale or the budget is invalid.
pub fn mesh_body(
    name: &str,
    base: Option<&Path>,
    packages: &PackagePaths,
    scale: &Vector3<f64>,
    max_faces: usize,
) -> Result<MeshBody, MeshError> {
    let file = packages.resolve(name, base)?;
    let mesh = load_mesh(&file.path, scale)?;
    let bounding = mesh.bounding_polyhedron(max_faces)?;
    Ok(MeshBody {
        summary: MeshSummary {
            name: name.to_string(),
            file,
            scale: *scale,
            triangles: mesh.triangles.len(),
            hull_faces: bounding.hull_faces,
            faces: bounding.polyhedron.num_faces(),
            hausdorff: bounding.hausdorff,
            volume_excess: bounding.volume_excess,
        },
        polyhedron: bounding.polyhedron,
    })
}

/// A triangle mesh read from a file: its vertices (m, after the scale) and triangles.
#[derive(Clone, Debug)]
pub struct TriangleMesh {
    file: PathBuf,
    vertices: Vec<Vector3<f64>>,
    triangles: Vec<[u32; 3]>,
}

/// Reads the mesh file `file` (STL binary or ASCII, OBJ, COLLADA `.dae`; the format from the
/// extension or the content) with every vertex multiplied by `scale` component-wise (URDF's
/// `<mesh scale>`). Several meshes in one file (OBJ groups, COLLADA geometries, placed by their
/// scene nodes) become one.
///
/// # Errors
/// [`MeshError::InvalidScale`] for a non-finite or non-positive scale; [`MeshError::Read`]
/// when the file cannot be read or parsed; [`MeshError::Empty`] without a triangle;
/// [`MeshError::NonFinite`] for a vertex with a NaN or infinite coordinate.
pub fn load_mesh(file: &Path, scale: &Vector3<f64>) -> Result<TriangleMesh, MeshError> {
    if let Some(&value) = scale.iter().find(|v| !(v.is_finite() && **v > 0.0)) {
        return Err(MeshError::InvalidScale {
            file: file.to_path_buf(),
            value,
        });
    }
    let scene = mesh_loader::Loader::default()
        .merge_meshes(true)
        .load(file)
        .map_err(|e| MeshError::Read {
            file: file.to_path_buf(),
            reason: e.to_string(),
        })?;
    let mut vertices = Vec::new();
    let mut triangles = Vec::new();
    for mesh in &scene.meshes {
        let first = vertices.len() as u32;
        for (i, v) in mesh.vertices.iter().enumerate() {
            let p = Vector3::new(f64::from(v[0]), f64::from(v[1]), f64::from(v[2]));
            if !p.iter().all(|c| c.is_finite()) {
                return Err(MeshError::NonFinite {
                    file: file.to_path_buf(),
                    vertex: first as usize + i,
                });
            }
            vertices.push(p.component_mul(scale));
        }
        triangles.extend(mesh.faces.iter().map(|f| f.map(|i| first + i)));
    }
    if triangles.is_empty() || vertices.is_empty() {
        return Err(MeshError::Empty {
            file: file.to_path_buf(),
        });
    }
    Ok(TriangleMesh {
        file: file.to_path_buf(),
        vertices,
        triangles,
    })
}

impl TriangleMesh {
    /// The file it was read from.
    pub fn file(&self) -> &Path {
        &self.file
    }

    /// Vertices (m), in the mesh's frame.
    pub fn vertices(&self) -> &[Vector3<f64>] {
        &self.vertices
    }

    /// Triangles (indices into [`TriangleMesh::vertices`]).
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    /// The mesh's vertices of used triangles only (a file may list vertices no triangle uses).
    fn used_vertices(&self) -> Vec<Vector3<f64>> {
        let mut used = vec![false; self.vertices.len()];
        for t in &self.triangles {
            for &i in t {
                if let Some(u) = used.get_mut(i as usize) {
                    *u = true;
                }
            }
        }
        self.vertices
            .iter()
            .zip(used)
            .filter_map(|(v, u)| u.then_some(*v))
            .collect()
    }

    /// A convex polyhedron with at most `max_faces` faces that contains every vertex of the
    /// mesh's triangles ([`ConvexPolyhedron::bounding`]), with its excess over the mesh's hull.
    ///
    /// # Errors
    /// [`MeshError::Shape`] naming the file: a flat mesh (all vertices in one plane), fewer
    /// than 4 vertices, or a budget below 4 faces.
    pub fn bounding_polyhedron(&self, max_faces: usize) -> Result<BoundingPolyhedron, MeshError> {
        ConvexPolyhedron::bounding(&self.used_vertices(), max_faces).map_err(|source| {
            MeshError::Shape {
                file: self.file.clone(),
                source,
            }
        })
    }
}
