//! The whole figure: title, then one panel, two side by side, or a panel
//! with an inset placed where it hides the fewest data marks.

use plotters::prelude::*;

use super::canvas::{Align, Canvas, Fonts};
use super::geometry::{geometry, Geometry};
use super::layout::{layout, Layout};
use super::legend::{legend_box, legend_cost};
use super::panel::draw_panel;
use super::{draw_err, zoom, Rect, INK};
use crate::spec::{FigureSpec, Legend, Panel, Placement};
use crate::PlotError;

const FIGURE_TITLE_SIZE: f64 = 25.0;

pub(super) fn draw_figure<DB: DrawingBackend>(
    c: &Canvas<DB>,
    spec: &FigureSpec,
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    c.area.fill(&WHITE).map_err(draw_err)?;
    // logical size: the layout is made for about 1000 x 750 and zoomed
    let z = zoom(spec);
    let (w, h) = (f64::from(spec.width) / z, f64::from(spec.height) / z);
    let mut y0 = 0.0;
    if !spec.title.trim().is_empty() {
        c.text(
            &spec.title,
            (w / 2.0, 10.0 + 0.8 * FIGURE_TITLE_SIZE),
            FIGURE_TITLE_SIZE,
            Align::Center,
            false,
            INK,
        )?;
        y0 = 14.0 + 1.15 * FIGURE_TITLE_SIZE;
    }
    let full = Rect {
        x0: 0.0,
        y0,
        x1: w,
        y1: h,
    };
    match &spec.second {
        None => {
            let l = layout(&spec.panel, full, Fonts::scaled(1.0));
            draw_panel(c, &spec.panel, &l, None)?;
        }
        Some(second) => match second.placement {
            Placement::SideBySide => {
                let left = Rect {
                    x1: w / 2.0,
                    ..full
                };
                let right = Rect {
                    x0: w / 2.0,
                    ..full
                };
                let l = layout(&spec.panel, left, Fonts::scaled(1.0));
                draw_panel(c, &spec.panel, &l, None)?;
                let l2 = layout(&second.panel, right, Fonts::scaled(1.0));
                draw_panel(c, &second.panel, &l2, None)?;
            }
            Placement::Inset { .. } | Placement::InsetAuto { .. } => {
                let l = layout(&spec.panel, full, Fonts::scaled(1.0));
                let a = l.plot;
                let (x, y, fw, fh) = match second.placement {
                    Placement::Inset { x, y, w, h } => (x, y, w, h),
                    Placement::InsetAuto { w, h } => auto_inset(&spec.panel, &l, w, h),
                    Placement::SideBySide => unreachable!("handled above"),
                };
                let inset = Rect {
                    x0: a.x0 + x * (a.x1 - a.x0),
                    y0: a.y0 + y * (a.y1 - a.y0),
                    x1: a.x0 + (x + fw) * (a.x1 - a.x0),
                    y1: a.y0 + (y + fh) * (a.y1 - a.y0),
                };
                draw_panel(c, &spec.panel, &l, Some(inset))?;
                // the inset keeps 2 px of white inside the main frame
                let back = Rect {
                    x0: inset.x0.max(a.x0 + 2.0),
                    y0: inset.y0.max(a.y0 + 2.0),
                    x1: inset.x1.min(a.x1 - 2.0),
                    y1: inset.y1.min(a.y1 - 2.0),
                };
                c.fill_rect(back, WHITE)?;
                let l2 = layout(&second.panel, back, Fonts::scaled(0.74));
                draw_panel(c, &second.panel, &l2, None)?;
            }
        },
    }
    Ok(())
}

/// The corner (as fractions x, y, w, h of the plotting area) where an inset
/// of size w x h hides the fewest data marks of the main panel.
fn auto_inset(panel: &Panel, l: &Layout, w: f64, h: f64) -> (f64, f64, f64, f64) {
    let geoms: Vec<Geometry> = panel.series.iter().map(|s| geometry(s, l)).collect();
    let m = 0.02;
    let a = l.plot;
    let mut best = (f64::INFINITY, (1.0 - m - w, m));
    for (x, y) in [
        (1.0 - m - w, m),
        (m, m),
        (1.0 - m - w, 1.0 - m - h),
        (m, 1.0 - m - h),
    ] {
        let r = Rect {
            x0: a.x0 + x * (a.x1 - a.x0),
            y0: a.y0 + y * (a.y1 - a.y0),
            x1: a.x0 + (x + w) * (a.x1 - a.x0),
            y1: a.y0 + (y + h) * (a.y1 - a.y0),
        };
        let mut cost = legend_cost(&r, &geoms, None);
        // an explicitly placed legend is not covered
        if panel.legend != Legend::Auto {
            if let Some(b) = legend_box(panel, l, panel.legend) {
                if b.overlaps(&r) {
                    cost += 1e6;
                }
            }
        }
        if cost < best.0 {
            best = (cost, (x, y));
        }
    }
    (best.1 .0, best.1 .1, w, h)
}
