//! Fig. 8: distribution of a rod's time between collisions in the large
//! system, against the exponential law of the same mean; the exact elastic
//! collision rate.

use super::{approximate, exact, Check, Checked, FigureChecks};
use crate::reproduce::data::Data;
use crate::reproduce::{paper, plan};
use anyhow::Result;
use rodgas::results::{Observable, TableKind};
use rodgas::{theory, Estimate, Params};

/// Largest total-variation distance to the exponential law that counts as
/// "follows the exponential law".
pub const MAX_DISTANCE: f64 = 0.15;

/// P(t) of one restitution, in bins of centre `t`.
pub struct CollisionTimeCurve {
    pub r: f64,
    pub t: Vec<f64>,
    pub pdf: Vec<f64>,
    pub stderr: Vec<f64>,
    /// A rod's mean time between collisions ⟨t⟩.
    pub mean_interval: f64,
}

pub struct CollisionTimePdf {
    pub curves: Vec<CollisionTimeCurve>,
    /// The elastic point's parameters and its collisions per rod and time.
    pub elastic: Params,
    pub elastic_rate: Estimate,
}

pub struct CollisionTimePdfOutcome {
    /// Total-variation distance to e^{-t/⟨t⟩}/⟨t⟩ below [`MAX_DISTANCE`], per r.
    pub near_exponential: Vec<Check>,
    /// (r, distance, ⟨t⟩).
    pub distance: Vec<(f64, f64, f64)>,
    /// The elastic collision rate against (N-1)/F (T_b/pi m)^{1/2} (exact).
    pub rate: Check,
}

/// Total-variation distance of a binned pdf to the exponential with mean
/// `tau`: half the integral of |P - P_exp| (the fraction of probability
/// that would have to move), from bin averages of the exponential.
pub fn distance_to_exponential(t: &[f64], pdf: &[f64], tau: f64) -> f64 {
    let w = if t.len() > 1 { t[1] - t[0] } else { 1.0 };
    0.5 * (0..t.len())
        .map(|i| {
            let law =
                ((-(t[i] - w / 2.0).max(0.0) / tau).exp() - (-(t[i] + w / 2.0) / tau).exp()) / w;
            (pdf[i] - law).abs() * w
        })
        .sum::<f64>()
}

impl FigureChecks for CollisionTimePdf {
    type Outcome = CollisionTimePdfOutcome;
    const FIGURE: &'static str = "fig8";

    fn measure(d: &Data) -> Result<Self> {
        let curves = paper::RESTITUTIONS
            .iter()
            .map(|&r| {
                let name = plan::large_name(Some(r));
                let [t, pdf, stderr] =
                    d.columns(&name, TableKind::CollisionTimePdf, ["t", "pdf", "stderr"])?;
                Ok(CollisionTimeCurve {
                    r,
                    t,
                    pdf,
                    stderr,
                    mean_interval: d.obs(&name, Observable::MeanCollisionInterval)?.mean,
                })
            })
            .collect::<Result<_>>()?;
        let name = plan::large_name(Some(1.0));
        Ok(Self {
            curves,
            elastic: d.params(&name)?,
            elastic_rate: d.obs(&name, Observable::CollisionRate)?,
        })
    }

    fn check(&self) -> CollisionTimePdfOutcome {
        let fig = Self::FIGURE;
        let mut near_exponential = Vec::new();
        let mut distance = Vec::new();
        for c in &self.curves {
            let tau = c.mean_interval;
            let dist = distance_to_exponential(&c.t, &c.pdf, tau);
            distance.push((c.r, dist, tau));
            near_exponential.push(approximate(
                &format!("collision times near exponential, r = {}: total-variation distance to e^{{-t/⟨t⟩}}/⟨t⟩", c.r),
                fig,
                Estimate::new(dist, f64::NAN),
                0.0,
                dist < MAX_DISTANCE,
                &format!("paper: P(t) appears to follow the exponential law (pass: distance < {MAX_DISTANCE})"),
            ));
        }
        CollisionTimePdfOutcome {
            near_exponential,
            distance,
            rate: exact(
                "collision rate = (N-1)/F (T_b/πm)^{1/2}, r = 1, N = L = 1000",
                fig,
                self.elastic_rate,
                theory::elastic_collision_rate(&self.elastic),
            ),
        }
    }
}

impl Checked for CollisionTimePdfOutcome {
    fn checks(&self) -> Vec<Check> {
        let mut v = self.near_exponential.clone();
        v.push(self.rate.clone());
        v
    }
}
