//! Fig. 2: pressure against density (L = 40 sweep), Eq. (pressure) and the
//! exact elastic pressure.

use super::{below, exact, measurement, ratio, Check, Checked, FigureChecks};
use crate::reproduce::data::{Data, Sweep};
use crate::reproduce::{paper, plan};
use anyhow::Result;
use rodgas::results::Observable;
use rodgas::{theory, Estimate};

/// P at every density, per restitution.
pub struct Pressure {
    pub curves: Vec<Sweep>,
}

pub struct PressureOutcome {
    /// P against the exact finite-N elastic pressure, r = 1.
    pub elastic: Vec<Check>,
    /// P against Eq. (pressure), r < 1.
    pub formula: Vec<Check>,
    /// P(r < 1) below the elastic pressure at the densest point.
    pub slower: Vec<Check>,
    /// (rho sigma, P(r = 0.6)/P(r = 1)) at the densest point.
    pub ratio: Option<(f64, Estimate)>,
}

impl FigureChecks for Pressure {
    type Outcome = PressureOutcome;
    const FIGURE: &'static str = "fig2";

    fn measure(d: &Data) -> Result<Self> {
        let curves = d.sweep(
            &paper::RESTITUTIONS,
            &d.preset.density_n,
            plan::density_name,
            Observable::Pressure,
        )?;
        Ok(Self { curves })
    }

    fn check(&self) -> PressureOutcome {
        let fig = Self::FIGURE;
        let mut o = PressureOutcome {
            elastic: Vec::new(),
            formula: Vec::new(),
            slower: Vec::new(),
            ratio: None,
        };
        for c in &self.curves {
            for q in &c.points {
                if c.r == 1.0 {
                    o.elastic.push(exact(
                        &format!("P = T_b (1/L + (N-1)/(L - Nσ)), r = 1, N = {}", q.n),
                        fig,
                        q.value,
                        theory::elastic_pressure_finite_n(&q.params),
                    ));
                } else {
                    o.formula.push(measurement(
                        &format!("P vs Eq. (pressure), r = {}, N = {}", c.r, q.n),
                        fig,
                        q.value,
                        theory::pressure(&q.params),
                        "paper: Eq. (pressure) with T_g from Eq. (Tg); its Fig. 2 compares without a number",
                    ));
                }
            }
            if let (true, Some(q)) = (c.r < 1.0, c.points.last()) {
                o.slower.push(below(
                    &format!("P(r = {}) below elastic P at ρσ = {:.2}", c.r, q.packing()),
                    fig,
                    q.value,
                    theory::elastic_pressure_finite_n(&q.params),
                    "paper: P grows slower than the elastic pressure",
                ));
            }
        }
        let last = |r: f64| {
            self.curves
                .iter()
                .find(|c| c.r == r)
                .and_then(|c| c.points.last())
        };
        if let (Some(p6), Some(p1)) = (last(paper::STRONG), last(1.0)) {
            o.ratio = Some((p6.packing(), ratio(p6.value, p1.value)));
        }
        o
    }
}

impl Checked for PressureOutcome {
    fn checks(&self) -> Vec<Check> {
        [&self.elastic, &self.formula, &self.slower]
            .into_iter()
            .flatten()
            .cloned()
            .collect()
    }
}
