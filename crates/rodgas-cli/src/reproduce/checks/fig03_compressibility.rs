//! Fig. 3: isothermal compressibility from the pressure sweep (L = 40) at
//! r = 0.6 and r = 1, against the theory of Eq. (pressure) and the exact
//! elastic result.

use super::{exact, exceeds, measurement, Check, Checked, FigureChecks};
use crate::reproduce::data::{Data, Sweep};
use crate::reproduce::{paper, plan};
use anyhow::{anyhow, Result};
use rodgas::results::Observable;
use rodgas::{theory, Estimate};

/// P at every density for r = 0.6 and r = 1.
pub struct Compressibility {
    pub strong: Sweep,
    pub elastic: Sweep,
}

pub struct CompressibilityOutcome {
    /// (rho sigma, chi_T) at r = 0.6 and r = 1, by central differences.
    pub chi_strong: Vec<(f64, Estimate)>,
    pub chi_elastic: Vec<(f64, Estimate)>,
    /// (rho sigma, chi_T(0.6)/chi_T^el).
    pub ratio: Vec<(f64, Estimate)>,
    /// Elastic chi_T against the same difference of the exact pressure.
    pub elastic: Vec<Check>,
    /// chi_T(0.6) against the theory.
    pub formula: Vec<Check>,
    /// The largest ratio exceeds 1: more compressible than the elastic gas.
    pub larger: Check,
    /// Densities where the ratio exceeds 1 by more than 2 standard errors.
    pub above: usize,
}

/// chi_T of the inelastic gas at packing rs from Eqs. (Tg) and (pressure).
pub fn theory_chi(rs: f64, r: f64) -> f64 {
    theory::compressibility(&paper::at_packing(rs, r))
}

/// chi_T of the elastic gas in the thermodynamic limit, (1 - rho sigma)^2/(rho T_b).
pub fn elastic_chi(rs: f64) -> f64 {
    theory::elastic_compressibility(rs / paper::SIGMA, paper::SIGMA, paper::BATH_TEMPERATURE)
}

/// chi_T = 1/(rho dP/drho) by central differences over the density grid,
/// with the errors of the two pressures propagated; as (rho sigma, chi_T).
pub fn central_differences(s: &Sweep) -> Vec<(f64, Estimate)> {
    let q = &s.points;
    let rho: Vec<f64> = q.iter().map(|q| q.n as f64 / q.params.length).collect();
    let mut out = Vec::new();
    for k in 1..q.len().saturating_sub(1) {
        let (lo, hi) = (q[k - 1].value, q[k + 1].value);
        let dr = rho[k + 1] - rho[k - 1];
        let slope = (hi.mean - lo.mean) / dr;
        let slope_err = (hi.stderr.powi(2) + lo.stderr.powi(2)).sqrt() / dr;
        let chi = 1.0 / (rho[k] * slope);
        out.push((
            rho[k] * q[k].params.sigma,
            Estimate::new(chi, chi.abs() * slope_err / slope.abs()),
        ));
    }
    out
}

impl FigureChecks for Compressibility {
    type Outcome = CompressibilityOutcome;
    const FIGURE: &'static str = "fig3";

    fn measure(d: &Data) -> Result<Self> {
        let mut s = d
            .sweep(
                &[1.0, paper::STRONG],
                &d.preset.density_n,
                plan::density_name,
                Observable::Pressure,
            )?
            .into_iter();
        match (s.next(), s.next()) {
            (Some(elastic), Some(strong)) => Ok(Self { strong, elastic }),
            _ => Err(anyhow!("the density sweep has no pressures")),
        }
    }

    fn check(&self) -> CompressibilityOutcome {
        let fig = Self::FIGURE;
        let r = self.strong.r;
        let chi_strong = central_differences(&self.strong);
        let chi_elastic = central_differences(&self.elastic);
        // The same central difference applied to the exact finite-N elastic
        // pressure is the exact expectation of the elastic estimate.
        let q = &self.elastic.points;
        let pe = |k: usize| theory::elastic_pressure_finite_n(&q[k].params);
        let elastic = chi_elastic
            .iter()
            .enumerate()
            .map(|(k, (rs, c))| {
                let (nm, n0, np) = (q[k].n, q[k + 1].n, q[k + 2].n);
                let length = q[k + 1].params.length;
                let slope = (pe(k + 2) - pe(k)) / ((np - nm) as f64 / length);
                let expected = 1.0 / (n0 as f64 / length * slope);
                exact(
                    &format!("elastic χ_T by finite differences, ρσ = {rs:.3}"),
                    fig,
                    *c,
                    expected,
                )
                .note(&format!(
                    "expected: the same difference of the exact finite-N pressure; thermodynamic-limit χ_T = {:.4}",
                    elastic_chi(*rs)
                ))
            })
            .collect();
        let ratio: Vec<(f64, Estimate)> = chi_strong
            .iter()
            .map(|(rs, c)| {
                let el = elastic_chi(*rs);
                (*rs, Estimate::new(c.mean / el, c.stderr / el))
            })
            .collect();
        let formula = chi_strong
            .iter()
            .map(|(rs, c)| {
                measurement(
                    &format!("χ_T vs theory, r = {r}, ρσ = {rs:.3}"),
                    fig,
                    *c,
                    theory_chi(*rs, r),
                    "paper: theory from Eq. (pressure); its Fig. 3 compares without a number",
                )
            })
            .collect();
        let above = ratio
            .iter()
            .filter(|(_, q)| q.mean - 2.0 * q.stderr > 1.0)
            .count();
        let best = ratio
            .iter()
            .map(|p| p.1)
            .fold(
                Estimate::new(0.0, 0.0),
                |a, b| {
                    if b.mean > a.mean {
                        b
                    } else {
                        a
                    }
                },
            );
        let larger = exceeds(
            &format!("largest χ_T(r = {r})/χ_T^el"),
            fig,
            best,
            1.0,
            "paper: the inelastic gas is more compressible than the elastic one",
        );
        CompressibilityOutcome {
            chi_strong,
            chi_elastic,
            ratio,
            elastic,
            formula,
            larger,
            above,
        }
    }
}

impl Checked for CompressibilityOutcome {
    fn checks(&self) -> Vec<Check> {
        let mut v = self.elastic.clone();
        v.extend(self.formula.iter().cloned());
        v.push(self.larger.clone());
        v
    }
}
