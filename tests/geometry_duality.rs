//! The dual collision constraints of eq. (12) (Debrouwere et al. 2013): for a robot polyhedron
//! `{x : A_r x ≤ b_r}` and an obstacle `{y : A_o y ≤ b_o}` (world H-forms),
//!
//! ```text
//! max  −b_rᵀλ − b_oᵀμ   s.t.  A_rᵀλ + A_oᵀμ = 0,  ‖A_rᵀλ‖ ≤ 1,  λ, μ ≥ 0
//! ```
//!
//! is the distance when the bodies are apart and 0 when they overlap. Checked here on random
//! pairs of boxes, inscribed and circumscribed tubes, circumscribed spheres and hulls of random
//! points at random poses:
//!
//! 1. the certificate of `separating_duals_placed` is dual feasible and its bound is the GJK
//!    distance (weak duality from above, optimality from below);
//! 2. weak duality independently of the crate: duals built by hand from support vertices for any
//!    direction, scaled and with null combinations added, never bound more than the distance;
//! 3. the dual problem solved by Ipopt through the crate's NLP layer: optimum = GJK distance for
//!    separated pairs, 0 for overlapping pairs, where asking for a bound ≥ ε = 0.01 m is
//!    infeasible (as it is for pairs moved to ε/2 apart);
//! 4. certificates at gaps from 1 nm to 1 m, near and 120 m away from the world origin.
//!
//! One test is ignored: it states a documented property that the crate does not meet yet
//! (`certificate_bound_is_a_lower_bound_near_contact_far_from_the_origin`, see its doc); run it
//! with `cargo test --test geometry_duality -- --ignored`.

mod common;

use common::Rng;
use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use toppath::geometry::{
    distance, dual_residuals, separating_duals, separating_duals_placed, ConvexPolyhedron,
    HalfSpaces,
};
use toppath::nlp::{Block, NlpBuilder, NlpSolver, SolveStatus};
use toppath::scalar::Scalar;
use toppath::solvers::ipopt::{IpoptOptions, IpoptSolver};
use toppath::spatial::Pose;

/// The clearance of the infeasibility check (m).
const EPS: f64 = 0.01;

fn random_unit(rng: &mut Rng) -> Vector3<f64> {
    loop {
        let v = Vector3::new(
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
        );
        let n = v.norm();
        if n > 0.1 && n <= 1.0 {
            return v / n;
        }
    }
}

fn random_rotation(rng: &mut Rng) -> Matrix3<f64> {
    let q = nalgebra::Quaternion::new(
        rng.uniform(-1.0, 1.0),
        rng.uniform(-1.0, 1.0),
        rng.uniform(-1.0, 1.0),
        rng.uniform(-1.0, 1.0),
    );
    *UnitQuaternion::from_quaternion(q)
        .to_rotation_matrix()
        .matrix()
}

/// A random polyhedron of about 0.1–0.5 m near the origin of its frame, and its kind.
fn random_shape(rng: &mut Rng, kind: usize) -> (&'static str, ConvexPolyhedron) {
    let point = |rng: &mut Rng, s: f64| {
        Vector3::new(rng.uniform(-s, s), rng.uniform(-s, s), rng.uniform(-s, s))
    };
    match kind % 5 {
        0 => {
            let h = Vector3::new(
                rng.uniform(0.05, 0.3),
                rng.uniform(0.05, 0.3),
                rng.uniform(0.05, 0.3),
            );
            ("box", ConvexPolyhedron::cuboid(h).unwrap())
        }
        1 | 2 => {
            let p0 = point(rng, 0.1);
            let p1 = p0 + random_unit(rng) * rng.uniform(0.1, 0.5);
            let r = rng.uniform(0.02, 0.1);
            let k = 3 + (rng.next_u64() % 10) as usize;
            if kind % 5 == 1 {
                ("tube", ConvexPolyhedron::tube(p0, p1, r, k).unwrap())
            } else {
                (
                    "circumscribed tube",
                    ConvexPolyhedron::tube_circumscribed(p0, p1, r, k).unwrap(),
                )
            }
        }
        3 => {
            let n = 6 + (rng.next_u64() % 10) as usize;
            let pts: Vec<_> = (0..n).map(|_| point(rng, 0.25)).collect();
            ("hull", ConvexPolyhedron::convex_hull(&pts).unwrap())
        }
        _ => {
            let level = (rng.next_u64() % 2) as u8;
            (
                "sphere",
                ConvexPolyhedron::sphere_circumscribed(rng.uniform(0.05, 0.2), level).unwrap(),
            )
        }
    }
}

/// A placed pair: robot and obstacle with world poses, their world H-forms and vertices.
struct Pair {
    label: String,
    robot: ConvexPolyhedron,
    robot_pose: Pose<f64>,
    obstacle: ConvexPolyhedron,
    obstacle_pose: Pose<f64>,
    hr: HalfSpaces,
    ho: HalfSpaces,
    vr: Vec<Vector3<f64>>,
    vo: Vec<Vector3<f64>>,
    /// Signed GJK/EPA distance (m).
    d: f64,
}

/// Pair `index` of the seeded sequence: shape kinds cycle through all 25 combinations; the
/// obstacle is placed at a random gap (0–0.9 m) from the robot's origin in a random direction.
fn random_pair(rng: &mut Rng, index: usize) -> Pair {
    let (kr, robot) = random_shape(rng, index);
    let (ko, obstacle) = random_shape(rng, index / 5);
    let tr = Vector3::new(
        rng.uniform(-0.5, 0.5),
        rng.uniform(-0.5, 0.5),
        rng.uniform(-0.5, 0.5),
    );
    let to = tr + random_unit(rng) * rng.uniform(0.0, 0.9);
    let robot_pose = Pose::new(random_rotation(rng), tr);
    let obstacle_pose = Pose::new(random_rotation(rng), to);
    let hr = robot.halfspaces_at(&robot_pose);
    let ho = obstacle.halfspaces_at(&obstacle_pose);
    let vr = robot.transformed(&robot_pose).vertices().to_vec();
    let vo = obstacle.transformed(&obstacle_pose).vertices().to_vec();
    let d = distance(&robot, &robot_pose, &obstacle, &obstacle_pose).distance;
    Pair {
        label: format!("pair {index} ({kr} / {ko})"),
        robot,
        robot_pose,
        obstacle,
        obstacle_pose,
        hr,
        ho,
        vr,
        vo,
        d,
    }
}

fn combine(normals: &[Vector3<f64>], w: &[f64]) -> Vector3<f64> {
    normals
        .iter()
        .zip(w)
        .fold(Vector3::zeros(), |acc, (n, x)| acc + n * *x)
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// `−b_rᵀλ − b_oᵀμ`.
fn bound(p: &Pair, lambda: &[f64], mu: &[f64]) -> f64 {
    -dot(&p.hr.offsets, lambda) - dot(&p.ho.offsets, mu)
}

/// Multipliers `w ≥ 0` with `Aᵀw = dir` and `bᵀw = max_{x ∈ P} dir·x` (the support function),
/// built without the crate: the support vertex of `dir`, then the triple of faces active there
/// whose cone contains `dir` (conic Carathéodory; the active normals of a vertex span R³).
fn support_duals(h: &HalfSpaces, vertices: &[Vector3<f64>], dir: &Vector3<f64>) -> Vec<f64> {
    let v = vertices
        .iter()
        .max_by(|a, b| dir.dot(a).total_cmp(&dir.dot(b)))
        .unwrap();
    let active: Vec<usize> = (0..h.len())
        .filter(|&i| (h.normals[i].dot(v) - h.offsets[i]).abs() <= 1e-9)
        .collect();
    let mut best: Option<(f64, Vec<f64>)> = None;
    for (a, &i) in active.iter().enumerate() {
        for (b, &j) in active.iter().enumerate().skip(a + 1) {
            for &k in active.iter().skip(b + 1) {
                let m = Matrix3::from_columns(&[h.normals[i], h.normals[j], h.normals[k]]);
                if m.determinant().abs() < 1e-6 {
                    continue;
                }
                let c = m.lu().solve(dir).unwrap();
                let worst = c.min();
                if best.as_ref().is_none_or(|(w, _)| worst > *w) {
                    let mut w = vec![0.0; h.len()];
                    w[i] = c[0].max(0.0);
                    w[j] = c[1].max(0.0);
                    w[k] = c[2].max(0.0);
                    best = Some((worst, w));
                }
            }
        }
    }
    let (worst, w) = best.expect("a vertex has 3 independent active faces");
    assert!(
        worst >= -1e-9,
        "direction not in the normal cone: {worst:e}"
    );
    w
}

/// A non-negative combination `δ ≥ 0` with `Aᵀδ = 0`: face `j` plus the support duals of `−n_j`;
/// `bᵀδ` is the width of the polyhedron along `n_j` (> 0).
fn null_combination(h: &HalfSpaces, vertices: &[Vector3<f64>], j: usize) -> Vec<f64> {
    let mut w = support_duals(h, vertices, &(-h.normals[j]));
    w[j] += 1.0;
    w
}

/// `count` seeded pairs (all 25 kind combinations from 25 pairs on); about 70 % of them apart.
fn pairs(seed: u64, count: usize) -> Vec<Pair> {
    let mut rng = Rng(seed);
    (0..count).map(|i| random_pair(&mut rng, i)).collect()
}

#[test]
fn certificate_is_dual_feasible_and_its_bound_is_the_gjk_distance() {
    let (mut separated, mut overlapping) = (0, 0);
    let (mut max_gap, mut max_eq, mut max_norm) = (0.0f64, 0.0f64, 0.0f64);
    for p in pairs(20130506, 200) {
        let what = &p.label;
        let cert = separating_duals_placed(&p.robot, &p.robot_pose, &p.obstacle, &p.obstacle_pose);
        if p.d <= 0.0 {
            overlapping += 1;
            assert!(cert.is_none(), "{what}: certificate for d = {:e}", p.d);
            continue;
        }
        separated += 1;
        let c = cert.unwrap_or_else(|| panic!("{what}: no certificate for d = {:e}", p.d));
        assert_eq!(c.lambda.len(), p.robot.num_faces(), "{what}");
        assert_eq!(c.mu.len(), p.obstacle.num_faces(), "{what}");
        assert!(c.lambda.iter().chain(&c.mu).all(|x| *x >= 0.0), "{what}");
        let nr = combine(&p.hr.normals, &c.lambda);
        let eq = (nr + combine(&p.ho.normals, &c.mu)).norm();
        assert!(eq <= 1e-9, "{what}: ‖A_rᵀλ + A_oᵀμ‖ = {eq:e}");
        assert!(
            (c.equality_residual - eq).abs() <= 1e-12,
            "{what}: reported residual"
        );
        assert!(nr.norm() <= 1.0 + 1e-9, "{what}: ‖A_rᵀλ‖ = {}", nr.norm());
        let b = bound(&p, &c.lambda, &c.mu);
        assert!((b - c.bound).abs() <= 1e-12, "{what}: reported bound");
        // Weak duality: a feasible dual bounds the distance from below ...
        assert!(b <= p.d + 1e-9, "{what}: bound {b} above distance {}", p.d);
        // ... and the certificate of the GJK witness is optimal.
        assert!(b >= p.d - 1e-6, "{what}: bound {b} far below {}", p.d);
        let r = dual_residuals(&p.hr, &p.ho, &c.lambda, &c.mu, b).unwrap();
        assert!(r.is_feasible(1e-9), "{what}: residuals {r:?}");
        // The certificate only uses faces active at the witness points.
        let sep = distance(&p.robot, &p.robot_pose, &p.obstacle, &p.obstacle_pose);
        for (i, l) in c.lambda.iter().enumerate() {
            if *l > 1e-9 {
                let slack = p.hr.offsets[i] - p.hr.normals[i].dot(&sep.point_a);
                assert!(slack.abs() <= 1e-6, "{what}: λ[{i}] on an inactive face");
            }
        }
        assert_eq!(separating_duals(&p.hr, &p.ho, &sep).as_ref(), Some(&c));
        max_gap = max_gap.max(p.d - b);
        max_eq = max_eq.max(eq);
        max_norm = max_norm.max(nr.norm() - 1.0);
    }
    eprintln!(
        "certificates: {separated} separated, {overlapping} overlapping; max d − bound \
         {max_gap:e}, max equality residual {max_eq:e}, max ‖A_rᵀλ‖ − 1 {max_norm:e}"
    );
    assert!(separated >= 80 && overlapping >= 40);
}

#[test]
fn hand_built_feasible_duals_never_bound_more_than_the_distance() {
    let mut rng = Rng(7);
    let (mut checked, mut max_excess, mut max_eps_gap) = (0, f64::NEG_INFINITY, 0.0f64);
    for p in pairs(20130507, 200) {
        let what = &p.label;
        let sep = distance(&p.robot, &p.robot_pose, &p.obstacle, &p.obstacle_pose);
        let mut dirs: Vec<Vector3<f64>> = (0..20).map(|_| random_unit(&mut rng)).collect();
        dirs.push(sep.normal);
        for (k, w) in dirs.iter().enumerate() {
            let lambda = support_duals(&p.hr, &p.vr, w);
            let mu = support_duals(&p.ho, &p.vo, &(-w));
            let nr = combine(&p.hr.normals, &lambda);
            assert!((nr - w).norm() <= 1e-12, "{what}: A_rᵀλ ≠ w");
            assert!((nr + combine(&p.ho.normals, &mu)).norm() <= 1e-12, "{what}");
            // The bound of these duals is the separation of the projections on w.
            let b = bound(&p, &lambda, &mu);
            let lo = p.vo.iter().map(|y| w.dot(y)).fold(f64::INFINITY, f64::min);
            let hi =
                p.vr.iter()
                    .map(|x| w.dot(x))
                    .fold(f64::NEG_INFINITY, f64::max);
            assert!(
                (b - (lo - hi)).abs() <= 1e-12,
                "{what}: bound vs projections"
            );
            // With ‖A_rᵀλ‖ = 1 the bound is below the signed distance (for overlapping convex
            // bodies the depth is the smallest overlap of the projections); EPA's depth is
            // approximate, hence the looser tolerance there.
            let tol = if p.d > 0.0 { 1e-9 } else { 1e-6 };
            assert!(
                b <= p.d + tol,
                "{what}: direction {k}: bound {b} > d {}",
                p.d
            );
            max_excess = max_excess.max(b - p.d);
            if k == dirs.len() - 1 {
                // Along the GJK/EPA normal the bound is the distance (strong duality).
                max_eps_gap = max_eps_gap.max(p.d - b);
                assert!(b >= p.d - 1e-6, "{what}: along the normal {b} vs {}", p.d);
            }
            // Any other feasible point: scaled into the norm ball and with null combinations
            // of both bodies added; its bound is below max(d, 0).
            let c = rng.uniform(0.0, 1.0).max(1e-3);
            let mut lam: Vec<f64> = lambda.iter().map(|x| c * x).collect();
            let mut m: Vec<f64> = mu.iter().map(|x| c * x).collect();
            for _ in 0..2 {
                let j = (rng.next_u64() % p.hr.len() as u64) as usize;
                let t = rng.uniform(0.0, 0.5);
                for (x, y) in lam.iter_mut().zip(null_combination(&p.hr, &p.vr, j)) {
                    *x += t * y;
                }
                let j = (rng.next_u64() % p.ho.len() as u64) as usize;
                let t = rng.uniform(0.0, 0.5);
                for (x, y) in m.iter_mut().zip(null_combination(&p.ho, &p.vo, j)) {
                    *x += t * y;
                }
            }
            let bc = bound(&p, &lam, &m);
            // Feasible for eq. (12) with ε = their own bound.
            let r = dual_residuals(&p.hr, &p.ho, &lam, &m, bc).unwrap();
            assert!(
                r.is_feasible(1e-12),
                "{what}: hand-built duals infeasible {r:?}"
            );
            assert!(bc <= p.d.max(0.0) + 1e-9, "{what}: bound {bc} > max(d, 0)");
            assert!(
                bc <= c * b + 1e-12,
                "{what}: null combinations must lower the bound"
            );
            checked += 1;
        }
        // The crate's certificate, scaled by c ∈ (0, 1], stays feasible and below d.
        if let Some(cert) = separating_duals(&p.hr, &p.ho, &sep) {
            for c in [1.0, 0.7, 0.2, 1e-3] {
                let lam: Vec<f64> = cert.lambda.iter().map(|x| c * x).collect();
                let m: Vec<f64> = cert.mu.iter().map(|x| c * x).collect();
                let r = dual_residuals(&p.hr, &p.ho, &lam, &m, 0.0).unwrap();
                assert!(r.is_feasible(1e-9), "{what}: scaled certificate {r:?}");
                assert!(bound(&p, &lam, &m) <= p.d + 1e-9, "{what}");
            }
        }
    }
    eprintln!(
        "hand-built duals: {checked} checked; max (bound − d) {max_excess:e}, \
         max (d − bound along the normal) {max_eps_gap:e}"
    );
}

/// `n·n` (the squared norm of the robot-side normal `n = A_rᵀλ`).
struct NormSquared;

impl Block for NormSquared {
    fn num_inputs(&self) -> usize {
        3
    }
    fn num_outputs(&self) -> usize {
        1
    }
    fn eval<S: Scalar>(&self, x: &[S], out: &mut [S]) {
        out[0] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
    }
}

/// The dual problem as an NLP: variables `λ ≥ 0`, `μ ≥ 0`, `n` free; rows `n − A_rᵀλ = 0`,
/// `n + A_oᵀμ = 0`, `n·n ≤ 1`, and with `clearance` the row `−b_rᵀλ − b_oᵀμ ≥ clearance`;
/// objective `min b_rᵀλ + b_oᵀμ` (so the optimum is minus the best bound).
fn dual_nlp(p: &Pair, clearance: Option<f64>) -> toppath::nlp::Nlp {
    let mut b = NlpBuilder::new();
    let lam = b
        .add_variables("lambda", p.hr.len(), 0.0, f64::INFINITY, 0.0)
        .unwrap();
    let mu = b
        .add_variables("mu", p.ho.len(), 0.0, f64::INFINITY, 0.0)
        .unwrap();
    let n = b
        .add_variables("n", 3, f64::NEG_INFINITY, f64::INFINITY, 0.0)
        .unwrap();
    for axis in 0..3 {
        let mut terms = vec![(n.at(axis), 1.0)];
        terms.extend((0..p.hr.len()).map(|i| (lam.at(i), -p.hr.normals[i][axis])));
        b.add_linear_constraint("n = A_r^T lambda", &terms, 0.0, 0.0)
            .unwrap();
        let mut terms = vec![(n.at(axis), 1.0)];
        terms.extend((0..p.ho.len()).map(|i| (mu.at(i), p.ho.normals[i][axis])));
        b.add_linear_constraint("n = -A_o^T mu", &terms, 0.0, 0.0)
            .unwrap();
    }
    let nv: Vec<usize> = n.indices().collect();
    b.add_constraint_block("|n|^2 <= 1", NormSquared, &nv, &[f64::NEG_INFINITY], &[1.0])
        .unwrap();
    let mut objective: Vec<(usize, f64)> = (0..p.hr.len())
        .map(|i| (lam.at(i), p.hr.offsets[i]))
        .collect();
    objective.extend((0..p.ho.len()).map(|i| (mu.at(i), p.ho.offsets[i])));
    if let Some(eps) = clearance {
        let row: Vec<(usize, f64)> = objective.iter().map(|&(v, c)| (v, -c)).collect();
        b.add_linear_constraint("bound >= eps", &row, eps, f64::INFINITY)
            .unwrap();
    }
    b.add_linear_objective("b_r^T lambda + b_o^T mu", &objective)
        .unwrap();
    b.build().unwrap()
}

/// `p` with the obstacle moved by `by` (m, world).
fn moved(p: &Pair, by: Vector3<f64>, scene: Vector3<f64>) -> Pair {
    let robot_pose = Pose::new(p.robot_pose.rotation, p.robot_pose.translation + scene);
    let obstacle_pose = Pose::new(
        p.obstacle_pose.rotation,
        p.obstacle_pose.translation + by + scene,
    );
    let hr = p.robot.halfspaces_at(&robot_pose);
    let ho = p.obstacle.halfspaces_at(&obstacle_pose);
    let vr = p.robot.transformed(&robot_pose).vertices().to_vec();
    let vo = p.obstacle.transformed(&obstacle_pose).vertices().to_vec();
    let d = distance(&p.robot, &robot_pose, &p.obstacle, &obstacle_pose).distance;
    Pair {
        label: p.label.clone(),
        robot: p.robot.clone(),
        robot_pose,
        obstacle: p.obstacle.clone(),
        obstacle_pose,
        hr,
        ho,
        vr,
        vo,
        d,
    }
}

/// Far from the world origin (120 m).
const FAR: Vector3<f64> = Vector3::new(100.0, -60.0, 30.0);

/// Every separated pair of seed 20130509 moved along its separating normal to the gap `gap`
/// (the separating planes move with the obstacle, so the distance is exactly `gap`), in the
/// scene moved by `scene`, with its certificate and the bound of the certificate.
fn at_gap(gap: f64, scene: Vector3<f64>) -> Vec<(Pair, toppath::geometry::DualCertificate, f64)> {
    pairs(20130509, 60)
        .iter()
        .filter(|p| p.d > 1e-3)
        .map(|p| {
            let sep = distance(&p.robot, &p.robot_pose, &p.obstacle, &p.obstacle_pose);
            let q = moved(p, sep.normal * (gap - p.d), scene);
            let what = format!("{} at gap {gap:e}, scene offset {}", q.label, scene.norm());
            let tol = 1e-9 * (1.0 + scene.norm());
            assert!((q.d - gap).abs() <= tol, "{what}: GJK distance {:e}", q.d);
            let c = separating_duals_placed(&q.robot, &q.robot_pose, &q.obstacle, &q.obstacle_pose)
                .unwrap_or_else(|| panic!("{what}: no certificate"));
            let b = bound(&q, &c.lambda, &c.mu);
            (q, c, b)
        })
        .collect()
}

#[test]
fn certificates_at_small_and_large_gaps_near_and_far_from_the_origin() {
    let (mut checked, mut worst, mut worst_eq) = (0, 0.0f64, 0.0f64);
    for scene in [Vector3::zeros(), FAR] {
        for gap in [1e-7, 1e-5, 1e-3, 0.1, 1.0] {
            for (q, c, b) in at_gap(gap, scene) {
                let what = format!("{} at gap {gap:e}, scene offset {}", q.label, scene.norm());
                let r = dual_residuals(&q.hr, &q.ho, &c.lambda, &c.mu, b).unwrap();
                assert!(r.is_feasible(1e-9), "{what}: {r:?}");
                assert!(r.equality.norm() <= 1e-9, "{what}: {r:?}");
                let tol = 1e-9 * (1.0 + scene.norm());
                assert!(b <= q.d + tol, "{what}: bound {b:e} above the distance");
                assert!((b - gap).abs() <= tol, "{what}: bound {b:e}");
                worst = worst.max((b - gap).abs());
                worst_eq = worst_eq.max(r.equality.norm());
                checked += 1;
            }
        }
    }
    eprintln!(
        "gap sweep 0.1 µm – 1 m: {checked} certificates, max |bound − gap| {worst:e}, max \
         equality residual {worst_eq:e}"
    );
    assert!(checked >= 150);
}

#[test]
fn certificates_at_a_one_nanometre_gap_near_the_origin() {
    // At a 1 nm gap the witness direction (point_b − point_a)/gap is only known to ε·|x|/gap
    // (≈ 1e-7 here), and the separate cone fits of λ (to n) and μ (to −A_rᵀλ) leave an
    // equality residual of that order (measured up to 3.4e-8); near the origin the bound stays
    // within 1e-7 m of the gap.
    let mut worst_eq = 0.0f64;
    for (q, c, b) in at_gap(1e-9, Vector3::zeros()) {
        let what = format!("{} at gap 1 nm", q.label);
        let r = dual_residuals(&q.hr, &q.ho, &c.lambda, &c.mu, b).unwrap();
        assert!(r.equality.norm() <= 1e-7, "{what}: {r:?}");
        assert!(r.is_feasible(1e-7), "{what}: {r:?}");
        assert!((b - 1e-9).abs() <= 1e-7, "{what}: bound {b:e}");
        worst_eq = worst_eq.max(r.equality.norm());
    }
    eprintln!("1 nm gap: max equality residual {worst_eq:e}");
}

/// `DualCertificate::bound` is documented as "the certified lower bound on the distance", but
/// `separating_duals` accepts equality residuals `r = A_rᵀλ + A_oᵀμ` up to 1e-6, and the bound
/// `−b_rᵀλ − b_oᵀμ` of such multipliers moves by `−r·s` when the scene is translated by `s`:
/// it only bounds the distance up to `|r|·|x|`. Near contact (1 nm, residuals ~1e-8) 120 m
/// from the origin the "certified" bound is 3e-7 m, 300 times the distance. Fix: reject (or
/// correct) certificates whose `equality_residual · max|b|` exceeds the accuracy wanted
/// (e.g. 1e-9 m), or fit λ and μ jointly so that the equality holds to round-off.
#[test]
fn certificate_bound_is_a_lower_bound_near_contact_far_from_the_origin() {
    for p in pairs(20130509, 60).iter().filter(|p| p.d > 1e-3) {
        let sep = distance(&p.robot, &p.robot_pose, &p.obstacle, &p.obstacle_pose);
        let q = moved(p, sep.normal * (1e-9 - p.d), FAR);
        // No certificate is an honest answer this close; a certificate must bound from below.
        if let Some(c) =
            separating_duals_placed(&q.robot, &q.robot_pose, &q.obstacle, &q.obstacle_pose)
        {
            assert!(
                c.bound <= q.d + 1e-9,
                "{}: bound {:e} m above the distance {:e} m (equality residual {:e})",
                q.label,
                c.bound,
                q.d,
                c.equality_residual
            );
        }
    }
}

#[test]
fn ipopt_on_the_dual_problem_finds_the_distance_or_no_clearance() {
    let solver = IpoptSolver::new(IpoptOptions::default()).unwrap();
    let (mut separated, mut overlapping) = (0, 0);
    let (mut max_sep_err, mut max_overlap) = (0.0f64, f64::NEG_INFINITY);
    let all = pairs(20130508, 200);
    // A permutation of the pairs (37 is prime to 200), so that the first ten of each kind cover
    // many shape combinations.
    for p in (0..all.len()).map(|i| &all[(37 * i) % all.len()]) {
        let what = &p.label;
        if p.d > 2.0 * EPS && separated < 10 {
            separated += 1;
            // Feasible with the clearance row, and its optimum is the distance.
            let sol = solver.solve(&dual_nlp(p, Some(EPS))).unwrap();
            assert!(sol.status.is_success(), "{what}: {:?}", sol.status);
            let best = -sol.objective;
            assert!(
                (best - p.d).abs() <= 1e-5,
                "{what}: dual optimum {best} vs GJK {}",
                p.d
            );
            max_sep_err = max_sep_err.max((best - p.d).abs());
            // Closer than the clearance (gap ε/2, set by moving along the normal): infeasible.
            let sep = distance(&p.robot, &p.robot_pose, &p.obstacle, &p.obstacle_pose);
            let near = moved(p, sep.normal * (0.5 * EPS - p.d), Vector3::zeros());
            assert!((near.d - 0.5 * EPS).abs() <= 1e-9, "{what}");
            let sol = solver.solve(&dual_nlp(&near, Some(EPS))).unwrap();
            assert_eq!(
                sol.status,
                SolveStatus::Infeasible,
                "{what}: clearance {EPS} m at a distance of {} m",
                near.d
            );
        } else if p.d < -1e-3 && overlapping < 10 {
            overlapping += 1;
            // The best bound is 0 (λ = μ = 0) ...
            let sol = solver.solve(&dual_nlp(p, None)).unwrap();
            assert!(sol.status.is_success(), "{what}: {:?}", sol.status);
            let best = -sol.objective;
            assert!(
                best <= 1e-6,
                "{what}: overlapping pair with dual bound {best}"
            );
            assert!(
                best >= -1e-6,
                "{what}: λ = μ = 0 gives 0, Ipopt found {best}"
            );
            max_overlap = max_overlap.max(best);
            // ... so no multipliers reach the clearance.
            let sol = solver.solve(&dual_nlp(p, Some(EPS))).unwrap();
            assert_eq!(
                sol.status,
                SolveStatus::Infeasible,
                "{what}: clearance {EPS} m for overlapping bodies (d = {})",
                p.d
            );
        }
        if separated == 10 && overlapping == 10 {
            break;
        }
    }
    eprintln!(
        "Ipopt duals: {separated} separated (max |opt − d| {max_sep_err:e}), {overlapping} \
         overlapping (max optimum {max_overlap:e})"
    );
    assert_eq!((separated, overlapping), (10, 10));
}
