//! Drawing one series: its lines (solid, dashed, dash-dotted by kind), its
//! error bars and its markers.

use plotters::prelude::*;

use super::canvas::{Canvas, Fonts};
use super::geometry::{dash, Geometry};
use super::{series_color, DASH, DASH_DOT, P};
use crate::spec::{Marker, Series, SeriesKind};
use crate::PlotError;

fn line_style(kind: SeriesKind) -> Option<(f64, Option<&'static [f64]>)> {
    match kind {
        SeriesKind::Points => None,
        SeriesKind::LineMarkers => Some((1.3, None)),
        SeriesKind::Line => Some((2.6, None)),
        SeriesKind::Dashed => Some((2.2, Some(&DASH))),
        SeriesKind::Guide => Some((1.7, Some(&DASH_DOT))),
        SeriesKind::Path => Some((1.1, None)),
    }
}

pub(super) fn draw_line<DB: DrawingBackend>(
    c: &Canvas<DB>,
    line: &[P],
    kind: SeriesKind,
    color: RGBColor,
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    let Some((w, pattern)) = line_style(kind) else {
        return Ok(());
    };
    match pattern {
        None => c.polyline(line, color, w),
        Some(p) => {
            for piece in dash(line, p) {
                c.polyline(&piece, color, w)?;
            }
            Ok(())
        }
    }
}

pub(super) fn draw_marker<DB: DrawingBackend>(
    c: &Canvas<DB>,
    (x, y): P,
    marker: Marker,
    r: f64,
    color: RGBColor,
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    match marker {
        Marker::None => Ok(()),
        Marker::Circle => c.circle((x, y), r, color),
        Marker::Square => {
            let a = 0.88 * r;
            c.polygon(
                &[
                    (x - a, y - a),
                    (x + a, y - a),
                    (x + a, y + a),
                    (x - a, y + a),
                ],
                color,
            )
        }
        Marker::TriangleUp => c.polygon(
            &[
                (x, y - 1.25 * r),
                (x + 1.08 * r, y + 0.62 * r),
                (x - 1.08 * r, y + 0.62 * r),
            ],
            color,
        ),
        Marker::TriangleDown => c.polygon(
            &[
                (x, y + 1.25 * r),
                (x + 1.08 * r, y - 0.62 * r),
                (x - 1.08 * r, y - 0.62 * r),
            ],
            color,
        ),
        Marker::Diamond => c.polygon(
            &[
                (x, y - 1.25 * r),
                (x + 0.95 * r, y),
                (x, y + 1.25 * r),
                (x - 0.95 * r, y),
            ],
            color,
        ),
        Marker::Cross => {
            let a = 0.85 * r;
            c.polyline(&[(x - a, y - a), (x + a, y + a)], color, 2.0)?;
            c.polyline(&[(x - a, y + a), (x + a, y - a)], color, 2.0)
        }
        Marker::Plus => {
            c.polyline(&[(x - r, y), (x + r, y)], color, 2.0)?;
            c.polyline(&[(x, y - r), (x, y + r)], color, 2.0)
        }
    }
}

pub(super) const DEFAULT_MARKER: f64 = 6.0;

pub(super) fn draw_series<DB: DrawingBackend>(
    c: &Canvas<DB>,
    s: &Series,
    g: &Geometry,
    f: Fonts,
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    let col = series_color(s.color);
    if let (Some(_), Some([lo, hi])) = (&s.values, s.value_range) {
        let w = line_style(s.kind).map_or(1.1, |l| l.0);
        for &(a, b, v) in &g.segments {
            let rgb = crate::value_color((v - lo) / (hi - lo));
            c.polyline(&[a, b], RGBColor(rgb[0], rgb[1], rgb[2]), w)?;
        }
        return Ok(());
    }
    for line in &g.lines {
        draw_line(c, line, s.kind, col)?;
    }
    for &(x, yt, yb, ct, cb) in &g.bars {
        c.polyline(&[(x, yt), (x, yb)], col, 1.5)?;
        if ct {
            c.polyline(&[(x - CAP, yt), (x + CAP, yt)], col, 1.5)?;
        }
        if cb {
            c.polyline(&[(x - CAP, yb), (x + CAP, yb)], col, 1.5)?;
        }
    }
    let rad = s.marker_size.unwrap_or(DEFAULT_MARKER) * f.label / 24.0;
    for &p in &g.markers {
        draw_marker(c, p, s.marker, rad, col)?;
    }
    Ok(())
}
pub(super) const CAP: f64 = 4.5;
