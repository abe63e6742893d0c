//! Fig. 4: velocity distributions of the large system, their kurtosis, and
//! the elastic gas's Maxwellian.

use super::{approx, at, exact, exceeds, Check, Checked, FigureChecks};
use crate::reproduce::data::Data;
use crate::reproduce::{paper, plan};
use anyhow::Result;
use rodgas::results::{Observable, TableKind};
use rodgas::Estimate;

/// Largest relative deviation from the paper's kurtosis that counts as
/// agreement: the paper quotes "≈ 3.3" (text of Fig. 4), two significant
/// digits, so its value lies within 3.3 ± 0.05 (1.5%); the check allows
/// the measurement's 2 standard errors beyond that ([`super::approx`]).
pub const KURTOSIS_TOLERANCE: f64 = 0.05 / paper::KURTOSIS_STRONG;

/// P(v) of one restitution.
pub struct VelocityCurve {
    pub r: f64,
    pub v: Vec<f64>,
    pub pdf: Vec<f64>,
    pub stderr: Vec<f64>,
    /// The Gaussian of the same variance, at `v`.
    pub gaussian: Vec<f64>,
    /// ⟨v²⟩ (mean only: it scales the right panel).
    pub second_moment: f64,
    pub kurtosis: Estimate,
}

pub struct VelocityPdf {
    pub curves: Vec<VelocityCurve>,
    /// N = L of the large system.
    pub n: usize,
    /// T_g of the elastic large system and its bath temperature.
    pub elastic_temperature: Estimate,
    pub bath_temperature: f64,
}

pub struct VelocityPdfOutcome {
    /// (r, kurtosis).
    pub kurtosis: Vec<(f64, Estimate)>,
    /// Elastic gas: kurtosis 3 and T_g = T_b (exact).
    pub maxwellian: Vec<Check>,
    /// Kurtosis above 3 at r = 0.6.
    pub tails: Check,
    /// Kurtosis at r = 0.6 against the paper's 3.3.
    pub quoted: Check,
}

impl FigureChecks for VelocityPdf {
    type Outcome = VelocityPdfOutcome;
    const FIGURE: &'static str = "fig4";

    fn measure(d: &Data) -> Result<Self> {
        let curves = paper::RESTITUTIONS
            .iter()
            .map(|&r| {
                let name = plan::large_name(Some(r));
                let [v, pdf, stderr, gaussian] = d.columns(
                    &name,
                    TableKind::VelocityPdf,
                    ["v", "pdf", "stderr", "gaussian"],
                )?;
                Ok(VelocityCurve {
                    r,
                    v,
                    pdf,
                    stderr,
                    gaussian,
                    second_moment: d.obs(&name, Observable::VelocityMoment2)?.mean,
                    kurtosis: d.obs(&name, Observable::Kurtosis)?,
                })
            })
            .collect::<Result<_>>()?;
        let elastic = plan::large_name(Some(1.0));
        let p = d.params(&elastic)?;
        Ok(Self {
            curves,
            n: p.n,
            elastic_temperature: d.obs(&elastic, Observable::Temperature)?,
            bath_temperature: p.bath_temperature,
        })
    }

    fn check(&self) -> VelocityPdfOutcome {
        let fig = Self::FIGURE;
        let kurtosis: Vec<(f64, Estimate)> =
            self.curves.iter().map(|c| (c.r, c.kurtosis)).collect();
        let strong = paper::STRONG;
        let k6 = at(&kurtosis, strong);
        VelocityPdfOutcome {
            maxwellian: vec![
                exact("kurtosis = 3, r = 1", fig, at(&kurtosis, 1.0), 3.0),
                exact(
                    "T_g = T_b, r = 1, N = L = 1000",
                    fig,
                    self.elastic_temperature,
                    self.bath_temperature,
                ),
            ],
            tails: exceeds(
                &format!("kurtosis > 3, r = {strong}"),
                fig,
                k6,
                3.0,
                "paper: overpopulated tails",
            ),
            quoted: approx(
                &format!("kurtosis, r = {strong}"),
                fig,
                k6,
                paper::KURTOSIS_STRONG,
                KURTOSIS_TOLERANCE,
                &format!(
                    "paper: ⟨v⁴⟩/⟨v²⟩² ≈ {} at r = {strong}",
                    paper::KURTOSIS_STRONG
                ),
            ),
            kurtosis,
        }
    }
}

impl Checked for VelocityPdfOutcome {
    fn checks(&self) -> Vec<Check> {
        let mut v = vec![self.maxwellian[0].clone(), self.tails.clone()];
        v.push(self.quoted.clone());
        v.push(self.maxwellian[1].clone());
        v
    }
}
