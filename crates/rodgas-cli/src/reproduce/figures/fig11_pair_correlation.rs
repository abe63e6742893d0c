//! Fig. 11: g(x) in log-spaced x bins with the exact elastic g(x).

use super::caption::{conclusion, number};
use super::fig09_structure_factor::log_bin;
use super::style::{r_label, RestitutionStyle, REFERENCE};
use super::Draw;
use crate::reproduce::checks::fig11_pair_correlation::{PairCorrelation, PairCorrelationOutcome};
use rodgas_plot::{Axis, FigureSpec, Legend, Panel, Scale, Series, SeriesKind};

/// Log-spaced bins the g(x) bins are averaged in for display.
const DISPLAY_BINS: usize = 70;

impl Draw for PairCorrelation {
    const NAME: &'static str = "fig11_pair_correlation";

    fn draw(&self, o: &PairCorrelationOutcome) -> FigureSpec {
        let mut panel = Panel::new(
            Axis::log("distance", "x/σ", ""),
            Axis::linear("pair correlation", "g(x)", ""),
        )
        .legend(Legend::UpperRight);
        let mut contacts = Vec::new();
        for c in &self.curves {
            if c.x.is_empty() {
                continue;
            }
            let sigma = c.params.sigma;
            let (xb, gb, eb) = log_bin(&c.x, &c.g, &c.stderr, DISPLAY_BINS);
            panel = panel.series(
                Series::line_markers(
                    &format!("simulation, {}", r_label(c.r)),
                    xb.iter().map(|x| x / sigma).collect(),
                    gb,
                    Some(eb),
                )
                .restitution_style(c.r),
            );
            contacts.push(format!(
                "{} ± {} (r = {})",
                number(c.contact.mean),
                number(c.contact.stderr),
                c.r
            ));
        }
        if let Some(c) = self.curves.iter().find(|c| c.r == 1.0 && !c.x.is_empty()) {
            let sys = c.hard_rods();
            let sigma = c.params.sigma;
            let (x0, x1) = (c.x[0] / sigma, c.x[c.x.len() - 1] / sigma);
            panel = panel.series(
                Series::function(
                    "exact hard rods (elastic, N = L)",
                    SeriesKind::Line,
                    x0,
                    x1,
                    400,
                    Scale::Log,
                    |xs| sys.pair_correlation(xs * sigma),
                )
                .color(REFERENCE),
            );
        }
        let elastic = self.curves.iter().find(|c| c.r == 1.0);
        let caption = format!(
            "Paper (§IV.E, Eq. (pressure2)): the elastic hard-rod gas has g(σ+) = 1/(1 − ρσ){}; inelasticity makes the rods cluster, so g grows at contact and stays above 1 over a long range (the small-k peak of S(k), Fig. 9). \
             Measured contact values g(σ+): {} (log-linear extrapolation of the bins within min(σ, λ) of contact). {}. {}. \
             The exact curve is the sum over n-th neighbours of their distance densities for N rods on the ring (the gaps a uniform partition of the free length); the exact check covers x ≤ L/20. Bins averaged in log-spaced x for display (the run's CSV holds every bin of width λ/10).",
            elastic.map_or(String::new(), |c| format!(" = {:.4} here", c.hard_rods().contact_value())),
            contacts.join(", "),
            conclusion(
                o.exact.iter().chain(&o.contact),
                "The elastic g(x) and its contact value follow the exact hard-rod forms (exact checks)",
                "Agreement of the elastic g(x) with the exact hard-rod form",
            ),
            conclusion(
                &o.grows,
                "The contact peak grows as r falls",
                "A contact peak growing with inelasticity",
            ),
        );
        FigureSpec::new(Self::NAME, "Pair correlation", panel).caption(&caption)
    }
}
