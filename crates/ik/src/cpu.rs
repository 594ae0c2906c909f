//! Runs the hot loops in a build for AVX2 and FMA when the CPU has them.
//!
//! The workspace compiles for the x86-64 baseline (SSE2: no fused
//! multiply-add, two doubles per vector). The kinematics are short chains
//! of multiply-adds, so each hot entry point exists twice: the portable
//! body, and the same body inlined into a function compiled with
//! `#[target_feature(enable = "avx2,fma")]`, chosen at run time. Both give
//! the same answers up to rounding (fused multiply-adds round once).

/// `a·b + c`, fused into one rounding when `FMA` (the body is then compiled
/// for a CPU that has the instruction; otherwise `mul_add` would be a slow
/// library call).
#[inline(always)]
pub(crate) fn madd<const FMA: bool>(a: f64, b: f64, c: f64) -> f64 {
    if FMA { a.mul_add(b, c) } else { a * b + c }
}

/// Whether the CPU has AVX2 and FMA (detected once; std caches the answer).
#[inline(always)]
pub(crate) fn has_avx2_fma() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// Defines `$name` calling the `#[inline(always)]` generic body `$body::<FMA>`
/// with `FMA = true` inside an AVX2+FMA function when the CPU has them, and
/// with `FMA = false` otherwise.
macro_rules! dispatch {
    (
        $(#[$meta:meta])*
        $vis:vis fn $name:ident($($arg:ident: $ty:ty),* $(,)?) -> $ret:ty => $body:ident
    ) => {
        $(#[$meta])*
        #[inline]
        $vis fn $name($($arg: $ty),*) -> $ret {
            #[cfg(target_arch = "x86_64")]
            {
                #[target_feature(enable = "avx2,fma")]
                fn fast($($arg: $ty),*) -> $ret {
                    $body::<true>($($arg),*)
                }
                if $crate::cpu::has_avx2_fma() {
                    // SAFETY: `fast` only needs AVX2 and FMA, which the CPU
                    // was just found to support.
                    return unsafe { fast($($arg),*) };
                }
            }
            $body::<false>($($arg),*)
        }
    };
}
pub(crate) use dispatch;

#[cfg(test)]
mod tests {
    use crate::chain::tip_frame_body;
    use crate::jacobian::fk_jacobian_body;
    use crate::rng::SplitMix64;
    use crate::{JointKind, JointLimits, JointSpec, KinematicTree, LinkSpec, Pose, Rotation};
    use nalgebra::{Translation3, Unit, Vector3};

    /// The fused body (run here through the library `fma`, which rounds
    /// like the instruction) agrees with the portable one to rounding.
    #[test]
    fn fused_and_portable_bodies_agree() {
        let lim = Some(JointLimits {
            lower: -2.5,
            upper: 2.5,
        });
        let axes = [
            Vector3::z(),
            Vector3::y(),
            Vector3::x(),
            Vector3::new(0.2, -0.3, 0.9),
        ];
        let mut links = vec![LinkSpec::root("l0")];
        for (i, axis) in axes.iter().enumerate() {
            let origin = Pose::from_parts(
                Translation3::new(0.1 * i as f64, -0.2, 0.05),
                Rotation::from_euler_angles(0.1, -0.2 * i as f64, 0.3),
            );
            let kind = if i == 2 {
                JointKind::Prismatic
            } else {
                JointKind::Revolute
            };
            links.push(LinkSpec::child(
                format!("l{}", i + 1),
                format!("l{i}"),
                JointSpec::movable(
                    format!("j{i}"),
                    kind,
                    origin,
                    Unit::new_normalize(*axis),
                    lim,
                ),
            ));
        }
        let chain = KinematicTree::new(links)
            .unwrap()
            .chain("l0", "l4")
            .unwrap();
        let mut rng = SplitMix64::new(1);
        let (mut a, mut b) = (vec![[0.0; 6]; 4], vec![[0.0; 6]; 4]);
        for _ in 0..100 {
            let q: Vec<f64> = (0..4).map(|_| rng.uniform(-2.5, 2.5)).collect();
            let (fa, fb) = (
                tip_frame_body::<false>(&chain, &q),
                tip_frame_body::<true>(&chain, &q),
            );
            let ja = fk_jacobian_body::<false>(&chain, &q, &mut a);
            let jb = fk_jacobian_body::<true>(&chain, &q, &mut b);
            assert_eq!(fa, ja);
            assert_eq!(fb, jb);
            let d = (fa.to_pose().to_homogeneous() - fb.to_pose().to_homogeneous())
                .abs()
                .max();
            assert!(d < 1e-14, "{d:e}");
            for (ca, cb) in a.iter().zip(&b) {
                for (x, y) in ca.iter().zip(cb) {
                    assert!((x - y).abs() < 1e-14);
                }
            }
        }
    }
}
