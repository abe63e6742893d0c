//! Fig. 4: P(v) with Gaussians of the same variance; right: scaled to unit
//! variance against the unit Gaussian.

use super::caption::conclusion;
use super::style::{color_of, fit_log_y, r_label, RestitutionStyle, REFERENCE};
use super::Draw;
use crate::reproduce::checks::fig04_velocity_pdf::{
    VelocityPdf, VelocityPdfOutcome, KURTOSIS_TOLERANCE,
};
use crate::reproduce::checks::{at, filter3};
use crate::reproduce::paper;
use rodgas_plot::{Axis, FigureSpec, Legend, Panel, Scale, Series, SeriesKind};

impl Draw for VelocityPdf {
    const NAME: &'static str = "fig04_velocity_pdf";

    fn draw(&self, o: &VelocityPdfOutcome) -> FigureSpec {
        let mut left = Panel::new(
            Axis::linear("velocity", "v", "(T_b/m)^{1/2}"),
            Axis::log("velocity pdf", "P(v)", "(m/T_b)^{1/2}"),
        )
        .legend(Legend::Auto);
        let mut right = Panel::new(
            Axis::linear("scaled velocity", "v/⟨v²⟩^{1/2}", ""),
            Axis::log("scaled pdf", "⟨v²⟩^{1/2} P", ""),
        )
        .legend(Legend::Auto);
        for c in &self.curves {
            let r = c.r;
            let (vx, py, pe) = filter3(&c.v, &c.pdf, &c.stderr, |_, y, _| y > 0.0);
            left = left
                .series(
                    Series::points(
                        &format!("simulation, {}", r_label(r)),
                        vx.clone(),
                        py.clone(),
                        Some(pe.clone()),
                    )
                    .restitution_style(r)
                    .marker_size(4.0),
                )
                .series(
                    Series::dashed(
                        &format!("Gaussian fit, {}", r_label(r)),
                        c.v.clone(),
                        c.gaussian.clone(),
                    )
                    .color(color_of(r)),
                );
            let s = c.second_moment.sqrt();
            right = right.series(
                Series::points(
                    &r_label(r),
                    vx.iter().map(|x| x / s).collect(),
                    py.iter().map(|y| y * s).collect(),
                    Some(pe.iter().map(|y| y * s).collect()),
                )
                .restitution_style(r)
                .marker_size(4.0),
            );
        }
        right = right.series(
            Series::function(
                "unit Gaussian",
                SeriesKind::Dashed,
                -6.0,
                6.0,
                241,
                Scale::Linear,
                |c| (-0.5 * c * c).exp() / (2.0 * std::f64::consts::PI).sqrt(),
            )
            .color(REFERENCE),
        );
        let strong = paper::STRONG;
        let kurtosis: Vec<String> = paper::RESTITUTIONS
            .iter()
            .map(|&r| {
                let k = at(&o.kurtosis, r);
                format!("{:.3} ± {:.3} (r = {r})", k.mean, k.stderr)
            })
            .collect();
        let tolerance = 100.0 * KURTOSIS_TOLERANCE;
        let caption = format!(
            "Paper (Fig. 4): the velocity distribution of the inelastic gas is slightly non-Gaussian with overpopulated tails (⟨v⁴⟩/⟨v²⟩² ≈ {} at r = {strong}); dashed: Gaussians of the same variance. \
             Measured (N = L = {}): kurtosis {}. {}; {}. {}. Right: the same data scaled to unit variance{}.",
            paper::KURTOSIS_STRONG,
            self.n,
            kurtosis.join(", "),
            conclusion(
                [&o.tails],
                &format!("At r = {strong} the tails are overpopulated (kurtosis above 3)"),
                &format!("Overpopulated tails at r = {strong}"),
            ),
            conclusion(
                [&o.quoted],
                &format!("the kurtosis agrees with the paper's {} (its rounding, ±{tolerance:.1}%, plus 2 standard errors)", paper::KURTOSIS_STRONG),
                &format!("the paper's kurtosis {} (within its rounding, ±{tolerance:.1}%, plus 2 standard errors)", paper::KURTOSIS_STRONG),
            ),
            conclusion(
                &o.maxwellian,
                "The elastic gas is Maxwellian at T_b (kurtosis 3 and T_g = T_b, exact checks)",
                "A Maxwellian elastic gas at T_b",
            ),
            if o.tails.pass {
                ", where the tails stand out against the unit Gaussian"
            } else {
                ", against the unit Gaussian"
            },
        );
        FigureSpec::new(Self::NAME, "Velocity distributions", fit_log_y(left))
            .side_by_side(fit_log_y(right))
            .size(1400, 650)
            .caption(&caption)
    }
}
