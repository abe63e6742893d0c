//! Fig. 5: relative energy fluctuations against N with 2/N; right: N times
//! them, against 2.

use super::caption::conclusion;
use super::style::{fit_log_y, r_label, RestitutionStyle, REFERENCE};
use super::{list, Draw};
use crate::reproduce::checks::fig05_energy_fluctuations::{
    EnergyFluctuations, EnergyFluctuationsOutcome, ELASTIC_COEFFICIENT,
};
use rodgas_plot::{Axis, FigureSpec, Legend, Panel, Scale, Series, SeriesKind};

impl Draw for EnergyFluctuations {
    const NAME: &'static str = "fig05_energy_fluctuations";

    fn draw(&self, o: &EnergyFluctuationsOutcome) -> FigureSpec {
        let mut left = Panel::new(
            Axis::log("number of rods", "N", ""),
            Axis::log("energy fluctuation", "(⟨E²⟩-⟨E⟩²)/⟨E⟩²", ""),
        )
        .legend(Legend::LowerLeft);
        let mut right = Panel::new(
            Axis::log("number of rods", "N", ""),
            Axis::linear("scaled fluctuation", "N (⟨E²⟩-⟨E⟩²)/⟨E⟩²", ""),
        )
        .legend(Legend::Auto);
        for c in &self.curves {
            let x: Vec<f64> = c.points.iter().map(|q| q.n as f64).collect();
            let y: Vec<f64> = c.points.iter().map(|q| q.value.mean).collect();
            let e: Vec<f64> = c.points.iter().map(|q| q.value.stderr).collect();
            left = left.series(
                Series::points(
                    &format!("simulation, {}", r_label(c.r)),
                    x.clone(),
                    y.clone(),
                    Some(e.clone()),
                )
                .restitution_style(c.r),
            );
            right = right.series(
                Series::points(
                    &r_label(c.r),
                    x.clone(),
                    y.iter().zip(&x).map(|(a, b)| a * b).collect(),
                    Some(e.iter().zip(&x).map(|(a, b)| a * b).collect()),
                )
                .restitution_style(c.r),
            );
        }
        let ns: Vec<f64> = self.curves.first().map_or(Vec::new(), |c| {
            c.points.iter().map(|q| q.n as f64).collect()
        });
        let nmin = ns.first().copied().unwrap_or(1.0) * 0.8;
        let nmax = ns.last().copied().unwrap_or(1.0) * 1.3;
        left = left.series(
            Series::function(
                "2/N (independent Gaussian velocities)",
                SeriesKind::Line,
                nmin,
                nmax,
                50,
                Scale::Log,
                |n| ELASTIC_COEFFICIENT / n,
            )
            .color(REFERENCE),
        );
        right = right.series(
            Series::function("2", SeriesKind::Dashed, nmin, nmax, 2, Scale::Log, |_| {
                ELASTIC_COEFFICIENT
            })
            .color(REFERENCE),
        );
        let coefficients: Vec<String> = o
            .coefficients
            .iter()
            .map(|(r, c)| format!("{:.3} ± {:.3} (r = {r})", c.mean, c.stderr))
            .collect();
        let inelastic = o.coefficients.iter().map(|c| c.0).filter(|&r| r < 1.0);
        let caption = format!(
            "Paper (Fig. 5): the relative energy fluctuation scales as 1/N; the elastic gas follows 2/N (Eq. enerflut), the inelastic one has a coefficient slightly larger than 2. \
             Measured (ρ = 1): weighted mean of N (⟨E²⟩-⟨E⟩²)/⟨E⟩² = {}. {}. {}.",
            coefficients.join(", "),
            conclusion(
                &o.elastic,
                "The elastic gas follows 2/N at every N (exact checks)",
                "N (⟨E²⟩-⟨E⟩²)/⟨E⟩² = 2 for the elastic gas",
            ),
            conclusion(
                &o.above,
                &format!("The coefficient exceeds 2 for r = {}", list(inelastic)),
                "A coefficient above 2 for r < 1",
            ),
        );
        FigureSpec::new(Self::NAME, "Energy fluctuations vs N", fit_log_y(left))
            .side_by_side(right)
            .size(1400, 650)
            .caption(&caption)
    }
}
