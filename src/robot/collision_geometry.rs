//! URDF `<collision>` geometry as convex polyhedra: the one place where a URDF shape becomes a
//! [`ConvexPolyhedron`]. The geometry module only takes plain sizes (its `urdf_box`,
//! `urdf_cylinder`, `urdf_sphere` and `urdf_capsule` constructors follow URDF's conventions:
//! full box edges, shapes along `z` centred at the origin); it never sees a URDF type.

use crate::geometry::{ConvexPolyhedron, GeometryError, PrimitiveResolution};

/// Why a URDF collision geometry has no polyhedron.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CollisionGeometryError {
    /// A `<mesh>` element: meshes are not loaded.
    #[error(
        "URDF geometry `mesh ({filename})` is not supported: meshes are not loaded here; read \
         the mesh vertices and build ConvexPolyhedron::convex_hull of them"
    )]
    Mesh {
        /// The mesh's `filename` attribute.
        filename: String,
    },
    /// The primitive's sizes were rejected (non-finite or not positive).
    #[error(transparent)]
    Shape(#[from] GeometryError),
}

/// A URDF collision geometry as a polyhedron in its own frame (the `<origin>` of the
/// `<collision>` element is not applied: pass it as the body's offset pose). Box exactly;
/// cylinder, sphere and capsule circumscribed, with the numbers of faces of `resolution`.
///
/// # Errors
/// [`CollisionGeometryError::Mesh`] for `<mesh>` (load the mesh's vertices and use
/// [`ConvexPolyhedron::convex_hull`]); otherwise [`CollisionGeometryError::Shape`] with the
/// error of the primitive constructor.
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
