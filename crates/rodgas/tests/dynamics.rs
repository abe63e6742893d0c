//! Dynamics: the velocity autocorrelation C(t), the intermediate scattering
//! function F(k,t) with the collective diffusion D(k), Lebowitz–Percus'
//! tagged-rod diffusion without bath, and the centre-of-mass frame.
//!
//! Tier 1 (STYLE.md): each estimator against the naive O(T^2) sum over
//! all pairs of samples on seeded synthetic data. Tier 3: the exact
//! results (free-rod VACF, elastic overdamped D = D0/S(0), Lebowitz–Percus
//! D_coll, the Kramers bath's centre of mass) with fixed seeds, z-scores
//! against the measured standard errors and relative bounds.
//!
//! Fast tests take seconds (release). The long ones are `#[ignore]`d:
//! `cargo test --release -p rodgas --test dynamics -- --ignored --nocapture`.

#![allow(clippy::needless_range_loop)]

use rodgas::noise::{Noise, Purpose};
use rodgas::observe::{ComFrame, Layout, Msd, Observer, Report, Scattering, StepInfo, Table, Vacf};
use rodgas::queue::BucketQueue;
use rodgas::{run, Controls, Engine, Estimate, Params, State};
use std::f64::consts::PI;

fn table<'a>(r: &'a Report, name: &str) -> &'a Table {
    r.tables
        .iter()
        .find(|t| t.name == name)
        .unwrap_or_else(|| panic!("no table {name}"))
}

fn scalar(r: &Report, name: &str) -> Estimate {
    r.scalars
        .iter()
        .find(|s| s.name == name)
        .unwrap_or_else(|| panic!("no scalar {name}"))
        .value
}

fn step_info(step: u64, layout: &Layout) -> StepInfo<'static> {
    StepInfo {
        step,
        block: layout.block_of(step),
        dt: layout.dt,
        collisions: &[],
        n_collisions: 0,
        n_fast_collisions: 0,
        impulse_sum: 0.0,
        kinetic_integral: 0.0,
    }
}

/// A seeded trajectory of `steps` synthetic states of `n` rods: an AR(1)
/// velocity per rod (so correlations are not trivial) and positions that
/// integrate it, on a ring of length `length`.
fn synthetic(n: usize, steps: u64, length: f64, seed: u64) -> Vec<State> {
    let noise = Noise::new(seed);
    let mut x: Vec<f64> = (0..n)
        .map(|i| (i as f64 + 0.5) * length / n as f64)
        .collect();
    let mut v = vec![0.0; n];
    let mut out = Vec::new();
    for s in 0..steps {
        let key = noise.step_key(s, Purpose::Kick);
        for i in 0..n {
            v[i] = 0.9 * v[i] + key.rod(i as u64).gaussian() + 0.1;
            x[i] += 0.3 * v[i];
        }
        out.push(State {
            x: x.clone(),
            v: v.clone(),
            time: s as f64,
            length,
            sigma: 0.0,
            mass: 1.0,
        });
    }
    out
}

/// Whether `t0` (in samples) is a time origin of lag `lag` in the
/// multiple-tau scheme with base m and origin spacing s: lag = j m^l uses
/// the level-l samples that are multiples of ceil(s/m^l) (module docs of
/// `observe::correlator`).
fn is_origin(t0: u64, lag: u64, base: u64, spacing: u64) -> bool {
    if lag == 0 {
        return true;
    }
    let mut scale = 1;
    while lag / scale >= base {
        scale *= base;
    }
    t0.is_multiple_of(scale * spacing.div_ceil(scale))
}

fn synthetic_layout(steps: u64) -> Layout {
    Layout {
        dt: 0.5,
        warmup_steps: 0,
        blocks: 4,
        steps_per_block: steps / 4,
    }
}

/// The multiple-tau VACF equals the naive sum over all its (origin, end)
/// pairs at every lag, for every-sample origins and for spaced origins.
#[test]
fn vacf_matches_naive_sum() {
    let (n, steps, base) = (5, 400u64, 4usize);
    let traj = synthetic(n, steps, 10.0, 7);
    let layout = synthetic_layout(steps);
    for (every, spacing) in [(1u64, 1u64), (2, 3), (1, 10)] {
        let mut vacf = Vacf::new(&layout, n, base, every, spacing);
        for (s, st) in traj.iter().enumerate() {
            vacf.observe(st, &step_info(s as u64, &layout));
        }
        let r = vacf.report(&Params::default(), &layout);
        let t = table(&r, "vacf");
        let samples: Vec<&State> = traj.iter().step_by(every as usize).collect();
        let naive = |lag: usize| -> (f64, usize) {
            let (mut sum, mut count) = (0.0, 0);
            for t0 in 0..samples.len() - lag {
                if !is_origin(t0 as u64, lag as u64, base as u64, spacing) {
                    continue;
                }
                let (a, b) = (&samples[t0].v, &samples[t0 + lag].v);
                sum += (0..n).map(|i| a[i] * b[i]).sum::<f64>() / n as f64;
                count += 1;
            }
            (sum / count as f64, count)
        };
        let (v2, _) = naive(0);
        assert!(t.rows() > 10);
        for row in 0..t.rows() {
            let lag = (t.column("t").unwrap()[row] / (layout.dt * every as f64)).round() as usize;
            let (c, count) = naive(lag);
            let raw = t.column("velocity_correlation").unwrap()[row];
            let norm = t.column("vacf").unwrap()[row];
            assert_eq!(
                t.column("n_origins").unwrap()[row] as usize,
                count,
                "lag {lag}"
            );
            assert!(
                (raw - c).abs() < 1e-12 * v2,
                "every {every} spacing {spacing} lag {lag} count {count}: {raw} vs {c}"
            );
            assert!(
                (norm - c / v2).abs() < 1e-12,
                "lag {lag}: {norm} vs {}",
                c / v2
            );
        }
    }
}

/// F(k,t) from the multiple-tau correlator equals the naive sum
/// Re rho_k(t0 + t) rho_k(t0)^* / N over all origins t0, mode by mode.
#[test]
fn scattering_matches_naive_sum() {
    let (n, steps, base, modes, length) = (6, 300u64, 8usize, 3usize, 12.0);
    let traj = synthetic(n, steps, length, 11);
    let layout = synthetic_layout(steps);
    let mut sc = Scattering::new(&layout, n, length, modes, base, 1, 0.0);
    for (s, st) in traj.iter().enumerate() {
        sc.observe(st, &step_info(s as u64, &layout));
    }
    let r = sc.report(&Params::default(), &layout);
    let t = table(&r, "intermediate_scattering");
    let rho = |st: &State, m: usize| -> (f64, f64) {
        let k = 2.0 * PI * m as f64 / length;
        st.x.iter().fold((0.0, 0.0), |(c, s), &x| {
            (c + (k * x).cos(), s + (k * x).sin())
        })
    };
    let mut checked = 0;
    for row in 0..t.rows() {
        let m = t.column("n").unwrap()[row] as usize;
        let lag = (t.column("t").unwrap()[row] / layout.dt).round() as usize;
        let (mut sum, mut count) = (0.0, 0);
        for t0 in 0..traj.len() - lag {
            if !is_origin(t0 as u64, lag as u64, base as u64, 1) {
                continue;
            }
            let (a, b) = (rho(&traj[t0 + lag], m), rho(&traj[t0], m));
            sum += (a.0 * b.0 + a.1 * b.1) / n as f64;
            count += 1;
        }
        let f = t.column("f").unwrap()[row];
        assert_eq!(t.column("n_origins").unwrap()[row] as usize, count);
        assert!(
            (f - sum / count as f64).abs() < 1e-10,
            "mode {m} lag {lag}: {f}"
        );
        checked += 1;
    }
    assert_eq!(checked, t.rows());
    // D(k): the least-squares slope of ln(F/F(0)) over the reported window,
    // recomputed from the table's F values.
    let d = table(&r, "collective_diffusion");
    let mut fitted = 0;
    for q in 0..modes {
        let (t0, t1) = (
            d.column("fit_start").unwrap()[q],
            d.column("fit_end").unwrap()[q],
        );
        if d.column("fit_lags").unwrap()[q] < 3.0 {
            continue;
        }
        let rows: Vec<usize> = (0..t.rows())
            .filter(|&i| t.column("n").unwrap()[i] as usize == q + 1)
            .collect();
        let f0 = t.column("f").unwrap()[rows[0]];
        let (ts, ys): (Vec<f64>, Vec<f64>) = rows
            .iter()
            .map(|&i| (t.column("t").unwrap()[i], t.column("f").unwrap()[i]))
            .filter(|&(x, _)| x >= t0 && x <= t1)
            .map(|(x, f)| (x, (f / f0).ln()))
            .unzip();
        assert_eq!(ts.len() as f64, d.column("fit_lags").unwrap()[q]);
        let k = d.column("k").unwrap()[q];
        let naive = -rodgas::observe::scattering::slope(&ts, &ys) / (k * k);
        let got = d.column("diffusion").unwrap()[q];
        assert!(
            (got - naive).abs() < 1e-9 * naive.abs(),
            "mode {}: {got} vs {naive}",
            q + 1
        );
        fitted += 1;
    }
    assert!(fitted > 0, "no mode had a fit window");
}

/// Free rods in a Kramers bath: the sampled velocities are the exact
/// stationary Ornstein-Uhlenbeck process, so C(t) = e^{-gamma t} at every
/// lag (Uhlenbeck & Ornstein 1930; theory::transport::vacf_free).
#[test]
fn free_rod_vacf_is_exponential() {
    let gamma = 0.5;
    let p = Params {
        n: 200,
        length: 200.0,
        gamma,
        collisions: false,
        ..Params::default()
    };
    let c = Controls {
        dt: Some(0.02),
        warmup: 0.0,
        time: 2000.0,
        seed: 5,
        ..Controls::default()
    };
    let layout = run::layout(&p, &c).unwrap();
    let mut vacf = Vacf::new(&layout, p.n, 8, 1, 5);
    run::run(&p, &c, &mut [&mut vacf as &mut dyn Observer], |_| true).unwrap();
    let r = vacf.report(&p, &layout);
    let t = table(&r, "vacf");
    let mut checked = 0;
    for row in 0..t.rows() {
        let time = t.column("t").unwrap()[row];
        if time == 0.0 || time > 4.0 / gamma {
            continue;
        }
        let exact = rodgas::theory::transport::vacf_free(time, gamma);
        let (v, e) = (
            t.column("vacf").unwrap()[row],
            t.column("stderr").unwrap()[row],
        );
        let z = (v - exact) / e;
        assert!(
            z.abs() < 4.5,
            "t = {time}: C = {v} +- {e}, exact {exact}, z = {z}"
        );
        assert!(
            (v - exact).abs() < 0.02,
            "t = {time}: C = {v}, exact {exact}"
        );
        checked += 1;
    }
    assert!(checked >= 15, "only {checked} lags checked");
}

/// D(k) of the slowest modes of elastic rods (N = L = 40, sigma = 0.2,
/// T_b = 1) in a Kramers bath with friction `gamma`, over `time`, and the
/// hydrodynamic expectation at each k: the slow root of damped sound,
/// D(k) = Gamma(k)/k^2 -> D0/S(0) as k -> 0 with D0 = T_b/(m gamma) and
/// S(0) = (1 - rho sigma)^2 (paper Appendix A; theory::transport).
/// Returns (D, stderr, expected) for modes 1..=`modes`.
fn elastic_collective_diffusion(gamma: f64, time: f64, modes: usize) -> Vec<(f64, f64, f64)> {
    let p = Params {
        n: 40,
        length: 40.0,
        sigma: 0.2,
        restitution: 1.0,
        gamma,
        ..Params::default()
    };
    let c = Controls {
        warmup: 10.0,
        time,
        seed: 3,
        ..Controls::default()
    };
    let layout = run::layout(&p, &c).unwrap();
    let mut sc = Scattering::new(&layout, p.n, p.length, modes, 8, 20, 2.0);
    run::run(&p, &c, &mut [&mut sc as &mut dyn Observer], |_| true).unwrap();
    let r = sc.report(&p, &layout);
    let d = table(&r, "collective_diffusion");
    let s0 = rodgas::theory::percus_structure_factor_k0(p.density(), p.sigma);
    let d0 = rodgas::theory::diffusion_coefficient_free(&p);
    let c2 = rodgas::theory::transport::isothermal_sound_speed_squared(1.0, 1.0, s0);
    (0..modes)
        .map(|q| {
            let k = d.column("k").unwrap()[q];
            let expected = rodgas::theory::transport::density_relaxation_rate(k, gamma, c2) / (k * k);
            let (v, e) = (d.column("diffusion").unwrap()[q], d.column("stderr").unwrap()[q]);
            println!(
                "gamma {gamma}, k = {k:.4}: D = {v:.4} +- {e:.4}, hydrodynamic {expected:.4}, D0/S(0) = {:.4}, \
                 S(k) = {:.4} +- {:.4}, window {}..{} ({} lags)",
                d0 / s0,
                d.column("structure_factor").unwrap()[q],
                d.column("structure_factor_stderr").unwrap()[q],
                d.column("fit_start").unwrap()[q],
                d.column("fit_end").unwrap()[q],
                d.column("fit_lags").unwrap()[q]
            );
            (v, e, expected)
        })
        .collect()
}

/// Elastic rods at gamma = 2, slowest mode k = 2 pi/L = 0.157: D(k) against
/// D0/S(0) with the damped-sound correction (c k/gamma)^2 = 1%. The mode
/// relaxes in 1/(D k^2) = 52, so a run of 2e4 gives D to about 10%; the
/// relative bound is 4 such errors, and D0 without the 1/S(0) is 56% off.
#[test]
fn elastic_overdamped_collective_diffusion() {
    let (v, e, expected) = elastic_collective_diffusion(2.0, 20_000.0, 1)[0];
    let z = (v - expected) / e;
    assert!(z.abs() < 4.0, "D = {v} +- {e} vs {expected}: z = {z}");
    assert!((v / expected - 1.0).abs() < 0.3, "D = {v} vs {expected}");
    assert!(e < 0.12 * expected, "stderr {e} larger than expected");
}

/// As [`elastic_overdamped_collective_diffusion`] with 10 times the run
/// (about a minute) and the two slowest modes, to about 3%.
#[test]
#[ignore]
fn elastic_overdamped_collective_diffusion_long() {
    for (v, e, expected) in elastic_collective_diffusion(2.0, 200_000.0, 2) {
        let z = (v - expected) / e;
        assert!(z.abs() < 4.0, "D = {v} +- {e} vs {expected}: z = {z}");
        assert!((v / expected - 1.0).abs() < 0.1, "D = {v} vs {expected}");
    }
}

/// The equilibrium hard-rod start with its total momentum removed (the
/// centre of mass then stays at rest without bath; Maxwellian otherwise).
fn resting_equilibrium(p: &Params, seed: u64) -> State {
    let mut s = State::equilibrium(p, &Noise::new(seed));
    let mean = s.v.iter().sum::<f64>() / p.n as f64;
    s.v.iter_mut().for_each(|v| *v -= mean);
    s
}

/// Lebowitz–Percus: elastic rods without bath from a Maxwellian start at T
/// diffuse normally, R(t) = 2 D_coll t with D_coll = lambda sqrt(T/(2 pi m))
/// (paper Eq. (eq:fabia); theory::transport::lebowitz_percus_diffusion).
/// R(t)/(2t) at the lags in [20, 60] (tau_c = 0.8; the approach from the
/// ballistic start, R = 2 D t - c, leaves about -0.5% there) on a ring whose
/// crossing time L_free/<|v|> = 2e4 is long against them (finite-ring
/// corrections of order t <v^2>/(<|v|> L_free) < 0.5%).
#[test]
fn lebowitz_percus_diffusion() {
    let p = Params {
        n: 20_000,
        length: 20_000.0,
        sigma: 0.2,
        restitution: 1.0,
        gamma: 0.0,
        ..Params::default()
    };
    let c = Controls {
        warmup: 0.0,
        time: 3200.0,
        seed: 9,
        ..Controls::default()
    };
    let layout = run::layout(&p, &c).unwrap();
    let mut msd = Msd::new(&layout, p.n, 8, 1);
    let start = resting_equilibrium(&p, c.seed);
    let realized = start.v.iter().map(|v| v.abs()).sum::<f64>() / p.n as f64;
    println!(
        "realized <|v|> = {realized}, Maxwellian {}",
        (2.0 / PI).sqrt()
    );
    let mut engine: Engine<BucketQueue> =
        Engine::from_state(&p, &c, start, BucketQueue::default()).unwrap();
    for k in 0..layout.production_steps() {
        let tot = engine.step().unwrap();
        let mut info = step_info(k, &layout);
        info.n_collisions = tot.collisions;
        msd.observe(engine.state(), &info);
    }
    let r = msd.report(&p, &layout);
    let t = table(&r, "msd");
    let (ts, rs, es): (Vec<f64>, Vec<f64>, Vec<f64>) = (0..t.rows())
        .filter(|&i| (5.0..=500.0).contains(&t.column("t").unwrap()[i]))
        .map(|i| {
            (
                t.column("t").unwrap()[i],
                t.column("msd").unwrap()[i],
                t.column("stderr").unwrap()[i],
            )
        })
        .fold(
            (vec![], vec![], vec![]),
            |(mut a, mut b, mut c), (x, y, z)| {
                a.push(x);
                b.push(y);
                c.push(z);
                (a, b, c)
            },
        );
    // Elastic collisions exchange velocities, so the set of velocities is
    // the initial one forever: D_coll = lambda <|v|>/2 with the realized
    // mean speed (0.2% above the Maxwellian's at this seed).
    let exact = 0.5 * p.mean_free_path() * realized;
    let maxwell =
        rodgas::theory::transport::lebowitz_percus_diffusion(p.mean_free_path(), 1.0, 1.0);
    println!("D_coll = {exact:.5} (Maxwellian {maxwell:.5})");
    let mut checked = 0;
    for i in 0..ts.len() {
        let (d, e) = (rs[i] / (2.0 * ts[i]), es[i] / (2.0 * ts[i]));
        println!("t = {:7.2}  R/(2t) = {d:.5} +- {e:.5}", ts[i]);
        if !(20.0..=60.0).contains(&ts[i]) {
            continue;
        }
        assert!(
            ((d - exact) / e).abs() < 4.0,
            "t = {}: R/2t = {d} +- {e} vs {exact}",
            ts[i]
        );
        assert!(
            (d / exact - 1.0).abs() < 0.03,
            "t = {}: R/2t = {d} vs {exact}",
            ts[i]
        );
        checked += 1;
    }
    assert!(checked >= 4);
}

/// Elastic rods in a Kramers bath: the centre of mass is an
/// Ornstein-Uhlenbeck process with N m <V^2> = T_b (collisions conserve
/// momentum), and m (1/N) sum (v - V)^2 = T_b (N - 1)/N, exactly
/// (equipartition over the N - 1 internal and the one centre-of-mass
/// degrees of freedom of the equilibrium gas); each c_i is Gaussian, so
/// <c^4>/<c^2>^2 = 3.
#[test]
fn com_frame_of_elastic_rods() {
    let p = Params {
        n: 20,
        length: 20.0,
        restitution: 1.0,
        gamma: 1.0,
        ..Params::default()
    };
    let c = Controls {
        warmup: 10.0,
        time: 4000.0,
        seed: 2,
        ..Controls::default()
    };
    let layout = run::layout(&p, &c).unwrap();
    let mut com = ComFrame::new(&layout, 6.0, 60, 10);
    run::run(&p, &c, &mut [&mut com as &mut dyn Observer], |_| true).unwrap();
    let r = com.report(&p, &layout);
    let n = p.n as f64;
    for (name, exact) in [
        ("temperature_com_frame", (n - 1.0) / n),
        ("centre_of_mass_temperature", 1.0),
        ("kurtosis_com_frame", 3.0),
    ] {
        let e = scalar(&r, name);
        println!("{name}: {} +- {} (exact {exact})", e.mean, e.stderr);
        assert!(e.z(exact).abs() < 4.0, "{name}: {e:?} vs {exact}");
        assert!(
            (e.mean / exact - 1.0).abs() < 0.1,
            "{name}: {e:?} vs {exact}"
        );
    }
}
