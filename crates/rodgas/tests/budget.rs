//! The library refuses what cannot be run before allocating it: a run of
//! more bath steps than `Controls::max_steps` (new or resumed), more rods
//! than memory; and it records the warning for a bath step far above the
//! mean collision time in the run's outcome.

use rodgas::budget::{self, check_memory, memory};
use rodgas::checkpoint::Checkpoint;
use rodgas::engine::EngineError;
use rodgas::observe::ObserverConfig;
use rodgas::run::{layout, Runner};
use rodgas::Plan;
use rodgas::{Controls, Params};
use std::path::Path;

#[path = "common/physics.rs"]
mod physics;

fn small() -> (Params, Controls) {
    let p = Params {
        n: 20,
        length: 20.0,
        ..Params::default()
    };
    let c = Controls {
        warmup: 1.0,
        time: 10.0,
        blocks: 4,
        ..Controls::default()
    };
    (p, c)
}

/// The limit is the layout's total: warm-up round(1/0.0032) = 313, production
/// round(10/0.0032) = 3125 -> 4 x 781 = 3124; 3437 in all.
#[test]
fn max_steps_refuses_new_and_resumed_runs() {
    let (p, mut c) = small();
    let lay = layout(&p, &c).unwrap();
    assert_eq!(lay.total_steps(), 3437);
    c.max_steps = 3436;
    let e = layout(&p, &c).unwrap_err().to_string();
    assert!(
        e.starts_with(
            "max_steps is 3436, but this run needs 3437 bath steps (warm-up 313 + production 3124"
        ),
        "{e}"
    );
    c.max_steps = 3437;
    let mut r = Runner::new(&p, &c, &ObserverConfig::scalars_only()).unwrap();
    r.advance(None, |pr| pr.steps_done < 1000).unwrap();
    // a checkpoint whose limit was lowered (by hand) is refused on resume
    let mut ck = r.checkpoint().unwrap();
    ck.controls.max_steps = 100;
    let back = Checkpoint::from_bytes(&ck.to_bytes(), Path::new("mem")).unwrap();
    let e = Runner::resume(back).err().expect("refused").to_string();
    assert!(
        e.contains("max_steps is 100, but this run needs 3437"),
        "{e}"
    );
}

/// 10^9 rods with every observer: refused by `Runner::new` before the
/// engine allocates (tens of GB, and minutes).
#[test]
fn more_rods_than_memory_is_refused_before_allocating() {
    let p = Params {
        n: 1_000_000_000,
        length: 1e9,
        ..Params::default()
    };
    let c = Controls {
        warmup: 0.0,
        time: 1.0,
        blocks: 4,
        ..Controls::default()
    };
    let t0 = std::time::Instant::now();
    let e = match Runner::new(&p, &c, &ObserverConfig::all()) {
        Err(EngineError::Param(e)) => e,
        Err(e) => panic!("{e}"),
        Ok(_) => panic!("accepted"),
    };
    assert_eq!(e.parameter, "n");
    assert!(e.rule.starts_with("= 1000000000 needs about "), "{e}");
    assert!(t0.elapsed().as_secs_f64() < 5.0);
    // the estimate grows linearly in N: twice the rods, twice the bytes
    // (within the fixed parts)
    let total = |p: &Params| -> f64 {
        memory(&Plan::new(p, &c, &ObserverConfig::all()).unwrap())
            .iter()
            .map(|t| t.bytes)
            .sum()
    };
    let half = Params {
        n: p.n / 2,
        length: p.length / 2.0,
        ..p.clone()
    };
    let ratio = total(&p) / total(&half);
    assert!((ratio - 2.0).abs() < 0.01, "{ratio}");
    // with plenty of memory the same check passes
    check_memory(
        &Plan::new(&p, &c, &ObserverConfig::all()).unwrap(),
        Some(1e15),
    )
    .unwrap();
}

/// The estimate at the paper point counts the layout's steps times N and
/// the expected collisions N t sqrt(T_g/m)/lambda (paper Eq. (tauc)).
#[test]
fn duration_counts_steps_rods_and_collisions() {
    let p = Params {
        n: 1000,
        length: 1000.0,
        ..Params::default()
    };
    let c = Controls::default();
    let lay = layout(&p, &c).unwrap();
    let d = budget::duration(&Plan::new(&p, &c, &ObserverConfig::scalars_only()).unwrap());
    assert_eq!(d.steps, lay.total_steps());
    assert_eq!(d.rod_steps, 1000.0 * lay.total_steps() as f64);
    let t_g = rodgas::theory::granular_temperature(&p);
    let t = lay.total_steps() as f64 * lay.dt;
    let expected = 1000.0 * t * t_g.sqrt() / p.mean_free_path();
    assert!((d.collisions / expected - 1.0).abs() < 1e-12);
    // one core at the benchmark rates: 1.72e9 rod-steps at 1.74e8/s (9.9 s),
    // 1.72e6 steps at 6e-8 s and 4.4e6 collisions at 1.36e7/s: about 10.3 s
    assert!(d.seconds > 10.0 && d.seconds < 10.6, "{}", d.seconds);
    // every observer on: the measured factor 1.95 on the rod-steps
    let all = budget::duration(&Plan::new(&p, &c, &ObserverConfig::all()).unwrap());
    assert!(all.seconds > 1.9 * d.seconds && all.seconds < 2.0 * d.seconds);
}

#[test]
fn coarse_dt_warning_is_in_the_outcome() {
    let (p, mut c) = small();
    c.dt = Some(2.0);
    c.time = 40.0;
    let mut r = Runner::new(&p, &c, &ObserverConfig::scalars_only()).unwrap();
    r.advance(None, |_| true).unwrap();
    let w = r.outcome().run.warnings;
    assert_eq!(
        w.iter().filter(|w| w.starts_with("dt = 2 is ")).count(),
        1,
        "{w:?}"
    );
    c.dt = None;
    c.warmup = 30.0;
    let lay = layout(&p, &c).unwrap();
    assert!(budget::warnings(&p, &lay).is_empty());
}

/// gamma tau not small: the warning names the scheme's diffusion ratio
/// (1 - e^{-2 gamma tau})/(2 gamma tau) (`budget::scheme_diffusion_ratio`),
/// here at gamma tau = 0.4 (0.6883); at the automatic dt (gamma tau <=
/// 0.002) and with no friction (Andersen) there is none.
#[test]
fn friction_step_warning_names_the_diffusion_bias() {
    let (p, mut c) = small();
    c.warmup = 30.0;
    c.dt = Some(2.0);
    let lay = layout(&p, &c).unwrap();
    let w = budget::warnings(&p, &lay);
    let g: Vec<_> = w
        .iter()
        .filter(|w| w.starts_with("gamma dt = 0.4 "))
        .collect();
    assert_eq!(g.len(), 1, "{w:?}");
    assert!(g[0].contains("with 0.688 of the exact"), "{}", g[0]);
    c.dt = Some(0.4);
    let lay = layout(&p, &c).unwrap();
    assert!(budget::warnings(&p, &lay)
        .iter()
        .all(|w| !w.starts_with("gamma dt")));
}

/// The scheme's free-rod diffusion coefficient against a direct
/// measurement: one rod in the Kramers bath at gamma tau = 1 (explicit dt
/// = 5, gamma = 0.2, T_b = m = 1), where the ratio is (1 - e^{-2})/2 =
/// 0.4323 of T_b/(m gamma) = 5, i.e. D = 2.162. Displacements over K = 100
/// steps from 4000 independent rods started with a Maxwellian velocity;
/// <dx^2>/(2 t) with its standard error against the same sum taken over K
/// steps exactly: dx = phi sum_k v_k with corr(v_j, v_k) = a^|j-k|, a =
/// e^{-gamma tau}, so <dx^2> = phi^2 (T_b/m) [K (1+a)/(1-a) - 2a (1 - a^K)/(1-a)^2]
/// (2.143, 0.85% below the long-time D: the start is ballistic).
#[test]
fn scheme_diffusion_ratio_matches_a_one_rod_run() {
    use rodgas::stats::Estimate;
    let p = Params {
        n: 1,
        length: 10.0,
        ..Params::default()
    };
    let (dt, steps) = (5.0, 100u32);
    let t = dt * steps as f64;
    let (dx2, _) = physics::one_rod_displacements(
        &p,
        |seed| Controls {
            dt: Some(dt),
            seed: 7000 + seed,
            ..Controls::default()
        },
        0..4000,
        &[steps as usize],
    );
    let d: Vec<f64> = dx2[0].iter().map(|dx2| dx2 / (2.0 * t)).collect();
    let est = Estimate::of_samples(&d);
    let a = (-p.gamma * dt).exp();
    let phi = (1.0 - a) / p.gamma;
    let k = steps as f64;
    let sum = k * (1.0 + a) / (1.0 - a) - 2.0 * a * (1.0 - a.powf(k)) / (1.0 - a).powi(2);
    let expected = phi * phi * p.bath_temperature / p.mass * sum / (2.0 * t);
    // The long-time limit is the warning's ratio; the finite-K sum is 1 - 0.0085 of it.
    let long =
        budget::scheme_diffusion_ratio(p.gamma * dt) * p.bath_temperature / (p.mass * p.gamma);
    assert!((expected / long - 1.0).abs() < 0.01, "{expected} vs {long}");
    let z = est.z(expected);
    eprintln!(
        "D = {} +- {} (scheme ratio: {expected})",
        est.mean, est.stderr
    );
    assert!(
        z.abs() < 4.0 && (est.mean / expected - 1.0).abs() < 0.06,
        "D = {} +- {} against {expected} (z = {z})",
        est.mean,
        est.stderr
    );
    // The exact coefficient T_b/(m gamma) = 5 is far off: the bias is real.
    assert!(est.z(5.0).abs() > 20.0);
}

/// A warm-up shorter than 5 bath relaxation times 1/gamma is flagged, with
/// the warm-up that would do.
#[test]
fn short_warmup_warning() {
    let (p, mut c) = small();
    c.warmup = 10.0; // 2 relaxation times at gamma = 0.2
    let lay = layout(&p, &c).unwrap();
    let w = budget::warnings(&p, &lay);
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(
        w[0].starts_with("the warm-up of 10 is 2 bath relaxation times")
            && w[0].contains("--warmup to 25 or more"),
        "{}",
        w[0]
    );
    c.warmup = 25.0;
    let lay = layout(&p, &c).unwrap();
    assert!(budget::warnings(&p, &lay).is_empty());
}
