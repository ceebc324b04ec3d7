//! Errors of loading and validating a robot description.

use std::fmt;

use thiserror::Error;

/// Where the name of a missing link came from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum LinkRole {
    /// The base link of the options ([`crate::robot::UrdfOptions::new`]).
    Base,
    /// The tip link of the options.
    Tip,
    /// The parent link of the joint named here.
    ParentOf(String),
    /// The child link of the joint named here.
    ChildOf(String),
}

impl fmt::Display for LinkRole {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LinkRole::Base => f.write_str("the base link"),
            LinkRole::Tip => f.write_str("the tip link"),
            LinkRole::ParentOf(joint) => write!(f, "the parent of joint `{joint}`"),
            LinkRole::ChildOf(joint) => write!(f, "the child of joint `{joint}`"),
        }
    }
}

/// Which option named a missing joint.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointRole {
    /// [`crate::robot::UrdfOptions::lock`].
    Locked,
    /// [`crate::robot::UrdfOptions::limit_override`].
    LimitOverride,
}

impl fmt::Display for JointRole {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            JointRole::Locked => "locked joints",
            JointRole::LimitOverride => "limit overrides",
        })
    }
}

/// The element of a description (or of the options) that holds a non-finite number.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ModelElement {
    /// The link named here.
    Link(String),
    /// The joint named here.
    Joint(String),
    /// The options' gravity or base pose.
    Options,
    /// The value at which the options lock the joint named here.
    LockedJoint(String),
}

impl fmt::Display for ModelElement {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ModelElement::Link(name) => write!(f, "link `{name}`"),
            ModelElement::Joint(name) => write!(f, "joint `{name}`"),
            ModelElement::Options => f.write_str("the options"),
            ModelElement::LockedJoint(name) => write!(f, "locked joint `{name}`"),
        }
    }
}

/// Why a robot description was rejected. Every variant names the file (or `<string>` for text
/// given directly) and the offending link, joint or value, and says what to do.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ModelError {
    /// The file could not be read.
    #[error("cannot read the robot description {file}: {reason}")]
    Read {
        /// File path.
        file: String,
        /// The operating system's reason.
        reason: String,
    },
    /// The text is not a URDF document urdf-rs can parse (XML syntax, missing required
    /// attribute such as a joint's `type` or a limit's `velocity`, a malformed number).
    #[error("{file}: not a valid URDF document: {reason}")]
    Parse {
        /// File path.
        file: String,
        /// The parser's reason.
        reason: String,
    },
    /// Two links or two joints have the same name.
    #[error("{file}: the {kind} name `{name}` is used twice; names must be unique")]
    DuplicateName {
        /// File path.
        file: String,
        /// `"link"` or `"joint"`.
        kind: &'static str,
        /// The repeated name.
        name: String,
    },
    /// A link named by a joint or by the options does not exist.
    #[error("{file}: link `{link}` ({role}) is not a link of the description; check the spelling")]
    UnknownLink {
        /// File path.
        file: String,
        /// The missing link name.
        link: String,
        /// Where the name came from ("the base link", "the parent of joint `j2`", ...).
        role: LinkRole,
    },
    /// A joint named by the options does not exist.
    #[error("{file}: joint `{joint}` named in the {role} does not exist in the description")]
    UnknownJoint {
        /// File path.
        file: String,
        /// The missing joint name.
        joint: String,
        /// Which option named it ("locked joints", "limit overrides").
        role: JointRole,
    },
    /// A link is the child of more than one joint, or the parent relation has a cycle.
    #[error("{file}: link `{link}` closes a kinematic loop ({detail}); URDF must be a tree")]
    Loop {
        /// File path.
        file: String,
        /// A link on the loop.
        link: String,
        /// Which joints form it.
        detail: String,
    },
    /// A link is not connected to the tree of the others (more than one root).
    #[error(
        "{file}: link `{link}` is not connected to the tree rooted at `{root}`; \
         add a joint that attaches it or remove it"
    )]
    Disconnected {
        /// File path.
        file: String,
        /// The disconnected link (root of its own tree).
        link: String,
        /// The root of the tree that holds the base link.
        root: String,
    },
    /// The tip link is not a descendant of the base link.
    #[error("{file}: tip link `{tip}` is not below base link `{base}`; swap or fix them")]
    TipNotBelowBase {
        /// File path.
        file: String,
        /// Base link.
        base: String,
        /// Tip link.
        tip: String,
    },
    /// The chain from base to tip has no movable joint left.
    #[error("{file}: the chain from `{base}` to `{tip}` has no movable (unlocked) joint")]
    NoMovingJoint {
        /// File path.
        file: String,
        /// Base link.
        base: String,
        /// Tip link.
        tip: String,
    },
    /// A joint type the chain cannot represent (floating, planar, spherical).
    #[error(
        "{file}: joint `{joint}` has type {kind}, which toppath does not support below the \
         base; use revolute, continuous, prismatic or fixed"
    )]
    UnsupportedJoint {
        /// File path.
        file: String,
        /// Joint name.
        joint: String,
        /// The URDF type.
        kind: String,
    },
    /// A movable joint has a zero or non-finite axis.
    #[error("{file}: joint `{joint}` has axis {axis:?}, which is not a usable direction")]
    BadAxis {
        /// File path.
        file: String,
        /// Joint name.
        joint: String,
        /// The axis as written.
        axis: [f64; 3],
    },
    /// A moving body has no `<inertial>` in any of its lumped links.
    #[error(
        "{file}: link `{link}` moves with joint `{joint}` but has no <inertial> (neither do the \
         links rigidly attached to it); add mass, origin and inertia"
    )]
    MissingInertial {
        /// File path.
        file: String,
        /// The link moved by the joint.
        link: String,
        /// The joint that moves it.
        joint: String,
    },
    /// An inertia is not physical (negative or zero mass on a moving body, inertia not positive
    /// definite, triangle inequality violated).
    #[error("{file}: link `{link}` has a non-physical inertia: {reason}")]
    NonPhysicalInertia {
        /// File path.
        file: String,
        /// The link (for a moving body: the link moved by the joint, lumped links included).
        link: String,
        /// What is wrong, with values.
        reason: String,
    },
    /// A limit the chain needs is not given (urdf-rs would silently use 0).
    #[error(
        "{file}: joint `{joint}` has no {what}; write it in the <limit> element or override it \
         with UrdfOptions::limit_override"
    )]
    MissingLimit {
        /// File path.
        file: String,
        /// Joint name.
        joint: String,
        /// What is missing (e.g. "`<limit>` element", "effort limit").
        what: String,
    },
    /// A limit is given but unusable (lower > upper, velocity or effort not positive).
    #[error("{file}: joint `{joint}` has an unusable limit: {reason}")]
    InvalidLimit {
        /// File path.
        file: String,
        /// Joint name.
        joint: String,
        /// What is wrong, with values.
        reason: String,
    },
    /// A number in the description or in the options is NaN or infinite.
    #[error("{file}: {element} has the non-finite value {value} in {field}")]
    NonFinite {
        /// File path.
        file: String,
        /// The element, e.g. "joint `j1`" or "link `l2`".
        element: ModelElement,
        /// The field, e.g. "origin xyz".
        field: String,
        /// The value.
        value: f64,
    },
}
