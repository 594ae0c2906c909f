//! numpy at the edge: (4, 4) homogeneous matrices to and from poses, and
//! flat buffers to arrays.

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion};
use numpy::ndarray::{Array2, ArrayView2};
use numpy::{IntoPyArray, PyArray2};
use pyo3::prelude::*;

use crate::errors::Error;

/// How far from orthonormal (max entry of `RᵀR − I`) a rotation block may be.
const ORTHONORMAL_TOLERANCE: f64 = 1e-6;

/// A pose as a row-major (4, 4) homogeneous matrix.
pub fn pose_to_array<'py>(py: Python<'py>, pose: &Isometry3<f64>) -> Bound<'py, PyArray2<f64>> {
    let m = pose.to_homogeneous();
    Array2::from_shape_fn((4, 4), |(r, c)| m[(r, c)]).into_pyarray(py)
}

/// A pose from a (4, 4) homogeneous matrix; `what` names it in errors.
///
/// Errors: wrong shape, a non-finite entry, a last row other than
/// `[0, 0, 0, 1]`, a rotation block that is not a proper rotation.
pub fn pose_from_view(
    m: ArrayView2<'_, f64>,
    what: &dyn Fn() -> String,
) -> Result<Isometry3<f64>, Error> {
    if m.shape() != [4, 4] {
        return Err(Error::Kinematics(format!(
            "{} has shape {:?}, expected (4, 4)",
            what(),
            m.shape()
        )));
    }
    if m.iter().any(|v| !v.is_finite()) {
        return Err(Error::Kinematics(format!(
            "{} is not finite (NaN or infinite)",
            what()
        )));
    }
    let last = [m[(3, 0)], m[(3, 1)], m[(3, 2)], m[(3, 3)]];
    if last != [0.0, 0.0, 0.0, 1.0] {
        return Err(Error::Kinematics(format!(
            "{}: last row is {last:?}, expected [0, 0, 0, 1]",
            what()
        )));
    }
    let r = Matrix3::from_fn(|i, j| m[(i, j)]);
    let off = (r.transpose() * r - Matrix3::identity()).abs().max();
    if off > ORTHONORMAL_TOLERANCE || r.determinant() <= 0.0 {
        return Err(Error::Kinematics(format!(
            "{}: the rotation block is not a rotation (|RᵀR − I| = {off:.1e}, det = {:.3})",
            what(),
            r.determinant()
        )));
    }
    let rotation = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r));
    Ok(Isometry3::from_parts(
        Translation3::new(m[(0, 3)], m[(1, 3)], m[(2, 3)]),
        rotation,
    ))
}

/// A flat row-major buffer as a (rows, cols) array.
pub fn matrix_to_array<'py>(
    py: Python<'py>,
    rows: usize,
    cols: usize,
    data: Vec<f64>,
) -> Result<Bound<'py, PyArray2<f64>>, Error> {
    Array2::from_shape_vec((rows, cols), data)
        .map(|a| a.into_pyarray(py))
        .map_err(|e| Error::Value(format!("internal shape error: {e}")))
}
