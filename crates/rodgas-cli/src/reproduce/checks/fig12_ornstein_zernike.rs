//! Fig. 12: the Ornstein–Zernike form S(k) ≈ 1/(S(0)^{-1} + c2 k^2) at
//! small k (paper §IV.E), fitted to the large system's S(k) for r = 1,
//! 0.8, 0.6 over the widest window where it holds
//! ([`rodgas::observe::structure::oz_window`]): c2 < 0 for elastic rods
//! (Percus' S(k) rises with k), c2 > 0 for inelastic ones (the small-k
//! peak).

use super::{
    approximate, below, exact, exceeds, not_computed, Check, CheckKind, Checked, FigureChecks,
};
use crate::reproduce::data::Data;
use crate::reproduce::{paper, plan};
use anyhow::Result;
use rodgas::observe::structure::oz_window;
use rodgas::results::TableKind;
use rodgas::stats::fit::{ornstein_zernike_fit, ornstein_zernike_fit_windowed, OrnsteinZernikeFit};
use rodgas::{theory, Estimate, Params};

/// S(k) of one restitution and its OZ fit.
pub struct OzCurve {
    pub r: f64,
    pub params: Params,
    pub k: Vec<f64>,
    pub s: Vec<f64>,
    pub stderr: Vec<f64>,
    /// The fit, or why there is none.
    pub fit: std::result::Result<OrnsteinZernikeFit, String>,
}

pub struct OrnsteinZernike {
    pub curves: Vec<OzCurve>,
}

pub struct OrnsteinZernikeOutcome {
    /// Elastic S(0) and c2 against the same fit to Percus' S(k) (exact).
    pub percus: Vec<Check>,
    /// The sign of c2 per restitution: < 0 elastic, > 0 inelastic.
    pub sign: Vec<Check>,
    /// (r, S(0), c2, k window).
    pub fits: Vec<(f64, Estimate, Estimate, f64, f64)>,
}

impl FigureChecks for OrnsteinZernike {
    type Outcome = OrnsteinZernikeOutcome;
    const FIGURE: &'static str = "fig12";

    fn measure(d: &Data) -> Result<Self> {
        let curves = paper::RESTITUTIONS
            .iter()
            .map(|&r| {
                let name = plan::large_name(Some(r));
                let [k, s, stderr] =
                    d.columns(&name, TableKind::StructureFactor, ["k", "s", "stderr"])?;
                let params = d.params(&name)?;
                let info = d.info(&name)?;
                let rule = oz_window(&params, info.production_time / info.blocks as f64);
                let fit =
                    ornstein_zernike_fit_windowed(&k, &s, &stderr, rule).map_err(|e| e.to_string());
                Ok(OzCurve {
                    r,
                    params,
                    k,
                    s,
                    stderr,
                    fit,
                })
            })
            .collect::<Result<_>>()?;
        Ok(Self { curves })
    }

    fn check(&self) -> OrnsteinZernikeOutcome {
        let fig = Self::FIGURE;
        let mut o = OrnsteinZernikeOutcome {
            percus: Vec::new(),
            sign: Vec::new(),
            fits: Vec::new(),
        };
        for c in &self.curves {
            let f = match &c.fit {
                Ok(f) => f,
                Err(e) => {
                    let none = Estimate::new(f64::NAN, f64::NAN);
                    o.sign.push(approximate(
                        &format!("OZ fit, r = {}", c.r),
                        fig,
                        none,
                        0.0,
                        false,
                        &format!("no fit: {e}"),
                    ));
                    // The exact checks of r = 1 need the fit: they fail.
                    if c.r == 1.0 {
                        for what in ["S(0)", "c2"] {
                            o.percus.push(not_computed(
                                &format!("OZ {what} vs Percus, r = 1"),
                                fig,
                                CheckKind::Exact,
                                &format!("no Ornstein-Zernike fit of the simulated S(k): {e}"),
                            ));
                        }
                    }
                    continue;
                }
            };
            o.fits
                .push((c.r, f.structure_factor_zero, f.c2, f.k_min, f.k_max));
            let window = format!(
                "{:.3} ≤ kσ ≤ {:.3}",
                f.k_min * c.params.sigma,
                f.k_max * c.params.sigma
            );
            if c.r == 1.0 {
                // What the same estimator gives for Percus' S(k) on the same
                // modes, window and weights: the k^4 terms of 1/S bias c2 a
                // little over a wide window, and the reference carries that.
                let (rho, sigma) = (c.params.density(), c.params.sigma);
                let percus: Vec<f64> =
                    c.k.iter()
                        .map(|&k| theory::percus_structure_factor(k, rho, sigma))
                        .collect();
                let weights: Vec<f64> = c
                    .stderr
                    .iter()
                    .zip(&c.s)
                    .zip(&percus)
                    .map(|((e, s), p)| e * (p / s).powi(2))
                    .collect();
                match ornstein_zernike_fit(&c.k, &percus, &weights, f.k_min, f.k_max) {
                    Ok(p) => {
                        o.percus.push(
                            exact(
                                &format!("OZ S(0) vs Percus, r = 1, {window}"),
                                fig,
                                f.structure_factor_zero,
                                p.structure_factor_zero.mean,
                            )
                            .note("reference: the same weighted fit of 1/S vs k² to Percus' S(k), Eq. (sk_elastic), on the same modes; Percus is the N → ∞ form"),
                        );
                        o.percus.push(
                            exact(
                                &format!("OZ c2 vs Percus, r = 1, {window}"),
                                fig,
                                f.c2,
                                p.c2.mean,
                            )
                            .note(&format!(
                                "c2 in length²; Percus' k² coefficient -σ²(a/3 + a²/12) = {:.5}, a = ρσ/(1-ρσ); the reference is the same fit to Percus' S(k)",
                                -sigma * sigma * (rho * sigma / (1.0 - rho * sigma) / 3.0
                                    + (rho * sigma / (1.0 - rho * sigma)).powi(2) / 12.0)
                            )),
                        );
                    }
                    // The reference cannot be computed: both exact checks
                    // fail, with the reason.
                    Err(e) => {
                        for what in ["S(0)", "c2"] {
                            o.percus.push(not_computed(
                                &format!("OZ {what} vs Percus, r = 1, {window}"),
                                fig,
                                CheckKind::Exact,
                                &format!("the fit to Percus' S(k) failed: {e}"),
                            ));
                        }
                    }
                }
                o.sign.push(below(
                    &format!("OZ c2 < 0, r = 1, {window}"),
                    fig,
                    f.c2,
                    0.0,
                    "paper §IV.E: c2 is negative for hard rods",
                ));
            } else {
                o.sign.push(exceeds(
                    &format!("OZ c2 > 0, r = {}, {window}", c.r),
                    fig,
                    f.c2,
                    0.0,
                    "paper §IV.E: c2 is positive for the inelastic gas",
                ));
            }
        }
        o
    }
}

impl Checked for OrnsteinZernikeOutcome {
    fn checks(&self) -> Vec<Check> {
        self.percus.iter().chain(&self.sign).cloned().collect()
    }
}
