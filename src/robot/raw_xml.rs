//! What urdf-rs hides: which links have an `<inertial>` (with `<mass>` and `<inertia>`) and
//! which joints have a `<limit>` and which of its attributes are written.
//!
//! urdf-rs fills a missing `<inertial>` with mass 0 and a missing `<limit>` with `0..0`
//! silently, so the loader reads the XML tree once more (with the parser urdf-rs uses) to tell
//! "zero" from "absent".

use std::collections::{HashMap, HashSet};
use xml::{Element, Xml};

use super::error::ModelError;

/// Presence information for one link.
#[derive(Debug, Default, Clone)]
pub(crate) struct RawLink {
    /// The link has an `<inertial>` child.
    pub inertial: bool,
    /// The `<inertial>` has `<mass>`.
    pub mass: bool,
    /// The `<inertial>` has `<inertia>`.
    pub inertia: bool,
}

/// Presence information for one joint.
#[derive(Debug, Default, Clone)]
pub(crate) struct RawJoint {
    /// The joint has a `<limit>` child.
    pub limit: bool,
    /// The attributes written on `<limit>`.
    pub limit_attributes: HashSet<String>,
}

/// Presence information of a whole document (top-level links and joints of `<robot>`).
#[derive(Debug, Default)]
pub(crate) struct RawDocument {
    pub links: HashMap<String, RawLink>,
    pub joints: HashMap<String, RawJoint>,
    pub link_names: Vec<String>,
    pub joint_names: Vec<String>,
}

fn children<'a>(e: &'a Element, name: &'a str) -> impl Iterator<Item = &'a Element> + 'a {
    e.children.iter().filter_map(move |c| match c {
        Xml::ElementNode(el) if el.name == name => Some(el),
        _ => None,
    })
}

/// Reads the presence information; `Err` carries the XML parser's message.
pub(crate) fn inspect(text: &str) -> Result<RawDocument, String> {
    let root: Element = text.parse().map_err(|e| format!("{e:?}"))?;
    if root.name != "robot" {
        return Err(format!(
            "the root element is <{}>, expected <robot>",
            root.name
        ));
    }
    let mut doc = RawDocument::default();
    for link in children(&root, "link") {
        let Some(name) = link.get_attribute("name", None) else {
            continue;
        };
        let mut raw = RawLink::default();
        if let Some(inertial) = children(link, "inertial").next() {
            raw.inertial = true;
            raw.mass = children(inertial, "mass").next().is_some();
            raw.inertia = children(inertial, "inertia").next().is_some();
        }
        doc.link_names.push(name.to_string());
        doc.links.insert(name.to_string(), raw);
    }
    for joint in children(&root, "joint") {
        let Some(name) = joint.get_attribute("name", None) else {
            continue;
        };
        let mut raw = RawJoint::default();
        if let Some(limit) = children(joint, "limit").next() {
            raw.limit = true;
            raw.limit_attributes = limit.attributes.keys().map(|(k, _)| k.clone()).collect();
        }
        doc.joint_names.push(name.to_string());
        doc.joints.insert(name.to_string(), raw);
    }
    Ok(doc)
}

/// Checks that the raw document has the elements and attributes urdf-rs would default silently
/// or reject with a generic message: every `<inertial>` has `<mass>` and `<inertia>`, every
/// `<limit>` a `velocity`.
pub(crate) fn check_present(file: &str, raw: &RawDocument) -> Result<(), ModelError> {
    for name in &raw.link_names {
        let l = &raw.links[name];
        if l.inertial && !(l.mass && l.inertia) {
            let what = if l.mass { "<inertia>" } else { "<mass>" };
            return Err(ModelError::NonPhysicalInertia {
                file: file.into(),
                link: name.clone(),
                reason: format!("its <inertial> has no {what} element"),
            });
        }
    }
    for name in &raw.joint_names {
        let j = &raw.joints[name];
        if j.limit && !j.limit_attributes.contains("velocity") {
            return Err(ModelError::MissingLimit {
                file: file.into(),
                joint: name.clone(),
                what: "velocity attribute on <limit>".into(),
            });
        }
    }
    Ok(())
}
