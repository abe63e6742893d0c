//! Long-run numerical health: the library engine stepped for a given
//! number of collisions at the dense point N = 160, L = 40 (sigma = 0.2,
//! packing 0.8; gamma = 0.2, T_b = 1, default bath step) at r = 0.6 and
//! r = 0.1, checking as it goes
//!
//! - every `CHECK_EVERY` steps: `State::validate` (label order, no overlap
//!   beyond 1e-9 L, finite positions, velocities and time), and the
//!   simulated time equal to origin + step x tau bit for bit;
//! - every step: the centre of mass of the unwrapped positions against an
//!   independent integral of the total momentum (below), compared every
//!   `CHECK_EVERY` steps.
//!
//! **The centre-of-mass relation.** In a Kramers bath every rod flies as
//! x(t) = x0 + v0 phi(t) with phi(t) = (1 - e^{-gamma t})/gamma
//! (`kinematics.rs`); a collision exchanges momentum between two rods at
//! one instant without moving either, so between collisions
//! d/dt sum_i x_i = sum_i v_i, and sum_i v_i(t) = e^{-gamma t} sum_i v_i(0)
//! holds across collisions (they conserve it; the TC guard only makes
//! some of them elastic). Over one step, then,
//!     sum_i x_i(tau) - sum_i x_i(0) = phi(tau) sum_i v_i(0),
//! with v_i(0) the velocities after the previous step's kicks; the kicks
//! (`finish.rs`) change velocities only. The soak sums these increments in
//! a compensated (Neumaier) sum from the velocities it reads before each
//! step, and compares with the compensated sum of the positions. Rounding
//! alone moves sum x by a random walk of about ulp(max |x|) per
//! floating-point operation on a position: N per step (the flight) and a
//! few per collision, so after S steps and C collisions its size is about
//! ulp sqrt(N S + 4 C); the check allows 64 times that (a lost or doubled
//! flight, a wrapped position or a collision that is not
//! momentum-conserving moves it by orders of magnitude more). The
//! discrepancy is printed as a centre-of-mass offset in units of sigma.
//!
//! The full soak (at least 1e9 collisions per point; on one core about 40
//! minutes at r = 0.6, 8 at r = 0.1):
//!
//! ```text
//! cargo test --release -p rodgas --test soak -- --ignored --nocapture
//! ```
//!
//! with `RODGAS_SOAK_COLLISIONS` (default 1e9) and `RODGAS_SOAK_POINTS`
//! (restitutions, comma-separated; default `0.6,0.1`, run one after the
//! other) and `RODGAS_SOAK_SEED` (default 1). The short test below runs
//! the same checks on 1e6 collisions in the normal suite.

use rodgas::kinematics::flight_distance_factor;
use rodgas::{Controls, Engine, Params, State};
use std::time::Instant;

/// Steps between two full checks (validate, time, centre of mass).
const CHECK_EVERY: u64 = 1000;

/// A compensated sum (Neumaier's variant of Kahan summation: the rounding
/// error of each addition is carried in `c`, whichever term is larger).
#[derive(Debug, Clone, Copy, Default)]
struct Neumaier {
    s: f64,
    c: f64,
}

impl Neumaier {
    fn add(&mut self, x: f64) {
        let t = self.s + x;
        if self.s.abs() >= x.abs() {
            self.c += (self.s - t) + x;
        } else {
            self.c += (x - t) + self.s;
        }
        self.s = t;
    }
    fn value(&self) -> f64 {
        self.s + self.c
    }
    fn of(xs: &[f64]) -> f64 {
        let mut n = Neumaier::default();
        xs.iter().for_each(|&x| n.add(x));
        n.value()
    }
}

/// sum of `v` in four lanes (vectorised; its rounding, ~sqrt(N) ulp(|v|),
/// times phi(tau) is far below that of the positions).
fn lane_sum(v: &[f64]) -> f64 {
    let mut acc = [0.0; 4];
    let chunks = v.chunks_exact(4);
    let rest: f64 = chunks.remainder().iter().sum();
    for c in chunks {
        for k in 0..4 {
            acc[k] += c[k];
        }
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + rest
}

/// The dense state point of the soak at restitution `r`.
fn point(r: f64) -> Params {
    Params {
        n: 160,
        length: 40.0,
        restitution: r,
        ..Params::default()
    }
}

/// What one soak measured.
#[derive(Debug, Clone)]
struct Soak {
    steps: u64,
    collisions: u64,
    time: f64,
    dt: f64,
    wall_s: f64,
    /// Per tenth of the run: (mean T_g, standard deviation of the samples,
    /// number of samples), T_g = m <v^2> over rods after a step.
    tenths: Vec<(f64, f64, u64)>,
    guard_triggers: u64,
    fast_collisions: u64,
    max_collisions_in_step: u64,
    /// Largest |sum x - integral| / (N sigma) seen: the centre-of-mass
    /// discrepancy \[sigma\].
    max_com_sigma: f64,
    /// Largest |sum x - integral| over its allowed rounding size.
    max_com_ratio: f64,
    /// Smallest gap seen at a check, over sigma.
    min_gap_sigma: f64,
    /// Largest |x| seen at a check \[length\].
    max_abs_x: f64,
}

/// Step the engine at restitution `r` until `target` collisions, checking
/// as described in the module header; an error names what failed.
fn soak(r: f64, target: u64, seed: u64, progress: bool) -> Result<Soak, String> {
    let p = point(r);
    let c = Controls {
        seed,
        ..Controls::default()
    };
    let mut e = Engine::new(&p, &c).map_err(|e| e.to_string())?;
    e.set_parallel(false);
    let dt = e.dt();
    let phi = flight_distance_factor(p.gamma, dt);
    let n = p.n as f64;
    let origin = e.time_origin();
    let mut integral = Neumaier::default();
    integral.add(Neumaier::of(&e.state().x));
    // Tenths by collision count; each sample is T_g after a checked step.
    let mut tenth = 0usize;
    let mut acc = [0.0f64; 3];
    let mut tenths = Vec::with_capacity(10);
    let (mut max_com_sigma, mut max_com_ratio) = (0.0f64, 0.0f64);
    let (mut min_gap, mut max_abs_x) = (f64::INFINITY, 0.0f64);
    let start = Instant::now();
    let mut step = 0u64;
    if progress {
        println!(
            "soak r = {r}: N = {}, L = {}, sigma = {}, gamma = {}, T_b = {}, tau = {dt:e}, seed {seed}, target {target:e} collisions",
            p.n, p.length, p.sigma, p.gamma, p.bath_temperature
        );
    }
    loop {
        let v_sum = lane_sum(&e.state().v);
        e.step().map_err(|err| format!("step {step}: {err}"))?;
        integral.add(phi * v_sum);
        step += 1;
        if !step.is_multiple_of(CHECK_EVERY) {
            continue;
        }
        let s: &State = e.state();
        s.validate(&p)
            .map_err(|err| format!("step {step}: {err}"))?;
        if s.time != origin + step as f64 * dt || e.step_count() != step {
            return Err(format!(
                "step {step}: time {} is not origin + step x tau = {}",
                s.time,
                origin + step as f64 * dt
            ));
        }
        let x_abs = s.x.iter().fold(0.0f64, |m, &x| m.max(x.abs()));
        max_abs_x = max_abs_x.max(x_abs);
        min_gap = (0..p.n).map(|i| s.gap(i)).fold(min_gap, f64::min);
        let counters = e.counters();
        let off = (Neumaier::of(&s.x) - integral.value()).abs();
        let ulp = f64::EPSILON * (max_abs_x + p.length);
        let allowed = 64.0 * ulp * (n * step as f64 + 4.0 * counters.collisions as f64).sqrt();
        max_com_sigma = max_com_sigma.max(off / n / p.sigma);
        max_com_ratio = max_com_ratio.max(off / allowed);
        if off > allowed {
            return Err(format!(
                "step {step}: sum x = {} but the momentum integral gives {} (off by {off:e}, allowed {allowed:e}): unwrapped positions drifted",
                Neumaier::of(&s.x),
                integral.value()
            ));
        }
        let tg = p.mass * s.v.iter().map(|v| v * v).sum::<f64>() / n;
        acc[0] += tg;
        acc[1] += tg * tg;
        acc[2] += 1.0;
        let done = counters.collisions >= target;
        if done || counters.collisions >= (tenth as u64 + 1) * target / 10 {
            let m = acc[0] / acc[2];
            let sd = (acc[1] / acc[2] - m * m).max(0.0).sqrt();
            let samples = acc[2] as u64;
            tenths.push((m, sd, samples));
            acc = [0.0; 3];
            tenth += 1;
            if progress {
                let wall = start.elapsed().as_secs_f64();
                println!(
                    "  tenth {tenth:2}: {:.4e} collisions, {:.4e} steps, time {:.6e}, T_g = {m:.4} (spread {sd:.4}, {} samples), COM discrepancy so far {max_com_sigma:.2e} sigma, {wall:.0} s wall",
                    counters.collisions as f64,
                    step as f64,
                    s.time,
                    samples,
                );
            }
        }
        if done {
            break;
        }
    }
    let counters = e.counters();
    Ok(Soak {
        steps: step,
        collisions: counters.collisions,
        time: e.state().time,
        dt,
        wall_s: start.elapsed().as_secs_f64(),
        tenths,
        guard_triggers: counters.guard_triggers,
        fast_collisions: counters.fast_collisions,
        max_collisions_in_step: counters.max_collisions_in_step,
        max_com_sigma,
        max_com_ratio,
        min_gap_sigma: min_gap / p.sigma,
        max_abs_x,
    })
}

/// Print what a soak measured, with units; the mean T_g over the tenths
/// carries the standard error of the ten tenth means (each tenth is many
/// velocity correlation times 1/(2 gamma) = 2.5 long).
fn print(r: f64, s: &Soak) {
    let n = 160.0;
    let means: Vec<f64> = s.tenths.iter().map(|t| t.0).collect();
    let k = means.len() as f64;
    let mean = means.iter().sum::<f64>() / k;
    let var = means.iter().map(|m| (m - mean).powi(2)).sum::<f64>() / (k - 1.0).max(1.0);
    println!("soak r = {r}: PASS");
    println!("  collisions              {:.6e}", s.collisions as f64);
    println!(
        "  steps                   {:.6e} (tau = {:e} time units)",
        s.steps as f64, s.dt
    );
    println!(
        "  simulated time          {:.6e} time units (= step x tau exactly)",
        s.time
    );
    println!("  wall time               {:.1} s", s.wall_s);
    println!(
        "  rates                   {:.3e} rod-steps/s, {:.3e} collisions/s",
        s.steps as f64 * n / s.wall_s,
        s.collisions as f64 / s.wall_s
    );
    println!(
        "  T_g                     {mean:.5} +- {:.5} energy (mean of the tenths +- its standard error)",
        (var / k).sqrt()
    );
    for (i, t) in s.tenths.iter().enumerate() {
        println!(
            "    tenth {:2}: T_g = {:.5} energy, spread (sd of samples) {:.5}, {} samples",
            i + 1,
            t.0,
            t.1,
            t.2
        );
    }
    println!("  guard triggers          {}", s.guard_triggers);
    println!("  fast collisions         {}", s.fast_collisions);
    println!("  max collisions in step  {}", s.max_collisions_in_step);
    println!(
        "  max COM discrepancy     {:.3e} sigma ({:.3e} of the allowed rounding size)",
        s.max_com_sigma, s.max_com_ratio
    );
    println!("  smallest gap at checks  {:.3e} sigma", s.min_gap_sigma);
    println!("  largest |x| at checks   {:.3e} length", s.max_abs_x);
}

fn env_or<T: std::str::FromStr>(name: &str, default: T) -> T {
    match std::env::var(name) {
        Ok(s) => s
            .parse()
            .unwrap_or_else(|_| panic!("{name} = {s:?} does not parse")),
        Err(_) => default,
    }
}

/// The documented soak: at least 1e9 collisions (`RODGAS_SOAK_COLLISIONS`)
/// at each restitution of `RODGAS_SOAK_POINTS` (default 0.6 and 0.1).
#[test]
#[ignore = "long soak (about 50 minutes for both points): cargo test --release -p rodgas --test soak -- --ignored --nocapture"]
fn soak_no_overlap_no_nan() {
    let target = env_or::<f64>("RODGAS_SOAK_COLLISIONS", 1e9) as u64;
    let seed = env_or::<u64>("RODGAS_SOAK_SEED", 1);
    let points: Vec<f64> = std::env::var("RODGAS_SOAK_POINTS")
        .unwrap_or_else(|_| "0.6,0.1".into())
        .split(',')
        .map(|r| r.trim().parse().expect("RODGAS_SOAK_POINTS: restitutions"))
        .collect();
    for r in points {
        match soak(r, target, seed, true) {
            Ok(s) => print(r, &s),
            Err(e) => panic!("soak r = {r}: FAIL: {e}"),
        }
    }
}

/// The same checks on a short run at both points (5e5 collisions each),
/// so that the checks themselves run in the normal suite.
#[test]
fn short_soak_keeps_every_check() {
    for r in [0.6, 0.1] {
        let s = soak(r, 500_000, 3, false).unwrap_or_else(|e| panic!("r = {r}: {e}"));
        assert!(s.collisions >= 500_000);
        assert_eq!(s.tenths.len(), 10);
        // Every tenth's T_g is a finite temperature below T_b (inelastic
        // collisions cool the rods).
        for t in &s.tenths {
            assert!(t.0.is_finite() && t.0 > 0.0 && t.0 < 1.0, "{t:?}");
        }
        assert!(s.max_com_ratio < 1.0 && s.max_com_sigma.is_finite());
        print(r, &s);
    }
}
