//! Fig. 10: mean-square displacement R(t) of free rods (exact), elastic
//! rods in single file (Harris law) and inelastic rods (larger R).

use super::{
    approx, exact, exceeds, max_z_check, not_computed, ratio, Check, CheckKind, Checked,
    FigureChecks,
};
use crate::reproduce::data::Data;
use crate::reproduce::{paper, plan};
use anyhow::Result;
use rodgas::results::{Observable, TableKind};
use rodgas::{theory, Estimate, Params};

/// R(t) is compared with infinite-line laws up to this fraction of the
/// ring's relaxation time L^2/(4 pi^2 D) (see [`ring_time`]).
pub const RING_FRACTION: f64 = 0.2;
/// Fewest time origins behind a lag that is shown.
pub const MIN_ORIGINS_SHOWN: f64 = 20.0;
/// Fewest time origins behind the lag of the Harris comparison.
pub const MIN_ORIGINS_HARRIS: f64 = 50.0;

/// R(t) of one kind of rod: `r` is None for free rods.
pub struct MsdCurve {
    pub r: Option<f64>,
    pub t: Vec<f64>,
    pub msd: Vec<f64>,
    pub stderr: Vec<f64>,
    /// Time origins and groups of blocks behind each lag.
    pub origins: Vec<f64>,
    pub groups: Vec<f64>,
}

impl MsdCurve {
    /// The lags shown: seen from enough time origins for an error bar (the
    /// last lags are not), with a finite error and a positive R.
    pub fn shown(&self) -> Vec<usize> {
        (0..self.t.len())
            .take_while(|&i| self.origins[i] >= MIN_ORIGINS_SHOWN)
            .filter(|&i| self.stderr[i].is_finite() && self.msd[i] > 0.0)
            .collect()
    }

    /// The last lag at or below `t` (the first lag if none is).
    fn at_or_below(&self, t: f64) -> (f64, Estimate) {
        let i = self.t.iter().rposition(|&v| v <= t).unwrap_or(0);
        (self.t[i], Estimate::new(self.msd[i], self.stderr[i]))
    }
}

pub struct Msd {
    /// Free rods, elastic rods, r = 0.6, in this order.
    pub free: MsdCurve,
    pub elastic: MsdCurve,
    pub strong: MsdCurve,
    pub free_params: Params,
    pub elastic_params: Params,
    /// T_g of the free rods, and T_g (mean) at r = 0.6.
    pub free_temperature: Estimate,
    pub strong_temperature: f64,
}

pub struct MsdOutcome {
    /// Free rods against the exact Ornstein-Uhlenbeck R(t) (exact).
    pub free: Check,
    /// Free rods stay at T_b (exact).
    pub free_temperature: Check,
    /// Elastic R(t) against the Harris law at the longest usable lag.
    pub harris: Option<Check>,
    /// (lag, R(0.6)/R(1), the check that it exceeds 1).
    pub ratio: Option<(f64, Estimate, Check)>,
    /// Lags beyond this feel the finite ring: RING_FRACTION L^2/(4 pi^2 D).
    pub t_ring: f64,
    /// D = D0/S(0), the elastic collective diffusion constant.
    pub collective_diffusion: f64,
}

/// The time L^2/(4 pi^2 D) in which the slowest density mode of the ring,
/// k = 2 pi/L, relaxes, D = D0/S(0) the collective diffusion constant of
/// the elastic gas (D0 = T_b/(m gamma), S(0) = (1 - rho sigma)^2 from
/// Percus; docs/physics.md §4 and paper Appendix A). Beyond a fraction of it the
/// finite ring is felt: a tagged rod's R(t) crosses over from single-file
/// sub-diffusion to the centre-of-mass diffusion 2 D0 t/N.
pub fn ring_time(p: &Params) -> f64 {
    p.length.powi(2) / (4.0 * std::f64::consts::PI.powi(2) * collective_diffusion(p))
}

/// D0/S(0), S(0) of the Percus form.
pub fn collective_diffusion(p: &Params) -> f64 {
    let s0 = theory::percus_structure_factor_k0(p.density(), p.sigma);
    theory::diffusion_coefficient_free(p) / s0
}

fn curve(d: &Data, name: &str, r: Option<f64>) -> Result<MsdCurve> {
    let [t, msd, stderr, origins, groups] = d.columns(
        name,
        TableKind::Msd,
        ["t", "msd", "stderr", "n_origins", "error_groups"],
    )?;
    Ok(MsdCurve {
        r,
        t,
        msd,
        stderr,
        origins,
        groups,
    })
}

impl FigureChecks for Msd {
    type Outcome = MsdOutcome;
    const FIGURE: &'static str = "fig10";

    fn measure(d: &Data) -> Result<Self> {
        let (free, elastic, strong) = (
            plan::large_name(None),
            plan::large_name(Some(1.0)),
            plan::large_name(Some(paper::STRONG)),
        );
        Ok(Self {
            free: curve(d, &free, None)?,
            elastic: curve(d, &elastic, Some(1.0))?,
            strong: curve(d, &strong, Some(paper::STRONG))?,
            free_params: d.params(&free)?,
            elastic_params: d.params(&elastic)?,
            free_temperature: d.obs(&free, Observable::Temperature)?,
            strong_temperature: d.obs(&strong, Observable::Temperature)?.mean,
        })
    }

    fn check(&self) -> MsdOutcome {
        let fig = Self::FIGURE;
        let p1 = &self.elastic_params;
        let t_ring = RING_FRACTION * ring_time(p1);
        let f = &self.free;
        let pf = &self.free_params;
        let free = max_z_check(
            "free R(t) vs exact 2(T_b/mγ)(t - (1-e^{-γt})/γ)",
            fig,
            ("lag", "t"),
            (&f.t, &f.msd, &f.stderr, &f.groups),
            |t| theory::msd_free(t, pf),
            "independent Ornstein-Uhlenbeck rods",
        );
        // Harris law at the longest lag seen from enough origins, within the
        // cap t_ring (asymptotic: approximate).
        let el = &self.elastic;
        let shown = el.shown();
        let harris = shown
            .iter()
            .rposition(|&i| el.origins[i] >= MIN_ORIGINS_HARRIS && el.t[i] <= t_ring)
            .filter(|&k| k > 0)
            .map(|k| {
                let i = shown[k];
                approx(
                    &format!(
                        "elastic R(t) vs Harris 2λ(D₀t/π)^{{1/2}} at t = {:.0}",
                        el.t[i]
                    ),
                    fig,
                    Estimate::new(el.msd[i], el.stderr[i]),
                    theory::msd_single_file(el.t[i], p1),
                    0.15,
                    &format!("Harris (1965): single-file asymptote for t ≫ 1/γ, τ_c, on an infinite line; compared at t ≤ {RING_FRACTION} L²/(4π²D) = {t_ring:.0}, D = D₀/S(0), before the finite ring is felt"),
                )
            });
        // R(0.6)/R(1) at the longest lag both show, within the cap t_ring.
        let last = |c: &MsdCurve| c.shown().last().map(|&i| c.t[i]);
        let ratio = match (last(el), last(&self.strong)) {
            (Some(a), Some(b)) => {
                let lag = a.min(b).min(t_ring);
                let ((lag, re), (_, ri)) = (el.at_or_below(lag), self.strong.at_or_below(lag));
                let q = ratio(ri, re);
                let c = exceeds(
                    &format!("R(t) inelastic over elastic at t = {lag:.0}"),
                    fig,
                    q,
                    1.0,
                    &format!("paper: self-diffusion enhanced by inelasticity; compared at t ≤ {RING_FRACTION} L²/(4π²D) = {t_ring:.0}, before the finite ring is felt"),
                );
                Some((lag, q, c))
            }
            _ => None,
        };
        MsdOutcome {
            free,
            free_temperature: exact(
                "T_g = T_b, free rods",
                fig,
                self.free_temperature,
                pf.bath_temperature,
            ),
            harris,
            ratio,
            t_ring,
            collective_diffusion: collective_diffusion(p1),
        }
    }
}

impl Checked for MsdOutcome {
    fn checks(&self) -> Vec<Check> {
        let mut v = vec![self.free.clone()];
        // A comparison without a usable lag is a failed check with its reason.
        v.push(self.harris.clone().unwrap_or_else(|| {
            not_computed(
                "elastic R(t) vs Harris 2λ(D₀t/π)^{1/2}",
                <Msd as FigureChecks>::FIGURE,
                CheckKind::Approximate,
                &format!(
                    "no lag after the first seen from {MIN_ORIGINS_HARRIS} origins at t ≤ {RING_FRACTION} L²/(4π²D) = {:.0}",
                    self.t_ring
                ),
            )
        }));
        v.push(self.ratio.as_ref().map_or_else(
            || {
                not_computed(
                    "R(t) inelastic over elastic",
                    <Msd as FigureChecks>::FIGURE,
                    CheckKind::Approximate,
                    "the elastic or the inelastic R(t) shows no lag",
                )
            },
            |r| r.2.clone(),
        ));
        v.push(self.free_temperature.clone());
        v
    }
}
