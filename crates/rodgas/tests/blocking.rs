//! The blocking analysis (rodgas::stats::blocking) against direct
//! computations and on series whose error of the mean is known in closed
//! form: white noise, sigma/sqrt(n); the Gaussian AR(1) process
//! x_k = rho x_{k-1} + sqrt(1 - rho^2) e_k (unit variance, correlation
//! rho^|k|), whose mean of n values has the variance
//! (1/n) ((1 + rho)/(1 - rho) - 2 rho (1 - rho^n)/(n (1 - rho)^2))
//! (e.g. Sokal, "Monte Carlo methods in statistical mechanics", 1997,
//! Eq. 2.20-2.22; Priestley, "Spectral analysis and time series", 1981,
//! Eq. 5.3.7). Fixed seeds.

use rand::rngs::StdRng;
use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};
use rodgas::stats::blocking::{self, student_factor, Grid, LONG_ENOUGH};
use rodgas::stats::{jackknife, BlockAverager, Estimate};

/// AR(1) with correlation time `tau` (rho = e^{-dt/tau}), stationary start.
fn ar1(n: u64, dt: f64, tau: f64, seed: u64) -> Vec<f64> {
    let mut rng = StdRng::seed_from_u64(seed);
    let rho = if tau > 0.0 { (-dt / tau).exp() } else { 0.0 };
    let s = (1.0 - rho * rho).sqrt();
    let mut x: f64 = StandardNormal.sample(&mut rng);
    (0..n)
        .map(|_| {
            let e: f64 = StandardNormal.sample(&mut rng);
            x = rho * x + s * e;
            x
        })
        .collect()
}

/// Standard error of the mean of `n` values of that AR(1) (module doc).
fn ar1_error(n: u64, dt: f64, tau: f64) -> f64 {
    let rho = (-dt / tau).exp();
    let n = n as f64;
    ((1.0 / n)
        * ((1.0 + rho) / (1.0 - rho) - 2.0 * rho * (1.0 - rho.powf(n)) / (n * (1.0 - rho).powi(2))))
    .sqrt()
}

/// The series through a BlockAverager on `blocks` blocks, sample k at
/// production step k.
fn averager(x: &[f64], blocks: usize, dt: f64) -> BlockAverager {
    let spb = x.len() as u64 / blocks as u64;
    let mut b = BlockAverager::new(2, Grid::new(blocks, spb, dt));
    for (k, &v) in x.iter().take((spb * blocks as u64) as usize).enumerate() {
        let block = (k as u64 / spb) as usize;
        b.push(block, k as u64, &[v, 2.0 + v * v]);
    }
    b
}

#[test]
fn levels_equal_the_jackknife_of_directly_merged_blocks() {
    // 32 blocks of 100 steps: 32 sub-blocks of 3 or 4 steps; 10 blocks of
    // 7 steps: 4 sub-blocks, and odd counts merged into the last pair.
    for (blocks, spb) in [(32usize, 100u64), (10, 7), (6, 1)] {
        let x = ar1(blocks as u64 * spb, 0.01, 0.1, 21);
        let b = averager(&x, blocks, 0.01);
        let grid = Grid::new(blocks, spb, 0.01);
        let s = grid.sub_blocks;
        assert!(s.is_power_of_two() && s as u64 <= spb && s <= blocking::MAX_SUB_BLOCKS);
        // Level 0: the sample ranges of each sub-block, as Grid::fine_of
        // places them; each coarser level merges neighbouring ranges.
        let mut ranges: Vec<(usize, usize)> = (0..blocks * s)
            .map(|k| {
                let (blk, j) = ((k / s) as u64, (k % s) as u64);
                let start = blk * spb + (j * spb).div_ceil(s as u64);
                let end = blk * spb + ((j + 1) * spb).div_ceil(s as u64);
                (start as usize, end as usize)
            })
            .collect();
        let f = |m: &[f64]| m[1] / (m[0] * m[0] + 1.0);
        let levels = b.levels(&f);
        let mut k = 0;
        while ranges.len() >= 2 {
            let rows: Vec<Vec<f64>> = ranges
                .iter()
                .map(|&(a, e)| {
                    let n = (e - a) as f64;
                    vec![
                        x[a..e].iter().sum::<f64>() / n,
                        x[a..e].iter().map(|v| 2.0 + v * v).sum::<f64>() / n,
                    ]
                })
                .collect();
            let direct = jackknife(&rows, f).stderr;
            let l = levels[k];
            assert_eq!(l.blocks, ranges.len(), "blocks {blocks}, level {k}");
            assert!(
                (l.stderr - direct).abs() <= 1e-9 * direct,
                "blocks {blocks}, level {k}: {} vs {direct}",
                l.stderr
            );
            if k == grid.block_level() {
                // The default blocks themselves.
                assert_eq!(ranges.len(), blocks);
                let plain = b.jackknife(f).stderr;
                assert!((l.stderr - plain).abs() <= 1e-9 * plain);
            }
            let g = (ranges.len() / 2).max(1);
            ranges = (0..g)
                .map(|i| {
                    let last = if i + 1 == g {
                        ranges.len() - 1
                    } else {
                        2 * i + 1
                    };
                    (ranges[2 * i].0, ranges[last].1)
                })
                .collect();
            k += 1;
        }
        assert_eq!(levels.len(), k);
    }
}

#[test]
fn white_noise_is_reliable_with_its_plateau_at_the_finest_level() {
    let n = 32 * 1000;
    let x = ar1(n, 0.01, 0.0, 3);
    let b = averager(&x, 32, 0.01);
    let c = b.mean_checked(0);
    let k = c.check.expect("checked");
    assert!(k.reliable, "{k:?}");
    assert_eq!(k.plateau, Some(0), "{k:?}");
    // The default error, bit for bit, within 3 of its errors of 1/sqrt(n).
    assert_eq!(c.value, b.mean(0));
    let expected = 1.0 / (n as f64).sqrt();
    let e = c.value.stderr;
    assert!(
        (e - expected).abs() < 3.0 * e / (2.0f64 * 31.0).sqrt(),
        "{e} vs {expected}"
    );
    assert_eq!(k.error_blocks, Some(32));
    assert_eq!(k.dof, 31.0);
}

/// Expected plateau: the first level at least LONG_ENOUGH tau long.
fn expected_plateau(levels: &[blocking::Level], tau: f64) -> usize {
    levels
        .iter()
        .position(|l| l.length >= LONG_ENOUGH * tau)
        .unwrap()
}

#[test]
fn correlated_series_long_enough_keep_their_default_error() {
    // tau = 2.5 time units, blocks of 250 = 100 tau: reliable.
    let (dt, tau) = (0.01, 2.5);
    let x = ar1(32 * 25_000, dt, tau, 5);
    let b = averager(&x, 32, dt);
    let c = b.mean_checked(0);
    let k = c.check.unwrap();
    assert!(k.reliable, "{k:?}");
    assert_eq!(c.value, b.mean(0));
    let levels = b.levels(&|m: &[f64]| m[0]);
    let p = k.plateau.unwrap() as i64;
    assert!(
        (p - expected_plateau(&levels, tau) as i64).abs() <= 1,
        "{k:?} {levels:?}"
    );
    // tau fitted within 20% (the blocks' length is 100 tau: a 20% error
    // changes nothing here).
    assert!((k.correlation_time / tau - 1.0).abs() < 0.2, "{k:?}");
    let exact = ar1_error(x.len() as u64, dt, tau);
    let e = c.value.stderr;
    assert!(
        (e - exact).abs() < 3.0 * e / (2.0f64 * 31.0).sqrt(),
        "{e} vs {exact}"
    );
}

#[test]
fn correlated_series_too_short_for_their_blocks_get_a_longer_error() {
    // tau = 2.5, 400 time units: blocks of 12.5 = 5 tau, too short (the
    // plain 32-block error is sqrt(1 - tau/b) = 0.9 of the truth on average).
    let (dt, tau) = (0.01, 2.5);
    for seed in [6, 7, 8] {
        let x = ar1(32 * 1250, dt, tau, seed);
        let b = averager(&x, 32, dt);
        let c = b.mean_checked(0);
        let k = c.check.unwrap();
        assert!(!k.reliable, "{k:?}");
        let levels = b.levels(&|m: &[f64]| m[0]);
        let exact = ar1_error(x.len() as u64, dt, tau);
        // The error before the Student factor, within 3 of its own errors.
        let plain = c.value.stderr / student_factor(k.dof);
        assert!(
            (plain - exact).abs() < 3.0 * exact / (2.0 * k.dof).sqrt(),
            "seed {seed}: {plain} vs {exact}, {k:?}"
        );
        assert!((k.correlation_time / tau - 1.0).abs() < 0.5, "{k:?}");
        match k.plateau {
            Some(p) => assert!((p as i64 - expected_plateau(&levels, tau) as i64).abs() <= 1),
            None => assert!(levels.last().unwrap().length < 2.0 * LONG_ENOUGH * tau),
        }
    }
}

#[test]
fn a_series_much_shorter_than_its_correlation_time_is_unreliable() {
    // tau = 100 T: the levels grow by sqrt 2 per level at every level.
    let (dt, n) = (0.01, 32 * 160);
    let tau = 100.0 * n as f64 * dt;
    for seed in [8, 9, 10] {
        let x = ar1(n, dt, tau, seed);
        let b = averager(&x, 32, dt);
        let c = b.mean_checked(0);
        let k = c.check.unwrap();
        assert!(!k.reliable && k.plateau.is_none(), "{k:?}");
        assert_eq!(k.dof, 1.0);
        assert!(c.value.stderr > b.mean(0).stderr, "{c:?}");
    }
}

#[test]
fn constant_and_tiny_series() {
    let b = averager(&[2.0; 320], 32, 0.1);
    let c = b.mean_checked(0);
    assert_eq!(c.value, Estimate::new(2.0, 0.0));
    assert!(c.check.unwrap().reliable);
    // 8 blocks of one step: 8, 4 and 2 blocks; too few levels to fit.
    let b = averager(&ar1(8, 0.1, 0.0, 1), 8, 0.1);
    assert_eq!(b.levels(&|m: &[f64]| m[0]).len(), 3);
    let c = b.mean_checked(0);
    assert!(c.check.is_none());
    assert_eq!(c.value, b.mean(0));
}
