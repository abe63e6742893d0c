//! A panel's layout: the resolved axes and the plotting rectangle left
//! after room for tick labels, axis labels and the title.

use super::canvas::Fonts;
use super::{Rect, P};
use crate::axis::{self, ResolvedAxis};
use crate::rich;
use crate::spec::{Panel, SeriesKind};

/// Where a panel's parts go.
pub(super) struct Layout {
    pub(super) region: Rect,
    pub(super) plot: Rect,
    pub(super) x: ResolvedAxis,
    pub(super) y: ResolvedAxis,
    pub(super) fonts: Fonts,
}

impl Layout {
    pub(super) fn map(&self, (u, v): P) -> P {
        let p = self.plot;
        (
            p.x0 + (u - self.x.lo) / (self.x.hi - self.x.lo) * (p.x1 - p.x0),
            p.y1 - (v - self.y.lo) / (self.y.hi - self.y.lo) * (p.y1 - p.y0),
        )
    }
}

/// The values that set automatic ranges: drawable points (both coordinates
/// drawable on their scales) and their error-bar ends; guides are left out
/// unless a panel has nothing else.
fn range_data(panel: &Panel) -> (Vec<f64>, Vec<f64>) {
    let any_non_guide = panel.series.iter().any(|s| s.kind != SeriesKind::Guide);
    let (sx, sy) = (panel.x.scale, panel.y.scale);
    let mut xs = Vec::new();
    let mut ys = Vec::new();
    for s in &panel.series {
        if any_non_guide && s.kind == SeriesKind::Guide {
            continue;
        }
        for (i, (&x, &y)) in s.x.iter().zip(&s.y).enumerate() {
            if axis::to_axis(sx, x).is_none() || axis::to_axis(sy, y).is_none() {
                continue;
            }
            xs.push(x);
            ys.push(y);
            if let Some(e) = s.yerr.as_ref().map(|e| e[i]) {
                if e.is_finite() && e > 0.0 {
                    ys.push(y + e);
                    ys.push(y - e);
                }
            }
        }
    }
    (xs, ys)
}

pub(super) fn layout(panel: &Panel, region: Rect, fonts: Fonts) -> Layout {
    let (xs, ys) = range_data(panel);
    let x = axis::resolve(&panel.x, &xs);
    let y = axis::resolve(&panel.y, &ys);
    let pad = 10.0 * fonts.label / 24.0;
    let ytick_w = y
        .major
        .iter()
        .map(|t| rich::width(&t.label, fonts.tick))
        .fold(0.0, f64::max);
    let ylabel = panel.y.label();
    let xlabel = panel.x.label();
    let mut left = region.x0 + pad + ytick_w + 0.45 * fonts.tick;
    if !ylabel.is_empty() {
        left += 1.25 * fonts.label + 0.4 * fonts.tick;
    }
    let mut bottom = region.y1 - pad - 1.45 * fonts.tick;
    if !xlabel.is_empty() {
        bottom -= 1.3 * fonts.label;
    }
    let mut top = region.y0 + pad + 0.55 * fonts.tick;
    if !panel.title.is_empty() {
        top += 1.3 * fonts.title;
    }
    let last_x = x
        .major
        .iter()
        .rev()
        .find(|t| !t.label.is_empty() && (t.at - x.hi).abs() < 0.02 * (x.hi - x.lo));
    let right_room = last_x.map_or(0.0, |t| rich::width(&t.label, fonts.tick) / 2.0 + 4.0);
    let right = region.x1 - pad - right_room.max(0.6 * fonts.tick);
    Layout {
        region,
        plot: Rect {
            x0: left,
            y0: top,
            x1: right,
            y1: bottom,
        },
        x,
        y,
        fonts,
    }
}
