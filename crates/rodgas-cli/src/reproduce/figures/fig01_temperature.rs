//! Fig. 1: T_g against rho sigma, with Eq. (Tg) and the elastic T_b.

use super::caption::conclusion;
use super::style::{color_of, r_label, RestitutionStyle};
use super::{list, Draw};
use crate::reproduce::checks::fig01_temperature::{Temperature, TemperatureOutcome};
use crate::reproduce::data::SweepPoint;
use crate::reproduce::paper;
use rodgas::theory;
use rodgas_plot::{Axis, FigureSpec, Legend, Panel, Scale, Series, SeriesKind};

impl Draw for Temperature {
    const NAME: &'static str = "fig01_temperature";

    fn draw(&self, o: &TemperatureOutcome) -> FigureSpec {
        let mut panel = Panel::new(
            Axis::linear("packing fraction", "ρσ", ""),
            Axis::linear("granular temperature", "T_g", "T_b"),
        )
        .legend(Legend::LowerLeft);
        for c in &self.curves {
            panel = panel.series(
                Series::points(
                    &format!("simulation, {}", r_label(c.r)),
                    c.points.iter().map(SweepPoint::packing).collect(),
                    c.points.iter().map(|q| q.value.mean).collect(),
                    Some(c.points.iter().map(|q| q.value.stderr).collect()),
                )
                .restitution_style(c.r),
            );
        }
        for r in paper::INELASTIC {
            // Eq. (Tg) depends on the density only: evaluate it on a continuous rho.
            let g = move |rs: f64| theory::granular_temperature(&paper::at_packing(rs, r));
            panel = panel.series(
                Series::function(
                    &format!("Eq. (Tg), r = {r}"),
                    SeriesKind::Line,
                    0.005,
                    0.82,
                    200,
                    Scale::Linear,
                    g,
                )
                .color(color_of(r)),
            );
        }
        panel = panel.series(
            Series::function(
                "elastic: T_g = T_b",
                SeriesKind::Dashed,
                0.0,
                0.82,
                2,
                Scale::Linear,
                |_| 1.0,
            )
            .color(color_of(1.0)),
        );
        let setting =
            self.curves
                .iter()
                .find_map(|c| c.points.first())
                .map_or(String::new(), |q| {
                    let p = &q.params;
                    format!(
                        " (L = {}, σ = {}, γ = {}, T_b = {})",
                        p.length, p.sigma, p.gamma, p.bath_temperature
                    )
                });
        let inelastic = || o.worst.iter().map(|w| w.0);
        let worst: Vec<String> = o
            .worst
            .iter()
            .map(|(r, dev)| format!("{:+.1}% (r = {r})", 100.0 * dev))
            .collect();
        let caption = format!(
            "Paper (Fig. 1): T_g falls with density and with inelasticity, and Eq. (Tg) agrees \"fairly well\". \
             Measured{setting}: {}; largest relative deviation from Eq. (Tg): {}. {}. {}.",
            conclusion(
                &o.decreasing,
                &format!("T_g decreases monotonically with ρσ for r = {}", list(inelastic())),
                "a monotonic decrease of T_g with ρσ",
            ),
            worst.join(", "),
            "The deviations from Eq. (Tg) are measurements: the paper gives no number for the agreement",
            conclusion(
                &o.elastic,
                "Elastic runs give T_g = T_b within errors (exact checks)",
                "T_g = T_b for the elastic runs",
            ),
        );
        FigureSpec::new(Self::NAME, "Granular temperature vs density", panel).caption(&caption)
    }
}
