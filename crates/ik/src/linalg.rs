//! The damped-least-squares step on fixed-size arrays: `dq = Jᵀ (J Jᵀ + λ² I)⁻¹ e`
//! with a hand-written 6×6 Cholesky factorisation.

use crate::math::Real;

/// Writes the damped-least-squares step for residual `e` into `dq` (one
/// entry per Jacobian column) and returns `false` if `J Jᵀ + λ² I` is not
/// numerically positive definite (only possible with `λ = 0`).
#[inline]
#[allow(clippy::needless_range_loop)] // triangular index loops read like the maths
pub(crate) fn dls_step(cols: &[[Real; 6]], e: &[Real; 6], lambda2: Real, dq: &mut [Real]) -> bool {
    // Lower triangle of A = Σ c cᵀ + λ² I.
    let mut a = [[0.0; 6]; 6];
    for c in cols {
        for r in 0..6 {
            for k in 0..=r {
                a[r][k] += c[r] * c[k];
            }
        }
    }
    for (i, row) in a.iter_mut().enumerate() {
        row[i] += lambda2;
    }
    // A = L Lᵀ in place; `inv` holds 1 / L_jj.
    let mut inv = [0.0; 6];
    for j in 0..6 {
        let mut d = a[j][j];
        for k in 0..j {
            d -= a[j][k] * a[j][k];
        }
        if d.is_nan() || d <= 0.0 {
            return false;
        }
        let l = d.sqrt();
        a[j][j] = l;
        inv[j] = 1.0 / l;
        for i in (j + 1)..6 {
            let mut s = a[i][j];
            for k in 0..j {
                s -= a[i][k] * a[j][k];
            }
            a[i][j] = s * inv[j];
        }
    }
    // L z = e, then Lᵀ y = z.
    let mut y = [0.0; 6];
    for i in 0..6 {
        let mut s = e[i];
        for k in 0..i {
            s -= a[i][k] * y[k];
        }
        y[i] = s * inv[i];
    }
    for i in (0..6).rev() {
        let mut s = y[i];
        for k in (i + 1)..6 {
            s -= a[k][i] * y[k];
        }
        y[i] = s * inv[i];
    }
    for (d, c) in dq.iter_mut().zip(cols) {
        *d = c.iter().zip(&y).map(|(a, b)| a * b).sum();
    }
    true
}

#[cfg(test)]
mod tests {
    use super::dls_step;
    use nalgebra::{DMatrix, DVector};

    #[test]
    fn matches_the_normal_equations() {
        let cols: Vec<[f64; 6]> = (0..7)
            .map(|j| std::array::from_fn(|i| ((i * 7 + j * 3) as f64 * 0.37).sin()))
            .collect();
        let e = [0.1, -0.2, 0.05, 0.3, -0.1, 0.2];
        let lambda2 = 1e-3;
        let mut dq = vec![0.0; 7];
        assert!(dls_step(&cols, &e, lambda2, &mut dq));
        let j = DMatrix::from_fn(6, 7, |i, k| cols[k][i]);
        let a = &j * j.transpose() + DMatrix::identity(6, 6) * lambda2;
        let y = a.lu().solve(&DVector::from_row_slice(&e)).unwrap();
        let expected = j.transpose() * y;
        for (a, b) in dq.iter().zip(expected.iter()) {
            assert!((a - b).abs() < 1e-12);
        }
    }
}
