//! The ten figures and the checks, as functions of the saved results.
//!
//! Every figure is a [`FigureSpec`] (data + styling, written as PNG, SVG,
//! CSV and JSON) built from the points' `summary.json` and tables; every
//! simulation-vs-theory comparison becomes a [`Check`]. "exact" checks are
//! closed forms that hold exactly for elastic rods in a bath (an equilibrium
//! hard-rod gas, DESIGN §4); "approximate" ones test the paper's mean-field
//! formulas and qualitative claims, which are expected to hold only roughly.

use super::plan::{self, Preset, DENSITY_L, RESTITUTIONS};
use crate::sweep::PointResult;
use anyhow::{anyhow, Result};
use rodgas::observe::Table;
use rodgas::stats::max_z_bonferroni;
use rodgas::{theory, Estimate, Params};
use rodgas_plot::{
    Axis, Check, CheckKind, FigureSpec, Legend, Marker, Panel, Scale, Series, SeriesKind,
};
use std::collections::HashMap;

/// z beyond which an exact check fails.
pub const EXACT_Z: f64 = 4.0;

/// The finished points, by name.
pub struct Data {
    points: HashMap<String, PointResult>,
    pub preset: Preset,
}

fn color_of(r: f64) -> usize {
    if r == 1.0 {
        0
    } else if r == 0.8 {
        4
    } else {
        1
    }
}
fn marker_of(r: f64) -> Marker {
    if r == 1.0 {
        Marker::Circle
    } else if r == 0.8 {
        Marker::Square
    } else {
        Marker::TriangleUp
    }
}

/// The one style of simulation data at restitution r in every figure: its
/// colour ([`color_of`]) and marker ([`marker_of`]).
trait RestitutionStyle {
    fn restitution_style(self, r: f64) -> Self;
}

impl RestitutionStyle for Series {
    fn restitution_style(self, r: f64) -> Series {
        self.color(color_of(r)).marker(marker_of(r))
    }
}

fn r_label(r: f64) -> String {
    if r == 1.0 {
        "r = 1 (elastic)".into()
    } else {
        format!("r = {r}")
    }
}

impl Data {
    pub fn new(
        results: Vec<PointResult>,
        specs: &[crate::point::PointSpec],
        preset: Preset,
    ) -> Self {
        let points = results
            .into_iter()
            .map(|r| (specs[r.index].name.clone(), r))
            .collect();
        Self { points, preset }
    }

    fn point(&self, name: &str) -> Result<&PointResult> {
        self.points
            .get(name)
            .ok_or_else(|| anyhow!("point {name} has no result"))
    }

    fn obs(&self, name: &str, key: &str) -> Result<Estimate> {
        let p = self.point(name)?;
        let o = p
            .summary
            .observables
            .get(key)
            .ok_or_else(|| anyhow!("point {name} has no observable {key}"))?;
        Ok(Estimate::new(o.mean, o.stderr))
    }

    fn params(&self, name: &str) -> Result<Params> {
        Ok(self.point(name)?.summary.params.clone())
    }

    fn table(&self, name: &str, table: &str) -> Result<Table> {
        self.point(name)?.table(table)
    }
}

fn col(t: &Table, name: &str) -> Result<Vec<f64>> {
    t.column(name)
        .map(|c| c.to_vec())
        .ok_or_else(|| anyhow!("table {} has no column {name}", t.name))
}

/// Keep rows where `keep(x, y, err)`.
fn filter3(
    x: &[f64],
    y: &[f64],
    e: &[f64],
    keep: impl Fn(f64, f64, f64) -> bool,
) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut out = (Vec::new(), Vec::new(), Vec::new());
    for i in 0..x.len() {
        if keep(x[i], y[i], e[i]) {
            out.0.push(x[i]);
            out.1.push(y[i]);
            out.2.push(e[i]);
        }
    }
    out
}

/// Fit a log y axis to the data: from a third of the smallest value that
/// stands clear of its error bar (bins with one or two entries would
/// otherwise stretch the axis down to nothing) to twice the largest value;
/// theory curves are cut where they leave that range.
fn fit_log_y(mut panel: Panel) -> Panel {
    if panel.y.scale != Scale::Log {
        return panel;
    }
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    for s in &panel.series {
        if let (SeriesKind::Points | SeriesKind::LineMarkers, Some(e)) = (s.kind, &s.yerr) {
            for (y, e) in s.y.iter().zip(e) {
                if *y > 0.0 && *y > 2.0 * e && y.is_finite() {
                    lo = lo.min(*y);
                }
                if y.is_finite() {
                    hi = hi.max(*y + if e.is_finite() { *e } else { 0.0 });
                }
            }
        }
    }
    if !(lo.is_finite() && hi > lo) {
        return panel;
    }
    let (lo, hi) = (lo / 3.0, hi * 2.0);
    panel.y.range = Some([lo, hi]);
    for s in &mut panel.series {
        if matches!(
            s.kind,
            SeriesKind::Line | SeriesKind::Dashed | SeriesKind::Guide
        ) {
            let keep: Vec<bool> =
                s.y.iter()
                    .map(|y| *y >= lo * 0.999 && *y <= hi * 1.001)
                    .collect();
            let mut k = keep.iter();
            s.x.retain(|_| *k.next().unwrap());
            let mut k = keep.iter();
            s.y.retain(|_| *k.next().unwrap());
        }
    }
    panel
}

fn exact(name: &str, fig: &str, e: Estimate, theory: f64) -> Check {
    Check::new(
        name,
        fig,
        CheckKind::Exact,
        e.mean,
        e.stderr,
        theory,
        EXACT_Z,
    )
}

/// An approximate check: passes when the relative deviation is within `rel`.
fn approx(name: &str, fig: &str, e: Estimate, theory: f64, rel: f64, note: &str) -> Check {
    let ok = ((e.mean - theory) / theory).abs() <= rel;
    Check::new(
        name,
        fig,
        CheckKind::Approximate,
        e.mean,
        e.stderr,
        theory,
        f64::INFINITY,
    )
    .pass(ok)
    .note(&format!(
        "{note} (pass: within {:.0}% of the formula)",
        rel * 100.0
    ))
}

/// A qualitative claim: `value` exceeds `threshold` by more than 2 standard errors.
fn exceeds(name: &str, fig: &str, e: Estimate, threshold: f64, note: &str) -> Check {
    Check::new(
        name,
        fig,
        CheckKind::Approximate,
        e.mean,
        e.stderr,
        threshold,
        f64::INFINITY,
    )
    .pass(e.mean - 2.0 * e.stderr > threshold)
    .note(&format!("{note} (pass: value > reference + 2 stderr)"))
}

fn ratio(a: Estimate, b: Estimate) -> Estimate {
    let m = a.mean / b.mean;
    Estimate::new(
        m,
        m.abs() * ((a.stderr / a.mean).powi(2) + (b.stderr / b.mean).powi(2)).sqrt(),
    )
}

/// Mean squared z-score of (value, err) rows against `f`. With errors
/// estimated from B blocks each z follows Student's t with nu = B - 1 degrees
/// of freedom, so the expectation is nu/(nu - 2), not 1, and one term has
/// variance 2 nu^2 (nu - 1)/((nu - 2)^2 (nu - 4)). Returns (mean z^2,
/// its expectation with the standard error for independent rows, rows used).
fn chi2(
    x: &[f64],
    y: &[f64],
    e: &[f64],
    blocks: usize,
    f: impl Fn(f64) -> f64,
) -> (Estimate, f64, usize) {
    let mut s = 0.0;
    let mut n = 0usize;
    for i in 0..x.len() {
        if e[i] > 0.0 && e[i].is_finite() && y[i].is_finite() {
            s += ((y[i] - f(x[i])) / e[i]).powi(2);
            n += 1;
        }
    }
    let nu = blocks as f64 - 1.0;
    let expect = nu / (nu - 2.0);
    let var = 2.0 * nu * nu * (nu - 1.0) / ((nu - 2.0).powi(2) * (nu - 4.0));
    (
        Estimate::new(s / n.max(1) as f64, (var / n.max(1) as f64).sqrt()),
        expect,
        n,
    )
}

/// A chi^2-type exact check: mean z^2 against its expectation.
fn chi2_check(name: &str, fig: &str, c: (Estimate, f64, usize), note: &str) -> Check {
    Check::new(
        &format!("{name}: mean z² over {} points", c.2),
        fig,
        CheckKind::Exact,
        c.0.mean,
        c.0.stderr,
        c.1,
        EXACT_Z,
    )
    .note(&format!(
        "expectation ν/(ν-2) for errors from blocks (Student t); {note}"
    ))
}

fn blocks_of(d: &Data, name: &str) -> Result<usize> {
    Ok(d.point(name)?.summary.run.info.blocks)
}

fn rho_sigma(n: usize) -> f64 {
    n as f64 * 0.2 / DENSITY_L
}

// ---------------------------------------------------------------- Figs 1-3

/// Fig. 1: T_g vs rho sigma with Eq. (Tg).
pub fn fig1(d: &Data) -> Result<(FigureSpec, Vec<Check>)> {
    let mut panel = Panel::new(
        Axis::linear("packing fraction", "ρσ", ""),
        Axis::linear("granular temperature", "T_g", "T_b"),
    )
    .legend(Legend::LowerLeft);
    let mut checks = Vec::new();
    let mut worst = HashMap::new();
    for r in RESTITUTIONS {
        let (mut x, mut y, mut e) = (Vec::new(), Vec::new(), Vec::new());
        for &n in &d.preset.density_n {
            let name = plan::density_name(r, n);
            let t = d.obs(&name, "temperature")?;
            x.push(rho_sigma(n));
            y.push(t.mean);
            e.push(t.stderr);
            let p = d.params(&name)?;
            if r == 1.0 {
                checks.push(exact(
                    &format!("T_g = T_b, r = 1, N = {n}"),
                    "fig1",
                    t,
                    p.bath_temperature,
                ));
            } else {
                let th = theory::granular_temperature(&p);
                let dev = (t.mean - th) / th;
                let w = worst.entry((r * 10.0) as i64).or_insert(0.0f64);
                if dev.abs() > w.abs() {
                    *w = dev;
                }
                checks.push(approx(
                    &format!("T_g vs Eq. (Tg), r = {r}, N = {n}"),
                    "fig1",
                    t,
                    th,
                    0.15,
                    "paper: agreement \"fairly good\"",
                ));
            }
        }
        panel = panel.series(
            Series::points(&format!("simulation, {}", r_label(r)), x, y, Some(e))
                .restitution_style(r),
        );
    }
    for r in [0.8, 0.6] {
        // Eq. (Tg) depends on the density only: evaluate it on a continuous rho.
        let g = move |rs: f64| {
            theory::granular_temperature(&Params {
                n: 1000,
                length: 1000.0 * 0.2 / rs,
                restitution: r,
                ..Params::default()
            })
        };
        panel = panel.series(
            Series::function(
                &format!("Eq. (Tg), r = {r}"),
                SeriesKind::Line,
                0.005,
                0.82,
                200,
                Scale::Linear,
                g,
            )
            .color(color_of(r)),
        );
    }
    panel = panel.series(
        Series::function(
            "elastic: T_g = T_b",
            SeriesKind::Dashed,
            0.0,
            0.82,
            2,
            Scale::Linear,
            |_| 1.0,
        )
        .color(color_of(1.0)),
    );
    let caption = format!(
        "Paper (Fig. 1): T_g falls with density and with inelasticity, and Eq. (Tg) agrees \"fairly well\". \
         Measured (L = 40, σ = γ = 0.2, T_b = 1): T_g decreases monotonically with ρσ for r = 0.8 and 0.6; largest relative deviation from Eq. (Tg): \
         {:+.1}% (r = 0.8), {:+.1}% (r = 0.6). Elastic runs give T_g = T_b within errors (exact checks).",
        100.0 * worst.get(&8).copied().unwrap_or(f64::NAN),
        100.0 * worst.get(&6).copied().unwrap_or(f64::NAN)
    );
    Ok((
        FigureSpec::new(
            "fig01_temperature",
            "Granular temperature vs density",
            panel,
        )
        .caption(&caption),
        checks,
    ))
}

/// Elastic Tonks pressure at packing rs (thermodynamic limit): T_b rho/(1 - rho sigma).
fn tonks(rs: f64) -> f64 {
    let rho = rs / 0.2;
    rho / (1.0 - rs)
}

/// Fig. 2: P vs rho sigma with Eq. (pressure) and elastic Tonks.
pub fn fig2(d: &Data) -> Result<(FigureSpec, Vec<Check>)> {
    let mut panel = Panel::new(
        Axis::linear("packing fraction", "ρσ", ""),
        Axis::log("pressure", "P", "T_b/σ"),
    )
    .legend(Legend::UpperLeft);
    let mut checks = Vec::new();
    let mut slower = Vec::new();
    for r in RESTITUTIONS {
        let (mut x, mut y, mut e) = (Vec::new(), Vec::new(), Vec::new());
        for &n in &d.preset.density_n {
            let name = plan::density_name(r, n);
            let pr = d.obs(&name, "pressure")?;
            let p = d.params(&name)?;
            x.push(rho_sigma(n));
            // In units of T_b/sigma.
            y.push(pr.mean * p.sigma);
            e.push(pr.stderr * p.sigma);
            if r == 1.0 {
                checks.push(exact(
                    &format!("P = T_b (1/L + (N-1)/(L - Nσ)), r = 1, N = {n}"),
                    "fig2",
                    pr,
                    theory::elastic_pressure_finite_n(&p),
                ));
            } else {
                checks.push(approx(
                    &format!("P vs Eq. (pressure), r = {r}, N = {n}"),
                    "fig2",
                    pr,
                    theory::pressure(&p),
                    0.15,
                    "paper: Eq. (pressure) with T_g from Eq. (Tg)",
                ));
                if n == *d.preset.density_n.last().unwrap() {
                    let el = theory::elastic_pressure_finite_n(&p);
                    slower.push(Check::new(&format!("P(r = {r}) below elastic P at ρσ = {:.2}", rho_sigma(n)), "fig2", CheckKind::Approximate, pr.mean, pr.stderr, el, f64::INFINITY)
                        .pass(pr.mean + 2.0 * pr.stderr < el)
                        .note("paper: P grows slower than the elastic pressure (pass: value + 2 stderr < elastic)"));
                }
            }
        }
        panel = panel.series(
            Series::points(&format!("simulation, {}", r_label(r)), x, y, Some(e))
                .restitution_style(r),
        );
    }
    for r in [0.8, 0.6] {
        let g = move |rs: f64| {
            let p = Params {
                n: 1000,
                length: 1000.0 * 0.2 / rs,
                restitution: r,
                ..Params::default()
            };
            theory::pressure(&p) * 0.2
        };
        panel = panel.series(
            Series::function(
                &format!("Eq. (pressure), r = {r}"),
                SeriesKind::Line,
                0.01,
                0.82,
                200,
                Scale::Linear,
                g,
            )
            .color(color_of(r)),
        );
    }
    panel = panel.series(
        Series::function(
            "elastic (Tonks)",
            SeriesKind::Dashed,
            0.01,
            0.82,
            200,
            Scale::Linear,
            |rs| tonks(rs) * 0.2,
        )
        .color(color_of(1.0)),
    );
    checks.extend(slower);
    let last = *d.preset.density_n.last().unwrap();
    let p6 = d.obs(&plan::density_name(0.6, last), "pressure")?;
    let p1 = d.obs(&plan::density_name(1.0, last), "pressure")?;
    let caption = format!(
        "Paper (Fig. 2): the pressure grows more slowly with density than the elastic pressure at the same bath, because T_g falls with ρ; Eq. (pressure) follows the data. \
         Measured at ρσ = {:.2}: P(r = 0.6)/P(r = 1) = {:.3} ± {:.3}. Elastic points match the exact finite-N pressure (exact checks).",
        rho_sigma(last),
        ratio(p6, p1).mean,
        ratio(p6, p1).stderr
    );
    Ok((
        FigureSpec::new("fig02_pressure", "Pressure vs density", fit_log_y(panel))
            .caption(&caption),
        checks,
    ))
}

/// chi_T = 1/(rho dP/drho) by central differences over the density grid,
/// with the errors of the two pressures propagated.
fn compressibility_fd(d: &Data, r: f64) -> Result<Vec<(f64, Estimate)>> {
    let ns = &d.preset.density_n;
    let mut out = Vec::new();
    let pr: Vec<Estimate> = ns
        .iter()
        .map(|&n| d.obs(&plan::density_name(r, n), "pressure"))
        .collect::<Result<_>>()?;
    let rho: Vec<f64> = ns.iter().map(|&n| n as f64 / DENSITY_L).collect();
    for k in 1..ns.len().saturating_sub(1) {
        let dp = pr[k + 1].mean - pr[k - 1].mean;
        let dr = rho[k + 1] - rho[k - 1];
        let slope = dp / dr;
        let slope_err = (pr[k + 1].stderr.powi(2) + pr[k - 1].stderr.powi(2)).sqrt() / dr;
        let chi = 1.0 / (rho[k] * slope);
        out.push((
            rho[k] * 0.2,
            Estimate::new(chi, chi.abs() * slope_err / slope.abs()),
        ));
    }
    Ok(out)
}

/// Fig. 3: chi_T vs rho sigma for r = 0.6, theory, elastic; inset: ratio.
pub fn fig3(d: &Data) -> Result<(FigureSpec, Vec<Check>)> {
    let chi6 = compressibility_fd(d, 0.6)?;
    let chi1 = compressibility_fd(d, 1.0)?;
    let th6 = |rs: f64| {
        theory::compressibility(&Params {
            n: 1000,
            length: 1000.0 * 0.2 / rs,
            restitution: 0.6,
            ..Params::default()
        })
    };
    let el = |rs: f64| theory::elastic_compressibility(rs / 0.2, 0.2, 1.0);
    let unpack = |v: &[(f64, Estimate)]| -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        (
            v.iter().map(|p| p.0).collect(),
            v.iter().map(|p| p.1.mean).collect(),
            v.iter().map(|p| p.1.stderr).collect(),
        )
    };
    let (x6, y6, e6) = unpack(&chi6);
    let (x1, y1, e1) = unpack(&chi1);
    // chi in units of sigma/T_b.
    let s = 1.0 / 0.2;
    let panel = Panel::new(
        Axis::linear("packing fraction", "ρσ", ""),
        Axis::log("compressibility", "χ_T", "σ/T_b"),
    )
    .legend(Legend::LowerLeft)
    .series(
        Series::points(
            "simulation, r = 0.6",
            x6.clone(),
            y6.iter().map(|c| c * s).collect(),
            Some(e6.iter().map(|c| c * s).collect()),
        )
        .restitution_style(0.6),
    )
    .series(
        Series::points(
            "simulation, r = 1",
            x1.clone(),
            y1.iter().map(|c| c * s).collect(),
            Some(e1.iter().map(|c| c * s).collect()),
        )
        .restitution_style(1.0),
    )
    .series(
        Series::function(
            "theory (Eqs. Tg, pressure), r = 0.6",
            SeriesKind::Line,
            0.02,
            0.8,
            200,
            Scale::Linear,
            move |rs| th6(rs) * s,
        )
        .color(color_of(0.6)),
    )
    .series(
        Series::function(
            "elastic (1-ρσ)²/(ρT_b)",
            SeriesKind::Dashed,
            0.02,
            0.8,
            200,
            Scale::Linear,
            move |rs| el(rs) * s,
        )
        .color(color_of(1.0)),
    );
    let rx: Vec<f64> = x6.clone();
    let ry: Vec<Estimate> = chi6
        .iter()
        .map(|(rs, c)| Estimate::new(c.mean / el(*rs), c.stderr / el(*rs)))
        .collect();
    let inset = Panel::new(
        Axis::linear("packing fraction", "ρσ", ""),
        Axis::linear("ratio", "χ_T/χ_T^{el}", ""),
    )
    .legend(Legend::UpperLeft)
    .series(
        Series::points(
            "simulation ratio",
            rx.clone(),
            ry.iter().map(|e| e.mean).collect(),
            Some(ry.iter().map(|e| e.stderr).collect()),
        )
        .restitution_style(0.6),
    )
    .series(
        Series::function(
            "theory ratio",
            SeriesKind::Line,
            0.02,
            0.8,
            100,
            Scale::Linear,
            move |rs| th6(rs) / el(rs),
        )
        .color(color_of(0.6)),
    )
    .series(
        Series::function(
            "elastic: 1",
            SeriesKind::Dashed,
            0.0,
            0.8,
            2,
            Scale::Linear,
            |_| 1.0,
        )
        .color(color_of(1.0)),
    );
    let mut checks = Vec::new();
    // The same central difference applied to the exact finite-N elastic
    // pressure is the exact expectation of the elastic estimate.
    let ns = &d.preset.density_n;
    for (k, (rs, c)) in chi1.iter().enumerate() {
        let pe =
            |n: usize| theory::elastic_pressure_finite_n(&plan::paper_params(n, DENSITY_L, 1.0));
        let (nm, n0, np) = (ns[k], ns[k + 1], ns[k + 2]);
        let slope = (pe(np) - pe(nm)) / ((np - nm) as f64 / DENSITY_L);
        let expected = 1.0 / (n0 as f64 / DENSITY_L * slope);
        checks.push(exact(&format!("elastic χ_T by finite differences, ρσ = {rs:.3}"), "fig3", *c, expected).note(&format!("expected: the same difference of the exact finite-N pressure; thermodynamic-limit χ_T = {:.4}", el(*rs))));
    }
    let mut above = 0;
    for ((rs, c), q) in chi6.iter().zip(&ry) {
        if q.mean - 2.0 * q.stderr > 1.0 {
            above += 1;
        }
        checks.push(approx(
            &format!("χ_T vs theory, r = 0.6, ρσ = {rs:.3}"),
            "fig3",
            *c,
            th6(*rs),
            0.25,
            "paper: theory from Eq. (pressure)",
        ));
    }
    let best =
        ry.iter().cloned().fold(
            Estimate::new(0.0, 0.0),
            |a, b| if b.mean > a.mean { b } else { a },
        );
    checks.push(exceeds(
        "largest χ_T(r = 0.6)/χ_T^el",
        "fig3",
        best,
        1.0,
        "paper: the inelastic gas is more compressible than the elastic one",
    ));
    let caption = format!(
        "Paper (Fig. 3): the inelastic system (r = 0.6) responds to compression much more than the elastic one; the right panel (the paper's inset) shows the ratio to the elastic χ_T. \
         Measured by central differences of the pressure sweep (errors propagated): χ_T(0.6)/χ_T^el exceeds 1 by more than 2σ at {above} of {} densities, \
         up to {:.2} ± {:.2}.",
        ry.len(),
        best.mean,
        best.stderr
    );
    let fig = FigureSpec::new(
        "fig03_compressibility",
        "Compressibility vs density, r = 0.6",
        fit_log_y(panel),
    )
    .side_by_side(inset)
    .size(1400, 650)
    .caption(&caption);
    Ok((fig, checks))
}

// ---------------------------------------------------------------- large system

fn large(r: f64) -> String {
    plan::large_name(Some(r))
}

/// Fig. 4: P(v) with Gaussians; right: scaled to unit variance.
pub fn fig4(d: &Data) -> Result<(FigureSpec, Vec<Check>)> {
    let mut left = Panel::new(
        Axis::linear("velocity", "v", "(T_b/m)^{1/2}"),
        Axis::log("velocity pdf", "P(v)", "(m/T_b)^{1/2}"),
    )
    .legend(Legend::Auto);
    let mut right = Panel::new(
        Axis::linear("scaled velocity", "v/⟨v²⟩^{1/2}", ""),
        Axis::log("scaled pdf", "⟨v²⟩^{1/2} P", ""),
    )
    .legend(Legend::Auto);
    let mut checks = Vec::new();
    let mut kurt = Vec::new();
    for r in RESTITUTIONS {
        let t = d.table(&large(r), "velocity_pdf")?;
        let (v, p, e, g) = (
            col(&t, "v")?,
            col(&t, "pdf")?,
            col(&t, "stderr")?,
            col(&t, "gaussian")?,
        );
        let (vx, py, pe) = filter3(&v, &p, &e, |_, y, _| y > 0.0);
        left = left
            .series(
                Series::points(
                    &format!("simulation, {}", r_label(r)),
                    vx.clone(),
                    py.clone(),
                    Some(pe.clone()),
                )
                .restitution_style(r)
                .marker_size(4.0),
            )
            .series(
                Series::dashed(&format!("Gaussian fit, {}", r_label(r)), v.clone(), g)
                    .color(color_of(r)),
            );
        let v2 = d.obs(&large(r), "velocity_moment_2")?.mean;
        let s = v2.sqrt();
        right = right.series(
            Series::points(
                &r_label(r),
                vx.iter().map(|x| x / s).collect(),
                py.iter().map(|y| y * s).collect(),
                Some(pe.iter().map(|y| y * s).collect()),
            )
            .restitution_style(r)
            .marker_size(4.0),
        );
        let k = d.obs(&large(r), "kurtosis")?;
        kurt.push((r, k));
        if r == 1.0 {
            checks.push(exact("kurtosis = 3, r = 1", "fig4", k, 3.0));
        }
    }
    right = right.series(
        Series::function(
            "unit Gaussian",
            SeriesKind::Dashed,
            -6.0,
            6.0,
            241,
            Scale::Linear,
            |c| (-0.5 * c * c).exp() / (2.0 * std::f64::consts::PI).sqrt(),
        )
        .color(6),
    );
    let k6 = kurt.iter().find(|(r, _)| *r == 0.6).unwrap().1;
    let k8 = kurt.iter().find(|(r, _)| *r == 0.8).unwrap().1;
    checks.push(exceeds(
        "kurtosis > 3, r = 0.6",
        "fig4",
        k6,
        3.0,
        "paper: overpopulated tails",
    ));
    checks.push(approx(
        "kurtosis, r = 0.6",
        "fig4",
        k6,
        3.3,
        0.05,
        "paper: ⟨v⁴⟩/⟨v²⟩² ≈ 3.3 at r = 0.6",
    ));
    let caption = format!(
        "Paper (Fig. 4): the velocity distribution of the inelastic gas is slightly non-Gaussian with overpopulated tails (⟨v⁴⟩/⟨v²⟩² ≈ 3.3 at r = 0.6); dashed: Gaussians of the same variance. \
         Measured (N = L = {}): kurtosis {:.3} ± {:.3} (r = 1), {:.3} ± {:.3} (r = 0.8), {:.3} ± {:.3} (r = 0.6). Right: the same data scaled to unit variance, where the tails stand out against the unit Gaussian.",
        d.preset.large_n, kurt[0].1.mean, kurt[0].1.stderr, k8.mean, k8.stderr, k6.mean, k6.stderr
    );
    Ok((
        FigureSpec::new(
            "fig04_velocity_pdf",
            "Velocity distributions",
            fit_log_y(left),
        )
        .side_by_side(fit_log_y(right))
        .size(1400, 650)
        .caption(&caption),
        checks,
    ))
}

/// Fig. 5: energy fluctuations vs N with 2/N; right: N times it.
pub fn fig5(d: &Data) -> Result<(FigureSpec, Vec<Check>)> {
    let mut left = Panel::new(
        Axis::log("number of rods", "N", ""),
        Axis::log("energy fluctuation", "(⟨E²⟩-⟨E⟩²)/⟨E⟩²", ""),
    )
    .legend(Legend::LowerLeft);
    let mut right = Panel::new(
        Axis::log("number of rods", "N", ""),
        Axis::linear("scaled fluctuation", "N (⟨E²⟩-⟨E⟩²)/⟨E⟩²", ""),
    )
    .legend(Legend::Auto);
    let mut checks = Vec::new();
    let mut coeff = Vec::new();
    for r in RESTITUTIONS {
        let (mut x, mut y, mut e) = (Vec::new(), Vec::new(), Vec::new());
        let mut w = (0.0, 0.0);
        for &n in &d.preset.size_n {
            let ef = d.obs(&plan::size_name(r, n), "energy_fluctuation")?;
            x.push(n as f64);
            y.push(ef.mean);
            e.push(ef.stderr);
            let scaled = Estimate::new(ef.mean * n as f64, ef.stderr * n as f64);
            if r == 1.0 {
                checks.push(exact(
                    &format!("N ΔE²/E² = 2, r = 1, N = {n}"),
                    "fig5",
                    scaled,
                    2.0,
                ));
            }
            let wt = 1.0 / scaled.stderr.powi(2);
            w = (w.0 + wt * scaled.mean, w.1 + wt);
        }
        let mean = Estimate::new(w.0 / w.1, 1.0 / w.1.sqrt());
        coeff.push((r, mean));
        if r < 1.0 {
            checks.push(exceeds(&format!("coefficient of 1/N above 2, r = {r}"), "fig5", mean, 2.0, "paper: scaling 1/N with a coefficient larger than 2 for r < 1 (weighted mean over N)"));
        }
        left = left.series(
            Series::points(
                &format!("simulation, {}", r_label(r)),
                x.clone(),
                y.clone(),
                Some(e.clone()),
            )
            .restitution_style(r),
        );
        right = right.series(
            Series::points(
                &r_label(r),
                x.clone(),
                y.iter().zip(&x).map(|(a, b)| a * b).collect(),
                Some(e.iter().zip(&x).map(|(a, b)| a * b).collect()),
            )
            .restitution_style(r),
        );
    }
    let nmax = *d.preset.size_n.last().unwrap() as f64 * 1.3;
    let nmin = d.preset.size_n[0] as f64 * 0.8;
    left = left.series(
        Series::function(
            "2/N (independent Gaussian velocities)",
            SeriesKind::Line,
            nmin,
            nmax,
            50,
            Scale::Log,
            |n| 2.0 / n,
        )
        .color(6),
    );
    right = right.series(
        Series::function("2", SeriesKind::Dashed, nmin, nmax, 2, Scale::Log, |_| 2.0).color(6),
    );
    let caption = format!(
        "Paper (Fig. 5): the relative energy fluctuation scales as 1/N; the elastic gas follows 2/N (Eq. enerflut), the inelastic one has a coefficient slightly larger than 2. \
         Measured (ρ = 1): weighted mean of N (⟨E²⟩-⟨E⟩²)/⟨E⟩² = {:.3} ± {:.3} (r = 1), {:.3} ± {:.3} (r = 0.8), {:.3} ± {:.3} (r = 0.6).",
        coeff[0].1.mean, coeff[0].1.stderr, coeff[1].1.mean, coeff[1].1.stderr, coeff[2].1.mean, coeff[2].1.stderr
    );
    Ok((
        FigureSpec::new(
            "fig05_energy_fluctuations",
            "Energy fluctuations vs N",
            fit_log_y(left),
        )
        .side_by_side(right)
        .size(1400, 650)
        .caption(&caption),
        checks,
    ))
}

/// Fig. 6: S_v(k) with the k^{-1/2} guide and the elastic T_b/m.
pub fn fig6(d: &Data) -> Result<(FigureSpec, Vec<Check>)> {
    let mut panel = Panel::new(
        Axis::log("wave number (labels)", "k", ""),
        Axis::log("velocity structure function", "S_v(k)", "T_b/m"),
    )
    .legend(Legend::LowerLeft);
    let mut checks = Vec::new();
    let mut rise = Vec::new();
    for r in RESTITUTIONS {
        let t = d.table(&large(r), "velocity_structure")?;
        let (k, s, e) = (col(&t, "k")?, col(&t, "s_v")?, col(&t, "stderr")?);
        panel = panel.series(
            Series::line_markers(
                &format!("simulation, {}", r_label(r)),
                k.clone(),
                s.clone(),
                Some(e.clone()),
            )
            .restitution_style(r),
        );
        if r == 1.0 {
            // The shape against the modes' own mean: all modes share the
            // total kinetic energy, which collisions conserve and only the
            // bath relaxes (in 1/(2 gamma), slower than a mode's own
            // decorrelation by collisions), so its fluctuation moves every
            // mode together, and mean z^2 against T_b/m would count one
            // energy fluctuation 500 times. The level, <v^2> = T_b/m, is the
            // exact T_g = T_b check of this point.
            let level = s.iter().sum::<f64>() / s.len().max(1) as f64;
            let c = chi2(&k, &s, &e, blocks_of(d, &large(r))?, |_| level);
            checks.push(chi2_check(
                "S_v(k) flat, r = 1 (shape, against the mean over k)",
                "fig6",
                c,
                &format!(
                    "independent Maxwellian velocities; mean over k {level:.5} (its level T_b/m is the T_g = T_b check)"
                ),
            ));
        }
        // Small-k rise: mean of the 5 smallest k over the mean of the 50 largest.
        let lo = Estimate::of_samples(&s[..5.min(s.len())]);
        let hi = Estimate::of_samples(&s[s.len().saturating_sub(50)..]);
        let q = ratio(
            Estimate::new(
                lo.mean,
                (e[..5.min(e.len())].iter().map(|x| x * x).sum::<f64>()).sqrt() / 5.0,
            ),
            hi,
        );
        rise.push((r, q));
        if r < 1.0 {
            checks.push(exceeds(
                &format!("S_v(small k)/S_v(large k) > 1, r = {r}"),
                "fig6",
                q,
                1.0,
                "paper: S_v rises at small k for r < 1",
            ));
        }
    }
    let k0 = 2.0 * std::f64::consts::PI / d.preset.large_n as f64;
    panel = panel
        .series(
            Series::function(
                "elastic: T_b/m",
                SeriesKind::Dashed,
                k0,
                std::f64::consts::PI,
                2,
                Scale::Log,
                |_| 1.0,
            )
            .color(6),
        )
        .series(
            Series::function(
                "guide ∝ k^{-1/2}",
                SeriesKind::Guide,
                0.12,
                1.5,
                20,
                Scale::Log,
                |k| 0.62 * (k / 0.3).powf(-0.5),
            )
            .color(6),
        );
    let caption = format!(
        "Paper (Fig. 6): the elastic gas has uncorrelated velocities (flat S_v = T_b/m); inelastic collisions correlate them, S_v(k) rises at small k (≈ k^{{-1/2}} in a middle range) and reaches a plateau at large k. \
         Measured: S_v at the 5 smallest k over the large-k plateau = {:.2} ± {:.2} (r = 1), {:.2} ± {:.2} (r = 0.8), {:.2} ± {:.2} (r = 0.6).",
        rise[0].1.mean, rise[0].1.stderr, rise[1].1.mean, rise[1].1.stderr, rise[2].1.mean, rise[2].1.stderr
    );
    Ok((
        FigureSpec::new(
            "fig06_velocity_structure",
            "Velocity structure function",
            fit_log_y(panel),
        )
        .caption(&caption),
        checks,
    ))
}

/// Fig. 7: spacing pdf with the exponential law.
/// Fewest expected gaps per block in a bin of the exact P(δx) check.
const SPACING_MIN_COUNTS: f64 = 30.0;

pub fn fig7(d: &Data) -> Result<(FigureSpec, Vec<Check>)> {
    let p1 = d.params(&large(1.0))?;
    let lambda = p1.mean_free_path();
    let sigma = p1.sigma;
    let mut panel = Panel::new(
        Axis::linear("spacing", "δx", "σ"),
        Axis::log("spacing pdf", "P(δx)", "1/σ"),
    )
    .legend(Legend::UpperRight);
    let mut checks = Vec::new();
    let mut small_large = Vec::new();
    for r in RESTITUTIONS {
        let t = d.table(&large(r), "spacing_pdf")?;
        let (x, p, e) = (col(&t, "dx")?, col(&t, "pdf")?, col(&t, "stderr")?);
        let (xs, ps, es) = filter3(&x, &p, &e, |_, y, _| y > 0.0);
        panel = panel.series(
            Series::points(
                &format!("simulation, {}", r_label(r)),
                xs.iter().map(|v| v / sigma).collect(),
                ps.iter().map(|v| v * sigma).collect(),
                Some(es.iter().map(|v| v * sigma).collect()),
            )
            .restitution_style(r)
            .marker_size(4.0),
        );
        let width = if x.len() > 1 { x[1] - x[0] } else { 1.0 };
        let law =
            |c: f64| theory::spacing_pdf_limit_bin(c - width / 2.0, c + width / 2.0, sigma, lambda);
        if r == 1.0 {
            let f = p1.free_length();
            let fin = |c: f64| {
                theory::spacing_pdf_finite_bin(c - width / 2.0, c + width / 2.0, p1.n, sigma, f)
            };
            // Only bins with at least SPACING_MIN_COUNTS expected gaps per
            // block: with fewer, a bin's block error comes from a handful
            // of counts and its z is far from Student t (small counts give
            // small errors: the far tail's z lean negative). max |z|, not
            // mean z^2: neighbouring bins move together, since the block
            // means follow the ring's slow density modes.
            let point = d.point(&large(r))?;
            let info = &point.summary.run.info;
            let snapshots = info.steps_per_block as f64
                / point
                    .summary
                    .observers
                    .resolved_snapshot_every(&p1, info.dt) as f64;
            let blocks = vec![info.blocks as f64; x.len()];
            let keep: Vec<usize> = (0..x.len())
                .filter(|&i| fin(x[i]) * width * p1.n as f64 * snapshots >= SPACING_MIN_COUNTS)
                .collect();
            let pick = |v: &[f64]| keep.iter().map(|&i| v[i]).collect::<Vec<f64>>();
            let (kx, kp, ke, kb) = (pick(&x), pick(&p), pick(&e), pick(&blocks));
            checks.push(max_z_check_of(
                "P(δx) vs finite-N exact form (N-1)/F (1-g/F)^{N-2}, r = 1",
                "fig7",
                ("bin", "δx"),
                (&kx, &kp, &ke, &kb),
                fin,
                &format!(
                    "bin averages of the exact pdf; bins with fewer than {SPACING_MIN_COUNTS} expected gaps per block left out ({} of {})",
                    x.len() - keep.len(),
                    x.len()
                ),
            ));
        }
        // First bin and the tail beyond 5 lambda, relative to the exponential law.
        let first = Estimate::new(p[0], e[0]);
        let q_small = ratio(first, Estimate::new(law(x[0]), 0.0));
        let tail: Vec<usize> = (0..x.len())
            .filter(|&i| x[i] - sigma > 5.0 * lambda)
            .collect();
        let obs_tail: f64 = tail.iter().map(|&i| p[i]).sum();
        let obs_err: f64 = tail.iter().map(|&i| e[i] * e[i]).sum::<f64>().sqrt();
        let th_tail: f64 = tail.iter().map(|&i| law(x[i])).sum();
        let q_large = ratio(
            Estimate::new(obs_tail, obs_err),
            Estimate::new(th_tail, 0.0),
        );
        small_large.push((r, q_small, q_large));
        if r < 1.0 {
            checks.push(exceeds(
                &format!("P(δx → σ) above the exponential law, r = {r}"),
                "fig7",
                q_small,
                1.0,
                "paper: more small gaps (clusters)",
            ));
            checks.push(exceeds(
                &format!("P(δx > σ + 5λ) above the exponential law, r = {r}"),
                "fig7",
                q_large,
                1.0,
                "paper: more large voids",
            ));
        }
    }
    panel = panel.series(
        Series::function(
            "elastic: e^{-(δx-σ)/λ}/λ",
            SeriesKind::Line,
            1.0,
            (sigma + 12.0 * lambda) / sigma,
            200,
            Scale::Linear,
            |c| sigma * theory::spacing_pdf_limit(c * sigma, sigma, lambda),
        )
        .color(6),
    );
    let caption = format!(
        "Paper (Fig. 7): inelasticity raises the probability of small gaps and of large voids compared with the elastic exponential law (clustering). \
         Measured, observed/exponential in the first bin: {:.3} ± {:.3} (r = 1), {:.3} ± {:.3} (r = 0.8), {:.3} ± {:.3} (r = 0.6); beyond σ + 5λ: {:.3} ± {:.3}, {:.3} ± {:.3}, {:.3} ± {:.3}.",
        small_large[0].1.mean, small_large[0].1.stderr, small_large[1].1.mean, small_large[1].1.stderr, small_large[2].1.mean, small_large[2].1.stderr,
        small_large[0].2.mean, small_large[0].2.stderr, small_large[1].2.mean, small_large[1].2.stderr, small_large[2].2.mean, small_large[2].2.stderr
    );
    Ok((
        FigureSpec::new(
            "fig07_spacing_pdf",
            "Distribution of spacings",
            fit_log_y(panel),
        )
        .caption(&caption),
        checks,
    ))
}

/// Fig. 8: collision-time pdf with exponential laws.
pub fn fig8(d: &Data) -> Result<(FigureSpec, Vec<Check>)> {
    let mut left = Panel::new(
        Axis::linear("time between collisions of a rod", "t", "ℓ(m/T_b)^{1/2}"),
        Axis::log("collision-time pdf", "P(t)", ""),
    )
    .legend(Legend::UpperRight);
    let mut right = Panel::new(
        Axis::linear("scaled time", "t/⟨t⟩", ""),
        Axis::log("scaled pdf", "⟨t⟩ P", ""),
    )
    .legend(Legend::UpperRight);
    let mut checks = Vec::new();
    let mut devs = Vec::new();
    for r in RESTITUTIONS {
        let t = d.table(&large(r), "collision_time_pdf")?;
        let (x, p, e) = (col(&t, "t")?, col(&t, "pdf")?, col(&t, "stderr")?);
        let tau = d.obs(&large(r), "mean_collision_interval")?.mean;
        let (xs, ps, es) = filter3(&x, &p, &e, |_, y, _| y > 0.0);
        left = left
            .series(
                Series::points(
                    &format!("simulation, {}", r_label(r)),
                    xs.clone(),
                    ps.clone(),
                    Some(es.clone()),
                )
                .restitution_style(r)
                .marker_size(4.0),
            )
            .series(
                Series::function(
                    &format!("e^{{-t/τ}}/τ, τ = ⟨t⟩ ({})", r_label(r)),
                    SeriesKind::Dashed,
                    0.0,
                    x.last().copied().unwrap_or(1.0),
                    100,
                    Scale::Linear,
                    move |s| (-s / tau).exp() / tau,
                )
                .color(color_of(r)),
            );
        right = right.series(
            Series::points(
                &r_label(r),
                xs.iter().map(|s| s / tau).collect(),
                ps.iter().map(|y| y * tau).collect(),
                Some(es.iter().map(|y| y * tau).collect()),
            )
            .restitution_style(r)
            .marker_size(4.0),
        );
        // Total-variation distance to the exponential with the same mean:
        // half the integral of |P - P_exp| (the fraction of probability that
        // would have to move), from bin averages of the exponential.
        let w = if x.len() > 1 { x[1] - x[0] } else { 1.0 };
        let worst: f64 = 0.5
            * (0..x.len())
                .map(|i| {
                    let law = ((-(x[i] - w / 2.0).max(0.0) / tau).exp()
                        - (-(x[i] + w / 2.0) / tau).exp())
                        / w;
                    (p[i] - law).abs() * w
                })
                .sum::<f64>();
        devs.push((r, worst, tau));
        checks.push(
            Check::new(&format!("collision times near exponential, r = {r}: total-variation distance to e^{{-t/⟨t⟩}}/⟨t⟩"), "fig8", CheckKind::Approximate, worst, f64::NAN, 0.0, f64::INFINITY)
                .pass(worst < 0.15)
                .note("paper: P(t) appears to follow the exponential law (pass: distance < 0.15)"),
        );
    }
    right = right.series(
        Series::function(
            "e^{-x}",
            SeriesKind::Line,
            0.0,
            25.0,
            200,
            Scale::Linear,
            |s| (-s).exp(),
        )
        .color(6),
    );
    let caption = format!(
        "Paper (Fig. 8): the distribution of times between collisions stays close to the exponential law for all r, apart from a rescaling with the thermal velocity. \
         Measured mean intervals ⟨t⟩ = {:.3}, {:.3}, {:.3} (r = 1, 0.8, 0.6); the total-variation distance to e^{{-t/⟨t⟩}}/⟨t⟩ is {:.0}%, {:.0}%, {:.0}% of the probability: close to exponential for r = 1 and 0.8 over the first few ⟨t⟩, but the inelastic gas has clearly more short intervals and a fatter tail beyond 3⟨t⟩ (visible on the log scale), so we confirm the paper's claim only roughly.",
        devs[0].2, devs[1].2, devs[2].2, 100.0 * devs[0].1, 100.0 * devs[1].1, 100.0 * devs[2].1
    );
    Ok((
        FigureSpec::new(
            "fig08_collision_time_pdf",
            "Distribution of collision times",
            fit_log_y(left),
        )
        .side_by_side(fit_log_y(right))
        .size(1400, 650)
        .caption(&caption),
        checks,
    ))
}

/// Fig. 9: S(k) with the Percus formula.
pub fn fig9(d: &Data) -> Result<(FigureSpec, Vec<Check>)> {
    let p1 = d.params(&large(1.0))?;
    let (rho, sigma) = (p1.density(), p1.sigma);
    let mut panel = Panel::new(
        Axis::log("wave number", "kσ", ""),
        Axis::log("structure factor", "S(k)", ""),
    )
    .legend(Legend::LowerRight);
    let mut checks = Vec::new();
    let mut small = Vec::new();
    let mut k_slow_all: Option<f64> = None;
    for r in RESTITUTIONS {
        let t = d.table(&large(r), "structure_factor")?;
        let (k, s, e) = (col(&t, "k")?, col(&t, "s")?, col(&t, "stderr")?);
        // Thin the 10^4 modes for the plot: average in log-spaced bins.
        let (kb, sb, eb) = log_bin(&k, &s, &e, 60);
        panel = panel.series(
            Series::line_markers(
                &format!("simulation, {}", r_label(r)),
                kb.iter().map(|x| x * sigma).collect(),
                sb,
                Some(eb),
            )
            .restitution_style(r),
        );
        // Modes slower than a tenth of a block give underestimated errors: the
        // density mode k relaxes in about S(k)/(D0 k^2) (collective diffusion
        // D0/S(0), paper Appendix A), so keep k^2 > 10 S(0)/(D0 t_block).
        let pt = d.params(&large(r))?;
        let t_block = d.point(&large(r))?.summary.run.info.production_time
            / d.point(&large(r))?.summary.run.info.blocks as f64;
        let s0 = theory::percus_structure_factor_k0(rho, sigma);
        let k_slow = (10.0 * s0 / (theory::diffusion_coefficient_free(&pt) * t_block)).sqrt();
        k_slow_all = Some(k_slow);
        let idx: Vec<usize> = (0..k.len())
            .filter(|&i| k[i] > k_slow && k[i] * sigma < 0.1)
            .collect();
        let m = idx.len().max(1) as f64;
        let lo = Estimate::new(
            idx.iter().map(|&i| s[i]).sum::<f64>() / m,
            idx.iter().map(|&i| e[i] * e[i]).sum::<f64>().sqrt() / m,
        );
        small.push((r, lo));
        if r == 1.0 {
            let (kk, ss, ee) = filter3(&k, &s, &e, |q, _, _| q > k_slow);
            let c = chi2(&kk, &ss, &ee, blocks_of(d, &large(r))?, |q| {
                theory::percus_structure_factor(q, rho, sigma)
            });
            checks.push(chi2_check(&format!("S(k) vs Percus, r = 1, kσ > {:.3}", k_slow * sigma), "fig9", c, "Percus is the N → ∞ form (finite-N corrections O(1/N)); modes slower than t_block/10 excluded"));
            let th = idx
                .iter()
                .map(|&i| theory::percus_structure_factor(k[i], rho, sigma))
                .sum::<f64>()
                / m;
            checks.push(exact(
                &format!(
                    "mean S(k) for {:.3} < kσ < 0.1 vs Percus, r = 1",
                    k_slow * sigma
                ),
                "fig9",
                lo,
                th,
            ));
        }
    }
    if let Some(ks) = k_slow_all {
        let (lo, hi) = (0.3, 6.0);
        panel = panel.series(
            Series::guide(
                "left of this line: modes slower than t_{block}/10 (errors unreliable)",
                vec![ks * sigma, ks * sigma],
                vec![lo, hi],
            )
            .color(3),
        );
    }
    for w in small.windows(2) {
        checks.push(exceeds(
            &format!(
                "S(k_min) grows as r falls: r = {} over r = {}",
                w[1].0, w[0].0
            ),
            "fig9",
            ratio(w[1].1, w[0].1),
            1.0,
            "paper: the small-k peak grows with inelasticity",
        ));
    }
    let kmin = 2.0 * std::f64::consts::PI / p1.length * sigma;
    panel = panel.series(
        Series::function(
            "Percus (elastic), Eq. (sk\\_elastic)",
            SeriesKind::Line,
            kmin,
            4.0 * std::f64::consts::PI,
            300,
            Scale::Log,
            |ks| theory::percus_structure_factor(ks / sigma, rho, sigma),
        )
        .color(6),
    );
    let caption = format!(
        "Paper (Fig. 9): S(k) of the elastic gas follows the Percus formula; the inelastic gas has a peak at small k that grows as r decreases (clustering, long-range correlations). \
         Measured mean S over the small-k window (modes relaxing within a tenth of a block, up to kσ = 0.1): {:.3} ± {:.3} (r = 1; Percus S(0) = {:.3}), {:.3} ± {:.3} (r = 0.8), {:.3} ± {:.3} (r = 0.6). Modes left of the vertical line relax more slowly than a tenth of a block (in ~S(k)/(D₀k²)), so their error bars are underestimated and the peak there needs the paper preset; data averaged in log-spaced k bins for display (the run's CSV holds every mode).",
        small[0].1.mean, small[0].1.stderr, theory::percus_structure_factor_k0(rho, sigma), small[1].1.mean, small[1].1.stderr, small[2].1.mean, small[2].1.stderr
    );
    Ok((
        FigureSpec::new(
            "fig09_structure_factor",
            "Static structure factor",
            fit_log_y(panel),
        )
        .caption(&caption),
        checks,
    ))
}

/// Average (x, y) in `bins` log-spaced bins; errors combined as for a mean.
fn log_bin(x: &[f64], y: &[f64], e: &[f64], bins: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let (lo, hi) = (x[0].ln(), x[x.len() - 1].ln() + 1e-12);
    let mut out = (Vec::new(), Vec::new(), Vec::new());
    let mut i = 0;
    for b in 0..bins {
        let edge = lo + (hi - lo) * (b + 1) as f64 / bins as f64;
        let (mut sx, mut sy, mut se, mut c) = (0.0, 0.0, 0.0, 0.0);
        while i < x.len() && x[i].ln() <= edge {
            sx += x[i];
            sy += y[i];
            se += e[i] * e[i];
            c += 1.0;
            i += 1;
        }
        if c > 0.0 {
            out.0.push(sx / c);
            out.1.push(sy / c);
            out.2.push(se.sqrt() / c);
        }
    }
    out
}

/// Fewest groups of blocks behind an MSD error that enters a z-score test:
/// with G groups the jackknife error is itself uncertain by about
/// 1/sqrt(2(G-1)) (27% at G = 8).
const MSD_MIN_GROUPS: f64 = 8.0;

/// Family-wise false-alarm probability of a simultaneous (max |z|) exact
/// check: that of a single exact check at |z| = [`EXACT_Z`] for a normal z,
/// 2 (1 - Phi(4)).
pub const EXACT_ALPHA: f64 = 6.334e-5;

/// R(t) is compared with infinite-line laws up to this fraction of the
/// ring's relaxation time L^2/(4 pi^2 D) (see [`ring_time`]).
const RING_FRACTION: f64 = 0.2;

/// The time L^2/(4 pi^2 D) in which the slowest density mode of the ring,
/// k = 2 pi/L, relaxes, D = D0/S(0) the collective diffusion constant of
/// the elastic gas (D0 = T_b/(m gamma), S(0) = (1 - rho sigma)^2 from
/// Percus; DESIGN §4 and paper Appendix A). Beyond a fraction of it the
/// finite ring is felt: a tagged rod's R(t) crosses over from single-file
/// sub-diffusion to the centre-of-mass diffusion 2 D0 t/N.
fn ring_time(p: &Params) -> f64 {
    let s0 = theory::percus_structure_factor_k0(p.density(), p.sigma);
    let d = theory::diffusion_coefficient_free(p) / s0;
    p.length.powi(2) / (4.0 * std::f64::consts::PI.powi(2) * d)
}

/// A simultaneous exact check of a curve (x, y ± e) against `f` at every
/// row whose error rests on at least [`MSD_MIN_GROUPS`] groups of blocks:
/// max |z| against the Bonferroni critical value, i.e. every |z| below the
/// Student-t quantile (groups - 1 degrees of freedom) of two-sided tail
/// [`EXACT_ALPHA`]/K over the K rows ([`rodgas::stats::max_z_bonferroni`]).
/// Unlike mean z^2, valid however strongly the rows are correlated. The
/// check shows the worst row (smallest tail probability).
fn max_z_check(
    name: &str,
    fig: &str,
    (x, y, e, groups): (&[f64], &[f64], &[f64], &[f64]),
    f: impl Fn(f64) -> f64,
    note: &str,
) -> Check {
    max_z_check_of(name, fig, ("lag", "t"), (x, y, e, groups), f, note)
}

/// [`max_z_check`] for rows of any kind: `(row, x)` name a row ("lag",
/// "bin") and the abscissa ("t", "δx") in the check's text.
fn max_z_check_of(
    name: &str,
    fig: &str,
    (row, xname): (&str, &str),
    (x, y, e, groups): (&[f64], &[f64], &[f64], &[f64]),
    f: impl Fn(f64) -> f64,
    note: &str,
) -> Check {
    let rows: Vec<usize> = (0..x.len())
        .filter(|&i| {
            groups[i] >= MSD_MIN_GROUPS && e[i] > 0.0 && e[i].is_finite() && y[i].is_finite()
        })
        .collect();
    let z: Vec<(f64, u32)> = rows
        .iter()
        .map(|&i| ((y[i] - f(x[i])) / e[i], groups[i] as u32 - 1))
        .collect();
    match max_z_bonferroni(&z, EXACT_ALPHA) {
        Some(m) => {
            let i = rows[m.worst];
            Check::new(
                &format!(
                    "{name}: max |z| over {} {row}s (worst at {xname} = {:.3})",
                    m.count, x[i]
                ),
                fig,
                CheckKind::Exact,
                y[i],
                e[i],
                f(x[i]),
                m.threshold,
            )
            .pass(m.pass)
            .note(&format!(
                "pass: every {row}'s |z| below the Bonferroni critical value, Student t with ν = error groups - 1 at tail {EXACT_ALPHA:.1e}/{} ({:.2} at the worst {row}, ν = {}; largest |z| {:.2}); valid for correlated {row}s, unlike mean z²; {row}s with errors from fewer than {MSD_MIN_GROUPS} groups of blocks left out; {note}",
                m.count, m.threshold, m.dof, m.max_abs_z
            ))
        }
        None => Check::new(
            &format!("{name}: no {row} with an error from {MSD_MIN_GROUPS} groups"),
            fig,
            CheckKind::Exact,
            f64::NAN,
            f64::NAN,
            f64::NAN,
            EXACT_Z,
        ),
    }
}

/// Fig. 10: R(t) for free, elastic and r = 0.6 rods.
pub fn fig10(d: &Data) -> Result<(FigureSpec, Vec<Check>)> {
    let p1 = d.params(&large(1.0))?;
    let d0 = theory::diffusion_coefficient_free(&p1);
    let t_ring = RING_FRACTION * ring_time(&p1);
    let mut panel = Panel::new(
        Axis::log("time", "t", "ℓ(m/T_b)^{1/2}"),
        Axis::log("mean-square displacement", "R(t)", "σ²"),
    )
    .legend(Legend::LowerRight);
    let mut checks = Vec::new();
    let s2 = p1.sigma * p1.sigma;
    let mut last = Vec::new();
    let (mut y_lo, mut y_hi) = (f64::INFINITY, 0.0f64);
    for (label, name, r) in [
        ("free rods (no collisions)", plan::large_name(None), None),
        ("elastic, r = 1", large(1.0), Some(1.0)),
        ("inelastic, r = 0.6", large(0.6), Some(0.6)),
    ] {
        let t = d.table(&name, "msd")?;
        let (x, y, e, o) = (
            col(&t, "t")?,
            col(&t, "msd")?,
            col(&t, "stderr")?,
            col(&t, "n_origins")?,
        );
        // Drop the last lags, seen from too few time origins for an error bar.
        let rows: Vec<usize> = (0..x.len())
            .take_while(|&i| o[i] >= 20.0)
            .filter(|&i| e[i].is_finite() && y[i] > 0.0)
            .collect();
        let xs: Vec<f64> = rows.iter().map(|&i| x[i]).collect();
        let ys: Vec<f64> = rows.iter().map(|&i| y[i]).collect();
        let es: Vec<f64> = rows.iter().map(|&i| e[i]).collect();
        for v in &ys {
            y_lo = y_lo.min(v / s2);
            y_hi = y_hi.max(v / s2);
        }
        let series = Series::line_markers(
            label,
            xs.clone(),
            ys.iter().map(|v| v / s2).collect(),
            Some(es.iter().map(|v| v / s2).collect()),
        );
        panel = panel.series(match r {
            Some(r) => series.restitution_style(r),
            None => series.color(2).marker(Marker::Diamond),
        });
        if let (Some(&tx), Some(&ty), Some(&te)) = (xs.last(), ys.last(), es.last()) {
            last.push((name.clone(), tx, Estimate::new(ty, te)));
        }
        if r.is_none() {
            let pf = d.params(&name)?;
            let groups = col(&t, "error_groups")?;
            checks.push(max_z_check(
                "free R(t) vs exact 2(T_b/mγ)(t - (1-e^{-γt})/γ)",
                "fig10",
                (&x, &y, &e, &groups),
                |t| theory::msd_free(t, &pf),
                "independent Ornstein-Uhlenbeck rods",
            ));
        }
        if r == Some(1.0) {
            // Harris law at the longest lag seen from >= 50 origins, within
            // the cap t_ring (asymptotic: approximate).
            let k = rows
                .iter()
                .rposition(|&i| o[i] >= 50.0 && x[i] <= t_ring)
                .filter(|&k| k > 0);
            if let Some(k) = k {
                let harris = theory::msd_single_file(xs[k], &p1);
                checks.push(approx(
                    &format!(
                        "elastic R(t) vs Harris 2λ(D₀t/π)^{{1/2}} at t = {:.0}",
                        xs[k]
                    ),
                    "fig10",
                    Estimate::new(ys[k], es[k]),
                    harris,
                    0.15,
                    &format!("Harris (1965): single-file asymptote for t ≫ 1/γ, τ_c, on an infinite line; compared at t ≤ {RING_FRACTION} L²/(4π²D) = {t_ring:.0}, D = D₀/S(0), before the finite ring is felt"),
                ));
            }
        }
    }
    let tmax = last.iter().map(|l| l.1).fold(1.0, f64::max);
    let t0 = p1.mean_free_path() * 0.01;
    let tg6 = d.obs(&large(0.6), "temperature")?.mean;
    panel = panel
        .series(
            Series::function(
                "ballistic T_b t²/m",
                SeriesKind::Guide,
                t0,
                3.0,
                20,
                Scale::Log,
                |t| t * t / s2,
            )
            .color(2),
        )
        .series(
            Series::function(
                "ballistic T_g t²/m, r = 0.6",
                SeriesKind::Guide,
                t0,
                3.0,
                20,
                Scale::Log,
                move |t| tg6 * t * t / s2,
            )
            .color(color_of(0.6)),
        )
        .series(
            Series::function(
                "2 D₀ t",
                SeriesKind::Guide,
                1.0,
                tmax,
                20,
                Scale::Log,
                move |t| 2.0 * d0 * t / s2,
            )
            .color(6),
        )
        .series(
            Series::function(
                "Harris 2λ(D₀t/π)^{1/2}",
                SeriesKind::Dashed,
                1.0,
                tmax,
                30,
                Scale::Log,
                {
                    let p = p1.clone();
                    move |t| theory::msd_single_file(t, &p) / s2
                },
            )
            .color(color_of(1.0)),
        );
    if y_hi > y_lo && t_ring < tmax {
        panel = panel.series(
            Series::guide(
                &format!("finite ring felt: t > {RING_FRACTION} L²/(4π²D)"),
                vec![t_ring, t_ring],
                vec![y_lo, y_hi],
            )
            .color(3),
        );
    }
    let el = last.iter().find(|l| l.0 == large(1.0));
    let ie = last.iter().find(|l| l.0 == large(0.6));
    let mut caption = "Paper (Fig. 10): R(t) is ballistic at short times, then free rods diffuse (2D₀t) while rods in single file become sub-diffusive, R ∝ t^{1/2}; the inelastic gas has a larger R(t) than the elastic one. ".to_string();
    if let (Some(el), Some(ie)) = (el, ie) {
        let lag = el.1.min(ie.1).min(t_ring);
        let pick = |name: &str| -> Result<(f64, Estimate)> {
            let t = d.table(name, "msd")?;
            let (x, y, e) = (col(&t, "t")?, col(&t, "msd")?, col(&t, "stderr")?);
            let i = x.iter().rposition(|&v| v <= lag).unwrap_or(0);
            Ok((x[i], Estimate::new(y[i], e[i])))
        };
        let ((lag, re), (_, ri)) = (pick(&large(1.0))?, pick(&large(0.6))?);
        let q = ratio(ri, re);
        checks.push(exceeds(
            &format!("R(t) inelastic over elastic at t = {lag:.0}"),
            "fig10",
            q,
            1.0,
            &format!("paper: self-diffusion enhanced by inelasticity; compared at t ≤ {RING_FRACTION} L²/(4π²D) = {t_ring:.0}, before the finite ring is felt"),
        ));
        caption.push_str(&format!("Measured at t = {lag:.0}: R(0.6)/R(1) = {:.2} ± {:.2}; the elastic R(t) approaches the Harris law (dashed). ", q.mean, q.stderr));
    }
    caption.push_str(&format!(
        "The inelastic/elastic ratio and the Harris check use lags up to t = {RING_FRACTION} L²/(4π²D) = {t_ring:.0} only (vertical line; D = D₀/S(0) = {:.2} is the elastic collective diffusion constant, S(0) = (1-ρσ)²): the ring's slowest density mode, k = 2π/L, relaxes in L²/(4π²D), and beyond a fraction of that time the finite ring is felt (R(t) crosses over to the centre-of-mass diffusion 2D₀t/N), so the infinite-line laws no longer apply.",
        d0 / theory::percus_structure_factor_k0(p1.density(), p1.sigma)
    ));
    Ok((
        FigureSpec::new("fig10_msd", "Mean-square displacement", fit_log_y(panel))
            .caption(&caption),
        checks,
    ))
}

/// Every figure by number.
pub fn build(d: &Data, fig: u32) -> Result<(FigureSpec, Vec<Check>)> {
    match fig {
        1 => fig1(d),
        2 => fig2(d),
        3 => fig3(d),
        4 => fig4(d),
        5 => fig5(d),
        6 => fig6(d),
        7 => fig7(d),
        8 => fig8(d),
        9 => fig9(d),
        10 => fig10(d),
        _ => Err(anyhow!("figures must lie in 1..=10, got {fig}")),
    }
}

/// Elastic exact scalar checks not tied to a drawn curve.
pub fn extra_checks(d: &Data) -> Result<Vec<Check>> {
    let mut v = Vec::new();
    if let Ok(p) = d.params(&large(1.0)) {
        let rate = d.obs(&large(1.0), "collision_rate")?;
        v.push(exact(
            "collision rate = (N-1)/F (T_b/πm)^{1/2}, r = 1, N = L = 1000",
            "fig8",
            rate,
            theory::elastic_collision_rate(&p),
        ));
        let t = d.obs(&large(1.0), "temperature")?;
        v.push(exact("T_g = T_b, r = 1, N = L = 1000", "fig4", t, 1.0));
        let free_t = d.obs(&plan::large_name(None), "temperature");
        if let Ok(ft) = free_t {
            v.push(exact("T_g = T_b, free rods", "fig10", ft, 1.0));
        }
    }
    Ok(v)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rodgas::stats::student_t_two_sided_p;

    #[test]
    fn exact_alpha_is_the_normal_tail_at_exact_z() {
        // Student t with 2e6 dof is the normal to a relative 4e-5 here.
        let tail = student_t_two_sided_p(EXACT_Z, 2_000_001);
        assert!((tail / EXACT_ALPHA - 1.0).abs() < 1e-3, "{tail}");
    }

    #[test]
    fn max_z_check_passes_correlated_offsets_and_catches_one_outlier() {
        // 30 lags that all share one +3 sigma offset (fully correlated, as at
        // the short lags of R(t)): mean z^2 = 9, yet one 3-sigma event; the
        // Bonferroni threshold at 31 dof for K = 30 is ~5.2.
        let x: Vec<f64> = (1..=30).map(|i| i as f64).collect();
        let e = vec![0.1; 30];
        let mut y: Vec<f64> = x.iter().map(|t| 2.0 * t + 0.3).collect();
        let g = vec![32.0; 30];
        let c = max_z_check("c", "f", (&x, &y, &e, &g), |t| 2.0 * t, "");
        assert!(c.pass, "{c:?}");
        assert!((c.z - 3.0).abs() < 1e-9 && (c.value - c.theory - 0.3).abs() < 1e-9);
        assert!(
            c.stderr == 0.1 && c.name.contains("over 30 lags"),
            "{}",
            c.name
        );
        // One lag at 6.5 sigma fails; rows with fewer than 8 groups are left out.
        y[7] = 2.0 * x[7] + 0.65;
        let c = max_z_check("c", "f", (&x, &y, &e, &g), |t| 2.0 * t, "");
        assert!(!c.pass && c.name.contains("t = 8.000"), "{c:?}");
        let mut few = g.clone();
        few[7] = 7.0;
        let c = max_z_check("c", "f", (&x, &y, &e, &few), |t| 2.0 * t, "");
        assert!(c.pass && c.name.contains("over 29 lags"), "{c:?}");
        let none = max_z_check("c", "f", (&x, &y, &e, &vec![4.0; 30]), |t| t, "");
        assert!(!none.pass);
    }
}
