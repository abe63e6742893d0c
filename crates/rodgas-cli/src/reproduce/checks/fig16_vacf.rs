//! Fig. 16: velocity autocorrelation C(t) of free, elastic and r = 0.6
//! rods (paper §V.A: the cage effect gives a negative region and a slow
//! tail): exact e^{-gamma t} for free rods, the negative region, and the
//! single-file tail -A t^{-3/2}/(8 <v^2>) implied by R(t) = A t^{1/2}.

use super::{
    below, max_z_check, measurement, not_computed, Check, CheckKind, Checked, FigureChecks,
};
use crate::reproduce::data::Data;
use crate::reproduce::{paper, plan};
use anyhow::Result;
use rodgas::results::{Observable, TableKind};
use rodgas::theory::transport::{vacf_free, vacf_single_file_tail};
use rodgas::{theory, Estimate, Params};

/// The negative region is searched for between these multiples of the
/// mean free time tau_c = lambda sqrt(m/T_g).
pub const NEGATIVE_WINDOW: (f64, f64) = (0.5, 15.0);
/// The tail is compared with the single-file form over these multiples
/// of tau_c (t >> tau_c, 1/gamma; short against the ring's relaxation).
pub const TAIL_WINDOW: (f64, f64) = (10.0, 60.0);

/// C(t) of one kind of rod: `r` is None for free rods.
pub struct VacfCurve {
    pub r: Option<f64>,
    pub params: Params,
    /// T_g \[energy\] (the normalisation <v^2> = T_g/m).
    pub temperature: f64,
    pub t: Vec<f64>,
    pub c: Vec<f64>,
    pub stderr: Vec<f64>,
    pub groups: Vec<f64>,
}

impl VacfCurve {
    /// Mean free time lambda sqrt(m/T_g).
    pub fn mean_free_time(&self) -> f64 {
        self.params.mean_free_path() * (self.params.mass / self.temperature).sqrt()
    }

    /// Lags with a finite error, t > 0.
    pub fn shown(&self) -> Vec<usize> {
        (0..self.t.len())
            .filter(|&i| self.t[i] > 0.0 && self.stderr[i].is_finite())
            .collect()
    }

    /// The most negative C(t) over `NEGATIVE_WINDOW` tau_c: (t, C).
    pub fn minimum(&self) -> Option<(f64, Estimate)> {
        let tc = self.mean_free_time();
        self.shown()
            .into_iter()
            .filter(|&i| (NEGATIVE_WINDOW.0 * tc..=NEGATIVE_WINDOW.1 * tc).contains(&self.t[i]))
            .min_by(|&a, &b| self.c[a].total_cmp(&self.c[b]))
            .map(|i| (self.t[i], Estimate::new(self.c[i], self.stderr[i])))
    }

    /// The first lag after which C(t) is negative.
    pub fn first_negative(&self) -> Option<f64> {
        self.shown()
            .into_iter()
            .find(|&i| self.c[i] < 0.0)
            .map(|i| self.t[i])
    }

    /// The single-file tail -A t^{-3/2}/(8 T_g/m) with the prefactor A of
    /// (2/rho) sqrt(D0 S(0)/pi).
    pub fn tail(&self, t: f64, s0: f64) -> f64 {
        let p = &self.params;
        let a = theory::msd_single_file_general(
            1.0,
            p.density(),
            theory::diffusion_coefficient_free(p),
            s0,
        );
        vacf_single_file_tail(t, a, self.temperature, p.mass)
    }

    /// Weighted mean of C(t)/tail(t) over the lags in `TAIL_WINDOW` tau_c
    /// (errors of neighbouring lags are correlated: the error is the
    /// smallest single-lag error, not the weighted one).
    pub fn tail_ratio(&self, s0: f64) -> Option<Estimate> {
        let tc = self.mean_free_time();
        let rows: Vec<(f64, f64)> = self
            .shown()
            .into_iter()
            .filter(|&i| (TAIL_WINDOW.0 * tc..=TAIL_WINDOW.1 * tc).contains(&self.t[i]))
            .map(|i| {
                let f = self.tail(self.t[i], s0);
                (self.c[i] / f, (self.stderr[i] / f).abs())
            })
            .collect();
        if rows.is_empty() {
            return None;
        }
        let w: f64 = rows.iter().map(|r| r.1.powi(-2)).sum();
        let mean = rows.iter().map(|r| r.0 * r.1.powi(-2)).sum::<f64>() / w;
        let err = rows.iter().map(|r| r.1).fold(f64::INFINITY, f64::min);
        Some(Estimate::new(mean, err))
    }
}

pub struct Vacf {
    pub free: VacfCurve,
    pub elastic: VacfCurve,
    pub strong: VacfCurve,
    /// S(0) of the inelastic gas (Ornstein–Zernike fit of its S(k)).
    pub strong_s0: Estimate,
}

pub struct VacfOutcome {
    /// Free rods against e^{-gamma t} (exact).
    pub free: Check,
    /// The negative region of the elastic and of the r = 0.6 C(t).
    pub elastic_negative: Option<Check>,
    pub strong_negative: Option<Check>,
    /// The elastic tail against -A t^{-3/2}/(8 T_b/m), A Harris' prefactor.
    pub elastic_tail: Option<Check>,
    /// (measured C/tail of r = 0.6 over the tail window, with its S(0)).
    pub strong_tail: Option<Estimate>,
}

fn curve(d: &Data, name: &str, r: Option<f64>) -> Result<VacfCurve> {
    let [t, c, stderr, groups] = d.columns(
        name,
        TableKind::Vacf,
        ["t", "vacf", "stderr", "error_groups"],
    )?;
    Ok(VacfCurve {
        r,
        params: d.params(name)?,
        temperature: d.obs(name, Observable::Temperature)?.mean,
        t,
        c,
        stderr,
        groups,
    })
}

impl FigureChecks for Vacf {
    type Outcome = VacfOutcome;
    const FIGURE: &'static str = "fig16";

    fn measure(d: &Data) -> Result<Self> {
        let strong = plan::large_name(Some(paper::STRONG));
        Ok(Self {
            free: curve(d, &plan::large_name(None), None)?,
            elastic: curve(d, &plan::large_name(Some(1.0)), Some(1.0))?,
            strong_s0: super::fig18_msd_structure::structure_factor_k0(d, &strong)?,
            strong: curve(d, &strong, Some(paper::STRONG))?,
        })
    }

    fn check(&self) -> VacfOutcome {
        let fig = Self::FIGURE;
        let f = &self.free;
        let gamma = f.params.gamma;
        let free = max_z_check(
            "free C(t) vs exact e^{-γt}",
            fig,
            ("lag", "t"),
            (&f.t, &f.c, &f.stderr, &f.groups),
            |t| vacf_free(t, gamma),
            "Ornstein-Uhlenbeck velocities, sampled exactly by the piecewise-exact scheme",
        );
        let negative = |c: &VacfCurve, label: &str| {
            c.minimum().map(|(t, e)| {
                below(
                    &format!("{label} C(t) minimum (at t = {t:.2})"),
                    fig,
                    e,
                    0.0,
                    &format!(
                        "paper §V.A: the cage effect gives C(t) a negative region; most negative lag in [{}, {}] τ_c",
                        NEGATIVE_WINDOW.0, NEGATIVE_WINDOW.1
                    ),
                )
            })
        };
        let s0_elastic = theory::percus_structure_factor_k0(
            self.elastic.params.density(),
            self.elastic.params.sigma,
        );
        let elastic_tail = self.elastic.tail_ratio(s0_elastic).map(|q| {
            measurement(
                "elastic C(t) tail over -A t^{-3/2}/(8T_b/m), A = 2λ(D₀/π)^{1/2}",
                fig,
                q,
                1.0,
                &format!(
                    "single file: R(t) = A t^{{1/2}} (Harris) and C = R''/(2⟨v²⟩); weighted mean over lags in [{}, {}] τ_c (error: smallest single-lag error)",
                    TAIL_WINDOW.0, TAIL_WINDOW.1
                ),
            )
        });
        VacfOutcome {
            free,
            elastic_negative: negative(&self.elastic, "elastic"),
            strong_negative: negative(&self.strong, &format!("r = {}", paper::STRONG)),
            elastic_tail,
            strong_tail: self.strong.tail_ratio(self.strong_s0.mean),
        }
    }
}

impl Checked for VacfOutcome {
    fn checks(&self) -> Vec<Check> {
        // A comparison without usable lags is a failed row with its reason.
        let fig = <Vacf as FigureChecks>::FIGURE;
        let or_missing = |c: &Option<Check>, name: &str, reason: String| {
            c.clone()
                .unwrap_or_else(|| not_computed(name, fig, CheckKind::Approximate, &reason))
        };
        let window = |w: (f64, f64)| format!("no lag in [{}, {}] τ_c", w.0, w.1);
        vec![
            self.free.clone(),
            or_missing(
                &self.elastic_negative,
                "elastic C(t) minimum",
                window(NEGATIVE_WINDOW),
            ),
            or_missing(
                &self.strong_negative,
                &format!("r = {} C(t) minimum", paper::STRONG),
                window(NEGATIVE_WINDOW),
            ),
            or_missing(
                &self.elastic_tail,
                "elastic C(t) tail over -A t^{-3/2}/(8T_b/m), A = 2λ(D₀/π)^{1/2}",
                window(TAIL_WINDOW),
            ),
        ]
    }
}
