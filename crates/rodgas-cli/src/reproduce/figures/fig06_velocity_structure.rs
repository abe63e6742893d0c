//! Fig. 6: S_v(k) with the elastic T_b/m and a k^{-1/2} guide.

use super::caption::conclusion;
use super::style::{fit_log_y, r_label, RestitutionStyle, REFERENCE};
use super::{list, Draw};
use crate::reproduce::checks::fig06_velocity_structure::{
    VelocityStructure, VelocityStructureOutcome, SMALL_K,
};
use rodgas_plot::{Axis, FigureSpec, Legend, Panel, Scale, Series, SeriesKind};
use std::f64::consts::PI;

impl Draw for VelocityStructure {
    const NAME: &'static str = "fig06_velocity_structure";

    fn draw(&self, o: &VelocityStructureOutcome) -> FigureSpec {
        let mut panel = Panel::new(
            Axis::log("wave number (labels)", "k", ""),
            Axis::log("velocity structure function", "S_v(k)", "T_b/m"),
        )
        .legend(Legend::LowerLeft);
        for c in &self.curves {
            panel = panel.series(
                Series::line_markers(
                    &format!("simulation, {}", r_label(c.r)),
                    c.k.clone(),
                    c.s_v.clone(),
                    Some(c.stderr.clone()),
                )
                .restitution_style(c.r),
            );
        }
        let k0 = 2.0 * PI / self.n as f64;
        panel = panel
            .series(
                Series::function(
                    "elastic: T_b/m",
                    SeriesKind::Dashed,
                    k0,
                    PI,
                    2,
                    Scale::Log,
                    |_| 1.0,
                )
                .color(REFERENCE),
            )
            .series(
                Series::function(
                    "guide ∝ k^{-1/2}",
                    SeriesKind::Guide,
                    0.12,
                    1.5,
                    20,
                    Scale::Log,
                    |k| 0.62 * (k / 0.3).powf(-0.5),
                )
                .color(REFERENCE),
            );
        let rise: Vec<String> = o
            .rise
            .iter()
            .map(|(r, q)| format!("{:.2} ± {:.2} (r = {r})", q.mean, q.stderr))
            .collect();
        let inelastic = o.rise.iter().map(|q| q.0).filter(|&r| r < 1.0);
        let caption = format!(
            "Paper (Fig. 6): the elastic gas has uncorrelated velocities (flat S_v = T_b/m); inelastic collisions correlate them, S_v(k) rises at small k (≈ k^{{-1/2}} in a middle range) and reaches a plateau at large k. \
             Measured: S_v at the {SMALL_K} smallest k over the large-k plateau = {}. {}. {}.",
            rise.join(", "),
            conclusion(
                &o.rises,
                &format!("S_v rises at small k for r = {}", list(inelastic)),
                "A rise of S_v at small k for r < 1",
            ),
            conclusion(
                &o.flat,
                "The elastic S_v(k) is flat within errors (exact check)",
                "A flat elastic S_v(k)",
            ),
        );
        FigureSpec::new(Self::NAME, "Velocity structure function", fit_log_y(panel))
            .caption(&caption)
    }
}
