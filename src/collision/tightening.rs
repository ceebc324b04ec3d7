//! Algorithm I's tightening between rounds: where the fine check of a round's motion falls
//! short, constraints are added (nodes, interior points) or asked for more distance.

use crate::spatial::Pose;
use crate::topp::Grid;

use super::clearance::ClearanceScan;
use super::scene::CollisionScene;
use super::settings::CollisionSettings;
use super::transcription::InteriorPoint;

/// What [`tighten`] asks for.
pub(crate) struct Tightening {
    /// Something changed (constraints added or tightened); `false` means nothing falls short:
    /// certified clearances.
    pub changed: bool,
    /// New interior constraints `(pair, interval, point)`.
    pub new_interior: Vec<(usize, usize, InteriorPoint)>,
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

/// Key of a constraint's last duals: pair, node, and `θ` in millionths (0 at the node).
pub(crate) type ConstraintKey = (usize, usize, u32);

pub(crate) fn constraint_key(
    pair: usize,
    node: usize,
    point: Option<InteriorPoint>,
) -> ConstraintKey {
    let theta = point.map_or(0, |p| (p.theta * 1e6).round() as u32);
    (pair, node, theta)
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
/// but short between them gets a constraint at the closest approach (an interior point, whose
/// time is tied to the interval's speeds; at a node itself, the node asks for the shortfall
/// more); an interval short again although it has interior points asks for the shortfall more
/// at every constraint it has (nodes and interior points), and gets the new point too.
pub(crate) fn tighten(
    scan: &ClearanceScan,
    scene: &CollisionScene,
    settings: &CollisionSettings,
    grid: &Grid,
    active: &mut [Vec<bool>],
    extra_eps: &mut [Vec<f64>],
    interior: &mut [InteriorConstraint],
) -> Tightening {
    let nodes = grid.nodes();
    let mut changed = false;
    let mut new_interior: Vec<(usize, usize, InteriorPoint)> = Vec::new();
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
            if !(AT_NODE..=1.0 - AT_NODE).contains(&theta) {
                // Short at the node itself (to the solver's tolerance): ask for more there.
                let node = if theta < 0.5 { k } else { k + 1 };
                extra_eps[i][node] += more;
                continue;
            }
            // An interval short again although it already has interior points: the closest
            // approach slides along it as the motion changes. Its constraints all ask for the
            // shortfall more (eps raised locally), besides the new point.
            let repeat = interior.iter().any(|c| c.pair == i && c.interval == k);
            if repeat {
                extra_eps[i][k] += more;
                extra_eps[i][k + 1] += more;
                interior
                    .iter_mut()
                    .filter(|c| c.pair == i && c.interval == k)
                    .for_each(|c| c.extra_eps += more);
            }
            let same = interior.iter().any(|c| {
                c.pair == i && c.interval == k && (c.point.theta - theta).abs() < SAME_POINT
            });
            if !same
                && !new_interior
                    .iter()
                    .any(|&(pair, interval, _)| pair == i && interval == k)
            {
                new_interior.push((i, k, InteriorPoint { theta, ds }));
            }
        }
    }
    Tightening {
        changed,
        new_interior,
    }
}
