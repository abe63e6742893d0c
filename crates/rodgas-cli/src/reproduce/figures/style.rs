//! The shared look of the figures: one colour and marker per restitution,
//! its legend label, and log axes fitted to the data.

use rodgas_plot::{Marker, Panel, Scale, Series, SeriesKind};

/// Palette index of restitution r (blue, orange, vermillion).
pub fn color_of(r: f64) -> usize {
    if r == 1.0 {
        0
    } else if r == 0.8 {
        4
    } else {
        1
    }
}

pub fn marker_of(r: f64) -> Marker {
    if r == 1.0 {
        Marker::Circle
    } else if r == 0.8 {
        Marker::Square
    } else {
        Marker::TriangleUp
    }
}

/// Palette index of reference curves that belong to no restitution (black).
pub const REFERENCE: usize = 6;
/// Palette index of free rods (green).
pub const FREE: usize = 2;
/// Palette index of markers of a validity limit (purple).
pub const LIMIT: usize = 3;

/// The one style of simulation data at restitution r in every figure: its
/// colour ([`color_of`]) and marker ([`marker_of`]).
pub trait RestitutionStyle {
    fn restitution_style(self, r: f64) -> Self;
}

impl RestitutionStyle for Series {
    fn restitution_style(self, r: f64) -> Series {
        self.color(color_of(r)).marker(marker_of(r))
    }
}

pub fn r_label(r: f64) -> String {
    if r == 1.0 {
        "r = 1 (elastic)".into()
    } else {
        format!("r = {r}")
    }
}

/// Fit a log y axis to the data: from a third of the smallest value that
/// stands clear of its error bar (bins with one or two entries would
/// otherwise stretch the axis down to nothing) to twice the largest value;
/// theory curves are cut where they leave that range.
pub fn fit_log_y(mut panel: Panel) -> Panel {
    if panel.y.scale != Scale::Log {
        return panel;
    }
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    for s in &panel.series {
        if let (SeriesKind::Points | SeriesKind::LineMarkers, Some(e)) = (s.kind, &s.yerr) {
            for (y, e) in s.y.iter().zip(e) {
                if *y > 0.0 && *y > 2.0 * e && y.is_finite() {
                    lo = lo.min(*y);
                }
                if y.is_finite() {
                    hi = hi.max(*y + if e.is_finite() { *e } else { 0.0 });
                }
            }
        }
    }
    if !(lo.is_finite() && hi > lo) {
        return panel;
    }
    let (lo, hi) = (lo / 3.0, hi * 2.0);
    panel.y.range = Some([lo, hi]);
    for s in &mut panel.series {
        if matches!(
            s.kind,
            SeriesKind::Line | SeriesKind::Dashed | SeriesKind::Guide
        ) {
            let keep: Vec<bool> =
                s.y.iter()
                    .map(|y| *y >= lo * 0.999 && *y <= hi * 1.001)
                    .collect();
            let mut k = keep.iter();
            s.x.retain(|_| *k.next().unwrap());
            let mut k = keep.iter();
            s.y.retain(|_| *k.next().unwrap());
        }
    }
    panel
}
