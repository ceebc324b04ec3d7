//! The trajectory CSV is RFC 4180: a joint name with a comma or a quote is quoted in the
//! header, so that a CSV reader gets every column back; its write errors are typed.

use std::io::Write;

use toppath::path::JointLine;
use toppath::robot::{RobotModel, UrdfOptions};
use toppath::topp::{write_csv, CsvWriteError, MotionEvaluator, Timing};

const AWKWARD: [&str; 2] = ["shoulder, left", "elbow \"the second\""];

/// A two-joint planar arm whose joints are named [`AWKWARD`] (XML-escaped in the URDF).
fn awkward_arm() -> RobotModel {
    let link = |name: &str| {
        format!(
            r#"<link name="{name}"><inertial><mass value="1"/><origin xyz="0.2 0 0"/>
               <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>"#
        )
    };
    let joint = |name: &str, parent: &str, child: &str, x: f64| {
        format!(
            r#"<joint name="{name}" type="revolute"><parent link="{parent}"/><child link="{child}"/>
               <origin xyz="{x} 0 0"/><axis xyz="0 0 1"/>
               <limit lower="-3" upper="3" velocity="2" effort="50"/></joint>"#
        )
    };
    let urdf = format!(
        r#"<robot name="awkward">{}{}{}{}{}</robot>"#,
        link("base"),
        link("upper"),
        link("lower"),
        joint("shoulder, left", "base", "upper", 0.0),
        joint("elbow &quot;the second&quot;", "upper", "lower", 0.4),
    );
    RobotModel::from_urdf_str(&urdf, &UrdfOptions::new("base", "lower")).unwrap()
}

/// Constant path speed 1/s from s = 0 to 1: T = 1 s.
fn one_second() -> Timing {
    Timing {
        s: vec![0.0, 1.0],
        b: vec![1.0, 1.0],
        a: vec![0.0],
        t: vec![0.0, 1.0],
    }
}

#[test]
fn joint_names_with_a_comma_and_a_quote_are_quoted_and_read_back() {
    let model = awkward_arm();
    assert_eq!(model.joint_names(), AWKWARD);
    let path = JointLine::new(&[-0.5, 0.2], &[0.5, 1.2]).unwrap();
    let mut evaluator = MotionEvaluator::new(&model, &path);
    let mut bytes = Vec::new();
    write_csv(&mut bytes, &one_second(), &mut evaluator, 10.0).unwrap();
    let text = String::from_utf8(bytes.clone()).unwrap();
    // RFC 4180: the field is quoted, an inner quote doubled.
    let first_line = text.lines().next().unwrap();
    assert!(
        first_line.contains(r#","q_shoulder, left [rad]","#)
            && first_line.contains(r#","tau_elbow ""the second"" [N m]""#),
        "{first_line}"
    );
    let mut reader = csv::Reader::from_reader(bytes.as_slice());
    let header: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    let mut expected = vec!["t [s]", "s [-]", "sdot [1/s]"]
        .into_iter()
        .map(String::from)
        .collect::<Vec<_>>();
    for (prefix, unit) in [
        ("q", "rad"),
        ("qdot", "rad/s"),
        ("qddot", "rad/s^2"),
        ("tau", "N m"),
    ] {
        for name in AWKWARD {
            expected.push(format!("{prefix}_{name} [{unit}]"));
        }
    }
    assert_eq!(header, expected);
    let rows: Vec<Vec<f64>> = reader
        .records()
        .map(|r| r.unwrap().iter().map(|v| v.parse().unwrap()).collect())
        .collect();
    // 10 Hz over 1 s, the end included; every row as wide as the header.
    assert_eq!(rows.len(), 11);
    assert!(rows.iter().all(|r| r.len() == 3 + 4 * 2));
    let last = &rows[10];
    assert_eq!((last[0], last[1], last[2]), (1.0, 1.0, 1.0));
    assert_eq!((last[3], last[4]), (0.5, 1.2));
    // Numbers are the shortest decimals that read back as the same f64.
    let second_line = text.lines().nth(2).unwrap();
    assert!(second_line.starts_with("0.1,0.1,1.0,"), "{second_line}");
}

/// A destination that accepts `capacity` bytes, then fails like a full disk.
struct FullDisk {
    capacity: usize,
}

impl Write for FullDisk {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        if self.capacity == 0 {
            return Err(std::io::Error::new(
                std::io::ErrorKind::StorageFull,
                "no space left on the test device",
            ));
        }
        let n = buf.len().min(self.capacity);
        self.capacity -= n;
        Ok(n)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

#[test]
fn a_failing_destination_is_a_write_error_with_its_io_source() {
    let model = awkward_arm();
    let path = JointLine::new(&[-0.5, 0.2], &[0.5, 1.2]).unwrap();
    let mut evaluator = MotionEvaluator::new(&model, &path);
    let mut out = FullDisk { capacity: 100 };
    let e = write_csv(&mut out, &one_second(), &mut evaluator, 1000.0).unwrap_err();
    assert!(matches!(e, CsvWriteError::Write(_)), "{e:?}");
    assert!(
        e.to_string().contains("no space left on the test device"),
        "{e}"
    );
    let source = std::error::Error::source(&e).expect("the csv error is the source");
    let CsvWriteError::Write(csv_error) = &e else {
        unreachable!()
    };
    match csv_error.kind() {
        csv::ErrorKind::Io(io) => assert_eq!(io.kind(), std::io::ErrorKind::StorageFull),
        other => panic!("not an I/O error: {other:?} ({source})"),
    }
}

/// The motion's states at the controller rate are those its limit check computed (kept, not
/// sampled again), bit for bit what a fresh sampling of the result's timing gives; a result
/// whose timing was replaced after the check is sampled again.
#[test]
fn the_checked_states_are_the_motion_at_the_controller_rate() {
    use toppath::scenario::Scenario;
    use toppath::topp::controller_times;
    let file = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/box_conveyor.toml");
    let scenario = Scenario::from_path(std::path::Path::new(file)).unwrap();
    let result = scenario.solve(&mut |_| {}).unwrap();
    let robot = &result.robots[0];
    let rate_hz = 1000.0; // the file's output.rate_hz
    let fresh = |r: &toppath::scenario::RobotResult| {
        controller_times(r.timing.duration(), rate_hz)
            .into_iter()
            .map(|t| r.joint_state_at_uncertified(t).unwrap())
            .collect::<Vec<_>>()
    };
    let ticks = robot
        .check
        .ticks
        .as_ref()
        .expect("the check keeps its ticks");
    assert_eq!(ticks.rate_hz, rate_hz);
    let expected = fresh(robot);
    assert_eq!(ticks.states, expected);
    assert_eq!(robot.sample(rate_hz).unwrap(), expected);

    let mut replaced = robot.clone();
    replaced.timing = replaced.timing.clone().delayed(0.25).unwrap();
    let resampled = replaced.sample_uncertified(rate_hz).unwrap();
    assert_eq!(resampled.len(), expected.len() + 250);
    assert_eq!(resampled, fresh(&replaced));
}

/// A controller rate above the checker's 1 kHz: the checks sample at it, so every row of the
/// motion's CSV is a checked sample (and the written states are the checked ones).
#[test]
fn a_finer_output_rate_is_the_rate_the_motion_is_checked_at() {
    use toppath::scenario::Scenario;
    use toppath::topp::controller_times;
    let file = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/box_conveyor.toml");
    let text = std::fs::read_to_string(file)
        .unwrap()
        .replace("rate_hz = 1000.0", "rate_hz = 2000.0");
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let scenario = Scenario::from_str(&text, &dir, "box_2khz.toml").unwrap();
    assert_eq!(
        scenario.collision_settings().free_space.check.rate_hz,
        2000.0
    );
    assert_eq!(scenario.free_space_settings().check.rate_hz, 2000.0);
    let result = scenario.solve(&mut |_| {}).unwrap();
    let robot = &result.robots[0];
    assert!(robot.is_certified(), "{}", robot.message);
    let rows = controller_times(robot.timing.duration(), 2000.0);
    let ticks = robot.check.ticks.as_ref().expect("kept");
    assert_eq!((ticks.rate_hz, ticks.states.len()), (2000.0, rows.len()));
    assert!(robot.check.samples >= rows.len());
    assert_eq!(robot.sample(2000.0).unwrap(), ticks.states);
}
