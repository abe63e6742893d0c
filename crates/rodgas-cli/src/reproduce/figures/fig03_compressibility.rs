//! Fig. 3: chi_T against rho sigma at r = 0.6 and r = 1 with the theory and
//! the elastic law; right: the ratio to the elastic chi_T.

use super::caption::conclusion;
use super::style::{color_of, fit_log_y, RestitutionStyle};
use super::Draw;
use crate::reproduce::checks::fig03_compressibility::{
    elastic_chi, theory_chi, Compressibility, CompressibilityOutcome,
};
use crate::reproduce::paper;
use rodgas::Estimate;
use rodgas_plot::{Axis, FigureSpec, Legend, Panel, Scale, Series, SeriesKind};

/// (x, mean * scale, stderr * scale) of a list of (x, estimate).
fn unpack(v: &[(f64, Estimate)], scale: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    (
        v.iter().map(|p| p.0).collect(),
        v.iter().map(|p| p.1.mean * scale).collect(),
        v.iter().map(|p| p.1.stderr * scale).collect(),
    )
}

impl Draw for Compressibility {
    const NAME: &'static str = "fig03_compressibility";

    fn draw(&self, o: &CompressibilityOutcome) -> FigureSpec {
        let r = self.strong.r;
        // chi in units of sigma/T_b.
        let s = 1.0 / paper::SIGMA;
        let (x6, y6, e6) = unpack(&o.chi_strong, s);
        let (x1, y1, e1) = unpack(&o.chi_elastic, s);
        let panel = Panel::new(
            Axis::linear("packing fraction", "ρσ", ""),
            Axis::log("compressibility", "χ_T", "σ/T_b"),
        )
        .legend(Legend::LowerLeft)
        .series(
            Series::points(&format!("simulation, r = {r}"), x6, y6, Some(e6)).restitution_style(r),
        )
        .series(Series::points("simulation, r = 1", x1, y1, Some(e1)).restitution_style(1.0))
        .series(
            Series::function(
                &format!("theory (Eqs. Tg, pressure), r = {r}"),
                SeriesKind::Line,
                0.02,
                0.8,
                200,
                Scale::Linear,
                move |rs| theory_chi(rs, r) * s,
            )
            .color(color_of(r)),
        )
        .series(
            Series::function(
                "elastic (1-ρσ)²/(ρT_b)",
                SeriesKind::Dashed,
                0.02,
                0.8,
                200,
                Scale::Linear,
                move |rs| elastic_chi(rs) * s,
            )
            .color(color_of(1.0)),
        );
        let (rx, ry, re) = unpack(&o.ratio, 1.0);
        let inset = Panel::new(
            Axis::linear("packing fraction", "ρσ", ""),
            Axis::linear("ratio", "χ_T/χ_T^{el}", ""),
        )
        .legend(Legend::UpperLeft)
        .series(Series::points("simulation ratio", rx, ry, Some(re)).restitution_style(r))
        .series(
            Series::function(
                "theory ratio",
                SeriesKind::Line,
                0.02,
                0.8,
                100,
                Scale::Linear,
                move |rs| theory_chi(rs, r) / elastic_chi(rs),
            )
            .color(color_of(r)),
        )
        .series(
            Series::function(
                "elastic: 1",
                SeriesKind::Dashed,
                0.0,
                0.8,
                2,
                Scale::Linear,
                |_| 1.0,
            )
            .color(color_of(1.0)),
        );
        let best = &o.larger;
        let caption = format!(
            "Paper (Fig. 3): the inelastic system (r = {r}) responds to compression much more than the elastic one; the right panel (the paper's inset) shows the ratio to the elastic χ_T. \
             Measured by central differences of the pressure sweep (errors propagated): χ_T({r})/χ_T^el exceeds 1 by more than 2σ at {} of {} densities, \
             up to {:.2} ± {:.2}. {}. {}. {}.",
            o.above,
            o.ratio.len(),
            best.value,
            best.stderr,
            conclusion(
                [best],
                "The inelastic gas is more compressible than the elastic one",
                "A larger compressibility of the inelastic gas",
            ),
            "The deviations from the theory are measurements: the paper gives no number for the agreement",
            conclusion(
                &o.elastic,
                "The elastic χ_T matches the same differences of the exact finite-N pressure (exact checks)",
                "The exact elastic χ_T",
            ),
        );
        FigureSpec::new(
            Self::NAME,
            &format!("Compressibility vs density, r = {r}"),
            fit_log_y(panel),
        )
        .side_by_side(inset)
        .size(1400, 650)
        .caption(&caption)
    }
}
