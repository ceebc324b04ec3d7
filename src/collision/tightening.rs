//! Algorithm I's tightening between rounds: where the fine check of a round's motion falls
//! short, constraints are added (nodes, interior points) or asked for more distance.

use crate::spatial::Pose;
use crate::topp::{Grid, Timing};

use super::clearance::ClearanceScan;
use super::displacement::{part_travel, rigid_displacement};
use super::error::CollisionError;
use super::scene::CollisionScene;
use super::settings::CollisionSettings;
use super::transcription::{InteriorPoint, PointClock};

/// What [`tighten`] asks for.
pub(crate) struct Tightening {
    /// Something changed (constraints added or tightened); `false` means nothing falls short:
    /// certified clearances.
    pub changed: bool,
    /// New interior constraints.
    pub new_interior: Vec<NewInterior>,
}

/// A new interior constraint of [`tighten`].
pub(crate) struct NewInterior {
    pub pair: usize,
    pub interval: usize,
    pub point: InteriorPoint,
    /// Distance asked for beyond the pair's `ε` (m).
    pub extra_eps: f64,
}

/// A constraint at a point inside an interval (see [`InteriorPoint`]).
pub(crate) struct InteriorConstraint {
    pub pair: usize,
    pub interval: usize,
    pub point: InteriorPoint,
    /// World pose of every robot body at the point.
    pub poses: Vec<Pose<f64>>,
    /// Distance asked for beyond the pair's `ε` (m).
    pub extra_eps: f64,
}

/// Key of a constraint's last duals: pair, node, `θ` in millionths (0 at the node) and `φ`
/// in millionths (0 on the path clock).
pub(crate) type ConstraintKey = (usize, usize, u32, u32);

pub(crate) fn constraint_key(
    pair: usize,
    node: usize,
    point: Option<InteriorPoint>,
) -> ConstraintKey {
    let millionths = |v: f64| (v * 1e6).round() as u32;
    let theta = point.map_or(0, |p| millionths(p.theta));
    let phi = match point.map(|p| p.clock) {
        Some(PointClock::Time { phi }) => millionths(phi),
        _ => 0,
    };
    (pair, node, theta, phi)
}

/// Where a shortfall inside an interval gets its interior point: the clock of the point and the
/// distance it asks for beyond `ε` from the start (m), from the pair, the interval and the
/// shortfall's path parameter `s`.
pub(crate) type PointPlacement<'a> =
    &'a mut dyn FnMut(usize, usize, f64) -> Result<(PointClock, f64), CollisionError>;

/// The fraction of the interval's duration of a moment `t` inside it, kept off its ends.
pub(crate) fn time_fraction(t: f64, t_k: f64, t_next: f64) -> f64 {
    let span = t_next - t_k;
    let phi = if span > 0.0 { (t - t_k) / span } else { 0.5 };
    phi.clamp(AT_NODE, 1.0 - AT_NODE)
}

/// Interior points closer than this (as a fraction of the interval) are the same point. Where
/// the closest approach slides along an interval as its constraints ask for more (an edge
/// sweeping past), each round's shortfall is a new point about 1 % of the interval from the
/// last: with 5 % they were all "the same", only the distance asked for grew, and box_conveyor
/// row 1 at N = 200 ended its 8 rounds 0.14 mm short (BENCHMARKS.md §15).
const SAME_POINT: f64 = 0.005;

/// A shortfall closer than this to a node (as a fraction of the interval) is at the node
/// itself; farther, it gets an interior point of its own even next to a node: the distance can
/// have a corner just beside a node (an edge of a part sweeping past), where asking for more
/// at the node changes nothing.
const AT_NODE: f64 = 1e-3;

/// Adds or tightens constraints where the fine scan falls short: an interval whose nodes are
/// not both constrained gets them (and their neighbours); an interval constrained at both nodes
/// but short between them gets a constraint at the closest approach (an interior point,
/// `place`d on its clock; at a node itself, the node asks for the shortfall more); an interval
/// short again although it has interior points asks for the shortfall more at every interior
/// point of the new point's clock it has, and gets the new point too; on the path clock its
/// nodes ask for more as well (the closest approach slides along the interval as the motion
/// changes), on the time clock they do not (the robot waits inside the interval: what falls
/// short is a moment of the obstacle's motion, not the nodes).
pub(crate) fn tighten(
    scan: &ClearanceScan,
    scene: &CollisionScene,
    settings: &CollisionSettings,
    grid: &Grid,
    (active, extra_eps): (&mut [Vec<bool>], &mut [Vec<f64>]),
    interior: &mut [InteriorConstraint],
    place: PointPlacement,
) -> Result<Tightening, CollisionError> {
    let nodes = grid.nodes();
    let mut changed = false;
    let mut new_interior: Vec<NewInterior> = Vec::new();
    for (i, p) in scene.pairs().iter().enumerate() {
        for (k, &d) in scan.per_interval[i].iter().enumerate() {
            let shortfall = p.eps - settings.clearance_tolerance - d;
            if shortfall <= 0.0 {
                continue;
            }
            changed = true;
            let last = active[i].len() - 1;
            if !(active[i][k] && active[i][k + 1]) {
                // Neighbours too, so that the motion cannot slip through next to the interval.
                for node in [k.saturating_sub(1), k, k + 1, (k + 2).min(last)] {
                    active[i][node] = true;
                }
                continue;
            }
            let more = shortfall + 2.0 * settings.clearance_tolerance;
            let ds = nodes[k + 1] - nodes[k];
            let s = scan.per_interval_s[i][k];
            let theta = if s.is_finite() {
                (s - nodes[k]) / ds
            } else {
                0.5
            };
            let (clock, extra) = place(i, k, nodes[k] + theta.clamp(0.0, 1.0) * ds)?;
            let on_path = clock == PointClock::Path;
            if on_path && !(AT_NODE..=1.0 - AT_NODE).contains(&theta) {
                // Short at the node itself (to the solver's tolerance): ask for more there.
                let node = if theta < 0.5 { k } else { k + 1 };
                extra_eps[i][node] += more;
                continue;
            }
            let theta = theta.clamp(AT_NODE, 1.0 - AT_NODE);
            let point = InteriorPoint { theta, ds, clock };
            // An interval short again although it already has interior points of this clock:
            // they all ask for the shortfall more (eps raised locally), besides the new point.
            let mine = |c: &InteriorConstraint| {
                c.pair == i && c.interval == k && (c.point.clock == PointClock::Path) == on_path
            };
            if interior.iter().any(mine) {
                if on_path {
                    extra_eps[i][k] += more;
                    extra_eps[i][k + 1] += more;
                }
                interior
                    .iter_mut()
                    .filter(|c| mine(c))
                    .for_each(|c| c.extra_eps += more);
            }
            let same = interior
                .iter()
                .any(|c| mine(c) && same_point(&c.point, &point));
            if !same && !new_interior.iter().any(|n| n.pair == i && n.interval == k) {
                new_interior.push(NewInterior {
                    pair: i,
                    interval: k,
                    point,
                    extra_eps: extra,
                });
            }
        }
    }
    Ok(Tightening {
        changed,
        new_interior,
    })
}

/// Two points of one interval and clock are the same within [`SAME_POINT`] of their fraction.
fn same_point(a: &InteriorPoint, b: &InteriorPoint) -> bool {
    match (a.clock, b.clock) {
        (PointClock::Time { phi: x }, PointClock::Time { phi: y }) => (x - y).abs() < SAME_POINT,
        _ => (a.theta - b.theta).abs() < SAME_POINT,
    }
}

/// A robot part that moves less than this fraction of its obstacle's travel over an interval
/// waits there: a shortfall inside it is a moment of the obstacle's motion, and its interior
/// point goes on the time clock.
const WAITING: f64 = 0.1;

/// A time-clock point asks for the robot part's travel more (the distance it can move while
/// the obstacle passes); where that travel is a part of an interval (the moment of a wait
/// seeded from the first round, [`super::coarse::wait_moments`]; a shortfall beside a node the
/// robot crawls into), only up to this fraction of `ε`: asking for more than 1.5 `ε` sent
/// box_conveyor at N = 150 to a longer optimum (1.560274 s against 1.556474 s).
pub(crate) const TIME_CLOCK_TRAVEL: f64 = 0.5;

/// The clock of a shortfall's interior point in interval `k` of pair `pair` at path parameter
/// `s` along `timing`, with the distance it asks for beyond `ε` (m); `node_poses` are the body
/// poses at the grid's nodes, `at_s` those at `s`:
/// - on the time clock, at the shortfall's fraction of the interval's duration, where the robot
///   part moves less than [`WAITING`] times the obstacle over the interval and at most `ε`,
///   asking for the part's own travel over the interval more (a part that travels more than `ε`
///   while the obstacle passes would ask for more than twice the clearance: box_conveyor from
///   the paper's colliding start, whose rounds wait 3 cm of the tube's travel inside one
///   interval, then ended locally infeasible);
/// - on the time clock too where the robot crawls into (or out of) the node nearer in time,
///   moving less than [`WAITING`] times the obstacle and at most [`TIME_CLOCK_TRAVEL`] `ε`
///   between the shortfall and that node, asking for that travel more: the robot spends most of
///   the interval's duration there while the obstacle passes, and a point at a fixed place
///   of the path slid a little further from the node each round (box_conveyor row 1, the
///   40-interval grid: eight rounds, θ = 0.998, 0.993, 0.895, … 0.794 in one interval, T up to
///   1.584 s and back to 1.565 s; now four rounds and 1.557 s; BENCHMARKS.md §20);
/// - else on the path clock, asking for nothing more.
pub(crate) fn point_placement(
    scene: &CollisionScene,
    (node_poses, at_s): (&[Vec<Pose<f64>>], &[Pose<f64>]),
    timing: &Timing,
    (pair, k, s): (usize, usize, f64),
) -> (PointClock, f64) {
    let p = &scene.pairs()[pair];
    let (t_k, t_next) = (timing.t[k], timing.t[k + 1]);
    let motion = scene.obstacles()[p.obstacle].motion();
    let obstacle_travel = |a: f64, b: f64| {
        rigid_displacement(
            scene.obstacle_part(p),
            &motion.pose_at(a),
            &motion.pose_at(b),
        )
    };
    let t = timing.time_at_s(s);
    let phi = time_fraction(t, t_k, t_next);
    let robot = part_travel(scene, pair, &node_poses[k], &node_poses[k + 1]);
    if robot < WAITING * obstacle_travel(t_k, t_next) && robot <= p.eps {
        return (PointClock::Time { phi }, robot);
    }
    let (node, t_node) = if phi > 0.5 { (k + 1, t_next) } else { (k, t_k) };
    let crawl = part_travel(scene, pair, at_s, &node_poses[node]);
    if crawl < WAITING * obstacle_travel(t, t_node) && crawl <= TIME_CLOCK_TRAVEL * p.eps {
        return (PointClock::Time { phi }, crawl);
    }
    (PointClock::Path, 0.0)
}
