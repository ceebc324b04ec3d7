//! Shapes and robot bodies: tubes, boxes, spheres and hulls as convex polyhedra, the bodies
//! on robot frames, and a link's URDF `<collision>` elements.

use std::collections::HashSet;

use nalgebra::Vector3;

use super::{finite, list, Resolver, R};
use crate::geometry::{ConvexPolyhedron, GeometryError, PrimitiveResolution, RobotBody};
use crate::robot::RobotModel;
use crate::scenario::file::{BodyEntry, ShapeEntry};
use crate::spatial::Pose;

/// Largest number of lateral faces of a tube or cylinder. The hull of a k-face prism costs
/// about k² (parry's convex hull of 2k cocircular points: 0.75 s at k = 1000, 45 ms at 256),
/// and 256 faces already approximate the cylinder to 7.5e-5 of its radius.
const MAX_FACES: usize = 256;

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

    pub(super) fn shape(&self, field: &str, shape: &ShapeEntry) -> R<ConvexPolyhedron> {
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
        entries: &[BodyEntry],
        model: &RobotModel,
        urdf_text: &str,
    ) -> R<Vec<RobotBody>> {
        let mut names = HashSet::new();
        let mut bodies = Vec::with_capacity(entries.len());
        for (j, b) in entries.iter().enumerate() {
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
            let parts = self.body_parts(&at("shape"), b, urdf_text)?;
            bodies.push(
                RobotBody::on_frame(model, &b.name, &b.frame, Pose::identity(), parts)
                    .map_err(|e| self.invalid(&at("frame"), e.to_string()))?,
            );
        }
        Ok(bodies)
    }

    /// The polyhedra of body `b` (its shape at `field`), in its frame.
    fn body_parts(&self, field: &str, b: &BodyEntry, urdf_text: &str) -> R<Vec<ConvexPolyhedron>> {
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
            } => self.urdf_collision(
                &format!("{field}.urdf_collision"),
                urdf_text,
                &b.frame,
                &PrimitiveResolution {
                    cylinder_faces: *cylinder_faces,
                    sphere_subdivisions: *sphere_subdivisions,
                },
            ),
            shape => Ok(vec![self.shape(field, shape)?]),
        }
    }

    /// The `<collision>` elements of `link` as polyhedra in the link frame.
    fn urdf_collision(
        &self,
        field: &str,
        urdf_text: &str,
        link: &str,
        resolution: &PrimitiveResolution,
    ) -> R<Vec<ConvexPolyhedron>> {
        let robot = urdf_rs::read_from_string(urdf_text)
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
                let poly = crate::robot::collision_polyhedron(&c.geometry, resolution)
                    .map_err(|e| self.invalid(field, format!("link `{link}`: {e}")))?;
                let origin = Pose::from_xyz_rpy(*c.origin.xyz, *c.origin.rpy);
                Ok(if origin == Pose::identity() {
                    poly
                } else {
                    poly.transformed(&origin)
                })
            })
            .collect()
    }
}
