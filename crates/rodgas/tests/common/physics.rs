//! What the physics tests (`tests/elastic.rs`, `tests/edges.rs`,
//! `tests/budget.rs`) share: the thermodynamic scalars of a run, one-rod
//! displacements over many seeds, the statistical check, the controls of
//! a fixed bath step and a weighted line fit.

// Each test file that includes this module uses a part of it.
#![allow(dead_code)]

use rodgas::engine::Engine;
use rodgas::observe::{Observer, Thermo};
use rodgas::results::Observable;
use rodgas::run::{self, RunOutcome};
use rodgas::{Controls, Estimate, Params};

/// Run with the Thermo observer only: the outcome, and its scalars by name.
pub fn scalars(p: &Params, c: &Controls) -> (RunOutcome, impl Fn(Observable) -> Estimate) {
    let layout = run::layout(p, c).unwrap();
    let mut thermo = Thermo::new(&layout);
    let out = run::run(p, c, &mut [&mut thermo as &mut dyn Observer], |_| true).unwrap();
    let o = out.clone();
    (out, move |k: Observable| {
        o.get(k).unwrap_or_else(|| panic!("no {k}"))
    })
}

/// Independent rods (N = 1 in `p`), one per seed, each an engine built with
/// `controls(seed)` (a Maxwellian start) and stepped on: the squared
/// displacement of every rod at each of `lags` (bath steps, increasing),
/// and the rods' velocities after the last lag.
pub fn one_rod_displacements(
    p: &Params,
    controls: impl Fn(u64) -> Controls,
    seeds: std::ops::Range<u64>,
    lags: &[usize],
) -> (Vec<Vec<f64>>, Vec<f64>) {
    let count = seeds.end.saturating_sub(seeds.start) as usize;
    let mut dx2 = vec![Vec::with_capacity(count); lags.len()];
    let mut v_end = Vec::with_capacity(count);
    for seed in seeds {
        let mut e = Engine::new(p, &controls(seed)).unwrap();
        let x0 = e.state().x[0];
        let mut done = 0;
        for (k, &lag) in lags.iter().enumerate() {
            while done < lag {
                e.step().unwrap();
                done += 1;
            }
            dx2[k].push((e.state().x[0] - x0).powi(2));
        }
        v_end.push(e.state().v[0]);
    }
    (dx2, v_end)
}

/// |value - expected| < 6 stderr and < `rel` relative (HOOMD's
/// assert_close); the standard error must be positive and finite.
pub fn assert_close(name: &str, e: Estimate, expected: f64, rel: f64) {
    let z = e.z(expected);
    eprintln!(
        "{name}: {:.6e} ± {:.3e} vs {expected:.6e} (z = {z:.2})",
        e.mean, e.stderr
    );
    assert!(
        e.stderr > 0.0 && e.stderr.is_finite(),
        "{name}: bad stderr {}",
        e.stderr
    );
    assert!(
        z.abs() < 6.0,
        "{name}: {} ± {} vs {expected}, z = {z}",
        e.mean,
        e.stderr
    );
    assert!(
        ((e.mean - expected) / expected).abs() < rel,
        "{name}: {} vs {expected}: relative error above {rel}",
        e.mean
    );
}

/// Weighted least-squares line y = a + b x through estimates
/// ([`rodgas::stats::fit::weighted_line_fit`]): (a, se(a), b, chi^2), the
/// intercept's error not scaled by the fit's chi^2.
pub fn fit_line(x: &[f64], y: &[Estimate]) -> (f64, f64, f64, f64) {
    let (mean, stderr): (Vec<f64>, Vec<f64>) = y.iter().map(|e| (e.mean, e.stderr)).unzip();
    let f = rodgas::stats::fit::weighted_line_fit(x, &mean, &stderr)
        .expect("at least three points with errors");
    (f.intercept, f.var_intercept.sqrt(), f.slope, f.chi2)
}

/// Controls with a fixed bath step `dt`, no warm-up and 4 blocks.
pub fn controls(dt: f64, seed: u64) -> Controls {
    Controls {
        dt: Some(dt),
        warmup: 0.0,
        time: 1e4,
        blocks: 4,
        seed,
        ..Controls::default()
    }
}
