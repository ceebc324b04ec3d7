//! The link tree of a URDF document: unique names, the parent joint of every link (no loops,
//! one root), the base and tip links of the options and the chain of joints between them.

use std::collections::HashMap;

use super::error::{LinkRole, ModelError};

/// The links and joints of a document by name (each name used once).
pub(crate) struct Names<'r> {
    pub links: HashMap<&'r str, usize>,
    pub joints: HashMap<&'r str, usize>,
}

impl<'r> Names<'r> {
    /// The index of every link and joint of `robot`.
    ///
    /// # Errors
    /// [`ModelError::DuplicateName`].
    pub fn of(file: &str, robot: &'r urdf_rs::Robot) -> Result<Self, ModelError> {
        let duplicate = |kind: &'static str, name: &str| ModelError::DuplicateName {
            file: file.into(),
            kind,
            name: name.to_string(),
        };
        let mut links = HashMap::new();
        for (i, l) in robot.links.iter().enumerate() {
            if links.insert(l.name.as_str(), i).is_some() {
                return Err(duplicate("link", &l.name));
            }
        }
        let mut joints = HashMap::new();
        for (i, j) in robot.joints.iter().enumerate() {
            if joints.insert(j.name.as_str(), i).is_some() {
                return Err(duplicate("joint", &j.name));
            }
        }
        Ok(Self { links, joints })
    }
}

/// The tree structure: per link its parent joint and its root, per link its child joints.
pub(crate) struct Tree {
    pub parent_joint: Vec<Option<usize>>,
    pub root_of: Vec<usize>,
    pub child_joints: Vec<Vec<usize>>,
}

impl Tree {
    /// The parent joint and root of every link of `robot`.
    ///
    /// # Errors
    /// [`ModelError::UnknownLink`] (a joint's parent or child), [`ModelError::Loop`].
    pub fn of(file: &str, robot: &urdf_rs::Robot, names: &Names<'_>) -> Result<Self, ModelError> {
        let mut parent_joint: Vec<Option<usize>> = vec![None; robot.links.len()];
        for (ji, j) in robot.joints.iter().enumerate() {
            for (role, name) in [
                (LinkRole::ParentOf(j.name.clone()), &j.parent.link),
                (LinkRole::ChildOf(j.name.clone()), &j.child.link),
            ] {
                if !names.links.contains_key(name.as_str()) {
                    return Err(ModelError::UnknownLink {
                        file: file.into(),
                        link: name.clone(),
                        role,
                    });
                }
            }
            let c = names.links[j.child.link.as_str()];
            if let Some(other) = parent_joint[c] {
                return Err(ModelError::Loop {
                    file: file.into(),
                    link: j.child.link.clone(),
                    detail: format!(
                        "it is the child of both `{}` and `{}`",
                        robot.joints[other].name, j.name
                    ),
                });
            }
            parent_joint[c] = Some(ji);
        }
        let root_of = roots(file, robot, names, &parent_joint)?;
        let mut child_joints: Vec<Vec<usize>> = vec![Vec::new(); robot.links.len()];
        for (ji, j) in robot.joints.iter().enumerate() {
            child_joints[names.links[j.parent.link.as_str()]].push(ji);
        }
        Ok(Self {
            parent_joint,
            root_of,
            child_joints,
        })
    }

    /// The base and tip links named by the options (`base`, `tip`), in one tree with every
    /// other link.
    ///
    /// # Errors
    /// [`ModelError::UnknownLink`] (base or tip), [`ModelError::Disconnected`].
    pub fn base_and_tip(
        &self,
        file: &str,
        robot: &urdf_rs::Robot,
        names: &Names<'_>,
        (base, tip): (&str, &str),
    ) -> Result<(usize, usize), ModelError> {
        let find = |name: &str, role: LinkRole| {
            names
                .links
                .get(name)
                .copied()
                .ok_or_else(|| ModelError::UnknownLink {
                    file: file.into(),
                    link: name.to_string(),
                    role,
                })
        };
        let b = find(base, LinkRole::Base)?;
        let t = find(tip, LinkRole::Tip)?;
        let root = self.root_of[b];
        if let Some(other) = (0..robot.links.len()).find(|&l| self.root_of[l] != root) {
            return Err(ModelError::Disconnected {
                file: file.into(),
                link: robot.links[self.root_of[other]].name.clone(),
                root: robot.links[root].name.clone(),
            });
        }
        Ok((b, t))
    }

    /// The joints from link `base` down to link `tip`, in that order (`names` gives the
    /// links' names for the error).
    ///
    /// # Errors
    /// [`ModelError::TipNotBelowBase`].
    pub fn chain(
        &self,
        file: &str,
        robot: &urdf_rs::Robot,
        names: &Names<'_>,
        (base, tip): (usize, usize),
    ) -> Result<Vec<usize>, ModelError> {
        let mut chain: Vec<usize> = Vec::new();
        let mut l = tip;
        while l != base {
            let Some(j) = self.parent_joint[l] else {
                return Err(ModelError::TipNotBelowBase {
                    file: file.into(),
                    base: robot.links[base].name.clone(),
                    tip: robot.links[tip].name.clone(),
                });
            };
            chain.push(j);
            l = names.links[robot.joints[j].parent.link.as_str()];
        }
        chain.reverse();
        Ok(chain)
    }
}

/// The root of every link, following parent joints.
///
/// # Errors
/// [`ModelError::Loop`] when following parents never ends.
fn roots(
    file: &str,
    robot: &urdf_rs::Robot,
    names: &Names<'_>,
    parent_joint: &[Option<usize>],
) -> Result<Vec<usize>, ModelError> {
    let parent_link =
        |l: usize| parent_joint[l].map(|j| names.links[robot.joints[j].parent.link.as_str()]);
    let n_links = robot.links.len();
    let mut root_of = vec![usize::MAX; n_links];
    for start in 0..n_links {
        let mut l = start;
        let mut steps = 0;
        while let Some(p) = parent_link(l) {
            l = p;
            steps += 1;
            if steps > n_links {
                let j = parent_joint[start].map_or(String::new(), |j| robot.joints[j].name.clone());
                return Err(ModelError::Loop {
                    file: file.into(),
                    link: robot.links[start].name.clone(),
                    detail: format!(
                        "following parent joints from joint `{j}` never reaches a root"
                    ),
                });
            }
        }
        root_of[start] = l;
    }
    Ok(root_of)
}
