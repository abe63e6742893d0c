//! Drawing one panel: grid, series in layers, frame with inward ticks, tick
//! and axis labels, title and legend.

use plotters::prelude::*;

use super::canvas::{Align, Canvas};
use super::geometry::{geometry, Geometry};
use super::layout::Layout;
use super::legend::draw_legend;
use super::series::draw_series;
use super::{Rect, GRID_MAJOR, GRID_MINOR, INK};
use crate::spec::{Panel, Scale, SeriesKind};
use crate::PlotError;

pub(super) fn draw_panel<DB: DrawingBackend>(
    c: &Canvas<DB>,
    panel: &Panel,
    l: &Layout,
    avoid: Option<Rect>,
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    let r = l.plot;
    let f = l.fonts;
    // grid
    for &u in &l.x.minor {
        if l.x.scale == Scale::Log {
            let x = l.map((u, l.y.lo)).0;
            c.polyline(&[(x, r.y0), (x, r.y1)], GRID_MINOR, 1.0)?;
        }
    }
    for &v in &l.y.minor {
        if l.y.scale == Scale::Log {
            let y = l.map((l.x.lo, v)).1;
            c.polyline(&[(r.x0, y), (r.x1, y)], GRID_MINOR, 1.0)?;
        }
    }
    for t in &l.x.major {
        let x = l.map((t.at, l.y.lo)).0;
        c.polyline(&[(x, r.y0), (x, r.y1)], GRID_MAJOR, 1.0)?;
    }
    for t in &l.y.major {
        let y = l.map((l.x.lo, t.at)).1;
        c.polyline(&[(r.x0, y), (r.x1, y)], GRID_MAJOR, 1.0)?;
    }
    // data: dense data curves first, then theory lines and guides over them,
    // then sparse points (error bars, markers) on top
    let geoms: Vec<Geometry> = panel.series.iter().map(|s| geometry(s, l)).collect();
    let layers: [&dyn Fn(SeriesKind) -> bool; 3] = [
        &|k| matches!(k, SeriesKind::LineMarkers | SeriesKind::Path),
        &|k| matches!(k, SeriesKind::Line | SeriesKind::Dashed | SeriesKind::Guide),
        &|k| k == SeriesKind::Points,
    ];
    for in_layer in layers {
        for (s, g) in panel.series.iter().zip(&geoms) {
            if in_layer(s.kind) {
                draw_series(c, s, g, f)?;
            }
        }
    }
    // frame and ticks (inward, on all four sides)
    c.stroke_rect(r, INK, 1.4)?;
    let major_len = 9.0 * f.label / 24.0;
    let minor_len = 5.0 * f.label / 24.0;
    for (ticks, len) in [
        (
            l.x.major.iter().map(|t| t.at).collect::<Vec<_>>(),
            major_len,
        ),
        (l.x.minor.clone(), minor_len),
    ] {
        for u in ticks {
            let x = l.map((u, l.y.lo)).0;
            c.polyline(&[(x, r.y1), (x, r.y1 - len)], INK, 1.2)?;
            c.polyline(&[(x, r.y0), (x, r.y0 + len)], INK, 1.2)?;
        }
    }
    for (ticks, len) in [
        (
            l.y.major.iter().map(|t| t.at).collect::<Vec<_>>(),
            major_len,
        ),
        (l.y.minor.clone(), minor_len),
    ] {
        for v in ticks {
            let y = l.map((l.x.lo, v)).1;
            c.polyline(&[(r.x0, y), (r.x0 + len, y)], INK, 1.2)?;
            c.polyline(&[(r.x1, y), (r.x1 - len, y)], INK, 1.2)?;
        }
    }
    // tick labels
    for t in &l.x.major {
        let x = l.map((t.at, l.y.lo)).0;
        c.text(
            &t.label,
            (x, r.y1 + 0.45 * f.tick + 0.78 * f.tick),
            f.tick,
            Align::Center,
            false,
            INK,
        )?;
    }
    for t in &l.y.major {
        let y = l.map((l.x.lo, t.at)).1;
        c.text(
            &t.label,
            (r.x0 - 0.45 * f.tick, y + 0.36 * f.tick),
            f.tick,
            Align::Right,
            false,
            INK,
        )?;
    }
    // axis labels and panel title
    let pad = 10.0 * f.label / 24.0;
    let xl = panel.x.label();
    if !xl.is_empty() {
        c.text(
            &xl,
            ((r.x0 + r.x1) / 2.0, l.region.y1 - pad - 0.3 * f.label),
            f.label,
            Align::Center,
            false,
            INK,
        )?;
    }
    let yl = panel.y.label();
    if !yl.is_empty() {
        c.text(
            &yl,
            (l.region.x0 + pad + 0.95 * f.label, (r.y0 + r.y1) / 2.0),
            f.label,
            Align::Center,
            true,
            INK,
        )?;
    }
    if !panel.title.is_empty() {
        c.text(
            &panel.title,
            ((r.x0 + r.x1) / 2.0, r.y0 - 0.55 * f.tick - 0.35 * f.title),
            f.title,
            Align::Center,
            false,
            INK,
        )?;
    }
    draw_legend(c, panel, l, &geoms, avoid)
}
