//! Fig. 17: collective diffusion D(k), from the decay of F(k,t), in units
//! of D0/S(0) (paper Appendix A: D -> D0/S(0) in the overdamped regime):
//! the elastic gas against damped-sound hydrodynamics, which tends to
//! D0/S(0) as k -> 0, and how far the relation holds for r = 0.8, 0.6
//! with S(0) from the Ornstein–Zernike fit of their S(k).

use super::{measurement, not_computed, Check, CheckKind, Checked, FigureChecks};
use crate::reproduce::data::Data;
use crate::reproduce::{paper, plan};
use anyhow::Result;
use rodgas::results::TableKind;
use rodgas::theory::transport::{density_relaxation_rate, isothermal_sound_speed_squared};
use rodgas::{theory, Estimate, Params};

/// Modes compared: k below this fraction of gamma/c (c the elastic
/// isothermal sound speed), where the damped-sound correction to D0/S(0)
/// is below (c k/gamma)^2 ~ 6%.
pub const SMALL_K: f64 = 0.25;

/// D(k) of one restitution.
pub struct DiffusionCurve {
    pub r: f64,
    pub params: Params,
    /// S(0): exact (1 - rho sigma)^2 for r = 1, OZ fit otherwise.
    pub s0: Estimate,
    pub k: Vec<f64>,
    pub d: Vec<f64>,
    pub stderr: Vec<f64>,
}

impl DiffusionCurve {
    /// D0 = T_b/(m gamma).
    pub fn d0(&self) -> f64 {
        theory::diffusion_coefficient_free(&self.params)
    }

    /// Rows with a finite D and error.
    pub fn shown(&self) -> Vec<usize> {
        (0..self.k.len())
            .filter(|&i| {
                self.d[i].is_finite() && self.stderr[i].is_finite() && self.stderr[i] > 0.0
            })
            .collect()
    }

    /// Weighted mean of D(k) S(0)/D0 / reference(k) over the shown k <
    /// `k_max`, with the error of the weighted mean (modes are
    /// independent) and the error of S(0) added.
    pub fn small_k_ratio(&self, k_max: f64, reference: impl Fn(f64) -> f64) -> Option<Estimate> {
        let scale = self.s0.mean / self.d0();
        let rows: Vec<(f64, f64)> = self
            .shown()
            .into_iter()
            .filter(|&i| self.k[i] < k_max)
            .map(|i| {
                let f = reference(self.k[i]);
                (self.d[i] * scale / f, self.stderr[i] * scale / f)
            })
            .collect();
        if rows.is_empty() {
            return None;
        }
        let w: f64 = rows.iter().map(|r| r.1.powi(-2)).sum();
        let mean = rows.iter().map(|r| r.0 * r.1.powi(-2)).sum::<f64>() / w;
        let rel_s0 = self.s0.stderr / self.s0.mean;
        Some(Estimate::new(
            mean,
            (1.0 / w + (mean * rel_s0).powi(2)).sqrt(),
        ))
    }
}

pub struct CollectiveDiffusion {
    /// r = 1, 0.8, 0.6.
    pub curves: Vec<DiffusionCurve>,
}

impl CollectiveDiffusion {
    pub fn elastic(&self) -> &DiffusionCurve {
        &self.curves[0]
    }

    /// c^2 = T_b/(m S(0)) of the elastic gas.
    pub fn sound_speed_squared(&self) -> f64 {
        let e = self.elastic();
        isothermal_sound_speed_squared(e.params.bath_temperature, e.params.mass, e.s0.mean)
    }

    /// The upper end of the small-k window: SMALL_K gamma/c.
    pub fn k_max(&self) -> f64 {
        SMALL_K * self.elastic().params.gamma / self.sound_speed_squared().sqrt()
    }

    /// Damped-sound D(k) S(0)/D0 of the elastic gas (NaN where the mode is
    /// an underdamped sound wave).
    pub fn hydrodynamic(&self, k: f64) -> f64 {
        let e = self.elastic();
        let gamma = e.params.gamma;
        density_relaxation_rate(k, gamma, self.sound_speed_squared()) / (k * k) * e.s0.mean / e.d0()
    }
}

pub struct CollectiveDiffusionOutcome {
    /// Elastic D(k) over damped sound at small k.
    pub elastic: Option<Check>,
    /// (r, D(k) S(0)/D0 at small k) for r < 1, and its check.
    pub inelastic: Vec<(f64, Estimate, Check)>,
    /// The comparisons without a mode below k_max: failed rows.
    pub missing: Vec<Check>,
    pub k_max: f64,
}

impl FigureChecks for CollectiveDiffusion {
    type Outcome = CollectiveDiffusionOutcome;
    const FIGURE: &'static str = "fig17";

    fn measure(d: &Data) -> Result<Self> {
        let curves = paper::RESTITUTIONS
            .iter()
            .map(|&r| {
                let name = plan::large_name(Some(r));
                let params = d.params(&name)?;
                let [k, dv, stderr] = d.columns(
                    &name,
                    TableKind::CollectiveDiffusion,
                    ["k", "diffusion", "stderr"],
                )?;
                let s0 = if r == 1.0 {
                    Estimate::new(
                        theory::percus_structure_factor_k0(params.density(), params.sigma),
                        0.0,
                    )
                } else {
                    super::fig18_msd_structure::structure_factor_k0(d, &name)?
                };
                Ok(DiffusionCurve {
                    r,
                    params,
                    s0,
                    k,
                    d: dv,
                    stderr,
                })
            })
            .collect::<Result<_>>()?;
        Ok(Self { curves })
    }

    fn check(&self) -> CollectiveDiffusionOutcome {
        let fig = Self::FIGURE;
        let k_max = self.k_max();
        let elastic = self
            .elastic()
            .small_k_ratio(k_max, |k| self.hydrodynamic(k))
            .map(|q| {
                measurement(
                    &format!("elastic D(k) over damped sound, k < {k_max:.3}"),
                    fig,
                    q,
                    1.0,
                    "D(k) from the slope of ln F(k,t) (window from 3 max(1/γ, τ_c) until F/F(0) = e^{-1.5}); hydrodynamics: ω² + iγω = c²k², c² = T_b/(m S(0)), slow root → D₀/S(0) as k → 0 (paper Appendix A); weighted mean over the modes",
                )
            });
        let no_mode = format!("no mode with a D(k) fit at k < {k_max:.3}");
        let mut missing = Vec::new();
        if elastic.is_none() {
            missing.push(not_computed(
                "elastic D(k) over damped sound",
                fig,
                CheckKind::Approximate,
                &no_mode,
            ));
        }
        for c in &self.curves[1..] {
            if c.small_k_ratio(k_max, |_| 1.0).is_none() {
                missing.push(not_computed(
                    &format!("r = {}: D(k) S(0)/D₀", c.r),
                    fig,
                    CheckKind::Approximate,
                    &no_mode,
                ));
            }
        }
        let inelastic = self.curves[1..]
            .iter()
            .filter_map(|c| {
                let q = c.small_k_ratio(k_max, |_| 1.0)?;
                let check = measurement(
                    &format!("r = {}: D(k) S(0)/D₀, k < {k_max:.3}", c.r),
                    fig,
                    q,
                    1.0,
                    "paper Appendix A assumes D = D₀/S(0) for the inelastic gas too; S(0) from the Ornstein–Zernike fit of S(k); weighted mean over the modes",
                );
                Some((c.r, q, check))
            })
            .collect();
        CollectiveDiffusionOutcome {
            elastic,
            inelastic,
            missing,
            k_max,
        }
    }
}

impl Checked for CollectiveDiffusionOutcome {
    fn checks(&self) -> Vec<Check> {
        let mut v: Vec<Check> = self.elastic.iter().cloned().collect();
        v.extend(self.inelastic.iter().map(|x| x.2.clone()));
        v.extend(self.missing.iter().cloned());
        v
    }
}
