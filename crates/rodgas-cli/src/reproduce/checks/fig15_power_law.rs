//! Fig. 15: power-law correlations of randomly kicked rods without friction
//! (`kicks` bath; Williams & MacKintosh, Phys. Rev. E 54, R9 (1996), quoted
//! in the paper's §IV.E): g(x) ∝ x^{-eta} over a range of x, with eta -> 0
//! as r -> 1 and eta -> 1/2 as r -> 0. eta is fitted on log–log axes over
//! [`FIT_FROM_LAMBDA`] lambda <= x <= [`FIT_TO_L`] L, with a jackknife
//! error over blocks (the run's `pair_correlation_exponent`).

use super::{approximate, exceeds, Check, Checked, FigureChecks};
use crate::reproduce::data::Data;
use crate::reproduce::plan;
use anyhow::Result;
use rodgas::observe::pair_correlation::PairCorrelationOptions;
use rodgas::results::{Observable, TableKind};
use rodgas::stats::fit::power_law_fit;
use rodgas::{Estimate, Params};

/// g(x) of the kicked rods at one restitution, with its power-law fit.
pub struct KickedCurve {
    pub r: f64,
    pub params: Params,
    pub x: Vec<f64>,
    pub g: Vec<f64>,
    pub stderr: Vec<f64>,
    /// eta with its jackknife error, and the fit window [length].
    pub eta: Estimate,
    pub window: [f64; 2],
    /// Amplitude A of the fitted A x^{-eta} (NaN without a fit).
    pub amplitude: f64,
}

pub struct PowerLaw {
    pub curves: Vec<KickedCurve>,
}

pub struct PowerLawOutcome {
    /// eta within (0, 1/2) per restitution.
    pub range: Vec<Check>,
    /// eta grows as r falls, per neighbouring pair.
    pub grows: Vec<Check>,
}

impl FigureChecks for PowerLaw {
    type Outcome = PowerLawOutcome;
    const FIGURE: &'static str = "fig15";

    fn measure(d: &Data) -> Result<Self> {
        let curves = plan::KICKS_RESTITUTIONS
            .iter()
            .map(|&r| {
                let name = plan::kicks_name(r);
                let [x, g, stderr] =
                    d.columns(&name, TableKind::PairCorrelation, ["x", "g", "stderr"])?;
                let params = d.params(&name)?;
                let obs = d.observers(&name)?;
                let window = [
                    obs.options::<PairCorrelationOptions>()
                        .pair_correlation_fit_from
                        * params.mean_free_path(),
                    obs.options::<PairCorrelationOptions>()
                        .pair_correlation_fit_to
                        * params.length,
                ];
                let amplitude = power_law_fit(&x, &g, &stderr, window[0], window[1])
                    .map_or(f64::NAN, |f| f.amplitude.mean);
                let eta = d
                    .obs(&name, Observable::PairCorrelationExponent)
                    .unwrap_or(Estimate::new(f64::NAN, f64::NAN));
                Ok(KickedCurve {
                    r,
                    params,
                    x,
                    g,
                    stderr,
                    eta,
                    window,
                    amplitude,
                })
            })
            .collect::<Result<_>>()?;
        Ok(Self { curves })
    }

    fn check(&self) -> PowerLawOutcome {
        let fig = Self::FIGURE;
        let mut o = PowerLawOutcome {
            range: Vec::new(),
            grows: Vec::new(),
        };
        for c in &self.curves {
            let e = c.eta;
            let pass = e.mean - 2.0 * e.stderr > 0.0 && e.mean + 2.0 * e.stderr < 0.5;
            o.range.push(approximate(
                &format!("η in (0, 1/2), kicks, r = {}", c.r),
                fig,
                e,
                0.5,
                pass,
                "Williams & MacKintosh: η → 0 as r → 1, η → 1/2 as r → 0 (pass: 0 < η ± 2 stderr < 1/2)",
            ));
        }
        // Restitutions descend: eta should rise from one to the next.
        for w in self.curves.windows(2) {
            let d = Estimate::new(
                w[1].eta.mean - w[0].eta.mean,
                w[1].eta.stderr.hypot(w[0].eta.stderr),
            );
            o.grows.push(exceeds(
                &format!("η grows as r falls: η(r = {}) − η(r = {})", w[1].r, w[0].r),
                fig,
                d,
                0.0,
                "Williams & MacKintosh: stronger power-law correlations for more inelastic rods",
            ));
        }
        o
    }
}

impl Checked for PowerLawOutcome {
    fn checks(&self) -> Vec<Check> {
        self.range.iter().chain(&self.grows).cloned().collect()
    }
}
