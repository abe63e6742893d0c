//! Fig. 8: P(t) of a rod's time between collisions with the exponential
//! law of the same mean; right: scaled by the mean.

use super::caption::conclusion;
use super::style::{color_of, fit_log_y, r_label, RestitutionStyle, REFERENCE};
use super::Draw;
use crate::reproduce::checks::fig08_collision_time_pdf::{
    CollisionTimePdf, CollisionTimePdfOutcome, MAX_DISTANCE,
};
use crate::reproduce::checks::filter3;
use rodgas_plot::{Axis, FigureSpec, Legend, Panel, Scale, Series, SeriesKind};

impl Draw for CollisionTimePdf {
    const NAME: &'static str = "fig08_collision_time_pdf";

    fn draw(&self, o: &CollisionTimePdfOutcome) -> FigureSpec {
        let mut left = Panel::new(
            Axis::linear("time between collisions of a rod", "t", "ℓ(m/T_b)^{1/2}"),
            Axis::log("collision-time pdf", "P(t)", ""),
        )
        .legend(Legend::UpperRight);
        let mut right = Panel::new(
            Axis::linear("scaled time", "t/⟨t⟩", ""),
            Axis::log("scaled pdf", "⟨t⟩ P", ""),
        )
        .legend(Legend::UpperRight);
        for c in &self.curves {
            let (r, tau) = (c.r, c.mean_interval);
            let (xs, ps, es) = filter3(&c.t, &c.pdf, &c.stderr, |_, y, _| y > 0.0);
            left = left
                .series(
                    Series::points(
                        &format!("simulation, {}", r_label(r)),
                        xs.clone(),
                        ps.clone(),
                        Some(es.clone()),
                    )
                    .restitution_style(r)
                    .marker_size(4.0),
                )
                .series(
                    Series::function(
                        &format!("e^{{-t/τ}}/τ, τ = ⟨t⟩ ({})", r_label(r)),
                        SeriesKind::Dashed,
                        0.0,
                        c.t.last().copied().unwrap_or(1.0),
                        100,
                        Scale::Linear,
                        move |s| (-s / tau).exp() / tau,
                    )
                    .color(color_of(r)),
                );
            right = right.series(
                Series::points(
                    &r_label(r),
                    xs.iter().map(|s| s / tau).collect(),
                    ps.iter().map(|y| y * tau).collect(),
                    Some(es.iter().map(|y| y * tau).collect()),
                )
                .restitution_style(r)
                .marker_size(4.0),
            );
        }
        right = right.series(
            Series::function(
                "e^{-x}",
                SeriesKind::Line,
                0.0,
                25.0,
                200,
                Scale::Linear,
                |s| (-s).exp(),
            )
            .color(REFERENCE),
        );
        let rs: Vec<String> = o.distance.iter().map(|d| d.0.to_string()).collect();
        let means: Vec<String> = o.distance.iter().map(|d| format!("{:.3}", d.2)).collect();
        let dist: Vec<String> = o
            .distance
            .iter()
            .map(|d| format!("{:.0}%", 100.0 * d.1))
            .collect();
        let caption = format!(
            "Paper (Fig. 8): the distribution of times between collisions stays close to the exponential law for all r, apart from a rescaling with the thermal velocity. \
             Measured mean intervals ⟨t⟩ = {} (r = {}); the total-variation distance to e^{{-t/⟨t⟩}}/⟨t⟩ is {} of the probability. {}. {}.",
            means.join(", "),
            rs.join(", "),
            dist.join(", "),
            conclusion(
                &o.near_exponential,
                &format!("P(t) is close to the exponential law for every r (distance below {:.0}%)", 100.0 * MAX_DISTANCE),
                &format!("Closeness to the exponential law (distance below {:.0}%)", 100.0 * MAX_DISTANCE),
            ),
            conclusion(
                [&o.rate],
                "The elastic collision rate matches (N-1)/F (T_b/πm)^{1/2} (exact check)",
                "The exact elastic collision rate",
            ),
        );
        FigureSpec::new(
            Self::NAME,
            "Distribution of collision times",
            fit_log_y(left),
        )
        .side_by_side(fit_log_y(right))
        .size(1400, 650)
        .caption(&caption)
    }
}
