//! Fig. 7: distribution of the gaps between neighbouring rods of the large
//! system, against the exact elastic form and the exponential law.

use super::{exceeds, max_z_check, ratio, Check, Checked, FigureChecks};
use crate::reproduce::data::Data;
use crate::reproduce::{paper, plan};
use anyhow::Result;
use rodgas::results::TableKind;
use rodgas::{theory, Estimate, Params};

/// Fewest expected gaps per block in a bin of the exact P(δx) check.
pub const SPACING_MIN_COUNTS: f64 = 30.0;
/// The tail of P(δx) compared with the exponential law: δx > σ + this λ.
pub const TAIL_FREE_PATHS: f64 = 5.0;

/// P(δx) of one restitution, in bins of centre `dx`.
pub struct SpacingCurve {
    pub r: f64,
    pub dx: Vec<f64>,
    pub pdf: Vec<f64>,
    pub stderr: Vec<f64>,
}

pub struct SpacingPdf {
    pub curves: Vec<SpacingCurve>,
    /// The elastic point's parameters.
    pub elastic: Params,
    /// Snapshots of the gaps per block, and blocks, of the elastic point.
    pub snapshots: f64,
    pub blocks: usize,
}

pub struct SpacingPdfOutcome {
    /// The elastic P(δx) against the exact finite-N form (exact).
    pub exact: Option<Check>,
    /// The first bin above the exponential law, r < 1.
    pub small: Vec<Check>,
    /// The tail beyond σ + 5λ above the exponential law, r < 1.
    pub large: Vec<Check>,
    /// (r, observed/exponential in the first bin, beyond σ + 5λ).
    pub excess: Vec<(f64, Estimate, Estimate)>,
}

impl SpacingPdf {
    /// Width of the bins of `c`.
    pub fn width(c: &SpacingCurve) -> f64 {
        if c.dx.len() > 1 {
            c.dx[1] - c.dx[0]
        } else {
            1.0
        }
    }

    /// The bin average of the thermodynamic-limit law e^{-(δx-σ)/λ}/λ
    /// around `centre`, with the elastic λ.
    pub fn law_bin(&self, centre: f64, width: f64) -> f64 {
        let p = &self.elastic;
        theory::spacing_pdf_limit_bin(
            centre - width / 2.0,
            centre + width / 2.0,
            p.sigma,
            p.mean_free_path(),
        )
    }
}

impl FigureChecks for SpacingPdf {
    type Outcome = SpacingPdfOutcome;
    const FIGURE: &'static str = "fig7";

    fn measure(d: &Data) -> Result<Self> {
        let curves = paper::RESTITUTIONS
            .iter()
            .map(|&r| {
                let [dx, pdf, stderr] = d.columns(
                    &plan::large_name(Some(r)),
                    TableKind::SpacingPdf,
                    ["dx", "pdf", "stderr"],
                )?;
                Ok(SpacingCurve { r, dx, pdf, stderr })
            })
            .collect::<Result<_>>()?;
        let name = plan::large_name(Some(1.0));
        let elastic = d.params(&name)?;
        let point = d.point(&name)?;
        let info = &point.summary.run.info;
        let every = point
            .summary
            .observers
            .resolved_snapshot_every(&elastic, info.dt);
        Ok(Self {
            curves,
            snapshots: info.steps_per_block as f64 / every as f64,
            blocks: info.blocks,
            elastic,
        })
    }

    fn check(&self) -> SpacingPdfOutcome {
        let fig = Self::FIGURE;
        let p1 = &self.elastic;
        let (sigma, lambda) = (p1.sigma, p1.mean_free_path());
        let mut o = SpacingPdfOutcome {
            exact: None,
            small: Vec::new(),
            large: Vec::new(),
            excess: Vec::new(),
        };
        for c in &self.curves {
            let (x, p, e) = (&c.dx, &c.pdf, &c.stderr);
            let width = Self::width(c);
            let law = |c: f64| self.law_bin(c, width);
            if c.r == 1.0 {
                let f = p1.free_length();
                let fin = |c: f64| {
                    theory::spacing_pdf_finite_bin(c - width / 2.0, c + width / 2.0, p1.n, sigma, f)
                };
                // Only bins with at least SPACING_MIN_COUNTS expected gaps per
                // block: with fewer, a bin's block error comes from a handful
                // of counts and its z is far from Student t (small counts give
                // small errors: the far tail's z lean negative). max |z|, not
                // mean z^2: neighbouring bins move together, since the block
                // means follow the ring's slow density modes.
                let blocks = vec![self.blocks as f64; x.len()];
                let keep: Vec<usize> = (0..x.len())
                    .filter(|&i| {
                        fin(x[i]) * width * p1.n as f64 * self.snapshots >= SPACING_MIN_COUNTS
                    })
                    .collect();
                let pick = |v: &[f64]| keep.iter().map(|&i| v[i]).collect::<Vec<f64>>();
                let (kx, kp, ke, kb) = (pick(x), pick(p), pick(e), pick(&blocks));
                o.exact = Some(max_z_check(
                    "P(δx) vs finite-N exact form (N-1)/F (1-g/F)^{N-2}, r = 1",
                    fig,
                    ("bin", "δx"),
                    (&kx, &kp, &ke, &kb),
                    fin,
                    &format!(
                        "bin averages of the exact pdf; bins with fewer than {SPACING_MIN_COUNTS} expected gaps per block left out ({} of {})",
                        x.len() - keep.len(),
                        x.len()
                    ),
                ));
            }
            // First bin and the tail beyond TAIL_FREE_PATHS lambda, relative to the exponential law.
            let first = Estimate::new(p[0], e[0]);
            let q_small = ratio(first, Estimate::new(law(x[0]), 0.0));
            let tail: Vec<usize> = (0..x.len())
                .filter(|&i| x[i] - sigma > TAIL_FREE_PATHS * lambda)
                .collect();
            let obs_tail: f64 = tail.iter().map(|&i| p[i]).sum();
            let obs_err: f64 = tail.iter().map(|&i| e[i] * e[i]).sum::<f64>().sqrt();
            let th_tail: f64 = tail.iter().map(|&i| law(x[i])).sum();
            let q_large = ratio(
                Estimate::new(obs_tail, obs_err),
                Estimate::new(th_tail, 0.0),
            );
            o.excess.push((c.r, q_small, q_large));
            if c.r < 1.0 {
                o.small.push(exceeds(
                    &format!("P(δx → σ) above the exponential law, r = {}", c.r),
                    fig,
                    q_small,
                    1.0,
                    "paper: more small gaps (clusters)",
                ));
                o.large.push(exceeds(
                    &format!(
                        "P(δx > σ + {TAIL_FREE_PATHS}λ) above the exponential law, r = {}",
                        c.r
                    ),
                    fig,
                    q_large,
                    1.0,
                    "paper: more large voids",
                ));
            }
        }
        o
    }
}

impl Checked for SpacingPdfOutcome {
    fn checks(&self) -> Vec<Check> {
        let mut v: Vec<Check> = self.exact.iter().cloned().collect();
        for (s, l) in self.small.iter().zip(&self.large) {
            v.push(s.clone());
            v.push(l.clone());
        }
        v
    }
}
