//! Tier 3 of docs/testing.md for the observers: runs of the real engine with fixed
//! seeds, checked against closed forms with a z-score against the measured
//! (block) standard error plus a relative bound. Elastic rods in a Kramers
//! bath are an equilibrium hard-rod gas (docs/physics.md §4), free rods are
//! independent Ornstein-Uhlenbeck particles. The closed forms are written
//! here, independently of `theory.rs`.
//!
//! The fast tests run in a few seconds (release). The long ones are
//! `#[ignore]`d; run them with
//! `cargo test --release -p rodgas --test observers_physics -- --ignored --nocapture`.

// Reference computations index several parallel arrays by bin or lag.
#![allow(clippy::needless_range_loop)]

use rodgas::observe::ObserverConfig;
use rodgas::results::{Observable, Table, TableKind};
use rodgas::run::RunOutcome;
use rodgas::stats::max_z_bonferroni;
use rodgas::theory::percus_structure_factor;
use rodgas::{run, Controls, Estimate, Params};
use std::f64::consts::PI;

struct Run {
    out: RunOutcome,
}

impl Run {
    /// A run of `run::run`, which starts from an equilibrium hard-rod
    /// configuration (`State::equilibrium`: gaps a uniform partition of F,
    /// Maxwellian velocities at T_b). That matters for the large rings: their
    /// slowest density modes relax in L^2/(4 pi^2 D) ~ 3200 at N = L = 1000
    /// (D = D0/S(0)), longer than any affordable warm-up, and a lattice start
    /// would leave them underpopulated (S(k -> 0) = 0 on the lattice), which
    /// lowers S(k) at small k and R(t) at long lags.
    fn new(p: &Params, c: &Controls, cfg: &ObserverConfig) -> Self {
        let out = run::run_configured(p, c, cfg, |_| true).unwrap();
        assert!(out.run.complete);
        Self { out }
    }

    fn table(&self, kind: TableKind) -> &Table {
        self.out
            .table(kind)
            .unwrap_or_else(|| panic!("no table {kind}"))
    }

    fn col(&self, table: TableKind, col: &str) -> Vec<f64> {
        self.table(table).column(col).unwrap().to_vec()
    }

    fn scalar(&self, o: Observable) -> Estimate {
        self.out.get(o).unwrap_or_else(|| panic!("no scalar {o}"))
    }
}

/// |value - expected| < z_max stderr and, when `rel` is given, < rel
/// |expected| (HOOMD's assert_close).
fn assert_close(what: &str, value: f64, stderr: f64, expected: f64, z_max: f64, rel: Option<f64>) {
    let z = (value - expected) / stderr;
    assert!(
        stderr > 0.0 && stderr.is_finite(),
        "{what}: bad stderr {stderr}"
    );
    assert!(
        z.abs() < z_max,
        "{what}: {value} ± {stderr} vs {expected}, z = {z:.2}"
    );
    if let Some(rel) = rel {
        assert!(
            ((value - expected) / expected).abs() < rel,
            "{what}: {value} vs {expected}, relative error above {rel}"
        );
    }
}

/// Summary of z-scores over many points: max |z| and mean z^2.
fn z_summary(what: &str, z: &[f64]) -> (f64, f64) {
    let max = z.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let chi2 = z.iter().map(|x| x * x).sum::<f64>() / z.len() as f64;
    eprintln!(
        "{what}: {} points, max |z| = {max:.2}, mean z^2 = {chi2:.3}",
        z.len()
    );
    (max, chi2)
}

/// Exact S(k_n), k_n = 2 pi n/L, of N hard rods on a ring (canonical
/// ensemble): the N gaps are a uniform partition of F = L - N sigma, so the
/// distance from a rod to its m-th right neighbour is m sigma + F B_m with
/// B_m ~ Beta(m, N-m), whose characteristic function is Kummer's
/// 1F1(m; N; i k F). Hence S(k) = 1 + sum_{m=1}^{N-1} Re[e^{i k m sigma}
/// 1F1(m; N; i k F)]. Series summed directly (fine for k F up to ~30).
fn finite_n_structure_factor(n_rods: usize, length: f64, sigma: f64, mode: usize) -> f64 {
    let k = 2.0 * PI * mode as f64 / length;
    let z = k * (length - n_rods as f64 * sigma);
    let nn = n_rods as f64;
    let mut s = 1.0;
    for m in 1..n_rods {
        // 1F1(m; N; i z) = sum_s (m)_s/(N)_s (i z)^s / s!
        let (mut re, mut im) = (0.0, 0.0);
        let (mut tr, mut ti) = (1.0, 0.0);
        let mut j = 0.0;
        loop {
            re += tr;
            im += ti;
            // term *= (m + j)/(N + j) * i z / (j + 1)
            let f = (m as f64 + j) / (nn + j) * z / (j + 1.0);
            let (nr, ni) = (-ti * f, tr * f);
            tr = nr;
            ti = ni;
            j += 1.0;
            if j > z && tr.abs() + ti.abs() < 1e-18 {
                break;
            }
        }
        let (c, sn) = ((k * m as f64 * sigma).cos(), (k * m as f64 * sigma).sin());
        s += c * re - sn * im;
    }
    s
}

/// Bin average over [a, b] of the pdf of one gap g = dx - sigma of N rods
/// on a ring, (N-1)/F (1 - g/F)^{N-2} (docs/physics.md §4: the gaps are a uniform
/// partition of F into N parts).
fn finite_n_spacing_bin(n: usize, free: f64, a: f64, b: f64) -> f64 {
    let cdf_c = |g: f64| (1.0 - (g / free).clamp(0.0, 1.0)).powi(n as i32 - 1);
    (cdf_c(a) - cdf_c(b)) / (b - a)
}

/// Bin average of the Maxwellian at temperature t (mass m) over [a, b]
/// (midpoint rule on 64 sub-intervals).
fn maxwell_bin(t: f64, m: f64, a: f64, b: f64) -> f64 {
    let var = t / m;
    let k = 64;
    let h = (b - a) / k as f64;
    (0..k)
        .map(|i| {
            let v = a + (i as f64 + 0.5) * h;
            (-v * v / (2.0 * var)).exp() / (2.0 * PI * var).sqrt()
        })
        .sum::<f64>()
        / k as f64
}

fn elastic(n: usize, length: f64) -> Params {
    Params {
        n,
        length,
        restitution: 1.0,
        ..Params::default()
    }
}

/// Checks shared by the fast and the long elastic runs.
fn check_elastic_distributions(p: &Params, run: &Run, spacing_rel: f64) {
    let t = p.bath_temperature;
    let m = p.mass;
    // Velocity pdf: Maxwellian at T_b, moments 0, T/m, 0, 3 (T/m)^2.
    let moments = [0.0, t / m, 0.0, 3.0 * (t / m).powi(2)];
    let names = [
        Observable::VelocityMoment1,
        Observable::VelocityMoment2,
        Observable::VelocityMoment3,
        Observable::VelocityMoment4,
    ];
    for (k, &want) in moments.iter().enumerate() {
        let e = run.scalar(names[k]);
        eprintln!(
            "<v^{}> = {:.5} ± {:.5} (exact {want})",
            k + 1,
            e.mean,
            e.stderr
        );
        let rel = if want != 0.0 { Some(0.02) } else { None };
        assert_close(&format!("<v^{}>", k + 1), e.mean, e.stderr, want, 6.0, rel);
    }
    let kurt = run.scalar(Observable::Kurtosis);
    eprintln!("kurtosis = {:.4} ± {:.4}", kurt.mean, kurt.stderr);
    assert_close("kurtosis", kurt.mean, kurt.stderr, 3.0, 6.0, Some(0.02));
    let (v, pdf, err) = (
        run.col(TableKind::VelocityPdf, "v"),
        run.col(TableKind::VelocityPdf, "pdf"),
        run.col(TableKind::VelocityPdf, "stderr"),
    );
    let w = v[1] - v[0];
    let mut z = Vec::new();
    for i in 0..v.len() {
        let want = maxwell_bin(t, m, v[i] - w / 2.0, v[i] + w / 2.0);
        // Bins with at least ~1% of the peak density have well-defined errors.
        if want > 0.01 / (2.0 * PI * t / m).sqrt() {
            z.push((pdf[i] - want) / err[i]);
            if v[i].abs() < (t / m).sqrt() {
                // Central bins: a z-score bound plus a relative bound. Their
                // errors are ~0.7% here, so the relative bound is a gross-error
                // guard; a 2% bound was ~3 sigma and failed by chance in one of
                // ~20 bins for some seeds.
                assert!(
                    ((pdf[i] - want) / err[i]).abs() < 5.0 && (pdf[i] / want - 1.0).abs() < 0.05,
                    "P(v = {}) {} ± {} vs {want}",
                    v[i],
                    pdf[i],
                    err[i]
                );
            }
        }
    }
    let (max, chi2) = z_summary("velocity pdf vs Maxwellian", &z);
    assert!(max < 6.0 && chi2 < 2.0);
    let gauss = run.col(TableKind::VelocityPdf, "gaussian");
    let i0 = v.len() / 2;
    assert!((gauss[i0] / maxwell_bin(t, m, v[i0] - w / 2.0, v[i0] + w / 2.0) - 1.0).abs() < 0.02);

    // Spacing pdf: finite-N exact form, bin by bin.
    let (dx, pdf, err) = (
        run.col(TableKind::SpacingPdf, "dx"),
        run.col(TableKind::SpacingPdf, "pdf"),
        run.col(TableKind::SpacingPdf, "stderr"),
    );
    let w = dx[1] - dx[0];
    let free = p.free_length();
    let lambda = p.mean_free_path();
    let mut z = Vec::new();
    for i in 0..dx.len() {
        let (a, b) = (dx[i] - w / 2.0 - p.sigma, dx[i] + w / 2.0 - p.sigma);
        let want = finite_n_spacing_bin(p.n, free, a, b);
        if want * lambda > 1e-3 {
            z.push((pdf[i] - want) / err[i]);
        }
        if a < lambda {
            assert!(
                (pdf[i] / want - 1.0).abs() < spacing_rel,
                "P(dx = {}) = {} vs {want}",
                dx[i],
                pdf[i]
            );
        }
    }
    let (max, chi2) = z_summary("spacing pdf vs finite-N form", &z);
    assert!(max < 6.0 && chi2 < 2.0);

    // S_v(k) flat at T_b/m (independent Maxwellian velocities).
    let (s_v, err) = (
        run.col(TableKind::VelocityStructure, "s_v"),
        run.col(TableKind::VelocityStructure, "stderr"),
    );
    let z: Vec<f64> = s_v.iter().zip(&err).map(|(s, e)| (s - t / m) / e).collect();
    let (max, chi2) = z_summary("S_v(k) vs T_b/m", &z);
    assert!(max < 6.0 && chi2 < 2.0);
    let mean = s_v.iter().sum::<f64>() / s_v.len() as f64;
    assert!((mean / (t / m) - 1.0).abs() < 0.01, "mean S_v = {mean}");

    // Mean time between two collisions of one rod: the inverse of the
    // per-rod collision frequency 2 (N-1)/F sqrt(T/(pi m)) (contact density
    // of a gap times the mean approach speed, two rods per collision).
    let want = free / (2.0 * (p.n as f64 - 1.0)) * (PI * m / t).sqrt();
    let e = run.scalar(Observable::MeanCollisionInterval);
    eprintln!(
        "mean collision interval {:.5} ± {:.5} vs {want:.5}",
        e.mean, e.stderr
    );
    assert_close(
        "mean_collision_interval",
        e.mean,
        e.stderr,
        want,
        6.0,
        Some(0.02),
    );
}

/// N = 40 elastic rods, L = 40 (paper's common parameters otherwise): the
/// distributions, S_v(k), and S(k) at the smallest k against the exact
/// finite-N form (the small-k modes relax in 1/(D k^2) ~ 5, D = D0/S(0) = 7.8,
/// so a run of 8000 holds ~1000 independent samples of them).
#[test]
fn elastic_small_system_matches_exact_hard_rod_forms() {
    let p = elastic(40, 40.0);
    let c = Controls {
        warmup: 200.0,
        time: 8000.0,
        seed: 2024,
        ..Controls::default()
    };
    let run = Run::new(&p, &c, &ObserverConfig::all());
    check_elastic_distributions(&p, &run, 0.02);
    let (k, s, err) = (
        run.col(TableKind::StructureFactor, "k"),
        run.col(TableKind::StructureFactor, "s"),
        run.col(TableKind::StructureFactor, "stderr"),
    );
    assert!(k.last().unwrap() * p.sigma >= 4.0 * PI - 1e-9);
    for n in 1..=4 {
        let exact = finite_n_structure_factor(p.n, p.length, p.sigma, n);
        let i = n - 1;
        eprintln!(
            "S(k_{n} = {:.4}) = {:.4} ± {:.4}; exact (N = {}) {exact:.4}; Percus {:.4}",
            k[i],
            s[i],
            err[i],
            p.n,
            percus_structure_factor(k[i], p.density(), p.sigma)
        );
        assert_close(&format!("S(k_{n})"), s[i], err[i], exact, 6.0, Some(0.15));
    }
}

/// Free rods: independent Ornstein-Uhlenbeck particles, R(t) = 2 (T_b/(m
/// gamma)) (t - (1 - e^{-gamma t})/gamma) (docs/physics.md §4), at every lag whose
/// error is well determined. The scheme's O(gamma dt) ~ 1e-3 deviation is
/// below the errors.
///
/// Statistic: the largest |z| over the K tested lags against the Bonferroni
/// critical value: family-wise false-alarm probability 1e-3 split over the
/// K lags, each z taken as Student t with its jackknife degrees of freedom
/// (`stats::max_z_bonferroni`; 4.96 at 31 dof for K = 42). The lags'
/// estimates come from one trajectory and are strongly positively
/// correlated (at short lags R = <v^2> t^2 to O(gamma t), so they all carry
/// the same temperature fluctuation and share one z), so the mean z^2 over
/// lags keeps roughly the spread of a single z^2 instead of shrinking as
/// 1/K: the former bound "mean z^2 < 3" failed for 2-3 seeds in 20 with
/// correct physics. The union bound behind Bonferroni holds for any
/// correlation. Only lags whose error rests on at least `MIN_GROUPS` = 8
/// groups of blocks are tested (lags up to ~t_obs/8): with G groups the
/// jackknife error is itself uncertain by ~1/sqrt(2(G-1)) (27% at G = 8),
/// which the Student-t quantile with G - 1 dof accounts for; below 8 groups
/// the threshold would be too wide to test anything. Plus a relative bound
/// of 3% at the lags where the run pins R down to a fifth of it.
///
/// The run (t_obs = 8000) is long enough that the test has power: measured
/// over seeds 1-20 it passes 20/20 (with either kick generator of the
/// engine), and fails 20/20 with the exact form scaled by 1.03 or 0.97
/// (|z| ~ 7-14 at short lags) or with gamma off by 10% in it (|z| ~ 7-12
/// at gamma t ~ 3-6); with a 2% scale it fails 19/20.
#[test]
fn free_rods_msd_matches_ornstein_uhlenbeck_at_all_lags() {
    const MIN_GROUPS: f64 = 8.0;
    const ALPHA: f64 = 1e-3;
    let p = Params {
        n: 100,
        length: 100.0,
        collisions: false,
        ..Params::default()
    };
    let c = Controls {
        warmup: 50.0,
        time: 8000.0,
        seed: 99,
        ..Controls::default()
    };
    let cfg = ObserverConfig::scalars_only().switched_on(&["msd"]);
    let run = Run::new(&p, &c, &cfg);
    let (t, r, err, groups) = (
        run.col(TableKind::Msd, "t"),
        run.col(TableKind::Msd, "msd"),
        run.col(TableKind::Msd, "stderr"),
        run.col(TableKind::Msd, "error_groups"),
    );
    let d0 = p.bath_temperature / (p.mass * p.gamma);
    let exact = |t: f64| 2.0 * d0 * (t + (-p.gamma * t).exp_m1() / p.gamma);
    let dt = run::layout(&p, &c).unwrap().dt;
    assert!((t[0] - dt).abs() < 1e-12, "first lag is the bath step");
    assert!(
        *t.last().unwrap() > 0.5 * c.time,
        "lags reach the run length"
    );
    let mut z = Vec::new();
    let mut tested = Vec::new();
    for i in 0..t.len() {
        eprintln!(
            "t = {:9.4}: R = {:.5e} ± {:.1e} ({:2} groups)  exact {:.5e}  z = {:.2}",
            t[i],
            r[i],
            err[i],
            groups[i],
            exact(t[i]),
            (r[i] - exact(t[i])) / err[i]
        );
        if groups[i] >= MIN_GROUPS {
            assert!(err[i] > 0.0 && err[i].is_finite(), "error at t = {}", t[i]);
            z.push(((r[i] - exact(t[i])) / err[i], groups[i] as u32 - 1));
            tested.push(i);
        }
    }
    assert!(z.len() >= 30, "{} lags with an error", z.len());
    let m = max_z_bonferroni(&z, ALPHA).unwrap();
    eprintln!(
        "free R(t) vs OU: {} lags, max |z| = {:.2}; worst z = {:.2} at t = {:.4} ({} dof), Bonferroni threshold {:.2}",
        m.count, m.max_abs_z, m.z, t[tested[m.worst]], m.dof, m.threshold
    );
    assert!(
        m.pass,
        "free R(t): z = {:.2} at t = {} beyond {:.2}",
        m.z, t[tested[m.worst]], m.threshold
    );
    // Relative bound (a guard against errors that are too large to catch a
    // deviation) at the lags where the run pins R down to a fifth of it:
    // here those up to gamma t ~ 2, through the ballistic regime and the
    // crossover.
    let rel = 0.03;
    let mut pinned = 0;
    let mut worst_rel = 0.0f64;
    for i in 0..t.len() {
        if err[i] < rel / 5.0 * r[i] {
            let d = r[i] / exact(t[i]) - 1.0;
            assert!(d.abs() < rel, "R({}) = {} vs {}", t[i], r[i], exact(t[i]));
            worst_rel = if d.abs() > worst_rel.abs() {
                d
            } else {
                worst_rel
            };
            pinned += 1;
        }
    }
    eprintln!("relative bound {rel} at {pinned} lags, worst R/exact - 1 = {worst_rel:+.4}");
    assert!(
        pinned >= 20,
        "only {pinned} lags with errors below {}",
        rel / 5.0
    );
    // Short lags are ballistic: R = T_b/m t^2 to O(gamma t).
    assert!((r[0] / (dt * dt) - 1.0).abs() < 0.02);
}

/// Free rods: spacings of the sorted ring positions of N independent
/// uniform points, (N-1)/L (1 - d/L)^{N-2}; and S(k) = 1 (no correlations).
#[test]
fn free_rods_spacing_and_structure_are_ideal() {
    let p = Params {
        n: 100,
        length: 100.0,
        collisions: false,
        ..Params::default()
    };
    let c = Controls {
        warmup: 50.0,
        time: 1000.0,
        seed: 5,
        ..Controls::default()
    };
    let cfg = ObserverConfig::scalars_only().switched_on(&["spacing_pdf", "structure_factor"]);
    let run = Run::new(&p, &c, &cfg);
    let (dx, pdf, err) = (
        run.col(TableKind::SpacingPdf, "dx"),
        run.col(TableKind::SpacingPdf, "pdf"),
        run.col(TableKind::SpacingPdf, "stderr"),
    );
    assert!(dx[0] > 0.0 && dx[0] < p.sigma, "free spacings start at 0");
    let w = dx[1] - dx[0];
    let mut z = Vec::new();
    for i in 0..dx.len() {
        let want = finite_n_spacing_bin(p.n, p.length, dx[i] - w / 2.0, dx[i] + w / 2.0);
        if want > 1e-3 {
            z.push((pdf[i] - want) / err[i]);
        }
    }
    let (max, chi2) = z_summary("free spacing pdf", &z);
    assert!(max < 6.0 && chi2 < 2.0);
    let (s, err) = (
        run.col(TableKind::StructureFactor, "s"),
        run.col(TableKind::StructureFactor, "stderr"),
    );
    let z: Vec<f64> = s.iter().zip(&err).map(|(s, e)| (s - 1.0) / e).collect();
    let (max, chi2) = z_summary("free S(k) vs 1", &z);
    assert!(max < 6.0 && chi2 < 2.0);
}

/// N = 1000, L = 1000 elastic (the paper's figures' state point at r = 1):
/// S(k) against Percus at every k that relaxes within a block (k >= 0.3,
/// 1/(D k^2) < 1.5), and at the smallest k (relaxation time ~ 3200 >> block,
/// so only a loose check), plus the distributions. About a minute.
#[test]
#[ignore]
fn elastic_large_system_structure_factor_matches_percus() {
    let p = elastic(1000, 1000.0);
    let c = Controls {
        warmup: 500.0,
        time: 5000.0,
        seed: 31,
        ..Controls::default()
    };
    let run = Run::new(&p, &c, &ObserverConfig::all());
    check_elastic_distributions(&p, &run, 0.01);
    let (k, s, err) = (
        run.col(TableKind::StructureFactor, "k"),
        run.col(TableKind::StructureFactor, "s"),
        run.col(TableKind::StructureFactor, "stderr"),
    );
    let rho = p.density();
    let fast: Vec<usize> = (0..k.len()).filter(|&i| k[i] >= 0.3).collect();
    let z: Vec<f64> = fast
        .iter()
        .map(|&i| (s[i] - percus_structure_factor(k[i], rho, p.sigma)) / err[i])
        .collect();
    let (max, chi2) = z_summary("S(k) vs Percus, k >= 0.3", &z);
    assert!(max < 6.0 && chi2 < 1.5);
    // Bands of 100 neighbouring modes (one mode has ~3% noise here): the
    // band mean within 6 standard errors and 1% of Percus.
    for band in fast.chunks(100) {
        let n = band.len() as f64;
        let mean = band.iter().map(|&i| s[i]).sum::<f64>() / n;
        let want = band
            .iter()
            .map(|&i| percus_structure_factor(k[i], rho, p.sigma))
            .sum::<f64>()
            / n;
        let e = band.iter().map(|&i| err[i] * err[i]).sum::<f64>().sqrt() / n;
        let what = format!(
            "S over k in [{:.3}, {:.3}]",
            k[band[0]],
            k[*band.last().unwrap()]
        );
        if band[0] % 1000 < 100 {
            eprintln!("{what}: {mean:.5} ± {e:.5} vs Percus {want:.5}");
        }
        assert_close(&what, mean, e, want, 6.0, Some(0.01));
    }
    let s0 = percus_structure_factor(k[0], rho, p.sigma);
    let mean5 = s[..5].iter().sum::<f64>() / 5.0;
    let err5 = (err[..5].iter().map(|e| e * e).sum::<f64>()).sqrt() / 5.0;
    eprintln!(
        "S at the 5 smallest k: {mean5:.4} ± {err5:.4} (block error, underestimated); Percus {s0:.4}"
    );
    assert!((mean5 / s0 - 1.0).abs() < 0.3);
}

/// Elastic single file, N = 1000, L = 1000: R(t) tends to Harris's
/// 2 lambda sqrt(D0 t/pi), D0 = T_b/(m gamma) (paper Eq. singlefile;
/// T. E. Harris, J. Appl. Prob. 2, 323 (1965)) for 1/gamma, tau_c << t <<
/// L^2/(4 pi^2 D). Reference: the same law with the free (ghost) OU mean-square
/// displacement W(t) = 2 D0 (t - (1 - e^{-gamma t})/gamma) in place of
/// 2 D0 t, R = 2 lambda sqrt(W/(2 pi)) (hard rods map onto points on a ring
/// of length F, and elastic equal-mass points onto independent ghosts whose
/// labels are swapped; Kollmann, PRL 90, 180602 (2003); Burkhardt, J. Stat.
/// Phys. 177, 806 (2019) for Langevin dynamics); it is Harris's law times
/// 1 - 1/(2 gamma t) + ..., and neglects corrections of relative order
/// lambda/sqrt(W) (a few % at t ~ 50, below 1% beyond t ~ 1000). Checked
/// at t >= 50 (gamma t >= 10); measured (seed 77, t_obs = 20000): R/ghost
/// = 0.97-0.99 from t = 26 to 210 (± 1-2.5%), 1.01 ± 0.04 at t = 419;
/// beyond t ~ 1000 the ring is felt and the errors rest on few groups (a
/// run with the former hand-written loop gave 1.15 ± 0.08 at t = 1678,
/// this one 0.90 ± 0.09).
/// Starts from an equilibrium configuration (see `Run::new`).
/// About two minutes.
#[test]
#[ignore]
fn elastic_single_file_msd_approaches_harris() {
    let p = elastic(1000, 1000.0);
    let c = Controls {
        warmup: 200.0,
        time: 20000.0,
        seed: 77,
        ..Controls::default()
    };
    let cfg = ObserverConfig::scalars_only().switched_on(&["msd"]);
    let run = Run::new(&p, &c, &cfg);
    let (t, r, err) = (
        run.col(TableKind::Msd, "t"),
        run.col(TableKind::Msd, "msd"),
        run.col(TableKind::Msd, "stderr"),
    );
    let lambda = p.mean_free_path();
    let d0 = p.bath_temperature / (p.mass * p.gamma);
    let harris = |t: f64| 2.0 * lambda * (d0 * t / PI).sqrt();
    let ghost = |t: f64| {
        let w = 2.0 * d0 * (t + (-p.gamma * t).exp_m1() / p.gamma);
        2.0 * lambda * (w / (2.0 * PI)).sqrt()
    };
    // The ring is felt when sqrt(D t) nears L/(2 pi), D = D0/S(0),
    // S(0) = (1 - rho sigma)^2: R then crosses over to the centre-of-mass
    // diffusion 2 D0 t/N. Checked up to a fifth of that time (~650).
    let s0 = (1.0 - p.density() * p.sigma).powi(2);
    let t_ring = 0.2 * (p.length / (2.0 * PI)).powi(2) * s0 / d0;
    let mut checked = 0;
    for i in 0..t.len() {
        eprintln!(
            "t = {:9.2}: R = {:.4e} ± {:.1e}; R/Harris {:.4}; R/ghost form {:.4}",
            t[i],
            r[i],
            err[i],
            r[i] / harris(t[i]),
            r[i] / ghost(t[i])
        );
        // z-score at every lag with an error; the 5% relative bound where
        // the run pins R down to 1.5% (at longer lags the error rests on 4
        // to 8 groups of blocks and is itself uncertain by ~40%).
        if t[i] >= 50.0 && t[i] <= t_ring && err[i].is_finite() {
            let rel = (err[i] < 0.015 * r[i]).then_some(0.05);
            assert_close(&format!("R({})", t[i]), r[i], err[i], ghost(t[i]), 6.0, rel);
            checked += usize::from(rel.is_some());
        }
    }
    assert!(checked >= 3);
}
