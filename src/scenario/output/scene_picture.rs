//! `scene.svg`: the bodies and obstacles of every robot in a top and a side view at several
//! instants, the closest approach among them.

use std::collections::BTreeSet;

use nalgebra::Vector3;

use super::error::OutputError;
use super::plots::plot_error;
use crate::algorithm::{forward_kinematics, frame_pose, RobotData};
use crate::geometry::Obstacle;
use crate::path::{GeometricPath, PathPoint};
use crate::plot::{polyhedron_edges, RGBColor, SceneInstant, ScenePicture, Wireframe};
use crate::scenario::result::{RobotResult, ScenarioResult};
use crate::scenario::ScenarioPath;

/// The file this module renders.
pub(super) const SCENE_FILE: &str = "scene.svg";
/// Colours of the robots' bodies, by robot index.
const ROBOT_COLORS: [RGBColor; 4] = [
    RGBColor(0x1f, 0x77, 0xb4),
    RGBColor(0x2c, 0xa0, 0x2c),
    RGBColor(0x94, 0x67, 0xbd),
    RGBColor(0x17, 0xbe, 0xcf),
];
const OBSTACLE_COLOR: RGBColor = RGBColor(0xd6, 0x27, 0x28);
const LINK_COLOR: RGBColor = RGBColor(0x55, 0x55, 0x55);
const TIP_PATH_COLOR: RGBColor = RGBColor(0xbb, 0xbb, 0xbb);
/// Samples of `s` on the tip's path drawn in the background.
const TIP_PATH_SAMPLES: usize = 100;

/// The scene at `output.scene_instants` times (at least 2) from 0 to the longest `T`, the
/// closest approach replacing the nearest inner instant.
pub(super) fn scene_picture(result: &ScenarioResult) -> Result<String, OutputError> {
    let (times, closest_label) = scene_times(result);
    let obstacles = given_obstacles(&result.robots);
    let background = result
        .robots
        .iter()
        .map(tip_path)
        .collect::<Result<Vec<_>, _>>()?;
    let mut instants = Vec::new();
    for &t in &times {
        let mut wires = Vec::new();
        for (i, r) in result.robots.iter().enumerate() {
            wires.extend(robot_wires(r, ROBOT_COLORS[i % ROBOT_COLORS.len()], t)?);
        }
        wires.extend(obstacles.iter().map(|o| obstacle_wire(o, t)));
        instants.push(SceneInstant {
            label: format!("t = {t:.3} s"),
            wires,
        });
    }
    ScenePicture {
        title: format!("{}: robots and obstacles{closest_label}", result.name),
        instants,
        background,
    }
    .to_svg()
    .map_err(|source| plot_error(SCENE_FILE, source))
}

/// The instants of the picture (s) and the title's note on the closest approach (smallest
/// margin `distance − ε` of any pair), whose time replaces the nearest inner instant.
fn scene_times(result: &ScenarioResult) -> (Vec<f64>, String) {
    let t_max = result
        .robots
        .iter()
        .map(|r| r.timing.duration())
        .filter(|t| t.is_finite())
        .fold(0.0, f64::max);
    let n = result.output.scene_instants.max(2);
    let mut times: Vec<f64> = (0..n).map(|k| t_max * k as f64 / (n - 1) as f64).collect();
    let closest = result
        .robots
        .iter()
        .flat_map(|r| r.clearances.iter())
        .min_by(|a, b| (a.min_distance - a.eps).total_cmp(&(b.min_distance - b.eps)));
    let mut label = String::new();
    if let Some(c) = closest.filter(|c| c.t.is_finite()) {
        let k = (1..n - 1)
            .min_by(|&a, &b| (times[a] - c.t).abs().total_cmp(&(times[b] - c.t).abs()))
            .unwrap_or(0);
        times[k] = c.t;
        label = format!(
            "; closest approach {} = {:.4} m at t = {:.3} s",
            c.name, c.min_distance, c.t
        );
    }
    (times, label)
}

/// Obstacles with a given motion, once each by name (robot obstacles, named `ROBOT/...`, are
/// drawn as their robots).
fn given_obstacles(robots: &[RobotResult]) -> Vec<Obstacle> {
    let mut obstacles = Vec::new();
    let mut names = BTreeSet::new();
    for o in robots.iter().flat_map(|r| r.scene.obstacles().iter()) {
        if !o.name().contains('/') && names.insert(o.name().to_string()) {
            obstacles.push(o.clone());
        }
    }
    obstacles
}

fn path_error(r: &RobotResult) -> impl FnOnce(crate::path::PathError) -> OutputError + '_ {
    move |source| OutputError::Path {
        file: SCENE_FILE.to_string(),
        robot: r.name.clone(),
        source,
    }
}

fn kinematics_error(
    r: &RobotResult,
) -> impl FnOnce(crate::algorithm::AlgorithmError) -> OutputError + '_ {
    move |source| OutputError::Kinematics {
        file: SCENE_FILE.to_string(),
        robot: r.name.clone(),
        source,
    }
}

/// The tip's whole path (dashed, light grey), drawn in the background of every panel.
fn tip_path(r: &RobotResult) -> Result<Wireframe, OutputError> {
    let mut data = RobotData::new(&r.model);
    let mut point = PathPoint::zeros(r.model.dof());
    let path: &ScenarioPath = &r.path;
    let mut trace = Vec::new();
    for k in 0..=TIP_PATH_SAMPLES {
        let s = k as f64 / TIP_PATH_SAMPLES as f64;
        path.evaluate_into(s, &mut point).map_err(path_error(r))?;
        let q = point.q.as_slice();
        let tip = frame_pose(&r.model, &mut data, q, r.model.tip_frame());
        trace.push(tip.map_err(kinematics_error(r))?.translation);
    }
    let label = format!("{} tip path", r.name);
    Ok(Wireframe::polyline(&label, TIP_PATH_COLOR, 1, &trace).dashed())
}

/// A robot at time `t`: its links (base, joints, tip) and its bodies' edges in `color`.
fn robot_wires(r: &RobotResult, color: RGBColor, t: f64) -> Result<Vec<Wireframe>, OutputError> {
    let state = r.timing.state_at(t);
    let mut data = RobotData::new(&r.model);
    let mut point = PathPoint::zeros(r.model.dof());
    let path: &ScenarioPath = &r.path;
    path.evaluate_into(state.s, &mut point)
        .map_err(path_error(r))?;
    let q = point.q.as_slice();
    let mut joints = vec![r.model.base_pose().translation];
    let placements = forward_kinematics(&r.model, &mut data, q).map_err(kinematics_error(r))?;
    joints.extend(placements.iter().map(|p| p.translation));
    let tip = frame_pose(&r.model, &mut data, q, r.model.tip_frame());
    joints.push(tip.map_err(kinematics_error(r))?.translation);
    let links = format!("{} links", r.name);
    let mut wires = vec![Wireframe::polyline(&links, LINK_COLOR, 2, &joints)];
    let mut segments: Vec<[Vector3<f64>; 2]> = Vec::new();
    for body in r.scene.bodies() {
        let pose = body
            .pose(&r.model, &mut data, q)
            .map_err(kinematics_error(r))?;
        for part in body.parts() {
            segments.extend(polyhedron_edges(part, &pose));
        }
    }
    if !segments.is_empty() {
        let label = format!("{} bodies", r.name);
        wires.push(Wireframe::new(&label, color, 1, segments));
    }
    Ok(wires)
}

/// An obstacle's edges at time `t`.
fn obstacle_wire(o: &Obstacle, t: f64) -> Wireframe {
    let pose = o.pose_at(t);
    let segments = o
        .parts()
        .iter()
        .flat_map(|p| polyhedron_edges(p, &pose))
        .collect();
    let label = format!("obstacle {}", o.name());
    Wireframe::new(&label, OBSTACLE_COLOR, 1, segments)
}
