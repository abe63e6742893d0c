//! Tier 3 of docs/testing.md: elastic rods in a bath form an equilibrium hard-rod
//! gas, whose properties are known exactly (docs/physics.md §4). Fixed seeds; each
//! check is a z-score against the block-averaged standard error plus a
//! relative bound.

use rodgas::observe::ObserverConfig;
use rodgas::results::Observable;
use rodgas::{run, BathKind, Controls, Estimate, Params};

#[path = "common/physics.rs"]
mod physics;
use physics::{assert_close, scalars};

/// Exact results for N elastic rods on a ring at temperature T (docs/physics.md §4):
/// P = T (1/L + (N-1)/(L - N sigma)) from the configurational integral
/// L F^{N-1}/(N-1)!; `collision_rate` (each collision once, M_c/(N t_obs):
/// the rate of one neighbour pair) (N-1)/F sqrt(T/(pi m)) (contact density
/// of one gap, (N-1)/F, times the mean approach speed of two Maxwellians
/// sqrt(T/(pi m))); kurtosis 3; energy fluctuation 2/N.
fn check_equilibrium(p: &Params, c: &Controls, rel: f64) {
    let (_, s) = scalars(p, c);
    let (n, t) = (p.n as f64, p.bath_temperature);
    let f = p.free_length();
    assert_close("temperature", s(Observable::Temperature), t, rel);
    assert_close(
        "pressure",
        s(Observable::Pressure),
        t * (1.0 / p.length + (n - 1.0) / f),
        rel,
    );
    assert_close(
        "collision_rate",
        s(Observable::CollisionRate),
        (n - 1.0) / f * (t / (std::f64::consts::PI * p.mass)).sqrt(),
        rel,
    );
    assert_close("kurtosis", s(Observable::Kurtosis), 3.0, rel);
    assert_close(
        "energy_fluctuation",
        s(Observable::EnergyFluctuation),
        2.0 / n,
        5.0 * rel,
    );
}

/// The paper's state point (N = L = 40, sigma = gamma = 0.2, T_b = 1), elastic.
#[test]
fn elastic_kramers_paper_point() {
    let p = Params {
        restitution: 1.0,
        ..Params::default()
    };
    let c = Controls {
        warmup: 100.0,
        time: 15_000.0,
        seed: 11,
        ..Controls::default()
    };
    check_equilibrium(&p, &c, 0.02);
}

/// An odd point: m != 1, T_b != 1, gamma >= 1, high density (rho sigma = 0.75).
#[test]
fn elastic_kramers_odd_dense_point() {
    let p = Params {
        n: 50,
        length: 20.0,
        sigma: 0.3,
        mass: 2.5,
        restitution: 1.0,
        gamma: 1.5,
        bath_temperature: 0.7,
        ..Params::default()
    };
    let c = Controls {
        warmup: 20.0,
        time: 1_500.0,
        seed: 12,
        ..Controls::default()
    };
    check_equilibrium(&p, &c, 0.02);
}

/// The Andersen bath also equilibrates elastic rods at T_b.
#[test]
fn elastic_andersen_equilibrium() {
    let p = Params {
        restitution: 1.0,
        bath: BathKind::Andersen,
        andersen_rate: 0.5,
        ..Params::default()
    };
    let c = Controls {
        warmup: 100.0,
        time: 8_000.0,
        seed: 13,
        ..Controls::default()
    };
    check_equilibrium(&p, &c, 0.02);
}

/// Free rods in a Kramers bath: the piecewise-exact OU scheme samples the
/// exact velocity process, so T_g = T_b and kurtosis 3 even for a coarse step.
#[test]
fn free_mode_is_exact_ou() {
    let p = Params {
        collisions: false,
        n: 200,
        length: 200.0,
        ..Params::default()
    };
    let c = Controls {
        dt: Some(0.5),
        warmup: 50.0,
        time: 20_000.0,
        seed: 14,
        ..Controls::default()
    };
    let (_, s) = scalars(&p, &c);
    assert_close("temperature", s(Observable::Temperature), 1.0, 0.01);
    assert_close("kurtosis", s(Observable::Kurtosis), 3.0, 0.01);
    assert_close(
        "energy_fluctuation",
        s(Observable::EnergyFluctuation),
        2.0 / 200.0,
        0.05,
    );
    assert_eq!(s(Observable::CollisionRate).mean, 0.0);
}

/// `rod_collision_rate` = 2 M_c/(N t_obs) and `mean_collision_interval` (a
/// rod's own mean time tau between two of its collisions) are inverses.
/// Per rod the intervals span t_last - t_first in k - 1 intervals, so the
/// product is (k/T)(T - 2 tau)/(k - 1) = 1 - tau/T + O((tau/T)^2) (the
/// first and last, cut intervals: forward and backward recurrence times of
/// mean tau for exponential free times, elastic rods). `collision_rate`
/// counts each collision once: its product with tau is half of that.
#[test]
fn rod_collision_rate_is_the_inverse_of_a_rods_mean_interval() {
    let p = Params {
        n: 100,
        length: 100.0,
        restitution: 1.0,
        ..Params::default()
    };
    let c = Controls {
        warmup: 50.0,
        time: 3_000.0,
        seed: 15,
        ..Controls::default()
    };
    let cfg = ObserverConfig::scalars_only().switched_on(&["collision_time_pdf"]);
    let out = run::run_configured(&p, &c, &cfg, |_| true).unwrap();
    let rod = out.get(Observable::RodCollisionRate).unwrap();
    let pair = out.get(Observable::CollisionRate).unwrap();
    let tau = out.get(Observable::MeanCollisionInterval).unwrap();
    assert_eq!(rod.mean, 2.0 * pair.mean);
    assert_eq!(rod.stderr, 2.0 * pair.stderr);
    // Relative error of the product from the two relative errors in
    // quadrature: an upper bound, the two estimates being anti-correlated
    // (more collisions in a block, shorter intervals).
    let rel = ((rod.stderr / rod.mean).powi(2) + (tau.stderr / tau.mean).powi(2)).sqrt();
    let product = Estimate::new(rod.mean * tau.mean, rod.mean * tau.mean * rel);
    let expected = 1.0 - tau.mean / out.run.production_time;
    assert_close(
        "rod_collision_rate * mean_collision_interval",
        product,
        expected,
        0.01,
    );
    let half = Estimate::new(pair.mean * tau.mean, product.stderr / 2.0);
    assert_close(
        "collision_rate * mean_collision_interval",
        half,
        expected / 2.0,
        0.01,
    );
}
