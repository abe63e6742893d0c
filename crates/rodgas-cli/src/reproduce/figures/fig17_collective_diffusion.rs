//! Fig. 17: D(k) S(0)/D0 against k for r = 1, 0.8, 0.6, with 1 (paper
//! Appendix A) and the elastic damped-sound curve.

use super::caption::conclusion;
use super::style::{color_of, r_label, RestitutionStyle, REFERENCE};
use super::Draw;
use crate::reproduce::checks::fig17_collective_diffusion::{
    CollectiveDiffusion, CollectiveDiffusionOutcome,
};
use rodgas_plot::{Axis, FigureSpec, Legend, Panel, Scale, Series, SeriesKind};

impl Draw for CollectiveDiffusion {
    const NAME: &'static str = "fig17_collective_diffusion";

    fn draw(&self, o: &CollectiveDiffusionOutcome) -> FigureSpec {
        let mut panel = Panel::new(
            Axis::linear("wave number", "k", "1/ℓ"),
            Axis::linear("collective diffusion", "D(k) S(0)/D₀", "1").range(0.0, 2.5),
        )
        .legend(Legend::UpperLeft);
        let mut k_hi = 0.0f64;
        for c in &self.curves {
            let rows = c.shown();
            let scale = c.s0.mean / c.d0();
            k_hi = rows.iter().map(|&i| c.k[i]).fold(k_hi, f64::max);
            panel = panel.series(
                Series::points(
                    &r_label(c.r),
                    rows.iter().map(|&i| c.k[i]).collect(),
                    rows.iter().map(|&i| c.d[i] * scale).collect(),
                    Some(rows.iter().map(|&i| c.stderr[i] * scale).collect()),
                )
                .restitution_style(c.r),
            );
        }
        let k_hi = k_hi.max(o.k_max) * 1.05;
        panel = panel
            .series(
                Series::dashed("D = D₀/S(0) (Appendix A)", vec![0.0, k_hi], vec![1.0, 1.0])
                    .color(REFERENCE),
            )
            .series(
                Series::function(
                    "damped sound, r = 1",
                    SeriesKind::Line,
                    k_hi * 1e-3,
                    k_hi,
                    60,
                    Scale::Linear,
                    |k| self.hydrodynamic(k),
                )
                .color(color_of(1.0)),
            )
            .series(
                Series::guide(
                    &format!("k = {:.3} (window of the checks)", o.k_max),
                    vec![o.k_max, o.k_max],
                    vec![0.0, 2.5],
                )
                .color(super::style::LIMIT),
            );
        let e = self.elastic();
        let mut caption = format!(
            "Paper (Appendix A): in the overdamped regime density modes relax with D = D₀/S(0), D₀ = T_b/(mγ). D(k) is the decay rate of F(k,t) = ⟨ρ_k(t)ρ_{{-k}}(0)⟩/N over k², from a fit of ln F(k,t) (γ = {}). {}. ",
            e.params.gamma,
            o.elastic.as_ref().map_or(
                "The elastic D(k) could not be compared".to_string(),
                |c| format!(
                    "The elastic gas against damped-sound hydrodynamics (solid: ω² + iγω = c²k², c² = T_b/(mS(0))), which tends to D₀/S(0) as k → 0: D/D_hydro = {:.2} ± {:.2} (a measurement)",
                    c.value, c.stderr
                ),
            )
        );
        for (r, q, c) in &o.inelastic {
            caption.push_str(&format!(
                "r = {r}: D S(0)/D₀ = {:.2} ± {:.2} at k < {:.3}{}. ",
                q.mean,
                q.stderr,
                o.k_max,
                if c.pass {
                    " (a measurement: the paper gives no number)"
                } else {
                    ": not computed"
                }
            ));
        }
        for c in &o.missing {
            caption.push_str(&format!("{}. ", conclusion([c], "", &c.name)));
        }
        caption.push_str("S(0) is (1-ρσ)² for r = 1 and the Ornstein–Zernike extrapolation of S(k) for r < 1; the slowest modes relax in S(0)L²/(4π²D₀), longer than the run, so their points scatter.");
        FigureSpec::new(Self::NAME, "Collective diffusion", panel).caption(&caption)
    }
}
