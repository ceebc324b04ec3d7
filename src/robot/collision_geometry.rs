//! URDF `<collision>` geometry as convex polyhedra: the one place where a URDF shape becomes a
//! [`ConvexPolyhedron`]. The geometry module only takes plain sizes (its `urdf_box`,
//! `urdf_cylinder`, `urdf_sphere` and `urdf_capsule` constructors follow URDF's conventions:
//! full box edges, shapes along `z` centred at the origin); it never sees a URDF type. Meshes go
//! through [`crate::mesh`] (file names resolved, the mesh bounded by a polyhedron with a face
//! budget).

use std::path::PathBuf;

use nalgebra::Vector3;

use crate::geometry::{ConvexPolyhedron, GeometryError, PrimitiveResolution};
use crate::mesh::{mesh_body, MeshError, MeshSummary, PackagePaths};

/// Why a URDF collision geometry has no polyhedron.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CollisionGeometryError {
    /// A `<mesh>` element given to [`collision_polyhedron`], which makes primitives only.
    #[error(
        "URDF geometry `mesh ({filename})` needs its file: use collision_shape with MeshOptions \
         (where the mesh files are and the face budget)"
    )]
    Mesh {
        /// The mesh's `filename` attribute.
        filename: String,
    },
    /// The mesh file gives no polyhedron (not found, unreadable, empty, flat).
    #[error(transparent)]
    MeshFile(#[from] MeshError),
    /// The primitive's sizes were rejected (non-finite or not positive).
    #[error(transparent)]
    Shape(#[from] GeometryError),
}

/// How `<mesh>` elements become polyhedra.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshOptions {
    /// The search folders of `package://` names.
    pub packages: PackagePaths,
    /// The URDF file's folder, where relative mesh names start (`None` for a description that
    /// is not a file: relative names are refused).
    pub urdf_dir: Option<PathBuf>,
    /// The most faces of a mesh's polyhedron (at least 4); each face costs one dual variable
    /// per grid node and obstacle in problem (13).
    pub max_faces: usize,
}

/// A URDF collision geometry as a polyhedron, with the summary of its mesh if it was one.
#[derive(Clone, Debug)]
pub struct CollisionShape {
    /// The polyhedron in the geometry's own frame (the `<origin>` not applied).
    pub polyhedron: ConvexPolyhedron,
    /// For a `<mesh>`: the file, the face count and the excess over the mesh's hull.
    pub mesh: Option<MeshSummary>,
}

/// A URDF collision primitive as a polyhedron in its own frame (the `<origin>` of the
/// `<collision>` element is not applied: pass it as the body's offset pose). Box exactly;
/// cylinder, sphere and capsule circumscribed, with the numbers of faces of `resolution`.
///
/// # Errors
/// [`CollisionGeometryError::Mesh`] for `<mesh>` (use [`collision_shape`]); otherwise
/// [`CollisionGeometryError::Shape`] with the error of the primitive constructor.
///
/// # Example
/// ```
/// use toppath::geometry::PrimitiveResolution;
/// use toppath::robot::collision_polyhedron;
///
/// let cylinder = urdf_rs::Geometry::Cylinder { radius: 0.05, length: 0.3 };
/// let prism = collision_polyhedron(&cylinder, &PrimitiveResolution::default()).unwrap();
/// assert_eq!(prism.num_faces(), 8 + 2);
/// ```
pub fn collision_polyhedron(
    geometry: &urdf_rs::Geometry,
    resolution: &PrimitiveResolution,
) -> Result<ConvexPolyhedron, CollisionGeometryError> {
    Ok(match geometry {
        urdf_rs::Geometry::Box { size } => ConvexPolyhedron::urdf_box(size.0)?,
        urdf_rs::Geometry::Cylinder { radius, length } => {
            ConvexPolyhedron::urdf_cylinder(*radius, *length, resolution.cylinder_faces)?
        }
        urdf_rs::Geometry::Sphere { radius } => {
            ConvexPolyhedron::urdf_sphere(*radius, resolution.sphere_subdivisions)?
        }
        urdf_rs::Geometry::Capsule { radius, length } => {
            ConvexPolyhedron::urdf_capsule(*radius, *length, resolution.sphere_subdivisions)?
        }
        urdf_rs::Geometry::Mesh { filename, .. } => {
            return Err(CollisionGeometryError::Mesh {
                filename: filename.clone(),
            })
        }
    })
}

/// Any URDF collision geometry as a polyhedron in its own frame: primitives as
/// [`collision_polyhedron`], a `<mesh>` read from its file (its `scale` applied) and bounded by
/// a polyhedron of at most `meshes.max_faces` faces that contains every vertex.
///
/// # Errors
/// [`CollisionGeometryError::MeshFile`] for a mesh that does not resolve or load; the errors
/// of [`collision_polyhedron`] for primitives.
pub fn collision_shape(
    geometry: &urdf_rs::Geometry,
    resolution: &PrimitiveResolution,
    meshes: &MeshOptions,
) -> Result<CollisionShape, CollisionGeometryError> {
    match geometry {
        urdf_rs::Geometry::Mesh { filename, scale } => {
            let scale = scale.map_or(Vector3::new(1.0, 1.0, 1.0), |s| Vector3::from(s.0));
            let body = mesh_body(
                filename,
                meshes.urdf_dir.as_deref(),
                &meshes.packages,
                &scale,
                meshes.max_faces,
            )?;
            Ok(CollisionShape {
                polyhedron: body.polyhedron,
                mesh: Some(body.summary),
            })
        }
        primitive => Ok(CollisionShape {
            polyhedron: collision_polyhedron(primitive, resolution)?,
            mesh: None,
        }),
    }
}
