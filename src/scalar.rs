//! The scalar type that kinematics, dynamics, obstacle motions and NLP blocks are generic over.
//!
//! Everything that must be differentiated is written once over [`Scalar`]; it runs on `f64` for
//! plain evaluation and on num-dual numbers ([`num_dual::Dual64`], [`num_dual::HyperDual64`], ...)
//! when the NLP layer needs first or second derivatives.

use nalgebra::RealField;
use num_dual::DualNum;

/// A real scalar usable both as `f64` and as a forward-mode dual number over `f64`.
///
/// It is a nalgebra [`RealField`] (so vectors, rotations and isometries of it work) and a
/// num-dual [`DualNum`] with `f64` primitives; [`Scalar::value`] reads the value part.
pub trait Scalar: RealField + DualNum<Primitive = f64> + Copy {
    /// Lifts a constant `f64` into the scalar type (zero derivative parts).
    fn cst(value: f64) -> Self {
        Self::from(value)
    }

    /// The value part (`f64`) of the scalar, dropping every derivative part.
    fn value(&self) -> f64 {
        num_dual::DualStruct::re(self)
    }
}

impl<T: RealField + DualNum<Primitive = f64> + Copy> Scalar for T {}
