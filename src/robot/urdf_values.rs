//! The numbers of a URDF document and of its options: every one finite, and the limits of a
//! chain joint (from the description, overridden, validated).

use super::error::{ModelElement, ModelError};
use super::model::{JointKind, JointLimits};
use super::raw_xml::RawDocument;
use super::urdf::{LimitOverride, UrdfOptions};

fn check_finite(
    file: &str,
    element: &ModelElement,
    field: &str,
    values: &[f64],
) -> Result<(), ModelError> {
    match values.iter().find(|v| !v.is_finite()) {
        Some(&value) => Err(ModelError::NonFinite {
            file: file.into(),
            element: element.clone(),
            field: field.into(),
            value,
        }),
        None => Ok(()),
    }
}

/// Limits may be infinite (a continuous joint's position), not NaN.
fn check_not_nan(
    file: &str,
    element: &ModelElement,
    field: &str,
    value: f64,
) -> Result<(), ModelError> {
    if value.is_nan() {
        return Err(ModelError::NonFinite {
            file: file.into(),
            element: element.clone(),
            field: field.into(),
            value,
        });
    }
    Ok(())
}

/// Every inertial, origin and axis of `robot` is finite, no limit is NaN.
///
/// # Errors
/// [`ModelError::NonFinite`].
pub(crate) fn check_document(file: &str, robot: &urdf_rs::Robot) -> Result<(), ModelError> {
    for l in &robot.links {
        let el = ModelElement::Link(l.name.clone());
        let i = &l.inertial;
        check_finite(file, &el, "inertial origin xyz", &i.origin.xyz[..])?;
        check_finite(file, &el, "inertial origin rpy", &i.origin.rpy[..])?;
        check_finite(file, &el, "mass", &[i.mass.value])?;
        let t = &i.inertia;
        check_finite(
            file,
            &el,
            "inertia",
            &[t.ixx, t.ixy, t.ixz, t.iyy, t.iyz, t.izz],
        )?;
    }
    for j in &robot.joints {
        let el = ModelElement::Joint(j.name.clone());
        check_finite(file, &el, "origin xyz", &j.origin.xyz[..])?;
        check_finite(file, &el, "origin rpy", &j.origin.rpy[..])?;
        check_finite(file, &el, "axis", &j.axis.xyz[..])?;
        let lim = &j.limit;
        for (field, v) in [
            ("limit lower", lim.lower),
            ("limit upper", lim.upper),
            ("limit velocity", lim.velocity),
            ("limit effort", lim.effort),
        ] {
            check_not_nan(file, &el, field, v)?;
        }
    }
    Ok(())
}

/// The gravity, the base pose and the locked values of `options` are finite.
///
/// # Errors
/// [`ModelError::NonFinite`].
pub(crate) fn check_options(file: &str, options: &UrdfOptions) -> Result<(), ModelError> {
    let el = ModelElement::Options;
    check_finite(file, &el, "gravity", options.gravity.as_slice())?;
    check_finite(
        file,
        &el,
        "base pose rotation",
        options.base_pose.rotation.as_slice(),
    )?;
    check_finite(
        file,
        &el,
        "base pose translation",
        options.base_pose.translation.as_slice(),
    )?;
    for (name, v) in &options.locked {
        check_finite(
            file,
            &ModelElement::LockedJoint(name.clone()),
            "value",
            &[*v],
        )?;
    }
    Ok(())
}

/// The limits of a chain joint: from the description, overridden, validated.
pub(crate) fn chain_limits(
    file: &str,
    j: &urdf_rs::Joint,
    kind: JointKind,
    raw: &RawDocument,
    ov: Option<&LimitOverride>,
) -> Result<JointLimits, ModelError> {
    let ov = ov.copied().unwrap_or_default();
    let rj = raw.joints.get(&j.name);
    let has = |attr: &str| rj.is_some_and(|r| r.limit && r.limit_attributes.contains(attr));
    let missing = |what: &str| ModelError::MissingLimit {
        file: file.into(),
        joint: j.name.clone(),
        what: what.into(),
    };
    let pick = |attr: &str, written: f64, over: Option<f64>| -> Option<f64> {
        over.or(if has(attr) { Some(written) } else { None })
    };
    let (lower, upper) = match kind {
        JointKind::Continuous => (
            ov.lower.unwrap_or(f64::NEG_INFINITY),
            ov.upper.unwrap_or(f64::INFINITY),
        ),
        JointKind::Revolute | JointKind::Prismatic => {
            let lower = pick("lower", j.limit.lower, ov.lower);
            let upper = pick("upper", j.limit.upper, ov.upper);
            match (lower, upper) {
                (Some(l), Some(u)) => (l, u),
                _ if !rj.is_some_and(|r| r.limit) && ov == LimitOverride::default() => {
                    return Err(missing("<limit> element"))
                }
                (None, _) => return Err(missing("lower position limit")),
                (_, None) => return Err(missing("upper position limit")),
            }
        }
    };
    let velocity =
        pick("velocity", j.limit.velocity, ov.velocity).ok_or_else(|| missing("velocity limit"))?;
    let effort =
        pick("effort", j.limit.effort, ov.effort).ok_or_else(|| missing("effort limit"))?;
    let el = ModelElement::Joint(j.name.clone());
    for (field, v) in [
        ("lower limit", lower),
        ("upper limit", upper),
        ("velocity limit", velocity),
        ("effort limit", effort),
    ] {
        check_not_nan(file, &el, field, v)?;
    }
    let invalid = |reason: String| ModelError::InvalidLimit {
        file: file.into(),
        joint: j.name.clone(),
        reason,
    };
    if lower > upper {
        return Err(invalid(format!("lower {lower} is above upper {upper}")));
    }
    if velocity <= 0.0 {
        return Err(invalid(format!(
            "velocity limit {velocity} is not positive"
        )));
    }
    if effort <= 0.0 {
        return Err(invalid(format!("effort limit {effort} is not positive")));
    }
    Ok(JointLimits {
        lower,
        upper,
        velocity,
        effort,
    })
}
