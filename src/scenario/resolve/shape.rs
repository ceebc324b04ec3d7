//! Shapes and robot bodies: tubes, boxes, spheres and hulls as convex polyhedra, the bodies
//! on robot frames, and a link's URDF `<collision>` elements.

use std::collections::HashSet;

use nalgebra::Vector3;

use super::robot::UrdfSource;
use super::{finite, list, Resolver, R};
use crate::geometry::{ConvexPolyhedron, GeometryError, PrimitiveResolution, RobotBody};
use crate::mesh::{mesh_body, MeshError};
use crate::robot::{collision_shape, MeshOptions, RobotModel};
use crate::scenario::file::{BodyEntry, PoseEntry, RobotEntry, ShapeEntry};
use crate::scenario::{MeshOwner, MeshUse};
use crate::spatial::Pose;

/// Largest number of lateral faces of a tube or cylinder. The hull of a k-face prism costs
/// about k² (parry's convex hull of 2k cocircular points: 0.75 s at k = 1000, 45 ms at 256),
/// and 256 faces already approximate the cylinder to 7.5e-5 of its radius.
const MAX_FACES: usize = 256;

/// Largest face budget of a mesh's polyhedron: the final vertex enumeration costs `O(m⁴)`
/// (about 10 ms at 64 faces, BENCHMARKS.md §11), and each face is a dual variable per node.
const MAX_MESH_FACES: usize = 128;

/// The fields of a `mesh` shape.
struct MeshEntry<'e> {
    file: &'e str,
    scale: [f64; 3],
    max_faces: usize,
    pose: &'e PoseEntry,
}
/// The fields of a `tube` shape.
struct TubeEntry {
    from: [f64; 3],
    to: [f64; 3],
    radius: f64,
    faces: usize,
    circumscribed: bool,
}

impl Resolver<'_> {
    /// A geometry error of the shape at `field`, at its sub-field `sub`.
    fn geometry_error(
        &self,
        field: &str,
        sub: &str,
        e: GeometryError,
    ) -> crate::scenario::ScenarioError {
        self.invalid(&format!("{field}.{sub}"), e.to_string())
    }

    /// The polyhedron of `shape` at `field`, in its frame; a mesh is recorded for `owner`.
    pub(super) fn shape(
        &self,
        field: &str,
        shape: &ShapeEntry,
        owner: &MeshOwner,
    ) -> R<ConvexPolyhedron> {
        match shape {
            ShapeEntry::Tube {
                from,
                to,
                radius,
                faces,
                circumscribed,
            } => {
                let tube = TubeEntry {
                    from: *from,
                    to: *to,
                    radius: *radius,
                    faces: *faces,
                    circumscribed: *circumscribed,
                };
                self.tube(field, &tube)
            }
            ShapeEntry::Box { half_extents, pose } => {
                let cube = ConvexPolyhedron::cuboid(Vector3::from(*half_extents))
                    .map_err(|e| self.geometry_error(field, "box.half_extents", e))?;
                let pose = self.pose(&format!("{field}.box.pose"), pose)?;
                Ok(if pose == Pose::identity() {
                    cube
                } else {
                    cube.transformed(&pose)
                })
            }
            ShapeEntry::Sphere {
                radius,
                center,
                subdivisions,
            } => self.sphere(field, *radius, center, *subdivisions),
            ShapeEntry::Mesh {
                file,
                scale,
                max_faces,
                pose,
            } => {
                let entry = MeshEntry {
                    file,
                    scale: *scale,
                    max_faces: *max_faces,
                    pose,
                };
                self.mesh(field, &entry, owner)
            }
            ShapeEntry::Hull { points } => {
                let points: Vec<Vector3<f64>> = points.iter().map(|p| Vector3::from(*p)).collect();
                ConvexPolyhedron::convex_hull(&points)
                    .map_err(|e| self.geometry_error(field, "hull.points", e))
            }
            ShapeEntry::UrdfCollision { .. } => Err(self.invalid(
                &format!("{field}.urdf_collision"),
                "`urdf_collision` is only for robot bodies (it reads the link's <collision> \
                 elements)",
            )),
        }
    }

    /// A `mesh` shape: the file (relative to the scenario) bounded by a polyhedron, placed by
    /// its `pose`.
    fn mesh(&self, field: &str, m: &MeshEntry<'_>, owner: &MeshOwner) -> R<ConvexPolyhedron> {
        let at = |sub: &str| format!("{field}.mesh.{sub}");
        self.mesh_budget(&at("max_faces"), m.max_faces)?;
        if let Some(v) = finite(&m.scale) {
            return Err(self.invalid(&at("scale"), format!("{v} is not a finite number")));
        }
        let origin = self.pose(&at("pose"), m.pose)?;
        let body = mesh_body(
            m.file,
            Some(self.base_dir),
            &self.packages,
            &Vector3::from(m.scale),
            m.max_faces,
        )
        .map_err(|e| {
            let sub = match e {
                MeshError::InvalidScale { .. } => "scale",
                _ => "file",
            };
            self.invalid(&at(sub), e.to_string())
        })?;
        self.meshes.borrow_mut().push(MeshUse {
            field: field.to_string(),
            owner: owner.clone(),
            origin,
            summary: body.summary,
        });
        Ok(if origin == Pose::identity() {
            body.polyhedron
        } else {
            body.polyhedron.transformed(&origin)
        })
    }

    /// A face budget of a mesh's polyhedron must be 4 to [`MAX_MESH_FACES`].
    fn mesh_budget(&self, field: &str, max_faces: usize) -> R<()> {
        if (4..=MAX_MESH_FACES).contains(&max_faces) {
            return Ok(());
        }
        Err(self.invalid(
            field,
            format!(
                "{max_faces} faces: a mesh's polyhedron has 4 to {MAX_MESH_FACES} faces (each \
                 face is a dual variable per grid node)"
            ),
        ))
    }

    fn tube(&self, field: &str, t: &TubeEntry) -> R<ConvexPolyhedron> {
        let sub = |e: &GeometryError| match e {
            GeometryError::ZeroLength { .. } => "tube.to",
            GeometryError::TooFewFaces { .. } => "tube.faces",
            GeometryError::NonPositive { .. } => "tube.radius",
            GeometryError::NonFinite { what, .. } if what.contains("p0") => "tube.from",
            GeometryError::NonFinite { what, .. } if what.contains("p1") => "tube.to",
            GeometryError::NonFinite { .. } => "tube.radius",
            _ => "tube",
        };
        if t.faces > MAX_FACES {
            return Err(self.invalid(
                &format!("{field}.tube.faces"),
                format!(
                    "{} lateral faces: at most {MAX_FACES} are supported",
                    t.faces
                ),
            ));
        }
        let (p0, p1) = (Vector3::from(t.from), Vector3::from(t.to));
        let made = if t.circumscribed {
            ConvexPolyhedron::tube_circumscribed(p0, p1, t.radius, t.faces)
        } else {
            ConvexPolyhedron::tube(p0, p1, t.radius, t.faces)
        };
        made.map_err(|e| self.geometry_error(field, sub(&e), e))
    }

    fn sphere(
        &self,
        field: &str,
        radius: f64,
        center: &[f64; 3],
        subdivisions: u8,
    ) -> R<ConvexPolyhedron> {
        let ball = ConvexPolyhedron::sphere_circumscribed(radius, subdivisions).map_err(|e| {
            let sub = match e {
                GeometryError::TooManySubdivisions { .. } => "sphere.subdivisions",
                _ => "sphere.radius",
            };
            self.geometry_error(field, sub, e)
        })?;
        if let Some(v) = finite(center) {
            return Err(self.invalid(
                &format!("{field}.sphere.center"),
                format!("{v} is not a finite number"),
            ));
        }
        Ok(if *center == [0.0; 3] {
            ball
        } else {
            ball.transformed(&Pose::from_translation(Vector3::from(*center)))
        })
    }

    pub(super) fn bodies(
        &self,
        i: usize,
        robot: &RobotEntry,
        model: &RobotModel,
        source: &UrdfSource,
    ) -> R<Vec<RobotBody>> {
        let mut names = HashSet::new();
        let mut bodies = Vec::with_capacity(robot.bodies.len());
        for (j, b) in robot.bodies.iter().enumerate() {
            let at = |f: &str| format!("robots[{i}].bodies[{j}].{f}");
            self.entry_name(&at("name"), "body", &b.name, &mut names, " in this robot")?;
            if model.frame_id(&b.frame).is_none() {
                return Err(self.invalid(
                    &at("frame"),
                    format!(
                        "no frame `{}` in the model (chain `{}` → `{}`); frames are {}",
                        b.frame,
                        model.base_link(),
                        model.tip_link(),
                        list(model.frames().iter().map(|f| f.name()))
                    ),
                ));
            }
            let owner = MeshOwner::RobotBody {
                robot: robot.name.clone(),
                body: b.name.clone(),
                frame: b.frame.clone(),
            };
            let parts = self.body_parts(&at("shape"), b, source, &owner)?;
            bodies.push(
                RobotBody::on_frame(model, &b.name, &b.frame, Pose::identity(), parts)
                    .map_err(|e| self.invalid(&at("frame"), e.to_string()))?,
            );
        }
        Ok(bodies)
    }

    /// The polyhedra of body `b` (its shape at `field`), in its frame.
    fn body_parts(
        &self,
        field: &str,
        b: &BodyEntry,
        source: &UrdfSource,
        owner: &MeshOwner,
    ) -> R<Vec<ConvexPolyhedron>> {
        match &b.shape {
            ShapeEntry::UrdfCollision { cylinder_faces, .. } if *cylinder_faces > MAX_FACES => {
                Err(self.invalid(
                    &format!("{field}.urdf_collision.cylinder_faces"),
                    format!("{cylinder_faces} lateral faces: at most {MAX_FACES} are supported"),
                ))
            }
            ShapeEntry::UrdfCollision {
                cylinder_faces,
                sphere_subdivisions,
                max_faces,
            } => {
                let field = format!("{field}.urdf_collision");
                self.mesh_budget(&format!("{field}.max_faces"), *max_faces)?;
                let resolution = PrimitiveResolution {
                    cylinder_faces: *cylinder_faces,
                    sphere_subdivisions: *sphere_subdivisions,
                };
                let meshes = MeshOptions {
                    packages: self.packages.clone(),
                    urdf_dir: source.dir.clone(),
                    max_faces: *max_faces,
                };
                self.urdf_collision(&field, source, &b.frame, (&resolution, &meshes), owner)
            }
            shape => Ok(vec![self.shape(field, shape, owner)?]),
        }
    }

    /// The `<collision>` elements of `link` as polyhedra in the link frame; meshes are
    /// recorded for `owner`.
    fn urdf_collision(
        &self,
        field: &str,
        source: &UrdfSource,
        link: &str,
        (resolution, meshes): (&PrimitiveResolution, &MeshOptions),
        owner: &MeshOwner,
    ) -> R<Vec<ConvexPolyhedron>> {
        let robot = source
            .document()
            .map_err(|e| self.invalid(field, format!("the URDF cannot be read: {e}")))?;
        let l = robot
            .links
            .iter()
            .find(|l| l.name == link)
            .ok_or_else(|| self.invalid(field, format!("no link `{link}` in the URDF")))?;
        if l.collision.is_empty() {
            return Err(self.invalid(
                field,
                format!(
                    "link `{link}` has no <collision> element in the robot's URDF; describe the \
                     body with a tube, box, sphere or hull instead"
                ),
            ));
        }
        l.collision
            .iter()
            .map(|c| {
                let shape = collision_shape(&c.geometry, resolution, meshes)
                    .map_err(|e| self.invalid(field, format!("link `{link}`: {e}")))?;
                let origin = Pose::from_xyz_rpy(*c.origin.xyz, *c.origin.rpy);
                if let Some(summary) = shape.mesh {
                    self.meshes.borrow_mut().push(MeshUse {
                        field: field.to_string(),
                        owner: owner.clone(),
                        origin,
                        summary,
                    });
                }
                Ok(if origin == Pose::identity() {
                    shape.polyhedron
                } else {
                    shape.polyhedron.transformed(&origin)
                })
            })
            .collect()
    }
}
