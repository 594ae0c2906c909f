//! The damped-least-squares step on fixed-size arrays:
//! `dq = Jᵀ (J Jᵀ + λ² I)⁻¹ e`.
//!
//! `J Jᵀ + λ² I` is 6×6, symmetric positive definite. A Cholesky
//! factorisation of it is a chain of six dependent square roots and
//! divisions, which dominates the step; instead the system is solved by
//! 3×3 blocks (linear rows, angular rows) with a Schur complement, so the
//! critical path holds two 3×3 inversions by adjugate and little else.

use crate::cpu::madd;
use crate::math::Real;

/// A symmetric 3×3 matrix `[xx, yy, zz, xy, xz, yz]`.
type Sym3 = [Real; 6];
/// A general 3×3 matrix, row by row.
type Mat3 = [[Real; 3]; 3];

/// The inverse of a symmetric 3×3 matrix by its adjugate, or `None` if it
/// is not numerically invertible.
#[inline(always)]
fn inverse_sym3(m: &Sym3) -> Option<Sym3> {
    let [a, d, f, b, c, e] = *m; // [[a b c] [b d e] [c e f]]
    let (ca, cb, cc) = (d * f - e * e, c * e - b * f, b * e - c * d);
    let det = a * ca + b * cb + c * cc;
    if det.is_nan() || det.abs() <= Real::MIN_POSITIVE {
        return None;
    }
    let inv = 1.0 / det;
    Some([
        ca * inv,
        (a * f - c * c) * inv,
        (a * d - b * b) * inv,
        cb * inv,
        cc * inv,
        (b * c - a * e) * inv,
    ])
}

/// `S · v` for a symmetric `S`.
#[inline(always)]
fn sym3_mul(s: &Sym3, v: &[Real; 3]) -> [Real; 3] {
    [
        s[0] * v[0] + s[3] * v[1] + s[4] * v[2],
        s[3] * v[0] + s[1] * v[1] + s[5] * v[2],
        s[4] * v[0] + s[5] * v[1] + s[2] * v[2],
    ]
}

/// Writes the damped-least-squares step for residual `e` into `dq` (one
/// entry per Jacobian column) and returns `false` if `J Jᵀ + λ² I` is not
/// numerically invertible (only possible with `λ = 0`).
#[inline(always)]
pub(crate) fn dls_step<const F: bool>(
    cols: &[[Real; 6]],
    e: &[Real; 6],
    lambda2: Real,
    dq: &mut [Real],
) -> bool {
    // J Jᵀ + λ² I = [[P, Q], [Qᵀ, R]]: P linear, R angular, Q mixed.
    let mut p: Sym3 = [lambda2, lambda2, lambda2, 0.0, 0.0, 0.0];
    let mut r: Sym3 = [lambda2, lambda2, lambda2, 0.0, 0.0, 0.0];
    let mut q: Mat3 = [[0.0; 3]; 3];
    let fm = |a, b, c| madd::<F>(a, b, c);
    for c in cols {
        p = [
            fm(c[0], c[0], p[0]),
            fm(c[1], c[1], p[1]),
            fm(c[2], c[2], p[2]),
            fm(c[0], c[1], p[3]),
            fm(c[0], c[2], p[4]),
            fm(c[1], c[2], p[5]),
        ];
        r = [
            fm(c[3], c[3], r[0]),
            fm(c[4], c[4], r[1]),
            fm(c[5], c[5], r[2]),
            fm(c[3], c[4], r[3]),
            fm(c[3], c[5], r[4]),
            fm(c[4], c[5], r[5]),
        ];
        for (i, row) in q.iter_mut().enumerate() {
            *row = [
                fm(c[i], c[3], row[0]),
                fm(c[i], c[4], row[1]),
                fm(c[i], c[5], row[2]),
            ];
        }
    }
    let Some(ri) = inverse_sym3(&r) else {
        return false;
    };
    // M = Q R⁻¹; S = P − M Qᵀ (the Schur complement of R).
    let m: Mat3 = [
        sym3_mul(&ri, &q[0]),
        sym3_mul(&ri, &q[1]),
        sym3_mul(&ri, &q[2]),
    ];
    let dot = |a: &[Real; 3], b: &[Real; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let s: Sym3 = [
        p[0] - dot(&m[0], &q[0]),
        p[1] - dot(&m[1], &q[1]),
        p[2] - dot(&m[2], &q[2]),
        p[3] - dot(&m[0], &q[1]),
        p[4] - dot(&m[0], &q[2]),
        p[5] - dot(&m[1], &q[2]),
    ];
    let Some(si) = inverse_sym3(&s) else {
        return false;
    };
    // y₁ = S⁻¹ (e₁ − M e₂), y₂ = R⁻¹ (e₂ − Qᵀ y₁).
    let e1 = [e[0], e[1], e[2]];
    let e2 = [e[3], e[4], e[5]];
    let y1 = sym3_mul(
        &si,
        &[
            e1[0] - dot(&m[0], &e2),
            e1[1] - dot(&m[1], &e2),
            e1[2] - dot(&m[2], &e2),
        ],
    );
    let qt_y1 = [
        q[0][0] * y1[0] + q[1][0] * y1[1] + q[2][0] * y1[2],
        q[0][1] * y1[0] + q[1][1] * y1[1] + q[2][1] * y1[2],
        q[0][2] * y1[0] + q[1][2] * y1[1] + q[2][2] * y1[2],
    ];
    let y2 = sym3_mul(&ri, &[e2[0] - qt_y1[0], e2[1] - qt_y1[1], e2[2] - qt_y1[2]]);
    let y = [y1[0], y1[1], y1[2], y2[0], y2[1], y2[2]];
    for (d, c) in dq.iter_mut().zip(cols) {
        let lin = fm(c[0], y[0], fm(c[1], y[1], c[2] * y[2]));
        let ang = fm(c[3], y[3], fm(c[4], y[4], c[5] * y[5]));
        *d = lin + ang;
    }
    y.iter().all(|x| x.is_finite())
}

#[cfg(test)]
mod tests {
    use super::dls_step;
    use nalgebra::{DMatrix, DVector};

    fn check(cols: &[[f64; 6]], lambda2: f64, tol: f64) {
        let e = [0.1, -0.2, 0.05, 0.3, -0.1, 0.2];
        let mut dq = vec![0.0; cols.len()];
        assert!(dls_step::<false>(cols, &e, lambda2, &mut dq));
        let j = DMatrix::from_fn(6, cols.len(), |i, k| cols[k][i]);
        let a = &j * j.transpose() + DMatrix::identity(6, 6) * lambda2;
        let y = a.cholesky().unwrap().solve(&DVector::from_row_slice(&e));
        let expected = j.transpose() * y;
        for (a, b) in dq.iter().zip(expected.iter()) {
            assert!((a - b).abs() < tol * (1.0 + b.abs()), "{a} vs {b}");
        }
    }

    #[test]
    fn matches_the_normal_equations() {
        let cols: Vec<[f64; 6]> = (0..7)
            .map(|j| std::array::from_fn(|i| ((i * 7 + j * 3) as f64 * 0.37).sin()))
            .collect();
        check(&cols, 1e-3, 1e-9);
        // Rank-deficient J (a fully stretched arm): only the damping regularises,
        // and both solutions lose digits in the damped directions.
        let mut flat = cols.clone();
        for c in &mut flat {
            c[2] = 0.0;
            c[5] = 0.0;
        }
        check(&flat, 2.5e-5, 1e-6);
        check(&cols[..3], 2.5e-5, 1e-6);
    }

    #[test]
    fn undamped_singular_systems_are_refused() {
        let cols = [[1.0, 0.0, 0.0, 0.0, 0.0, 0.0]];
        let mut dq = [0.0];
        assert!(!dls_step::<false>(&cols, &[0.0; 6], 0.0, &mut dq));
    }
}
