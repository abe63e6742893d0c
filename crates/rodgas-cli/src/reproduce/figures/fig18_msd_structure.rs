//! Fig. 18: R(t)/t^{1/2} for r = 1, 0.8, 0.6 with the long-time prefactor
//! (2/rho) sqrt(D0 S(0)/pi) of each (paper §V.B).

use super::caption::conclusion;
use super::style::{color_of, r_label, RestitutionStyle, LIMIT};
use super::Draw;
use crate::reproduce::checks::fig18_msd_structure::{MsdStructure, MsdStructureOutcome};
use rodgas_plot::{Axis, FigureSpec, Legend, Panel, Series};

impl Draw for MsdStructure {
    const NAME: &'static str = "fig18_msd_structure";

    fn draw(&self, o: &MsdStructureOutcome) -> FigureSpec {
        let mut panel = Panel::new(
            Axis::log("time", "t", "ℓ(m/T_b)^{1/2}"),
            Axis::linear("", "R(t)/t^{1/2}", "ℓ²(T_b/m)^{1/2}/ℓ"),
        )
        .legend(Legend::UpperLeft);
        let (mut t_lo, mut t_hi, mut y_hi) = (f64::INFINITY, 0.0f64, 0.0f64);
        for c in &self.curves {
            let rows = c.shown();
            let xs: Vec<f64> = rows.iter().map(|&i| c.t[i]).collect();
            if let (Some(a), Some(b)) = (xs.first(), xs.last()) {
                t_lo = t_lo.min(*a);
                t_hi = t_hi.max(*b);
            }
            let ys: Vec<f64> = rows.iter().map(|&i| c.ratio[i]).collect();
            y_hi = ys.iter().copied().fold(y_hi, f64::max);
            panel = panel.series(
                Series::line_markers(
                    &r_label(c.r),
                    xs,
                    ys,
                    Some(rows.iter().map(|&i| c.stderr[i]).collect()),
                )
                .restitution_style(c.r),
            );
        }
        for c in &self.curves {
            let a = c.prediction().mean;
            y_hi = y_hi.max(a);
            panel = panel.series(
                Series::dashed(
                    &format!("(2/ρ)(D₀S(0)/π)^{{1/2}}, r = {}", c.r),
                    vec![t_lo, t_hi],
                    vec![a, a],
                )
                .color(color_of(c.r)),
            );
        }
        panel = panel.series(
            Series::guide(
                "longest lag compared",
                vec![o.t_max, o.t_max],
                vec![0.0, 1.1 * y_hi],
            )
            .color(LIMIT),
        );
        let mut caption = "Paper (§V.B): at long times R(t) → (2/ρ)(D₀S(0)t/π)^{1/2}, so the larger S(0) of the inelastic gas explains its larger self-diffusion. ".to_string();
        for (r, t, q, c) in &o.prefactors {
            let pred = self
                .curves
                .iter()
                .find(|x| x.r == *r)
                .map(|x| x.prediction());
            if let Some(pred) = pred {
                caption.push_str(&format!(
                    "r = {r}: R/t^{{1/2}} = {:.2} ± {:.2} at t = {t:.0} against {:.2} ± {:.2} ({}). ",
                    q.mean,
                    q.stderr,
                    pred.mean,
                    pred.stderr,
                    if c.pass { "a measurement: the paper gives no number" } else { "not computed" }
                ));
            }
        }
        for c in &o.missing {
            caption.push_str(&format!("{}. ", conclusion([c], "", &c.name)));
        }
        caption.push_str("S(0) = (1-ρσ)² for r = 1 (Harris' law) and from the Ornstein–Zernike fit of S(k) for r < 1; lags beyond the vertical line feel the finite ring.");
        FigureSpec::new(Self::NAME, "Self-diffusion and structure", panel).caption(&caption)
    }
}
