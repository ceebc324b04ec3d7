//! Input checks shared by the polyhedron constructors; each error names the input.

use nalgebra::Vector3;

use crate::geometry::GeometryError;

pub(super) fn finite(what: &str, value: f64) -> Result<(), GeometryError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(GeometryError::NonFinite {
            what: what.into(),
            value,
        })
    }
}

pub(super) fn finite_vec(what: &str, v: &Vector3<f64>) -> Result<(), GeometryError> {
    for (axis, x) in ["x", "y", "z"].iter().zip(v.iter()) {
        finite(&format!("{what} ({axis})"), *x)?;
    }
    Ok(())
}

pub(super) fn positive(what: &str, value: f64) -> Result<(), GeometryError> {
    finite(what, value)?;
    if value > 0.0 {
        Ok(())
    } else {
        Err(GeometryError::NonPositive {
            what: what.into(),
            value,
        })
    }
}

/// `max(1, max |x|)` over the given sizes.
pub(super) fn size_scale(values: impl Iterator<Item = f64>) -> f64 {
    values.map(f64::abs).fold(1.0, f64::max)
}
