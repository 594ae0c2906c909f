//! Temporary timing probe (not committed).
#[cfg(test)]
mod tests {
    use std::hint::black_box;
    use std::time::Instant;
    use crate::*;
    use crate::frame::Frame;
    include!("../tests/pr2_fixture_inner.rs");

    fn time<F: FnMut(usize)>(name: &str, n: usize, mut f: F) {
        let mut best = f64::INFINITY;
        for _ in 0..20 {
            let t = Instant::now();
            for i in 0..n { f(i); }
            best = best.min(t.elapsed().as_secs_f64() * 1e9 / n as f64);
        }
        println!("{name:30} {best:8.1} ns");
    }

    #[test]
    #[ignore]
    fn grid() {
        let chain = right_arm();
        let targets = bench::random_targets(&chain, 1000, 2024);
        for (mi, st, sf, d, lp) in [(40usize, 8usize, 0.5f64, 5e-3f64, 0usize), (40, 8, 0.5, 5e-3, 1), (40, 8, 0.5, 5e-3, 2), (40, 5, 0.5, 5e-3, 2), (40, 1000, 0.5, 5e-3, 2), (40, 4, 0.9, 5e-3, 2), (60, 8, 0.5, 5e-3, 2),(40, 8, 0.5, 1e-2, 2), (40, 8, 0.5, 2e-3, 2)] {
            let config = IkConfig { max_iterations: mi, stall_iterations: st, stall_factor: sf, damping: d, limit_passes: lp, max_restarts: 100000, ..IkConfig::default() };
            let mut its: Vec<usize> = targets.iter().map(|t| match solve(&chain, &t.pose, &PARK, &config) { Ok(s) => s.iterations, Err(_) => 1_000_000 }).collect();
            its.sort();
            let mean = its.iter().sum::<usize>() as f64 / 1000.0;
            println!("mi {mi} st {st} sf {sf} d {d} lp {lp}: iterations med {} mean {mean:.1} p90 {} p99 {} max {}", its[500], its[900], its[990], its[999]);
        }
    }

    #[test]
    #[ignore]
    fn probe() {
        let chain = right_arm();
        let targets = bench::random_targets(&chain, 1000, 1);
        let qs: Vec<Vec<f64>> = targets.iter().map(|t| t.q.clone()).collect();
        let n = 20000;
        time("sin_cos x7", n, |i| { let q = &qs[i % 1000]; for &x in q { black_box(crate::sincos::sin_cos(black_box(x))); } });
        time("std sin_cos x7", n, |i| { let q = &qs[i % 1000]; for &x in q { black_box(black_box(x).sin_cos()); } });
        time("tip_frame", n, |i| { black_box(chain.tip_frame(black_box(&qs[i % 1000]))); });
        let f = chain.tip_frame(&qs[0]);
        time("to_pose", n, |_| { black_box(black_box(f).to_pose()); });
        time("fk", n, |i| { black_box(chain.fk(black_box(&qs[i % 1000]))); });
        let mut cols = vec![[0.0; 6]; 7];
        time("fk_jacobian", n, |i| { black_box(chain.fk_jacobian(black_box(&qs[i % 1000]), &mut cols)); });
        let tf = Frame::from_pose(&targets[3].pose);
        time("residual", n, |i| { black_box(crate::residual::residual(&tf, black_box(&Frame::from_pose(&targets[i%1000].pose)))); });
        let e = [0.1, 0.2, 0.3, 0.01, 0.02, 0.03];
        let mut dq = vec![0.0; 7];
        time("dls_step", n, |_| { black_box(crate::linalg::dls_step(black_box(&cols), &e, 2.5e-5, &mut dq)); });
    }
}
