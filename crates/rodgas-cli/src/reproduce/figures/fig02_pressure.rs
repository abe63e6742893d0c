//! Fig. 2: P against rho sigma, with Eq. (pressure) and the elastic Tonks law.

use super::caption::conclusion;
use super::style::{color_of, fit_log_y, r_label, RestitutionStyle};
use super::{list, Draw};
use crate::reproduce::checks::fig02_pressure::{Pressure, PressureOutcome};
use crate::reproduce::data::SweepPoint;
use crate::reproduce::paper;
use rodgas::theory;
use rodgas_plot::{Axis, FigureSpec, Legend, Panel, Scale, Series, SeriesKind};

impl Draw for Pressure {
    const NAME: &'static str = "fig02_pressure";

    fn draw(&self, o: &PressureOutcome) -> FigureSpec {
        let mut panel = Panel::new(
            Axis::linear("packing fraction", "ρσ", ""),
            Axis::log("pressure", "P", "T_b/σ"),
        )
        .legend(Legend::UpperLeft);
        for c in &self.curves {
            // In units of T_b/sigma.
            panel = panel.series(
                Series::points(
                    &format!("simulation, {}", r_label(c.r)),
                    c.points.iter().map(SweepPoint::packing).collect(),
                    c.points
                        .iter()
                        .map(|q| q.value.mean * q.params.sigma)
                        .collect(),
                    Some(
                        c.points
                            .iter()
                            .map(|q| q.value.stderr * q.params.sigma)
                            .collect(),
                    ),
                )
                .restitution_style(c.r),
            );
        }
        for r in paper::INELASTIC {
            let g = move |rs: f64| theory::pressure(&paper::at_packing(rs, r)) * paper::SIGMA;
            panel = panel.series(
                Series::function(
                    &format!("Eq. (pressure), r = {r}"),
                    SeriesKind::Line,
                    0.01,
                    0.82,
                    200,
                    Scale::Linear,
                    g,
                )
                .color(color_of(r)),
            );
        }
        let tonks = |rs: f64| {
            let p = paper::at_packing(rs, 1.0);
            theory::tonks_pressure(p.n, p.length, p.sigma, p.bath_temperature) * p.sigma
        };
        panel = panel.series(
            Series::function(
                "elastic (Tonks)",
                SeriesKind::Dashed,
                0.01,
                0.82,
                200,
                Scale::Linear,
                tonks,
            )
            .color(color_of(1.0)),
        );
        let ratio = o.ratio.map_or(String::new(), |(rs, q)| {
            format!(
                "Measured at ρσ = {rs:.2}: P(r = {})/P(r = 1) = {:.3} ± {:.3}; ",
                paper::STRONG,
                q.mean,
                q.stderr
            )
        });
        let slower: Vec<f64> = self
            .curves
            .iter()
            .filter(|c| c.r < 1.0)
            .map(|c| c.r)
            .collect();
        let caption = format!(
            "Paper (Fig. 2): the pressure grows more slowly with density than the elastic pressure at the same bath, because T_g falls with ρ; Eq. (pressure) follows the data. \
             {ratio}{}. {}. {}.",
            conclusion(
                &o.slower,
                &format!(
                    "at the densest point the pressure for r = {} lies below the elastic one",
                    list(slower)
                ),
                "a pressure below the elastic one",
            ),
            "The deviations from Eq. (pressure) are measurements: the paper gives no number for the agreement",
            conclusion(
                &o.elastic,
                "Elastic points match the exact finite-N pressure (exact checks)",
                "The exact finite-N elastic pressure",
            ),
        );
        FigureSpec::new(Self::NAME, "Pressure vs density", fit_log_y(panel)).caption(&caption)
    }
}
