//! Fig. 1: granular temperature against density (L = 40 sweep) and Eq. (Tg).

use super::{decreases, exact, measurement, Check, Checked, FigureChecks};
use crate::reproduce::data::{Data, Sweep, SweepPoint};
use crate::reproduce::{paper, plan};
use anyhow::Result;
use rodgas::results::Observable;
use rodgas::theory;

/// T_g at every density, per restitution.
pub struct Temperature {
    pub curves: Vec<Sweep>,
}

pub struct TemperatureOutcome {
    /// T_g = T_b for the elastic runs (exact).
    pub elastic: Vec<Check>,
    /// T_g against Eq. (Tg), r < 1.
    pub formula: Vec<Check>,
    /// (r, largest relative deviation from Eq. (Tg)), r < 1.
    pub worst: Vec<(f64, f64)>,
    /// T_g decreases monotonically with density, r < 1.
    pub decreasing: Vec<Check>,
}

impl FigureChecks for Temperature {
    type Outcome = TemperatureOutcome;
    const FIGURE: &'static str = "fig1";

    fn measure(d: &Data) -> Result<Self> {
        let curves = d.sweep(
            &paper::RESTITUTIONS,
            &d.preset.density_n,
            plan::density_name,
            Observable::Temperature,
        )?;
        Ok(Self { curves })
    }

    fn check(&self) -> TemperatureOutcome {
        let fig = Self::FIGURE;
        let mut o = TemperatureOutcome {
            elastic: Vec::new(),
            formula: Vec::new(),
            worst: Vec::new(),
            decreasing: Vec::new(),
        };
        for c in &self.curves {
            if c.r == 1.0 {
                for q in &c.points {
                    o.elastic.push(exact(
                        &format!("T_g = T_b, r = 1, N = {}", q.n),
                        fig,
                        q.value,
                        q.params.bath_temperature,
                    ));
                }
                continue;
            }
            let mut worst = 0.0f64;
            for q in &c.points {
                let th = theory::granular_temperature(&q.params);
                let dev = (q.value.mean - th) / th;
                if dev.abs() > worst.abs() {
                    worst = dev;
                }
                o.formula.push(measurement(
                    &format!("T_g vs Eq. (Tg), r = {}, N = {}", c.r, q.n),
                    fig,
                    q.value,
                    th,
                    "paper: agreement \"fairly good\", no number",
                ));
            }
            if !c.points.is_empty() {
                o.worst.push((c.r, worst));
            }
            let x: Vec<f64> = c.points.iter().map(SweepPoint::packing).collect();
            o.decreasing.push(decreases(
                &format!("T_g decreases monotonically with ρσ, r = {}", c.r),
                fig,
                &x,
                &c.values(),
                "paper: T_g falls with density",
            ));
        }
        o
    }
}

impl Checked for TemperatureOutcome {
    fn checks(&self) -> Vec<Check> {
        [&self.elastic, &self.formula, &self.decreasing]
            .into_iter()
            .flatten()
            .cloned()
            .collect()
    }
}
