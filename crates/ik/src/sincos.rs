//! A fast `sin_cos` for joint angles.
//!
//! Forward kinematics spends about half of its time in `sin_cos`; the libm
//! version is accurate for every input but slow, and the baseline x86-64
//! target has no hardware rounding or FMA. Joint angles are small, so this
//! version reduces the argument by π/2 with a two-part Cody–Waite constant
//! and evaluates near-minimax polynomials on [-π/4, π/4] (absolute error
//! below 3e-15, far inside the 1e-9 that kinematics need). Arguments beyond
//! [`FAST_RANGE`] fall back to the standard library.

use crate::cpu::madd;

/// Largest |x| handled by the polynomial path (k·π/2 with k < 2^20 stays
/// exact in the two-part reduction).
const FAST_RANGE: f64 = 1.0e5;

/// 2/π.
const FRAC_2_PI: f64 = std::f64::consts::FRAC_2_PI;
/// The first 33 bits of π/2, so that k·PIO2_HI is exact for k < 2^20.
const PIO2_HI: f64 = 1.570_796_326_734_125_6;
/// π/2 − PIO2_HI.
const PIO2_LO: f64 = 6.077_100_506_506_192e-11;
// Near-minimax coefficients on [-π/4, π/4] (fitted by weighted least
// squares with Lawson iterations): sin r ≈ r + r³·S(r²) with absolute
// error < 2.5e-15, cos r ≈ 1 + r²·C(r²) with absolute error < 6e-16.
const S1: f64 = -0.166_666_666_666_060_84;
const S2: f64 = 0.008_333_333_321_925_884;
const S3: f64 = -0.000_198_412_623_668_450_35;
const S4: f64 = 2.755_509_906_151_104_6e-6;
const S5: f64 = -2.474_546_935_663_992_2e-8;
const C1: f64 = -0.499_999_999_999_998_5;
const C2: f64 = 0.041_666_666_666_521_78;
const C3: f64 = -0.001_388_888_886_889_481_6;
const C4: f64 = 2.480_157_710_226_600_8e-5;
const C5: f64 = -2.755_490_843_758_95e-7;
const C6: f64 = 2.060_812_645_727_566_3e-9;

/// 1.5·2^52: adding and subtracting it rounds to the nearest integer.
const ROUND_MAGIC: f64 = 6_755_399_441_055_744.0;

/// `(sin x, cos x)` to within 4e-15 for |x| ≤ 1e5, the standard library's
/// beyond.
#[inline(always)]
pub(crate) fn sin_cos<const F: bool>(x: f64) -> (f64, f64) {
    if x.is_nan() || x.abs() > FAST_RANGE {
        return x.sin_cos();
    }
    kernel::<F>(x)
}

/// Width of [`sin_cos_lanes`]: one AVX2 vector of `f64`.
pub(crate) const LANES: usize = 4;

/// [`sin_cos`] of [`LANES`] arguments at once: `(sines, cosines)`.
///
/// The kernel has no branches, so the lanes compile to vector
/// instructions (four per AVX2 operation, two with SSE2); a chain's joints
/// need their sines all at the start, not one by one on the critical path.
#[inline(always)]
pub(crate) fn sin_cos_lanes<const F: bool>(x: &[f64; LANES]) -> ([f64; LANES], [f64; LANES]) {
    let mut fast = true;
    for v in x {
        fast &= v.abs() <= FAST_RANGE;
    }
    if fast {
        kernel_lanes::<F>(x)
    } else {
        let mut s = [0.0; LANES];
        let mut c = [0.0; LANES];
        for i in 0..LANES {
            (s[i], c[i]) = sin_cos::<F>(x[i]);
        }
        (s, c)
    }
}

/// `[f(0), …, f(LANES − 1)]`.
#[inline(always)]
fn lanes(f: impl Fn(usize) -> f64) -> [f64; LANES] {
    let mut out = [0.0; LANES];
    for (i, o) in out.iter_mut().enumerate() {
        *o = f(i);
    }
    out
}

/// [`kernel`] on [`LANES`] arguments, written stage by stage (each stage
/// one short loop over the lanes) so that it compiles to vector
/// instructions; the per-lane form does not.
#[inline(always)]
fn kernel_lanes<const F: bool>(x: &[f64; LANES]) -> ([f64; LANES], [f64; LANES]) {
    let m = |a, b, c| madd::<F>(a, b, c);
    let shifted = lanes(|i| m(x[i], FRAC_2_PI, ROUND_MAGIC));
    let k = lanes(|i| shifted[i] - ROUND_MAGIC);
    let r = lanes(|i| m(-k[i], PIO2_LO, x[i] - k[i] * PIO2_HI));
    let r2 = lanes(|i| r[i] * r[i]);
    let s = lanes(|i| {
        let z = r2[i];
        m(r[i] * z, m(z, m(z, m(z, m(z, S5, S4), S3), S2), S1), r[i])
    });
    let c = lanes(|i| {
        let z = r2[i];
        m(z, m(z, m(z, m(z, m(z, m(z, C6, C5), C4), C3), C2), C1), 1.0)
    });
    let mut sin = [0.0; LANES];
    let mut cos = [0.0; LANES];
    for i in 0..LANES {
        (sin[i], cos[i]) = quadrant(shifted[i], s[i], c[i]);
    }
    (sin, cos)
}

/// The sine and cosine of `x` from those of its reduced argument, `k` held
/// in the low bits of `shifted`: without branches (a random quadrant would
/// defeat the branch predictor), swap sin and cos for odd k, negate sin for
/// k ≡ 2, 3 and cos for k ≡ 1, 2 (mod 4).
#[inline(always)]
fn quadrant(shifted: f64, s: f64, c: f64) -> (f64, f64) {
    let k = shifted.to_bits();
    let swap = (k & 1).wrapping_neg();
    let (sb, cb) = (s.to_bits(), c.to_bits());
    let sin = (sb & !swap) | (cb & swap);
    let cos = (cb & !swap) | (sb & swap);
    (
        f64::from_bits(sin ^ ((k & 2) << 62)),
        f64::from_bits(cos ^ ((k.wrapping_add(1) & 2) << 62)),
    )
}

/// The branch-free part of [`sin_cos`], valid for |x| ≤ [`FAST_RANGE`].
#[inline(always)]
fn kernel<const F: bool>(x: f64) -> (f64, f64) {
    let m = |a, b, c| madd::<F>(a, b, c);
    // The low bits of `shifted` hold k = round(x·2/π) (two's complement).
    let shifted = m(x, FRAC_2_PI, ROUND_MAGIC);
    let k = shifted - ROUND_MAGIC;
    // k·PIO2_HI is exact, so fusing the first subtraction changes nothing.
    let r = m(-k, PIO2_LO, x - k * PIO2_HI);
    let r2 = r * r;
    let s = m(r * r2, m(r2, m(r2, m(r2, m(r2, S5, S4), S3), S2), S1), r);
    let c = m(
        r2,
        m(r2, m(r2, m(r2, m(r2, m(r2, C6, C5), C4), C3), C2), C1),
        1.0,
    );
    quadrant(shifted, s, c)
}

#[cfg(test)]
mod tests {
    use super::sin_cos as sc;
    fn sin_cos(x: f64) -> (f64, f64) {
        sc::<false>(x)
    }

    #[test]
    fn matches_std_on_a_dense_grid() {
        let mut worst: f64 = 0.0;
        let n = 200_000;
        for i in 0..=n {
            let x = -50.0 + 100.0 * (i as f64) / (n as f64);
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            worst = worst.max((s - s0).abs()).max((c - c0).abs());
        }
        assert!(worst < 4e-15, "worst deviation {worst:e}");
    }

    #[test]
    fn lanes_match_the_scalar_version() {
        for xs in [[0.1, -2.0, 3.5, 40.0], [1e6, 0.3, f64::NAN, -1.0]] {
            let (s, c) = super::sin_cos_lanes::<false>(&xs);
            for i in 0..super::LANES {
                let (s0, c0) = sin_cos(xs[i]);
                assert!(s[i].to_bits() == s0.to_bits() || (s[i].is_nan() && s0.is_nan()));
                assert!(c[i].to_bits() == c0.to_bits() || (c[i].is_nan() && c0.is_nan()));
            }
        }
    }

    #[test]
    fn large_and_special_arguments() {
        for x in [1e5, -1e5 + 0.3, 12345.678, 1e7, -3e9, 0.0, -0.0] {
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            assert!((s - s0).abs() < 1e-10 && (c - c0).abs() < 1e-10, "{x}");
        }
        assert!(sin_cos(f64::NAN).0.is_nan());
        assert!(sin_cos(f64::INFINITY).1.is_nan());
    }
}
