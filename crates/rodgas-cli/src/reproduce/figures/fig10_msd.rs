//! Fig. 10: R(t) of free, elastic and r = 0.6 rods with the ballistic,
//! diffusive and Harris laws, and the lag beyond which the ring is felt.

use super::caption::conclusion;
use super::style::{color_of, fit_log_y, RestitutionStyle, FREE, LIMIT, REFERENCE};
use super::Draw;
use crate::reproduce::checks::fig10_msd::{Msd, MsdOutcome, RING_FRACTION};
use crate::reproduce::checks::Checked;
use rodgas::theory;
use rodgas_plot::{Axis, FigureSpec, Legend, Marker, Panel, Scale, Series, SeriesKind};

impl Draw for Msd {
    const NAME: &'static str = "fig10_msd";

    fn draw(&self, o: &MsdOutcome) -> FigureSpec {
        let p1 = &self.elastic_params;
        let d0 = theory::diffusion_coefficient_free(p1);
        let t_ring = o.t_ring;
        let mut panel = Panel::new(
            Axis::log("time", "t", "ℓ(m/T_b)^{1/2}"),
            Axis::log("mean-square displacement", "R(t)", "σ²"),
        )
        .legend(Legend::LowerRight);
        let s2 = p1.sigma * p1.sigma;
        let strong = self.strong.r.unwrap_or(f64::NAN);
        let mut tmax = 1.0f64;
        let (mut y_lo, mut y_hi) = (f64::INFINITY, 0.0f64);
        for (label, c) in [
            ("free rods (no collisions)".to_string(), &self.free),
            ("elastic, r = 1".to_string(), &self.elastic),
            (format!("inelastic, r = {strong}"), &self.strong),
        ] {
            let rows = c.shown();
            let xs: Vec<f64> = rows.iter().map(|&i| c.t[i]).collect();
            let ys: Vec<f64> = rows.iter().map(|&i| c.msd[i] / s2).collect();
            let es: Vec<f64> = rows.iter().map(|&i| c.stderr[i] / s2).collect();
            for v in &ys {
                y_lo = y_lo.min(*v);
                y_hi = y_hi.max(*v);
            }
            if let Some(&t) = xs.last() {
                tmax = tmax.max(t);
            }
            let series = Series::line_markers(&label, xs, ys, Some(es));
            panel = panel.series(match c.r {
                Some(r) => series.restitution_style(r),
                None => series.color(FREE).marker(Marker::Diamond),
            });
        }
        let t0 = p1.mean_free_path() * 0.01;
        let kinetic = p1.bath_temperature / p1.mass;
        let tg6 = self.strong_temperature / p1.mass;
        panel = panel
            .series(
                Series::function(
                    "ballistic T_b t²/m",
                    SeriesKind::Guide,
                    t0,
                    3.0,
                    20,
                    Scale::Log,
                    move |t| kinetic * t * t / s2,
                )
                .color(FREE),
            )
            .series(
                Series::function(
                    &format!("ballistic T_g t²/m, r = {strong}"),
                    SeriesKind::Guide,
                    t0,
                    3.0,
                    20,
                    Scale::Log,
                    move |t| tg6 * t * t / s2,
                )
                .color(color_of(strong)),
            )
            .series(
                Series::function(
                    "2 D₀ t",
                    SeriesKind::Guide,
                    1.0,
                    tmax,
                    20,
                    Scale::Log,
                    move |t| 2.0 * d0 * t / s2,
                )
                .color(REFERENCE),
            )
            .series(
                Series::function(
                    "Harris 2λ(D₀t/π)^{1/2}",
                    SeriesKind::Dashed,
                    1.0,
                    tmax,
                    30,
                    Scale::Log,
                    {
                        let p = p1.clone();
                        move |t| theory::msd_single_file(t, &p) / s2
                    },
                )
                .color(color_of(1.0)),
            );
        if y_hi > y_lo && t_ring < tmax {
            panel = panel.series(
                Series::guide(
                    &format!("finite ring felt: t > {RING_FRACTION} L²/(4π²D)"),
                    vec![t_ring, t_ring],
                    vec![y_lo, y_hi],
                )
                .color(LIMIT),
            );
        }
        // The rows of checks.json: [free, Harris, ratio, free T_g], a
        // missing comparison as a failed row.
        let rows = o.checks();
        let mut caption = "Paper (Fig. 10): R(t) is ballistic at short times, then free rods diffuse (2D₀t) while rods in single file become sub-diffusive, R ∝ t^{1/2}; the inelastic gas has a larger R(t) than the elastic one. ".to_string();
        if let Some((lag, q, c)) = &o.ratio {
            caption.push_str(&format!(
                "Measured at t = {lag:.0}: R({strong})/R(1) = {:.2} ± {:.2}: {}. ",
                q.mean,
                q.stderr,
                conclusion(
                    [c],
                    "the inelastic gas has the larger R(t)",
                    "a larger R(t) of the inelastic gas",
                )
            ));
        } else {
            caption.push_str(&format!(
                "{}. ",
                conclusion([&rows[2]], "", "a larger R(t) of the inelastic gas")
            ));
        }
        caption.push_str(&format!(
            "{}. {}. ",
            conclusion(
                [&rows[1]],
                "The elastic R(t) approaches the Harris law (dashed)",
                "The Harris law for the elastic R(t)",
            ),
            conclusion(
                [&o.free, &o.free_temperature],
                "Free rods follow the exact Ornstein-Uhlenbeck R(t) at T_g = T_b (exact checks)",
                "The exact R(t) of free rods",
            ),
        ));
        caption.push_str(&format!(
            "The inelastic/elastic ratio and the Harris check use lags up to t = {RING_FRACTION} L²/(4π²D) = {t_ring:.0} only (vertical line; D = D₀/S(0) = {:.2} is the elastic collective diffusion constant, S(0) = (1-ρσ)²): the ring's slowest density mode, k = 2π/L, relaxes in L²/(4π²D), and beyond a fraction of that time the finite ring is felt (R(t) crosses over to the centre-of-mass diffusion 2D₀t/N), so the infinite-line laws no longer apply.",
            o.collective_diffusion
        ));
        FigureSpec::new(Self::NAME, "Mean-square displacement", fit_log_y(panel)).caption(&caption)
    }
}
