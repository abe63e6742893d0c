//! Fig. 16: C(t) of free, elastic and r = 0.6 rods with e^{-gamma t} and
//! the single-file tails (log time axis, linear C).

use super::caption::conclusion;
use super::style::{color_of, RestitutionStyle, FREE, REFERENCE};
use super::Draw;
use crate::reproduce::checks::fig16_vacf::{Vacf, VacfCurve, VacfOutcome};
use crate::reproduce::checks::Checked;
use rodgas::theory;
use rodgas_plot::{Axis, FigureSpec, Legend, Marker, Panel, Scale, Series, SeriesKind};

fn data(c: &VacfCurve, label: &str) -> Series {
    let rows = c.shown();
    let s = Series::line_markers(
        label,
        rows.iter().map(|&i| c.t[i]).collect(),
        rows.iter().map(|&i| c.c[i]).collect(),
        Some(rows.iter().map(|&i| c.stderr[i]).collect()),
    );
    match c.r {
        Some(r) => s.restitution_style(r),
        None => s.color(FREE).marker(Marker::Diamond),
    }
}

impl Draw for Vacf {
    const NAME: &'static str = "fig16_vacf";

    fn draw(&self, o: &VacfOutcome) -> FigureSpec {
        let gamma = self.free.params.gamma;
        let strong = self.strong.r.unwrap_or(f64::NAN);
        let t_hi = 200.0f64;
        let t_lo = 0.05f64;
        let s0_elastic = theory::percus_structure_factor_k0(
            self.elastic.params.density(),
            self.elastic.params.sigma,
        );
        let (el, st) = (&self.elastic, &self.strong);
        let s0_strong = self.strong_s0.mean;
        let mut panel = Panel::new(
            Axis::log("time", "t", "ℓ(m/T_b)^{1/2}").range(t_lo, t_hi),
            Axis::linear("velocity autocorrelation", "C(t) = ⟨v(t)v(0)⟩/⟨v²⟩", "1")
                .range(-0.06, 1.02),
        )
        .legend(Legend::Auto)
        .series(data(&self.free, "free rods (no collisions)"))
        .series(data(el, "elastic, r = 1"))
        .series(data(st, &format!("inelastic, r = {strong}")))
        .series(
            Series::function(
                "e^{-γt}",
                SeriesKind::Line,
                t_lo,
                t_hi,
                60,
                Scale::Log,
                move |t| (-gamma * t).exp(),
            )
            .color(FREE),
        )
        .series(
            Series::function(
                "tail −A t^{-3/2}/(8T_b/m), r = 1",
                SeriesKind::Dashed,
                3.0,
                t_hi,
                40,
                Scale::Log,
                move |t| el.tail(t, s0_elastic),
            )
            .color(color_of(1.0)),
        );
        if s0_strong.is_finite() {
            panel = panel.series(
                Series::function(
                    &format!("tail −A t^{{-3/2}}/(8T_g/m), r = {strong}"),
                    SeriesKind::Dashed,
                    3.0,
                    t_hi,
                    40,
                    Scale::Log,
                    move |t| st.tail(t, s0_strong),
                )
                .color(color_of(strong)),
            );
        }
        // The negative region and the tail, magnified.
        let (z_lo, z_hi) = (0.5f64, t_hi);
        let mut zoom = Panel::new(
            Axis::log("time", "t", "ℓ(m/T_b)^{1/2}").range(z_lo, z_hi),
            Axis::linear("", "C(t)", "1").range(-0.04, 0.02),
        )
        .title("negative region and tail")
        .legend(Legend::Auto)
        .series(data(el, "elastic, r = 1"))
        .series(data(st, &format!("inelastic, r = {strong}")))
        .series(Series::dashed("0", vec![z_lo, z_hi], vec![0.0, 0.0]).color(REFERENCE))
        .series(
            Series::function(
                "−A t^{-3/2}/(8T_b/m)",
                SeriesKind::Dashed,
                3.0,
                z_hi,
                40,
                Scale::Log,
                move |t| el.tail(t, s0_elastic),
            )
            .color(color_of(1.0)),
        );
        if s0_strong.is_finite() {
            zoom = zoom.series(
                Series::function(
                    "−A t^{-3/2}/(8T_g/m)",
                    SeriesKind::Dashed,
                    3.0,
                    z_hi,
                    40,
                    Scale::Log,
                    move |t| st.tail(t, s0_strong),
                )
                .color(color_of(strong)),
            );
        }
        let describe = |c: &VacfCurve| match (c.first_negative(), c.minimum()) {
            (Some(t0), Some((tm, e))) => format!(
                "negative from t ≈ {t0:.2}, deepest {:.4} ± {:.4} at t = {tm:.2}",
                e.mean, e.stderr
            ),
            _ => "no negative region found".into(),
        };
        // The rows of checks.json: [free, elastic minimum, strong minimum,
        // elastic tail], a missing comparison as a failed row.
        let rows = o.checks();
        let mut caption = format!(
            "Paper (§V.A): in single file the cage effect gives the velocity autocorrelation a negative region and a slow tail. {}. Elastic: {}; r = {strong}: {}. ",
            conclusion(
                &rows[1..3],
                "Both the elastic and the inelastic C(t) turn negative",
                "A negative region of C(t)",
            ),
            describe(el),
            describe(st),
        );
        let tail = &rows[3];
        caption.push_str(&if tail.pass {
            format!(
                "The elastic tail over −A t^{{-3/2}}/(8T_b/m) with Harris' A = 2λ(D₀/π)^{{1/2}} (dashed; C = R''/(2⟨v²⟩) for R = A t^{{1/2}}) is {:.2} ± {:.2} (a measurement: the paper gives no number). ",
                tail.value, tail.stderr
            )
        } else {
            format!(
                "{}. ",
                conclusion([tail], "", "The single-file tail of the elastic C(t)")
            )
        });
        if let Some(q) = o.strong_tail {
            caption.push_str(&format!(
                "At r = {strong} the tail over the same form with A = (2/ρ)(D₀S(0)/π)^{{1/2}}, S(0) = {:.2} from the Ornstein–Zernike fit, is {:.2} ± {:.2} (not a check). ",
                s0_strong, q.mean, q.stderr
            ));
        }
        caption.push_str(&format!(
            "{}.",
            conclusion(
                [&o.free],
                "Free rods follow e^{-γt} exactly (exact check)",
                "The exact e^{-γt} of free rods",
            )
        ));
        FigureSpec::new(Self::NAME, "Velocity autocorrelation", panel)
            .side_by_side(zoom)
            .size(1400, 650)
            .caption(&caption)
    }
}
