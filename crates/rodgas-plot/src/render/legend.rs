//! The legend: its box at a corner, the corner that hides the least data
//! for `Legend::Auto`, and its entries (line sample, marker, label).

use plotters::prelude::*;

use super::canvas::{Align, Canvas};
use super::geometry::Geometry;
use super::layout::Layout;
use super::series::{draw_line, draw_marker, CAP, DEFAULT_MARKER};
use super::{series_color, Rect, INK, LEGEND_EDGE};
use crate::rich;
use crate::spec::{Legend, Panel, Series, SeriesKind};
use crate::PlotError;

pub(super) fn legend_box(panel: &Panel, l: &Layout, pos: Legend) -> Option<Rect> {
    let entries: Vec<&Series> = panel
        .series
        .iter()
        .filter(|s| !s.label.is_empty())
        .collect();
    if entries.is_empty() || pos == Legend::Hidden {
        return None;
    }
    let f = l.fonts.legend;
    let text_w = entries
        .iter()
        .map(|s| rich::width(&s.label, f))
        .fold(0.0, f64::max);
    let pad = 0.55 * f;
    let w = pad + 2.2 * f + 0.5 * f + text_w + pad;
    let h = 2.0 * 0.35 * f + entries.len() as f64 * 1.45 * f;
    let m = 0.5 * f;
    let r = l.plot;
    let (x0, y0) = match pos {
        Legend::UpperRight | Legend::Auto => (r.x1 - m - w, r.y0 + m),
        Legend::UpperLeft => (r.x0 + m, r.y0 + m),
        Legend::LowerRight => (r.x1 - m - w, r.y1 - m - h),
        Legend::LowerLeft => (r.x0 + m, r.y1 - m - h),
        Legend::Hidden => return None,
    };
    Some(Rect {
        x0,
        y0,
        x1: x0 + w,
        y1: y0 + h,
    })
}

/// How much data a legend box at `b` would hide.
pub(super) fn legend_cost(b: &Rect, geoms: &[Geometry], avoid: Option<Rect>) -> f64 {
    let grow = Rect {
        x0: b.x0 - 4.0,
        y0: b.y0 - 4.0,
        x1: b.x1 + 4.0,
        y1: b.y1 + 4.0,
    };
    let mut cost = 0.0;
    if let Some(a) = avoid {
        if grow.overlaps(&a) {
            cost += 1e6;
        }
    }
    for g in geoms {
        cost += 4.0 * g.markers.iter().filter(|&&p| grow.contains(p, 6.0)).count() as f64;
        for &(x, yt, yb, _, _) in &g.bars {
            if x >= grow.x0 && x <= grow.x1 && yt <= grow.y1 && yb >= grow.y0 {
                cost += 1.0;
            }
        }
        for line in &g.lines {
            for w in line.windows(2) {
                let (a, b) = (w[0], w[1]);
                let len = ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
                let n = (len / 3.0).ceil().max(1.0) as usize;
                for i in 0..n {
                    let t = i as f64 / n as f64;
                    let p = (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
                    if grow.contains(p, 0.0) {
                        cost += 0.3;
                    }
                }
            }
        }
    }
    cost
}

/// The legend position: the panel's, or for `Auto` the corner that hides the
/// least data (ties go to upper right, upper left, lower right, lower left).
pub(super) fn choose_legend(
    panel: &Panel,
    l: &Layout,
    geoms: &[Geometry],
    avoid: Option<Rect>,
) -> Legend {
    if panel.legend != Legend::Auto {
        return panel.legend;
    }
    let mut best = (f64::INFINITY, Legend::UpperRight);
    for cand in [
        Legend::UpperRight,
        Legend::UpperLeft,
        Legend::LowerRight,
        Legend::LowerLeft,
    ] {
        if let Some(b) = legend_box(panel, l, cand) {
            let cost = legend_cost(&b, geoms, avoid);
            if cost < best.0 {
                best = (cost, cand);
            }
        }
    }
    best.1
}

pub(super) fn draw_legend<DB: DrawingBackend>(
    c: &Canvas<DB>,
    panel: &Panel,
    l: &Layout,
    geoms: &[Geometry],
    avoid: Option<Rect>,
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    let pos = choose_legend(panel, l, geoms, avoid);
    let Some(b) = legend_box(panel, l, pos) else {
        return Ok(());
    };
    c.fill_rect(b, WHITE)?;
    c.stroke_rect(b, LEGEND_EDGE, 1.0)?;
    let f = l.fonts.legend;
    let pad = 0.55 * f;
    let sample = 2.2 * f;
    let entries = panel.series.iter().filter(|s| !s.label.is_empty());
    for (i, s) in entries.enumerate() {
        let cy = b.y0 + 0.35 * f + (i as f64 + 0.5) * 1.45 * f;
        let (sx0, sx1) = (b.x0 + pad, b.x0 + pad + sample);
        let col = series_color(s.color);
        if s.kind != SeriesKind::Points {
            draw_line(c, &[(sx0, cy), (sx1, cy)], s.kind, col)?;
        }
        if matches!(s.kind, SeriesKind::Points | SeriesKind::LineMarkers) {
            let mx = (sx0 + sx1) / 2.0;
            if s.yerr.is_some() {
                let e = 0.5 * f;
                c.polyline(&[(mx, cy - e), (mx, cy + e)], col, 1.5)?;
                c.polyline(&[(mx - CAP, cy - e), (mx + CAP, cy - e)], col, 1.5)?;
                c.polyline(&[(mx - CAP, cy + e), (mx + CAP, cy + e)], col, 1.5)?;
            }
            let rad = s.marker_size.unwrap_or(DEFAULT_MARKER).max(4.5) * l.fonts.label / 24.0;
            draw_marker(c, (mx, cy), s.marker, rad, col)?;
        }
        c.text(
            &s.label,
            (sx1 + 0.5 * f, cy + 0.36 * f),
            f,
            Align::Left,
            false,
            INK,
        )?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::canvas::Fonts;
    use super::super::geometry::geometry;
    use super::super::layout::layout;
    use super::*;

    #[test]
    fn auto_legend_avoids_the_data() {
        use crate::spec::Axis;
        // data crowd the upper half: the legend goes to a lower corner
        let xs: Vec<f64> = (0..50).map(|i| i as f64 / 49.0).collect();
        let panel = Panel::new(
            Axis::linear("", "x", ""),
            Axis::linear("", "y", "").range(0.0, 1.0),
        )
        .series(Series::points("upper", xs.clone(), vec![0.9; 50], None))
        .series(Series::line("theory", xs, vec![0.8; 50]));
        let l = layout(&panel, Rect::default_figure(), Fonts::scaled(1.0));
        let geoms: Vec<Geometry> = panel.series.iter().map(|s| geometry(s, &l)).collect();
        let pos = choose_legend(&panel, &l, &geoms, None);
        assert!(
            matches!(pos, Legend::LowerRight | Legend::LowerLeft),
            "{pos:?}"
        );
        // an inset in the lower right pushes it to the lower left
        let inset = Rect {
            x0: 600.0,
            y0: 400.0,
            x1: l.plot.x1,
            y1: l.plot.y1,
        };
        assert_eq!(
            choose_legend(&panel, &l, &geoms, Some(inset)),
            Legend::LowerLeft
        );
    }
}
