//! Fig. 9: S(k) in log-spaced k bins with the Percus form; the wave number
//! below which modes relax too slowly for their error bars.

use super::caption::conclusion;
use super::style::{fit_log_y, r_label, RestitutionStyle, LIMIT, REFERENCE};
use super::Draw;
use crate::reproduce::checks::fig09_structure_factor::{
    StructureFactor, StructureFactorOutcome, SMALL_K_SIGMA,
};
use rodgas::theory;
use rodgas_plot::{Axis, FigureSpec, Legend, Panel, Scale, Series, SeriesKind};
use std::f64::consts::PI;

/// Log-spaced bins the 10^4 modes are averaged in for display.
const DISPLAY_BINS: usize = 60;

/// Average (x, y) in `bins` log-spaced bins; errors combined as for a mean.
pub(crate) fn log_bin(
    x: &[f64],
    y: &[f64],
    e: &[f64],
    bins: usize,
) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let (lo, hi) = (x[0].ln(), x[x.len() - 1].ln() + 1e-12);
    let mut out = (Vec::new(), Vec::new(), Vec::new());
    let mut i = 0;
    for b in 0..bins {
        let edge = lo + (hi - lo) * (b + 1) as f64 / bins as f64;
        let (mut sx, mut sy, mut se, mut c) = (0.0, 0.0, 0.0, 0.0);
        while i < x.len() && x[i].ln() <= edge {
            sx += x[i];
            sy += y[i];
            se += e[i] * e[i];
            c += 1.0;
            i += 1;
        }
        if c > 0.0 {
            out.0.push(sx / c);
            out.1.push(sy / c);
            out.2.push(se.sqrt() / c);
        }
    }
    out
}

impl Draw for StructureFactor {
    const NAME: &'static str = "fig09_structure_factor";

    fn draw(&self, o: &StructureFactorOutcome) -> FigureSpec {
        let (rho, sigma) = (self.elastic.density(), self.elastic.sigma);
        let mut panel = Panel::new(
            Axis::log("wave number", "kσ", ""),
            Axis::log("structure factor", "S(k)", ""),
        )
        .legend(Legend::LowerRight);
        for c in &self.curves {
            if c.k.is_empty() {
                continue;
            }
            let (kb, sb, eb) = log_bin(&c.k, &c.s, &c.stderr, DISPLAY_BINS);
            panel = panel.series(
                Series::line_markers(
                    &format!("simulation, {}", r_label(c.r)),
                    kb.iter().map(|x| x * sigma).collect(),
                    sb,
                    Some(eb),
                )
                .restitution_style(c.r),
            );
        }
        if let Some(&(_, ks)) = o.k_slow.last() {
            panel = panel.series(
                Series::guide(
                    "left of this line: modes slower than t_{block}/10 (errors unreliable)",
                    vec![ks * sigma, ks * sigma],
                    vec![0.3, 6.0],
                )
                .color(LIMIT),
            );
        }
        let kmin = 2.0 * PI / self.elastic.length * sigma;
        panel = panel.series(
            Series::function(
                "Percus (elastic), Eq. (sk\\_elastic)",
                SeriesKind::Line,
                kmin,
                4.0 * PI,
                300,
                Scale::Log,
                |ks| theory::percus_structure_factor(ks / sigma, rho, sigma),
            )
            .color(REFERENCE),
        );
        let small: Vec<String> = o
            .small
            .iter()
            .map(|(r, s)| {
                let percus = if *r == 1.0 {
                    format!("; Percus S(0) = {:.3}", self.percus_k0())
                } else {
                    String::new()
                };
                format!("{:.3} ± {:.3} (r = {r}{percus})", s.mean, s.stderr)
            })
            .collect();
        let caption = format!(
            "Paper (Fig. 9): S(k) of the elastic gas follows the Percus formula; the inelastic gas has a peak at small k that grows as r decreases (clustering, long-range correlations). \
             Measured mean S over the small-k window (modes relaxing within a tenth of a block, up to kσ = {SMALL_K_SIGMA}): {}. {}. {}. \
             Modes left of the vertical line relax more slowly than a tenth of a block (in ~S(k)/(D₀k²)), so their error bars are underestimated and the peak there needs the paper preset; data averaged in log-spaced k bins for display (the run's CSV holds every mode).",
            small.join(", "),
            conclusion(
                &o.grows,
                "The small-k peak grows as r falls",
                "A small-k peak growing with inelasticity",
            ),
            conclusion(
                o.percus.iter().chain(&o.window),
                "The elastic S(k) follows Percus (exact checks)",
                "Agreement of the elastic S(k) with Percus",
            ),
        );
        FigureSpec::new(Self::NAME, "Static structure factor", fit_log_y(panel)).caption(&caption)
    }
}
