//! Fig. 18: the MSD–structure relation of paper §V.B, R(t) -> (2/rho)
//! sqrt(D0 S(0) t/pi) at long times: the measured R(t)/sqrt(t) against the
//! prefactor fed by S(0) for r = 1 (exact S(0) = (1 - rho sigma)^2:
//! Harris' law) and r = 0.8, 0.6 (S(0) from the Ornstein–Zernike fit of
//! S(k)), the paper's explanation of why inelastic rods diffuse more.

use super::fig10_msd::{ring_time, RING_FRACTION};
use super::{measurement, not_computed, Check, CheckKind, Checked, FigureChecks};
use crate::reproduce::data::Data;
use crate::reproduce::{paper, plan};
use anyhow::{anyhow, Result};
use rodgas::results::TableKind;
use rodgas::{theory, Estimate, Params};

/// The prefactor is read at the longest lag below RING_FRACTION times the
/// ring's relaxation time, which should lie beyond LONG_TIME/gamma.
pub const LONG_TIME: f64 = 20.0;
/// Fewest time origins behind the lag read.
pub const MIN_ORIGINS: f64 = 50.0;

/// Modes of the Ornstein–Zernike fit of S(k): n = 3..=40 (the two slowest
/// relax in ~ S(0) L^2/(4 pi^2 n^2 D0), longer than a block at N = L = 1000;
/// k sigma <= 0.05 at the paper's point, where the k^4 term of 1/S(k) is
/// negligible).
pub const OZ_MODES: (usize, usize) = (3, 40);

/// S(0) of a point from the Ornstein–Zernike fit 1/S(k) = 1/S(0) + c2 k^2
/// (paper §IV.E), weighted least squares over the modes [`OZ_MODES`], the
/// error of 1/S being stderr/S^2.
pub fn structure_factor_k0(d: &Data, name: &str) -> Result<Estimate> {
    let [k, s, e] = d.columns(name, TableKind::StructureFactor, ["k", "s", "stderr"])?;
    let (lo, hi) = OZ_MODES;
    let rows: Vec<usize> = (lo - 1..hi.min(k.len()))
        .filter(|&i| s[i] > 0.0 && e[i] > 0.0)
        .collect();
    if rows.len() < 3 {
        return Err(anyhow!(
            "point {name}: too few S(k) modes for an Ornstein–Zernike fit"
        ));
    }
    let (mut sw, mut sx, mut sy, mut sxx, mut sxy) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for &i in &rows {
        let (x, y, ey) = (k[i] * k[i], 1.0 / s[i], e[i] / (s[i] * s[i]));
        let w = ey.powi(-2);
        sw += w;
        sx += w * x;
        sy += w * y;
        sxx += w * x * x;
        sxy += w * x * y;
    }
    let det = sw * sxx - sx * sx;
    let a = (sxx * sy - sx * sxy) / det;
    Ok(Estimate::new(1.0 / a, (sxx / det).sqrt() / (a * a)))
}

/// R(t)/sqrt(t) of one restitution.
pub struct PrefactorCurve {
    pub r: f64,
    pub params: Params,
    pub s0: Estimate,
    pub t: Vec<f64>,
    /// R(t)/sqrt(t) and its error [length^2/time^{1/2}].
    pub ratio: Vec<f64>,
    pub stderr: Vec<f64>,
    pub origins: Vec<f64>,
}

impl PrefactorCurve {
    /// (2/rho) sqrt(D0 S(0)/pi), with the error from S(0).
    pub fn prediction(&self) -> Estimate {
        let p = &self.params;
        let a = theory::msd_single_file_general(
            1.0,
            p.density(),
            theory::diffusion_coefficient_free(p),
            self.s0.mean,
        );
        Estimate::new(a, 0.5 * a * self.s0.stderr / self.s0.mean)
    }

    /// Lags from the mean free time on with a finite error seen from
    /// enough origins.
    pub fn shown(&self) -> Vec<usize> {
        let tau_c =
            self.params.mean_free_path() * (self.params.mass / self.params.bath_temperature).sqrt();
        (0..self.t.len())
            .filter(|&i| {
                self.stderr[i].is_finite() && self.origins[i] >= MIN_ORIGINS && self.t[i] >= tau_c
            })
            .collect()
    }

    /// (t, R/sqrt(t)) at the longest shown lag up to t_max; a run too
    /// short to reach LONG_TIME/gamma there is read at its longest lag all
    /// the same (and the check says so).
    pub fn long_time(&self, t_max: f64) -> Option<(f64, Estimate)> {
        self.shown()
            .into_iter()
            .rfind(|&i| self.t[i] <= t_max)
            .map(|i| (self.t[i], Estimate::new(self.ratio[i], self.stderr[i])))
    }
}

pub struct MsdStructure {
    /// r = 1, 0.8, 0.6.
    pub curves: Vec<PrefactorCurve>,
}

pub struct MsdStructureOutcome {
    /// (r, lag, measured prefactor, its check against the S(0) formula).
    pub prefactors: Vec<(f64, f64, Estimate, Check)>,
    /// The restitutions without a lag to compare at: failed rows.
    pub missing: Vec<Check>,
    /// RING_FRACTION L^2/(4 pi^2 D): the longest lag compared.
    pub t_max: f64,
}

impl FigureChecks for MsdStructure {
    type Outcome = MsdStructureOutcome;
    const FIGURE: &'static str = "fig18";

    fn measure(d: &Data) -> Result<Self> {
        let curves = paper::RESTITUTIONS
            .iter()
            .map(|&r| {
                let name = plan::large_name(Some(r));
                let params = d.params(&name)?;
                let s0 = if r == 1.0 {
                    Estimate::new(
                        theory::percus_structure_factor_k0(params.density(), params.sigma),
                        0.0,
                    )
                } else {
                    structure_factor_k0(d, &name)?
                };
                let [t, msd, e, origins] =
                    d.columns(&name, TableKind::Msd, ["t", "msd", "stderr", "n_origins"])?;
                let root: Vec<f64> = t.iter().map(|x| x.sqrt()).collect();
                Ok(PrefactorCurve {
                    r,
                    params,
                    s0,
                    ratio: msd.iter().zip(&root).map(|(m, s)| m / s).collect(),
                    stderr: e.iter().zip(&root).map(|(m, s)| m / s).collect(),
                    t,
                    origins,
                })
            })
            .collect::<Result<_>>()?;
        Ok(Self { curves })
    }

    fn check(&self) -> MsdStructureOutcome {
        let fig = Self::FIGURE;
        let t_max = RING_FRACTION * ring_time(&self.curves[0].params);
        let prefactors = self
            .curves
            .iter()
            .filter_map(|c| {
                let (t, q) = c.long_time(t_max)?;
                let pred = c.prediction();
                let early = if t < LONG_TIME / c.params.gamma {
                    format!("; t < {LONG_TIME}/γ: the run is too short for the asymptote")
                } else {
                    String::new()
                };
                let source = if c.r == 1.0 {
                    "S(0) = (1-ρσ)² exact: Harris' law"
                } else {
                    "S(0) from the Ornstein–Zernike fit of S(k)"
                };
                let check = measurement(
                    &format!("r = {}: R(t)/t^{{1/2}} at t = {t:.0} vs (2/ρ)(D₀S(0)/π)^{{1/2}}", c.r),
                    fig,
                    q,
                    pred.mean,
                    &format!(
                        "paper §V.B (Alexander–Pincus, Kollmann); {source}, S(0) = {:.3} ± {:.3}; longest lag up to {RING_FRACTION} L²/(4π²D), meant to be beyond {LONG_TIME}/γ{early}",
                        c.s0.mean, c.s0.stderr
                    ),
                );
                Some((c.r, t, q, check))
            })
            .collect();
        let missing = self
            .curves
            .iter()
            .filter(|c| c.long_time(t_max).is_none())
            .map(|c| {
                not_computed(
                    &format!("r = {}: R(t)/t^{{1/2}} vs (2/ρ)(D₀S(0)/π)^{{1/2}}", c.r),
                    fig,
                    CheckKind::Approximate,
                    &format!("no lag at t ≤ {RING_FRACTION} L²/(4π²D) = {t_max:.0}"),
                )
            })
            .collect();
        MsdStructureOutcome {
            prefactors,
            missing,
            t_max,
        }
    }
}

impl Checked for MsdStructureOutcome {
    fn checks(&self) -> Vec<Check> {
        self.prefactors
            .iter()
            .map(|x| x.3.clone())
            .chain(self.missing.iter().cloned())
            .collect()
    }
}
