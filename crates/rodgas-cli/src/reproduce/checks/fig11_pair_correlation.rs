//! Fig. 11: pair correlation g(x) of the large system for r = 1, 0.8, 0.6,
//! against the exact hard-rod g(x) of the elastic gas (theory::pair, ring
//! form); its contact value, paper Eq. (pressure2), and the contact peak
//! that grows with inelasticity (paper §IV.E: clustering).

use super::{exact, exceeds, max_z_check, ratio, Check, Checked, FigureChecks};
use crate::reproduce::data::Data;
use crate::reproduce::{paper, plan};
use anyhow::Result;
use rodgas::results::{Observable, TableKind};
use rodgas::theory::pair::HardRodSystem;
use rodgas::{Estimate, Params};

/// The exact check covers distances up to L/20: beyond, g(x) - 1 is a few
/// 1e-4 and set by the slowest density modes, whose error bars a run of
/// the default preset underestimates (they relax in ~10^3 time units).
pub const EXACT_RANGE_OF_L: f64 = 0.05;

/// g(x) of one restitution.
pub struct PairCurve {
    pub r: f64,
    pub params: Params,
    pub x: Vec<f64>,
    pub g: Vec<f64>,
    pub stderr: Vec<f64>,
    pub contact: Estimate,
    pub blocks: usize,
}

pub struct PairCorrelation {
    pub curves: Vec<PairCurve>,
}

pub struct PairCorrelationOutcome {
    /// The elastic g(x) against the exact ring form, bin by bin (exact).
    pub exact: Option<Check>,
    /// The elastic contact value against 1/(1 - rho sigma) (exact).
    pub contact: Option<Check>,
    /// The contact value grows as r falls, per neighbouring pair.
    pub grows: Vec<Check>,
}

impl PairCurve {
    /// The elastic hard-rod gas of this point's N, L and sigma.
    pub fn hard_rods(&self) -> HardRodSystem {
        HardRodSystem::Ring {
            n: self.params.n,
            length: self.params.length,
            sigma: self.params.sigma,
        }
    }

    /// Width of the bins.
    pub fn width(&self) -> f64 {
        if self.x.len() > 1 {
            self.x[1] - self.x[0]
        } else {
            1.0
        }
    }
}

impl FigureChecks for PairCorrelation {
    type Outcome = PairCorrelationOutcome;
    const FIGURE: &'static str = "fig11";

    fn measure(d: &Data) -> Result<Self> {
        let curves = paper::RESTITUTIONS
            .iter()
            .map(|&r| {
                let name = plan::large_name(Some(r));
                let [x, g, stderr] =
                    d.columns(&name, TableKind::PairCorrelation, ["x", "g", "stderr"])?;
                Ok(PairCurve {
                    r,
                    params: d.params(&name)?,
                    x,
                    g,
                    stderr,
                    contact: d.obs(&name, Observable::PairCorrelationContact)?,
                    blocks: d.info(&name)?.blocks,
                })
            })
            .collect::<Result<_>>()?;
        Ok(Self { curves })
    }

    fn check(&self) -> PairCorrelationOutcome {
        let fig = Self::FIGURE;
        let mut o = PairCorrelationOutcome {
            exact: None,
            contact: None,
            grows: Vec::new(),
        };
        for c in self.curves.iter().filter(|c| c.r == 1.0) {
            let sys = c.hard_rods();
            let w = c.width();
            let x_max = EXACT_RANGE_OF_L * c.params.length;
            let keep: Vec<usize> = (0..c.x.len()).filter(|&i| c.x[i] <= x_max).collect();
            let pick = |v: &[f64]| keep.iter().map(|&i| v[i]).collect::<Vec<f64>>();
            let (x, g, e) = (pick(&c.x), pick(&c.g), pick(&c.stderr));
            let groups = vec![c.blocks as f64; x.len()];
            o.exact = Some(max_z_check(
                "g(x) vs the exact hard-rod g(x), r = 1",
                fig,
                ("bin", "x"),
                (&x, &g, &e, &groups),
                |xc| sys.pair_correlation_bin(xc - 0.5 * w, xc + 0.5 * w),
                &format!(
                    "exact finite-N form (sum of the n-th neighbour distance densities), bins up to x = L/{:.0}",
                    1.0 / EXACT_RANGE_OF_L
                ),
            ));
            o.contact = Some(
                exact(
                    "contact value g(σ+) vs 1/(1 - ρσ), r = 1",
                    fig,
                    c.contact,
                    sys.contact_value(),
                )
                .note("paper Eq. (pressure2); g(σ+) extrapolated log-linearly from the bins within min(σ, λ) of contact"),
            );
        }
        for w in self.curves.windows(2) {
            o.grows.push(exceeds(
                &format!("g(σ+) grows as r falls: r = {} over r = {}", w[1].r, w[0].r),
                fig,
                ratio(w[1].contact, w[0].contact),
                1.0,
                "paper §IV.E: inelastic rods cluster (more close pairs)",
            ));
        }
        o
    }
}

impl Checked for PairCorrelationOutcome {
    fn checks(&self) -> Vec<Check> {
        self.exact
            .iter()
            .chain(&self.contact)
            .chain(&self.grows)
            .cloned()
            .collect()
    }
}
