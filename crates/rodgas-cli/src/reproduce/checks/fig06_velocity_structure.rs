//! Fig. 6: velocity structure function S_v(k) of the large system: flat
//! for the elastic gas, rising at small k for r < 1.

use super::{chi2, chi2_check, exceeds, ratio, Check, Checked, FigureChecks};
use crate::reproduce::data::Data;
use crate::reproduce::{paper, plan};
use anyhow::Result;
use rodgas::results::TableKind;
use rodgas::Estimate;

/// Smallest wave numbers averaged for the small-k level of S_v.
pub const SMALL_K: usize = 5;
/// Largest wave numbers averaged for the plateau of S_v.
pub const LARGE_K: usize = 50;

/// S_v(k) of one restitution.
pub struct VelocityStructureCurve {
    pub r: f64,
    pub k: Vec<f64>,
    pub s_v: Vec<f64>,
    pub stderr: Vec<f64>,
    /// Blocks behind each error.
    pub blocks: usize,
}

pub struct VelocityStructure {
    pub curves: Vec<VelocityStructureCurve>,
    /// N = L of the large system.
    pub n: usize,
}

pub struct VelocityStructureOutcome {
    /// The elastic S_v(k) is flat (exact).
    pub flat: Option<Check>,
    /// S_v at small k over the plateau exceeds 1, r < 1.
    pub rises: Vec<Check>,
    /// (r, S_v at the smallest k over the plateau).
    pub rise: Vec<(f64, Estimate)>,
}

impl FigureChecks for VelocityStructure {
    type Outcome = VelocityStructureOutcome;
    const FIGURE: &'static str = "fig6";

    fn measure(d: &Data) -> Result<Self> {
        let curves = paper::RESTITUTIONS
            .iter()
            .map(|&r| {
                let name = plan::large_name(Some(r));
                let [k, s_v, stderr] =
                    d.columns(&name, TableKind::VelocityStructure, ["k", "s_v", "stderr"])?;
                Ok(VelocityStructureCurve {
                    r,
                    k,
                    s_v,
                    stderr,
                    blocks: d.info(&name)?.blocks,
                })
            })
            .collect::<Result<_>>()?;
        let n = d.params(&plan::large_name(Some(1.0)))?.n;
        Ok(Self { curves, n })
    }

    fn check(&self) -> VelocityStructureOutcome {
        let fig = Self::FIGURE;
        let mut o = VelocityStructureOutcome {
            flat: None,
            rises: Vec::new(),
            rise: Vec::new(),
        };
        for c in &self.curves {
            let (k, s, e) = (&c.k, &c.s_v, &c.stderr);
            if c.r == 1.0 {
                // The shape against the modes' own mean: all modes share the
                // total kinetic energy, which collisions conserve and only the
                // bath relaxes (in 1/(2 gamma), slower than a mode's own
                // decorrelation by collisions), so its fluctuation moves every
                // mode together, and mean z^2 against T_b/m would count one
                // energy fluctuation N/2 times. The level, <v^2> = T_b/m, is
                // the exact T_g = T_b check of this point.
                let level = s.iter().sum::<f64>() / s.len().max(1) as f64;
                let chi = chi2(k, s, e, c.blocks, |_| level);
                o.flat = Some(chi2_check(
                    "S_v(k) flat, r = 1 (shape, against the mean over k)",
                    fig,
                    chi,
                    &format!(
                        "independent Maxwellian velocities; mean over k {level:.5} (its level T_b/m is the T_g = T_b check)"
                    ),
                ));
            }
            // Small-k rise: mean of the smallest k over the mean of the largest.
            let small = SMALL_K.min(s.len());
            let lo = Estimate::of_samples(&s[..small]);
            let hi = Estimate::of_samples(&s[s.len().saturating_sub(LARGE_K)..]);
            let lo_err = e[..SMALL_K.min(e.len())]
                .iter()
                .map(|x| x * x)
                .sum::<f64>()
                .sqrt()
                / SMALL_K as f64;
            let q = ratio(Estimate::new(lo.mean, lo_err), hi);
            o.rise.push((c.r, q));
            if c.r < 1.0 {
                o.rises.push(exceeds(
                    &format!("S_v(small k)/S_v(large k) > 1, r = {}", c.r),
                    fig,
                    q,
                    1.0,
                    "paper: S_v rises at small k for r < 1",
                ));
            }
        }
        o
    }
}

impl Checked for VelocityStructureOutcome {
    fn checks(&self) -> Vec<Check> {
        self.flat.iter().chain(&self.rises).cloned().collect()
    }
}
