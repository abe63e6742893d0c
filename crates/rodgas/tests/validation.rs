//! Long physics validations of the numerical scheme (ignored by default).
//!
//! Run with:
//!   cargo test --release -p rodgas --test validation -- --ignored --nocapture
//!
//! They print the numbers quoted in BENCHMARKS.md.

#[path = "common/physics.rs"]
mod physics;

use rodgas::observe::{Observer, Thermo};
use rodgas::results::Observable;
use rodgas::{run, Controls, Estimate, Params};

fn scalars(p: &Params, c: &Controls) -> (impl Fn(Observable) -> Estimate, rodgas::Counters, f64) {
    let layout = run::layout(p, c).unwrap();
    let mut thermo = Thermo::new(&layout);
    let out = run::run(p, c, &mut [&mut thermo as &mut dyn Observer], |_| true).unwrap();
    let (counters, dt) = (out.counters, out.run.dt);
    (
        move |o: Observable| out.get(o).unwrap_or_else(|| panic!("no {o}")),
        counters,
        dt,
    )
}

/// A state point where an independent implementation collapsed with
/// dt = 0.01: r = 0.6, N = 80, L = 40, sigma = gamma = 0.2, T_b = 1.
fn collapse_point() -> Params {
    Params {
        n: 80,
        length: 40.0,
        restitution: 0.6,
        ..Params::default()
    }
}

/// dt convergence: T_g and P at several bath steps, extrapolated linearly to
/// dt -> 0; the default step's systematic error must be below its own
/// statistical error (docs/physics.md §2).
#[test]
#[ignore]
fn dt_convergence_at_collapse_point() {
    let p = collapse_point();
    let dts = [0.02, 0.01, 0.005, 0.0025];
    let mut xs = Vec::new();
    let (mut ts, mut ps) = (Vec::new(), Vec::new());
    for (k, &dt) in dts.iter().enumerate() {
        let c = Controls {
            dt: Some(dt),
            warmup: 200.0,
            time: 40_000.0,
            seed: 100 + k as u64,
            ..Controls::default()
        };
        let (s, counters, _) = scalars(&p, &c);
        eprintln!(
            "dt = {dt:<7} T_g = {:.5} ± {:.5}  P = {:.5} ± {:.5}  guard triggers = {}",
            s(Observable::Temperature).mean,
            s(Observable::Temperature).stderr,
            s(Observable::Pressure).mean,
            s(Observable::Pressure).stderr,
            counters.guard_triggers
        );
        xs.push(dt);
        ts.push(s(Observable::Temperature));
        ps.push(s(Observable::Pressure));
    }
    let c = Controls {
        warmup: 200.0,
        time: 40_000.0,
        seed: 99,
        ..Controls::default()
    };
    let (s, counters, dt0) = scalars(&p, &c);
    let (t_def, p_def) = (s(Observable::Temperature), s(Observable::Pressure));
    eprintln!(
        "default dt = {dt0:.5}: T_g = {:.5} ± {:.5}  P = {:.5} ± {:.5}  guard triggers = {}",
        t_def.mean, t_def.stderr, p_def.mean, p_def.stderr, counters.guard_triggers
    );
    for (name, ys, def) in [("T_g", &ts, t_def), ("P", &ps, p_def)] {
        let (a, se_a, b, _) = physics::fit_line(&xs, ys);
        let bias = b * dt0;
        eprintln!(
            "{name}: extrapolated dt->0 = {a:.5} ± {se_a:.5}, slope {b:.4}/time; bias of the default dt = {bias:.2e} (stat. error {:.2e}); default - extrapolation = {:.2e}",
            def.stderr,
            def.mean - a
        );
        assert!(
            bias.abs() < def.stderr,
            "{name}: default dt bias {bias} above stat error {}",
            def.stderr
        );
        assert!(((def.mean - a) / (def.stderr.powi(2) + se_a.powi(2)).sqrt()).abs() < 4.0);
    }
}

/// The TC guard's default t_c leaves T_g and P unchanged within errors: the
/// same runs with t_c 100 times shorter (closer to no guard) and 100 times
/// longer, at the collapse point with the coarse step dt = 0.01 (where
/// cascades are most frequent).
#[test]
#[ignore]
fn guard_default_leaves_observables_unchanged() {
    let p = collapse_point();
    let base = Controls {
        dt: Some(0.01),
        warmup: 200.0,
        time: 40_000.0,
        seed: 7,
        ..Controls::default()
    };
    let tc0 = base.resolved_tc(&p);
    let mut results = Vec::new();
    for factor in [1.0, 0.01, 100.0] {
        let mut c = base.clone();
        c.guard.tc = Some(tc0 * factor);
        c.seed = 7 + (factor * 1000.0) as u64;
        let (s, counters, _) = scalars(&p, &c);
        eprintln!(
            "t_c = {:.2e}: T_g = {:.5} ± {:.5}  P = {:.5} ± {:.5}  rate = {:.4}  fast rate = {:.4}  triggers = {} of {} collisions",
            tc0 * factor,
            s(Observable::Temperature).mean,
            s(Observable::Temperature).stderr,
            s(Observable::Pressure).mean,
            s(Observable::Pressure).stderr,
            s(Observable::CollisionRate).mean,
            s(Observable::CollisionRateFast).mean,
            counters.guard_triggers,
            counters.collisions
        );
        results.push((s(Observable::Temperature), s(Observable::Pressure)));
    }
    let (t0, p0) = results[0];
    for (t, pr) in &results[1..] {
        let zt = (t.mean - t0.mean) / (t.stderr.powi(2) + t0.stderr.powi(2)).sqrt();
        let zp = (pr.mean - p0.mean) / (pr.stderr.powi(2) + p0.stderr.powi(2)).sqrt();
        assert!(
            zt.abs() < 4.0 && zp.abs() < 4.0,
            "guard changes observables: z_T = {zt}, z_P = {zp}"
        );
    }
}
