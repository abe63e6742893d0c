//! Bath-step (tau) convergence in the normal suite: T_g and P of the
//! inelastic gas at r = 0.6 (the paper's N = L = 40, sigma = gamma = 0.2,
//! T_b = 1) at three bath steps lie on one straight line in tau, so the
//! pairs of steps extrapolate to the same tau -> 0 value within errors,
//! and that value agrees with the run at the default step (0.3% of the
//! largest step here), each run 20000 time units. The scheme is exact between kicks, and the kicks
//! are the exact Ornstein–Uhlenbeck increments, so its error comes from
//! collisions seeing the noise only at step ends: first order in tau.
//! The long version at the collapse point is
//! `tests/validation.rs` `dt_convergence_at_collapse_point` (ignored).

#[path = "common/physics.rs"]
mod physics;

use rodgas::results::Observable;
use rodgas::{Controls, Estimate, Params};

fn point() -> Params {
    Params {
        n: 40,
        length: 40.0,
        restitution: 0.6,
        ..Params::default()
    }
}

fn measure(p: &Params, dt: Option<f64>, time: f64, seed: u64) -> (Estimate, Estimate, f64) {
    let c = Controls {
        dt,
        warmup: 50.0,
        time,
        blocks: 32,
        seed,
        ..Controls::default()
    };
    let (out, s) = physics::scalars(p, &c);
    (
        s(Observable::Temperature),
        s(Observable::Pressure),
        out.run.dt,
    )
}

/// chi^2 of the line through three points (1 degree of freedom) below
/// 10.83 (probability 0.001); the intercept within 4 combined standard
/// errors of the default-step run and within 2% of it (a relative bound
/// of 5 combined standard errors at these lengths).
#[test]
fn temperature_and_pressure_converge_linearly_in_the_bath_step() {
    let p = point();
    let time: f64 = std::env::var("RODGAS_CONVERGENCE_TIME")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(20000.0);
    let seed: u64 = std::env::var("RODGAS_CONVERGENCE_SEED")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(40);
    let dts = [0.04, 0.02, 0.01];
    let (mut ts, mut ps) = (Vec::new(), Vec::new());
    for (k, &dt) in dts.iter().enumerate() {
        let (t, pr, _) = measure(&p, Some(dt), time, seed + k as u64);
        eprintln!("tau = {dt}: T_g = {t:?}, P = {pr:?}");
        ts.push(t);
        ps.push(pr);
    }
    let (t0, p0, dt0) = measure(&p, None, time, seed + 4);
    eprintln!("default tau = {dt0:.5}: T_g = {t0:?}, P = {p0:?}");
    for (name, ys, def) in [("T_g", &ts, t0), ("P", &ps, p0)] {
        let (a, se_a, b, chi2) = physics::fit_line(&dts, ys);
        let se = (se_a * se_a + def.stderr * def.stderr).sqrt();
        let z = (a - def.mean) / se;
        eprintln!(
            "{name}: tau -> 0: {a:.5} ± {se_a:.5} (slope {b:.4}, chi^2 {chi2:.2}); default step {:.5} ± {:.5}; z = {z:.2}; relative {:.2e} (combined error {:.2e})",
            def.mean,
            def.stderr,
            a / def.mean - 1.0,
            se / def.mean
        );
        assert!(
            chi2 < 10.83,
            "{name}: the three steps are not on a line: chi^2 = {chi2}"
        );
        assert!(
            z.abs() < 4.0,
            "{name}: extrapolation {a} vs default step {def:?}: z = {z}"
        );
        assert!((a / def.mean - 1.0).abs() < 0.02, "{name}: {a} vs {def:?}");
    }
}
