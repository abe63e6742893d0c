//! Fig. 15: g(x) of kicked rods on log–log axes with the fitted power laws.

use super::caption::{conclusion, number};
use super::fig09_structure_factor::log_bin;
use super::Draw;
use crate::reproduce::checks::fig15_power_law::{PowerLaw, PowerLawOutcome};
use rodgas_plot::{Axis, FigureSpec, Legend, Marker, Panel, Series};

/// Log-spaced bins the g(x) bins are averaged in for display.
const DISPLAY_BINS: usize = 60;
/// Colours and markers of the kicked restitutions, in order.
const STYLE: [(usize, Marker); 3] = [
    (0, Marker::Circle),
    (4, Marker::Square),
    (1, Marker::TriangleUp),
];

impl Draw for PowerLaw {
    const NAME: &'static str = "fig15_power_law";

    fn draw(&self, o: &PowerLawOutcome) -> FigureSpec {
        let mut panel = Panel::new(
            Axis::log("distance", "x/λ", ""),
            Axis::log("pair correlation", "g(x)", ""),
        )
        .legend(Legend::UpperRight);
        let mut etas = Vec::new();
        for (k, c) in self.curves.iter().enumerate() {
            if c.x.is_empty() {
                continue;
            }
            let (color, marker) = STYLE[k % STYLE.len()];
            let lambda = c.params.mean_free_path();
            let (xb, gb, eb) = log_bin(&c.x, &c.g, &c.stderr, DISPLAY_BINS);
            panel = panel.series(
                Series::line_markers(
                    &format!("kicks, r = {}", c.r),
                    xb.iter().map(|x| x / lambda).collect(),
                    gb,
                    Some(eb),
                )
                .color(color)
                .marker(marker),
            );
            if c.amplitude.is_finite() && c.eta.mean.is_finite() {
                let [a, b] = c.window;
                let f = |x: f64| c.amplitude * x.powf(-c.eta.mean);
                panel = panel.series(
                    Series::line(
                        &format!("x^{{−η}}, η = {:.3}, r = {}", c.eta.mean, c.r),
                        vec![a / lambda, b / lambda],
                        vec![f(a), f(b)],
                    )
                    .color(color),
                );
            }
            etas.push(format!(
                "{} ± {} (r = {})",
                number(c.eta.mean),
                number(c.eta.stderr),
                c.r
            ));
        }
        let window = self.curves.first().map_or(String::new(), |c| {
            format!(
                "{:.0} λ ≤ x ≤ L/{:.0}",
                c.window[0] / c.params.mean_free_path(),
                c.params.length / c.window[1]
            )
        });
        let point = self.curves.first().map_or(String::new(), |c| {
            let p = &c.params;
            format!(
                "Kicks bath (white-noise kicks of strength γT_b = {} without friction), N = {}, L = {}, σ = {}. ",
                p.gamma * p.bath_temperature,
                p.n,
                p.length,
                p.sigma
            )
        });
        let caption = format!(
            "Paper (§IV.E, after Williams & MacKintosh, PRE 54, R9 (1996)): for randomly kicked rods without friction g(x) ∝ x^{{−η}}, with η → 0 as r → 1 and η → 1/2 as r → 0. \
             {point}Fitted on log–log axes over {window} (past the contact structure, well inside the ring, whose finite size brings g back to 1 at large x); errors by jackknife over blocks: η = {}. {}. {}. \
             Bins averaged in log-spaced x for display.",
            etas.join(", "),
            conclusion(&o.range, "η lies between 0 and 1/2", "η between 0 and 1/2"),
            conclusion(&o.grows, "η grows as r falls", "η growing with inelasticity"),
        );
        FigureSpec::new(Self::NAME, "Power-law correlations of kicked rods", panel)
            .caption(&caption)
    }
}
