//! Fig. 9: static structure factor S(k) of the large system, against the
//! Percus form for the elastic gas; the small-k peak for r < 1.

use super::{chi2, chi2_check, exact, exceeds, filter3, ratio, Check, Checked, FigureChecks};
use crate::reproduce::data::Data;
use crate::reproduce::{paper, plan};
use anyhow::Result;
use rodgas::observe::structure::slow_mode_limit;
use rodgas::results::TableKind;
use rodgas::{theory, Estimate, Params};

/// Upper end, in k sigma, of the small-k window.
pub const SMALL_K_SIGMA: f64 = 0.1;

/// S(k) of one restitution.
pub struct StructureCurve {
    pub r: f64,
    pub params: Params,
    pub k: Vec<f64>,
    pub s: Vec<f64>,
    pub stderr: Vec<f64>,
    /// Production time per block, and blocks.
    pub block_time: f64,
    pub blocks: usize,
}

pub struct StructureFactor {
    pub curves: Vec<StructureCurve>,
    /// The elastic point's parameters (density and sigma of the Percus form).
    pub elastic: Params,
}

pub struct StructureFactorOutcome {
    /// The elastic S(k) against Percus above the slow modes (exact).
    pub percus: Option<Check>,
    /// The elastic mean S over the small-k window against Percus (exact).
    pub window: Option<Check>,
    /// S over the small-k window grows as r falls, per neighbouring pair.
    pub grows: Vec<Check>,
    /// (r, mean S over the small-k window).
    pub small: Vec<(f64, Estimate)>,
    /// (r, wave number below which modes relax slower than a tenth of a block).
    pub k_slow: Vec<(f64, f64)>,
}

impl StructureFactor {
    /// S(0) of the Percus form at the elastic point's density.
    pub fn percus_k0(&self) -> f64 {
        theory::percus_structure_factor_k0(self.elastic.density(), self.elastic.sigma)
    }
}

impl FigureChecks for StructureFactor {
    type Outcome = StructureFactorOutcome;
    const FIGURE: &'static str = "fig9";

    fn measure(d: &Data) -> Result<Self> {
        let curves = paper::RESTITUTIONS
            .iter()
            .map(|&r| {
                let name = plan::large_name(Some(r));
                let [k, s, stderr] =
                    d.columns(&name, TableKind::StructureFactor, ["k", "s", "stderr"])?;
                let info = d.info(&name)?;
                Ok(StructureCurve {
                    r,
                    params: d.params(&name)?,
                    k,
                    s,
                    stderr,
                    block_time: info.production_time / info.blocks as f64,
                    blocks: info.blocks,
                })
            })
            .collect::<Result<_>>()?;
        Ok(Self {
            curves,
            elastic: d.params(&plan::large_name(Some(1.0)))?,
        })
    }

    fn check(&self) -> StructureFactorOutcome {
        let fig = Self::FIGURE;
        let (rho, sigma) = (self.elastic.density(), self.elastic.sigma);
        let mut o = StructureFactorOutcome {
            percus: None,
            window: None,
            grows: Vec::new(),
            small: Vec::new(),
            k_slow: Vec::new(),
        };
        for c in &self.curves {
            let (k, s, e) = (&c.k, &c.s, &c.stderr);
            // Modes slower than a tenth of a block give underestimated errors.
            let k_slow = slow_mode_limit(&c.params, c.block_time);
            o.k_slow.push((c.r, k_slow));
            let idx: Vec<usize> = (0..k.len())
                .filter(|&i| k[i] > k_slow && k[i] * sigma < SMALL_K_SIGMA)
                .collect();
            let m = idx.len().max(1) as f64;
            let lo = Estimate::new(
                idx.iter().map(|&i| s[i]).sum::<f64>() / m,
                idx.iter().map(|&i| e[i] * e[i]).sum::<f64>().sqrt() / m,
            );
            o.small.push((c.r, lo));
            if c.r == 1.0 {
                let (kk, ss, ee) = filter3(k, s, e, |q, _, _| q > k_slow);
                let chi = chi2(&kk, &ss, &ee, c.blocks, |q| {
                    theory::percus_structure_factor(q, rho, sigma)
                });
                o.percus = Some(chi2_check(
                    &format!("S(k) vs Percus, r = 1, kσ > {:.3}", k_slow * sigma),
                    fig,
                    chi,
                    "Percus is the N → ∞ form (finite-N corrections O(1/N)); modes slower than t_block/10 excluded",
                ));
                let th = idx
                    .iter()
                    .map(|&i| theory::percus_structure_factor(k[i], rho, sigma))
                    .sum::<f64>()
                    / m;
                o.window = Some(exact(
                    &format!(
                        "mean S(k) for {:.3} < kσ < {SMALL_K_SIGMA} vs Percus, r = 1",
                        k_slow * sigma
                    ),
                    fig,
                    lo,
                    th,
                ));
            }
        }
        for w in o.small.windows(2) {
            o.grows.push(exceeds(
                &format!(
                    "S(k_min) grows as r falls: r = {} over r = {}",
                    w[1].0, w[0].0
                ),
                fig,
                ratio(w[1].1, w[0].1),
                1.0,
                "paper: the small-k peak grows with inelasticity",
            ));
        }
        o
    }
}

impl Checked for StructureFactorOutcome {
    fn checks(&self) -> Vec<Check> {
        self.percus
            .iter()
            .chain(&self.window)
            .chain(&self.grows)
            .cloned()
            .collect()
    }
}
