//! Temporary timing probe (not committed).
#[cfg(test)]
mod tests {
    use crate::frame::Frame;
    use crate::*;
    use std::hint::black_box;
    use std::time::Instant;
    include!("../tests/pr2_fixture_inner.rs");

    fn time<F: FnMut(usize)>(name: &str, n: usize, mut f: F) {
        let mut best = f64::INFINITY;
        for _ in 0..20 {
            let t = Instant::now();
            for i in 0..n {
                f(i);
            }
            best = best.min(t.elapsed().as_secs_f64() * 1e9 / n as f64);
        }
        println!("{name:30} {best:8.1} ns");
    }

    #[test]
    #[ignore]
    fn grid() {
        let chain = right_arm();
        for (pe, pr) in [(3usize, 0.5f64)] {
            for seed in [2024u64, 1, 7, 99] {
                let targets = bench::random_targets(&chain, 1000, seed);
                let config = IkConfig {
                    max_restarts: 100000,
                    perturb_every: pe,
                    perturbation: pr,
                    ..IkConfig::default()
                };
                let mut its: Vec<usize> = targets
                    .iter()
                    .map(|t| match solve(&chain, &t.pose, &PARK, &config) {
                        Ok(s) => s.iterations,
                        Err(_) => 1_000_000,
                    })
                    .collect();
                its.sort();
                let mean = its.iter().sum::<usize>() as f64 / 1000.0;
                print!("pe {pe} pr {pr} ");
                println!(
                    "seed {seed}: iterations med {} mean {mean:.1} p90 {} p99 {} max {}",
                    its[500], its[900], its[990], its[999]
                );
            }
        }
    }

    #[test]
    #[ignore]
    fn periter() {
        let chain = right_arm();
        let targets = bench::random_targets(&chain, 1000, 2024);
        for lp in [0usize, 2] {
            let config = IkConfig {
                limit_passes: lp,
                ..IkConfig::default()
            };
            let mut ws = IkWorkspace::new(7);
            for _ in 0..3 {
                let t = Instant::now();
                let mut its = 0;
                for tg in &targets {
                    its += match solve_with(&chain, &tg.pose, &PARK, &config, &mut ws) {
                        Ok(s) => s.iterations,
                        Err(_) => 0,
                    };
                }
                let el = t.elapsed().as_secs_f64() * 1e9;
                println!(
                    "lp {lp}: {:.1} ns per iteration, {:.0} iterations/solve",
                    el / its as f64,
                    its as f64 / 1000.0
                );
            }
        }
        let tf = Frame::from_pose(&targets[3].pose);
        let fr = Frame::from_pose(&targets[4].pose);
        time("residual far", 20000, |_| {
            black_box(crate::residual::residual::<false>(
                black_box(&tf),
                black_box(&fr),
            ));
        });
        let mut near = fr;
        near.r = tf.r;
        near.r[0][1] += 1e-4;
        time("residual near", 20000, |_| {
            black_box(crate::residual::residual::<false>(
                black_box(&tf),
                black_box(&near),
            ));
        });
    }

    #[test]
    #[ignore]
    fn probe() {
        let chain = right_arm();
        let targets = bench::random_targets(&chain, 1000, 1);
        let qs: Vec<Vec<f64>> = targets.iter().map(|t| t.q.clone()).collect();
        let n = 20000;
        time("sin_cos x7", n, |i| {
            let q = &qs[i % 1000];
            for &x in q {
                black_box(crate::sincos::sin_cos::<false>(black_box(x)));
            }
        });
        time("std sin_cos x7", n, |i| {
            let q = &qs[i % 1000];
            for &x in q {
                black_box(black_box(x).sin_cos());
            }
        });
        time("tip_frame", n, |i| {
            black_box(chain.tip_frame(black_box(&qs[i % 1000])));
        });
        let f = chain.tip_frame(&qs[0]);
        time("to_pose", n, |_| {
            black_box(black_box(f).to_pose());
        });
        time("fk", n, |i| {
            black_box(chain.fk(black_box(&qs[i % 1000])));
        });
        let mut cols = vec![[0.0; 6]; 7];
        time("fk_jacobian", n, |i| {
            black_box(chain.fk_jacobian(black_box(&qs[i % 1000]), &mut cols));
        });
        let tf = Frame::from_pose(&targets[3].pose);
        time("residual", n, |i| {
            black_box(crate::residual::residual::<false>(
                &tf,
                black_box(&Frame::from_pose(&targets[i % 1000].pose)),
            ));
        });
        let e = [0.1, 0.2, 0.3, 0.01, 0.02, 0.03];
        let mut dq = vec![0.0; 7];
        time("dls_step", n, |_| {
            black_box(crate::linalg::dls_step::<false>(
                black_box(&cols),
                &e,
                2.5e-5,
                &mut dq,
            ));
        });
    }
}
