//! Bounds on how far the parts of a pair move between two samples of a motion, from the
//! configurations and obstacle poses at the two samples alone. They let a clearance scan skip
//! the GJK distance at a sample that provably keeps its clearance: if a pair is `d` apart at one
//! sample and its parts move by at most `δ_robot` and `δ_obstacle` to another, it is at least
//! `d − δ_robot − δ_obstacle` apart there (every point of each part moves by at most its `δ`).
//!
//! Robot side: moving joint `j` alone by `Δq_j` moves a point at distance `r` from the joint's
//! axis along an arc of length `r |Δq_j|` (revolute) or by `|Δq_j|` (prismatic), and `r` is at
//! most the distance from the joint frame's origin, which is bounded whatever the configuration
//! by the lengths of the joint offsets between the joint and the body plus the part's radius in
//! the body frame (rotations keep lengths). Moving the joints one after the other from `q_a` to
//! `q_b` therefore moves every point of the part by at most `Σ_j R_j |q_b,j − q_a,j|`. No
//! derivative of the path is needed: the bound holds between any two configurations.
//!
//! Obstacle side: the part's frame moves from pose `(R_a, p_a)` to `(R_b, p_b)`; a point `x`
//! of the part moves by `|(R_b − R_a) x + p_b − p_a| ≤ ‖R_b − R_a‖₂ |x| + |p_b − p_a|`, and for
//! rotations `‖R_b − R_a‖₂ = ‖R_b − R_a‖_F / √2`.

use nalgebra::Vector3;

use crate::geometry::ConvexPolyhedron;
use crate::robot::{FrameParent, JointKind, RobotModel};
use crate::spatial::Pose;

use super::scene::CollisionScene;

/// Per pair of a scene: the joint radii `R_j` of its robot part and the radius of its obstacle
/// part (see the module documentation).
#[derive(Debug, Clone)]
pub(crate) struct DisplacementBound {
    /// Per pair, per joint: metres moved per radian (revolute) or per metre (prismatic) of that
    /// joint, at most; 0 for joints that do not move the part, `+∞` when unbounded (a prismatic
    /// joint without position limits between the joint and the part).
    joint_radii: Vec<Vec<f64>>,
    /// Per pair: the largest distance of the obstacle part's vertices from the obstacle frame's
    /// origin (m).
    obstacle_radii: Vec<f64>,
}

impl DisplacementBound {
    /// The bounds of every pair of `scene` on `model` (whose frames the scene's bodies name).
    pub fn new(model: &RobotModel, scene: &CollisionScene) -> Self {
        let (joint_radii, obstacle_radii) = scene
            .pairs()
            .iter()
            .map(|p| {
                let body = &scene.bodies()[p.body];
                let part = scene.robot_part(p);
                let frame = &model.frames()[body.frame().frame.0];
                let in_frame = frame.placement().compose(&body.frame().offset);
                let radii = match frame.parent() {
                    FrameParent::Base => vec![0.0; model.dof()],
                    FrameParent::Body(m) => joint_radii(model, m, radius(part, &in_frame)),
                };
                let origin = Pose::identity();
                (radii, radius(scene.obstacle_part(p), &origin))
            })
            .unzip();
        Self {
            joint_radii,
            obstacle_radii,
        }
    }

    /// How far (m) any point of pair `pair`'s robot part can be from where it was when the
    /// robot moves from configuration `q_a` to `q_b` (each of size dof).
    pub fn robot(&self, pair: usize, q_a: &[f64], q_b: &[f64]) -> f64 {
        self.robot_travel(pair, q_a.iter().zip(q_b).map(|(a, b)| (b - a).abs()))
    }

    /// How far (m) any point of pair `pair`'s robot part can move while each joint `j` moves
    /// by at most `travel_j` (rad or m, one per joint).
    pub fn robot_travel(&self, pair: usize, travel: impl IntoIterator<Item = f64>) -> f64 {
        self.joint_radii[pair]
            .iter()
            .zip(travel)
            .map(|(&r, d)| if r == 0.0 { 0.0 } else { r * d })
            .sum()
    }

    /// The largest distance (m) of pair `pair`'s obstacle part from its frame's origin.
    pub fn obstacle_radius(&self, pair: usize) -> f64 {
        self.obstacle_radii[pair]
    }

    /// How far (m) any point of pair `pair`'s obstacle part can be from where it was when the
    /// obstacle frame moves from pose `a` to pose `b`.
    pub fn obstacle(&self, pair: usize, a: &Pose<f64>, b: &Pose<f64>) -> f64 {
        let rotation = (b.rotation - a.rotation).norm() / std::f64::consts::SQRT_2;
        rotation * self.obstacle_radii[pair] + (b.translation - a.translation).norm()
    }
}

/// How far (m) any point of `part` (in its body's frame) can be from where it was when the
/// body moves from pose `a` to pose `b`, the bound of the module documentation for one rigid
/// motion: exact for the two poses, not for a path between them.
pub(crate) fn rigid_displacement(part: &ConvexPolyhedron, a: &Pose<f64>, b: &Pose<f64>) -> f64 {
    let rotation = (b.rotation - a.rotation).norm() / std::f64::consts::SQRT_2;
    rotation * radius(part, &Pose::identity()) + (b.translation - a.translation).norm()
}

/// How far (m) the robot part of pair `pair` of `scene` moves between the body poses `a` and `b`
/// (per body of the scene, e.g. at the two nodes of a grid interval): [`rigid_displacement`].
pub(crate) fn part_travel(
    scene: &CollisionScene,
    pair: usize,
    a: &[Pose<f64>],
    b: &[Pose<f64>],
) -> f64 {
    let p = &scene.pairs()[pair];
    rigid_displacement(scene.robot_part(p), &a[p.body], &b[p.body])
}

/// Per joint `j` of `model`: the bound `R_j` for a part on body `m` whose vertices are at most
/// `part_radius` from the body frame's origin.
fn joint_radii(model: &RobotModel, m: usize, part_radius: f64) -> Vec<f64> {
    let joints = model.joints();
    let mut radii = vec![0.0; joints.len()];
    // The distance from joint j's origin to the part, accumulated from the body backwards:
    // the part's radius, then each joint offset (a prismatic joint's by its position too).
    let mut reach = part_radius;
    for j in (0..=m).rev() {
        radii[j] = match joints[j].kind() {
            JointKind::Revolute | JointKind::Continuous => reach,
            JointKind::Prismatic => 1.0,
        };
        let joint = &joints[j];
        reach += joint.placement().translation.norm();
        if joint.kind() == JointKind::Prismatic {
            let limits = joint.limits();
            reach += limits.lower.abs().max(limits.upper.abs());
        }
    }
    // Bounds are never NaN: an unbounded reach is +∞ for the joints before it.
    radii.iter_mut().for_each(|r| {
        if r.is_nan() {
            *r = f64::INFINITY;
        }
    });
    radii
}

/// The largest distance (m) of `part`'s vertices, placed by `pose`, from the origin.
fn radius(part: &ConvexPolyhedron, pose: &Pose<f64>) -> f64 {
    part.vertices()
        .iter()
        .map(|v: &Vector3<f64>| pose.transform_point(v).norm())
        .fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algorithm::RobotData;
    use crate::geometry::{Motion, Obstacle, RobotBody};
    use crate::robot::builtin;

    /// The bound holds on random pairs of configurations: every vertex of the part moves by
    /// at most the bound (the Panda's end-effector tube).
    #[test]
    fn robot_bound_covers_every_vertex_move() {
        let model = builtin::panda().unwrap();
        let tube =
            ConvexPolyhedron::tube(Vector3::zeros(), Vector3::new(0.0, 0.0, 0.2), 0.05, 8).unwrap();
        let body = RobotBody::on_frame(&model, "tube", "panda_link7", Pose::identity(), vec![tube])
            .unwrap();
        let box_part = ConvexPolyhedron::cuboid(Vector3::new(0.1, 0.1, 0.1)).unwrap();
        let obstacle =
            Obstacle::new("box", vec![box_part], Motion::Static(Pose::identity())).unwrap();
        let scene = CollisionScene::all_pairs(vec![body], vec![obstacle], 0.01).unwrap();
        let bound = DisplacementBound::new(&model, &scene);
        let mut data = RobotData::new(&model);
        let mut rng = 0x2545_f491_4f6c_dd1d_u64;
        let mut uniform = || {
            rng ^= rng << 13;
            rng ^= rng >> 7;
            rng ^= rng << 17;
            (rng >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut tightest = 0.0_f64;
        for _ in 0..500 {
            let q_a: Vec<f64> = (0..7).map(|_| 6.0 * uniform() - 3.0).collect();
            let step = 0.5 * uniform().powi(3);
            let q_b: Vec<f64> = q_a
                .iter()
                .map(|q| q + step * (2.0 * uniform() - 1.0))
                .collect();
            let pose_a = scene.body_poses(&model, &mut data, &q_a).unwrap()[0];
            let pose_b = scene.body_poses(&model, &mut data, &q_b).unwrap()[0];
            let moved = scene.bodies()[0].parts()[0]
                .vertices()
                .iter()
                .map(|v| (pose_b.transform_point(v) - pose_a.transform_point(v)).norm())
                .fold(0.0, f64::max);
            let b = bound.robot(0, &q_a, &q_b);
            assert!(moved <= b + 1e-12, "moved {moved} > bound {b}");
            tightest = tightest.max(moved / b);
        }
        // Not vacuous: the bound is within a small factor of the real motion somewhere.
        assert!(tightest > 0.2, "the bound is loose everywhere ({tightest})");
    }

    /// The obstacle bound is exact for a pure rotation about the frame origin of a point at the
    /// radius, and adds the translation.
    #[test]
    fn obstacle_bound_of_a_rotation_and_a_translation() {
        let model = builtin::panda().unwrap();
        let part = ConvexPolyhedron::cuboid(Vector3::new(0.1, 0.1, 0.1)).unwrap();
        let body = RobotBody::on_frame(
            &model,
            "b",
            "panda_link7",
            Pose::identity(),
            vec![part.clone()],
        )
        .unwrap();
        let obstacle = Obstacle::new("o", vec![part], Motion::Static(Pose::identity())).unwrap();
        let scene = CollisionScene::all_pairs(vec![body], vec![obstacle], 0.01).unwrap();
        let bound = DisplacementBound::new(&model, &scene);
        let a = Pose::identity();
        let angle = 0.3_f64;
        let b = Pose::new(
            crate::spatial::axis_rotation(&Vector3::z(), angle),
            Vector3::new(0.0, 0.0, 0.2),
        );
        let radius = 0.1 * 3.0_f64.sqrt();
        let expected = 2.0 * (angle / 2.0).sin() * radius + 0.2;
        assert!((bound.obstacle(0, &a, &b) - expected).abs() < 1e-12);
    }
}
