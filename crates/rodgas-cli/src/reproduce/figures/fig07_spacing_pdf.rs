//! Fig. 7: P(δx) with the elastic exponential law.

use super::caption::conclusion;
use super::style::{fit_log_y, r_label, RestitutionStyle, REFERENCE};
use super::{list, Draw};
use crate::reproduce::checks::fig07_spacing_pdf::{SpacingPdf, SpacingPdfOutcome, TAIL_FREE_PATHS};
use crate::reproduce::checks::filter3;
use rodgas::theory;
use rodgas_plot::{Axis, FigureSpec, Legend, Panel, Scale, Series, SeriesKind};

impl Draw for SpacingPdf {
    const NAME: &'static str = "fig07_spacing_pdf";

    fn draw(&self, o: &SpacingPdfOutcome) -> FigureSpec {
        let sigma = self.elastic.sigma;
        let lambda = self.elastic.mean_free_path();
        let mut panel = Panel::new(
            Axis::linear("spacing", "δx", "σ"),
            Axis::log("spacing pdf", "P(δx)", "1/σ"),
        )
        .legend(Legend::UpperRight);
        for c in &self.curves {
            let (xs, ps, es) = filter3(&c.dx, &c.pdf, &c.stderr, |_, y, _| y > 0.0);
            panel = panel.series(
                Series::points(
                    &format!("simulation, {}", r_label(c.r)),
                    xs.iter().map(|v| v / sigma).collect(),
                    ps.iter().map(|v| v * sigma).collect(),
                    Some(es.iter().map(|v| v * sigma).collect()),
                )
                .restitution_style(c.r)
                .marker_size(4.0),
            );
        }
        panel = panel.series(
            Series::function(
                "elastic: e^{-(δx-σ)/λ}/λ",
                SeriesKind::Line,
                1.0,
                (sigma + 12.0 * lambda) / sigma,
                200,
                Scale::Linear,
                |c| sigma * theory::spacing_pdf_limit(c * sigma, sigma, lambda),
            )
            .color(REFERENCE),
        );
        let first: Vec<String> = o
            .excess
            .iter()
            .map(|(r, q, _)| format!("{:.3} ± {:.3} (r = {r})", q.mean, q.stderr))
            .collect();
        let tail: Vec<String> = o
            .excess
            .iter()
            .map(|(r, _, q)| format!("{:.3} ± {:.3} (r = {r})", q.mean, q.stderr))
            .collect();
        let inelastic = || o.excess.iter().map(|q| q.0).filter(|&r| r < 1.0);
        let caption = format!(
            "Paper (Fig. 7): inelasticity raises the probability of small gaps and of large voids compared with the elastic exponential law (clustering). \
             Measured, observed/exponential in the first bin: {}; beyond σ + {TAIL_FREE_PATHS}λ: {}. {}. {}. {}.",
            first.join(", "),
            tail.join(", "),
            conclusion(
                &o.small,
                &format!("Small gaps are more frequent than the exponential law for r = {}", list(inelastic())),
                "An excess of small gaps for r < 1",
            ),
            conclusion(
                &o.large,
                &format!("Large voids are more frequent for r = {}", list(inelastic())),
                "An excess of large voids for r < 1",
            ),
            conclusion(
                &o.exact,
                "The elastic P(δx) matches the exact finite-N form (exact check)",
                "The exact finite-N elastic P(δx)",
            ),
        );
        FigureSpec::new(Self::NAME, "Distribution of spacings", fit_log_y(panel)).caption(&caption)
    }
}
