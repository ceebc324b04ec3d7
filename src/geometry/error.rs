//! Errors of the geometry layer: every message names the offending value and what to do.

use thiserror::Error;

/// Why a polyhedron, a motion or a body could not be built.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum GeometryError {
    /// A coordinate, radius, time or other number is NaN or infinite.
    #[error("{what} is {value}, not a finite number: pass finite values (m, rad, s)")]
    NonFinite {
        /// Which input (e.g. `point 3`, `radius`).
        what: String,
        /// The offending value.
        value: f64,
    },
    /// A size that must be strictly positive is not.
    #[error("{what} is {value}, but it must be > 0: pass a strictly positive size")]
    NonPositive {
        /// Which input (e.g. `half extent y`, `radius`).
        what: String,
        /// The offending value.
        value: f64,
    },
    /// The axis segment of a tube or cylinder has (almost) zero length.
    #[error(
        "the tube axis from p0 to p1 has length {length} m: give two distinct end points \
         (at least 1e-9 m apart)"
    )]
    ZeroLength {
        /// The segment length (m).
        length: f64,
    },
    /// A prism or polyhedron was asked with too few faces.
    #[error("{what}: {got} faces requested, at least {min} are needed for a closed solid")]
    TooFewFaces {
        /// Which constructor or input.
        what: String,
        /// Faces requested.
        got: usize,
        /// Minimal number of faces.
        min: usize,
    },
    /// Too few points for a convex hull with volume.
    #[error("convex hull of {got} points: at least 4 points not in one plane are needed")]
    TooFewPoints {
        /// Points given.
        got: usize,
    },
    /// The input spans no volume (points in a plane or on a line, two opposite half-spaces that
    /// only leave a plane, ...).
    #[error(
        "{what} spans no volume (thickness {thickness:e} m): the solid is flat; give points or \
         half-spaces that enclose a 3-D region"
    )]
    Flat {
        /// Which constructor.
        what: String,
        /// The measured thickness (m): smallest singular value of the centred points, or the
        /// smallest slack of the vertex centroid.
        thickness: f64,
    },
    /// The half-spaces have no common point.
    #[error("the {faces} half-spaces have no common point: the polyhedron is empty; check the signs of the offsets")]
    Empty {
        /// Number of half-spaces given.
        faces: usize,
    },
    /// The half-spaces do not bound a finite region.
    #[error(
        "the {faces} half-spaces do not enclose a bounded region (a vertex lies {extent:e} m \
         from the origin): add half-spaces whose normals surround the origin in every direction"
    )]
    Unbounded {
        /// Number of half-spaces given.
        faces: usize,
        /// Largest coordinate found on the artificial bounding box (m).
        extent: f64,
    },
    /// A half-space normal is the zero vector.
    #[error("normal {index} is (0, 0, 0): every half-space needs a non-zero normal")]
    ZeroNormal {
        /// Index of the half-space.
        index: usize,
    },
    /// Two inputs that must have equal lengths do not.
    #[error("{what}: {left} against {right}; pass one entry per item in both")]
    LengthMismatch {
        /// Which inputs (e.g. `normals against offsets`).
        what: String,
        /// Length of the first.
        left: usize,
        /// Length of the second.
        right: usize,
    },
    /// parry's convex hull or shape construction failed on the (already validated) points.
    #[error("convex hull construction failed ({reason}): the points are probably nearly degenerate; perturb or thin them out")]
    HullFailed {
        /// parry's reason.
        reason: String,
    },
    /// A subdivision level above the supported maximum.
    #[error("sphere subdivision level {got} is above the maximum {max}: use 0 (12 faces), 1 (42) or 2 (162)")]
    TooManySubdivisions {
        /// Level asked.
        got: u8,
        /// Largest supported level.
        max: u8,
    },
    /// Waypoint times not strictly increasing.
    #[error(
        "waypoint time {index} is {value} s, not after time {} ({previous} s): times must be \
         strictly increasing", index - 1
    )]
    TimesNotIncreasing {
        /// Index of the offending time.
        index: usize,
        /// The time before it (s).
        previous: f64,
        /// The offending time (s).
        value: f64,
    },
    /// A motion through waypoints needs at least one waypoint.
    #[error("a waypoint motion needs at least 1 waypoint, got 0: give times and poses")]
    NoWaypoints,
    /// A pose whose rotation is not a rotation matrix.
    #[error(
        "{what}: the rotation is not orthonormal with determinant +1 (|RᵀR − I| = {error:e}, \
         det = {det}): pass a proper rotation matrix"
    )]
    NotARotation {
        /// Which pose.
        what: String,
        /// Frobenius norm of `RᵀR − I`.
        error: f64,
        /// Determinant of the matrix.
        det: f64,
    },
    /// A body or obstacle made of no polyhedron.
    #[error("{what} `{name}` has no polyhedron: give at least one part")]
    NoParts {
        /// `robot body` or `obstacle`.
        what: &'static str,
        /// Its name.
        name: String,
    },
    /// A frame name that the robot model does not have.
    #[error("robot body `{body}`: the model has no frame named `{frame}`; use one of the model's link or frame names")]
    UnknownFrame {
        /// The body's name.
        body: String,
        /// The unknown frame name.
        frame: String,
    },
}
