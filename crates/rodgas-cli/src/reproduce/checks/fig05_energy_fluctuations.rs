//! Fig. 5: relative energy fluctuations against N at rho = 1, and the
//! elastic 2/N of Eq. (enerflut).

use super::{exact, exceeds, Check, Checked, FigureChecks};
use crate::reproduce::data::{Data, Sweep};
use crate::reproduce::{paper, plan};
use anyhow::Result;
use rodgas::results::Observable;
use rodgas::Estimate;

/// N (⟨E²⟩-⟨E⟩²)/⟨E⟩² of N independent Gaussian velocities (Eq. enerflut):
/// the elastic gas's exact value.
pub const ELASTIC_COEFFICIENT: f64 = 2.0;

/// (⟨E²⟩-⟨E⟩²)/⟨E⟩² at every N, per restitution.
pub struct EnergyFluctuations {
    pub curves: Vec<Sweep>,
}

pub struct EnergyFluctuationsOutcome {
    /// N ΔE²/E² = 2 at every N, r = 1 (exact).
    pub elastic: Vec<Check>,
    /// The coefficient of 1/N exceeds 2, r < 1.
    pub above: Vec<Check>,
    /// (r, weighted mean over N of N ΔE²/E²).
    pub coefficients: Vec<(f64, Estimate)>,
}

impl FigureChecks for EnergyFluctuations {
    type Outcome = EnergyFluctuationsOutcome;
    const FIGURE: &'static str = "fig5";

    fn measure(d: &Data) -> Result<Self> {
        let curves = d.sweep(
            &paper::RESTITUTIONS,
            &d.preset.size_n,
            plan::size_name,
            Observable::EnergyFluctuation,
        )?;
        Ok(Self { curves })
    }

    fn check(&self) -> EnergyFluctuationsOutcome {
        let fig = Self::FIGURE;
        let mut o = EnergyFluctuationsOutcome {
            elastic: Vec::new(),
            above: Vec::new(),
            coefficients: Vec::new(),
        };
        for c in &self.curves {
            let mut w = (0.0, 0.0);
            for q in &c.points {
                let n = q.n as f64;
                let scaled = Estimate::new(q.value.mean * n, q.value.stderr * n);
                if c.r == 1.0 {
                    o.elastic.push(exact(
                        &format!("N ΔE²/E² = 2, r = 1, N = {}", q.n),
                        fig,
                        scaled,
                        ELASTIC_COEFFICIENT,
                    ));
                }
                let wt = 1.0 / scaled.stderr.powi(2);
                w = (w.0 + wt * scaled.mean, w.1 + wt);
            }
            let mean = Estimate::new(w.0 / w.1, 1.0 / w.1.sqrt());
            o.coefficients.push((c.r, mean));
            if c.r < 1.0 {
                o.above.push(exceeds(
                    &format!("coefficient of 1/N above 2, r = {}", c.r),
                    fig,
                    mean,
                    ELASTIC_COEFFICIENT,
                    "paper: scaling 1/N with a coefficient larger than 2 for r < 1 (weighted mean over N)",
                ));
            }
        }
        o
    }
}

impl Checked for EnergyFluctuationsOutcome {
    fn checks(&self) -> Vec<Check> {
        [&self.elastic, &self.above]
            .into_iter()
            .flatten()
            .cloned()
            .collect()
    }
}
