//! A series in logical pixels: polylines clipped to the plotting area
//! (broken at undrawable points), markers, error bars; dash patterns.

use super::layout::Layout;
use super::{Rect, P};
use crate::spec::{Marker, Series, SeriesKind};

/// A series in logical pixels, clipped to the plotting area.
#[derive(Default)]
pub(super) struct Geometry {
    pub(super) lines: Vec<Vec<P>>,
    pub(super) markers: Vec<P>,
    /// (x, y_top, y_bottom, cap_top, cap_bottom)
    pub(super) bars: Vec<(f64, f64, f64, bool, bool)>,
    /// Clipped segments with the value of their first point (series with
    /// `values`).
    pub(super) segments: Vec<(P, P, f64)>,
}

/// Liang–Barsky clipping of segment a-b to r.
fn clip_segment(a: P, b: P, r: &Rect) -> Option<(P, P)> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let mut t0: f64 = 0.0;
    let mut t1: f64 = 1.0;
    for (p, q) in [
        (-dx, a.0 - r.x0),
        (dx, r.x1 - a.0),
        (-dy, a.1 - r.y0),
        (dy, r.y1 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
            if t0 > t1 {
                return None;
            }
        }
    }
    Some((
        (a.0 + t0 * dx, a.1 + t0 * dy),
        (a.0 + t1 * dx, a.1 + t1 * dy),
    ))
}

pub(super) fn geometry(s: &Series, l: &Layout) -> Geometry {
    let r = l.plot;
    let mut g = Geometry::default();
    let pts: Vec<Option<P>> =
        s.x.iter()
            .zip(&s.y)
            .map(|(&x, &y)| match (l.x.to_axis(x), l.y.to_axis(y)) {
                (Some(u), Some(v)) => Some(l.map((u, v))),
                _ => None,
            })
            .collect();
    if let Some(values) = &s.values {
        for (i, w) in pts.windows(2).enumerate() {
            if let (Some(a), Some(b)) = (w[0], w[1]) {
                if let Some((ca, cb)) = clip_segment(a, b, &r) {
                    g.segments.push((ca, cb, values[i]));
                }
            }
        }
        return g;
    }
    if s.kind != SeriesKind::Points {
        let mut cur: Vec<P> = Vec::new();
        for w in pts.windows(2) {
            match (w[0], w[1]) {
                (Some(a), Some(b)) => match clip_segment(a, b, &r) {
                    Some((ca, cb)) => {
                        if cur.last() != Some(&ca) {
                            if cur.len() > 1 {
                                g.lines.push(std::mem::take(&mut cur));
                            }
                            cur.clear();
                            cur.push(ca);
                        }
                        cur.push(cb);
                    }
                    None => {
                        if cur.len() > 1 {
                            g.lines.push(std::mem::take(&mut cur));
                        }
                        cur.clear();
                    }
                },
                _ => {
                    if cur.len() > 1 {
                        g.lines.push(std::mem::take(&mut cur));
                    }
                    cur.clear();
                }
            }
        }
        if cur.len() > 1 {
            g.lines.push(cur);
        }
    }
    if matches!(s.kind, SeriesKind::Points | SeriesKind::LineMarkers) {
        for (i, p) in pts.iter().enumerate() {
            let Some(p) = *p else { continue };
            if s.marker != Marker::None && r.contains(p, 0.5) {
                g.markers.push(p);
            }
            let Some(e) = s.yerr.as_ref().map(|e| e[i]) else {
                continue;
            };
            if !(e.is_finite() && e > 0.0) || p.0 < r.x0 || p.0 > r.x1 {
                continue;
            }
            let y = s.y[i];
            let Some(top) = l.y.to_axis(y + e).map(|v| l.map((0.0, v)).1) else {
                continue;
            };
            let bottom =
                l.y.to_axis(y - e)
                    .map_or(f64::INFINITY, |v| l.map((0.0, v)).1);
            if top > r.y1 || bottom < r.y0 {
                continue;
            }
            let (ct, cb) = (top >= r.y0, bottom <= r.y1);
            g.bars.push((p.0, top.max(r.y0), bottom.min(r.y1), ct, cb));
        }
    }
    g
}

/// Splits a polyline into the "on" pieces of a dash pattern.
pub(super) fn dash(line: &[P], pattern: &[f64]) -> Vec<Vec<P>> {
    let mut out = Vec::new();
    let mut idx = 0;
    let mut left = pattern[0];
    let mut on = true;
    let mut cur: Vec<P> = vec![line[0]];
    for w in line.windows(2) {
        let (mut a, b) = (w[0], w[1]);
        let mut seg = ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
        while seg > left {
            let t = left / seg;
            let m = (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
            if on {
                cur.push(m);
                out.push(std::mem::take(&mut cur));
            } else {
                cur = vec![m];
            }
            seg -= left;
            a = m;
            on = !on;
            idx = (idx + 1) % pattern.len();
            left = pattern[idx];
        }
        left -= seg;
        if on {
            cur.push(b);
        }
    }
    if on && cur.len() > 1 {
        out.push(cur);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::super::canvas::Fonts;
    use super::super::layout::layout;
    use super::*;
    use crate::spec::Panel;

    #[test]
    pub(super) fn clipping_keeps_inside_and_cuts_at_edges() {
        let r = Rect {
            x0: 0.0,
            y0: 0.0,
            x1: 10.0,
            y1: 10.0,
        };
        assert_eq!(
            clip_segment((1.0, 1.0), (2.0, 2.0), &r),
            Some(((1.0, 1.0), (2.0, 2.0)))
        );
        assert_eq!(
            clip_segment((-5.0, 5.0), (15.0, 5.0), &r),
            Some(((0.0, 5.0), (10.0, 5.0)))
        );
        assert_eq!(clip_segment((-5.0, -5.0), (-1.0, 20.0), &r), None);
    }

    #[test]
    pub(super) fn log_error_bars_below_zero_are_clipped_at_the_frame() {
        use crate::spec::Axis;
        let panel = Panel::new(
            Axis::linear("", "x", ""),
            Axis::log("", "y", "").range(0.1, 10.0),
        )
        .series(Series::points(
            "p",
            vec![1.0, 2.0, 3.0, 4.0],
            vec![1.0, 0.0, -1.0, 1.0],
            Some(vec![2.0, 1.0, 1.0, 0.5]),
        ));
        let l = layout(&panel, Rect::default_figure(), Fonts::scaled(1.0));
        let g = geometry(&panel.series[0], &l);
        // points with y <= 0 are dropped, with their error bars
        assert_eq!(g.markers.len(), 2);
        assert_eq!(g.bars.len(), 2);
        // y - yerr < 0: the bar runs to the bottom of the frame, without a cap
        let (_, _, yb, _, cap_bottom) = g.bars[0];
        assert_eq!(yb, l.plot.y1);
        assert!(!cap_bottom);
        // y - yerr > 0: an ordinary bar with both caps
        let (_, yt, yb, ct, cb) = g.bars[1];
        assert!(ct && cb && yt < yb && yb < l.plot.y1);
    }

    #[test]
    pub(super) fn lines_break_at_undrawable_points_and_are_clipped() {
        use crate::spec::Axis;
        let panel = Panel::new(
            Axis::log("", "x", "").range(1.0, 100.0),
            Axis::linear("", "y", "").range(0.0, 1.0),
        )
        .series(Series::line(
            "l",
            vec![0.5, 2.0, 3.0, 0.0, 4.0, 5.0, 1e6],
            vec![0.5, 0.5, 0.5, 0.5, 0.5, f64::NAN, 0.5],
        ));
        let l = layout(&panel, Rect::default_figure(), Fonts::scaled(1.0));
        let g = geometry(&panel.series[0], &l);
        // 0.5 -> 2 -> 3 (clipped at x = 1), then a break at x = 0; 4 alone; 5 is NaN
        assert_eq!(g.lines.len(), 1, "{:?}", g.lines);
        assert_eq!(g.lines[0].len(), 3);
        assert!((g.lines[0][0].0 - l.plot.x0).abs() < 1e-9);
    }
    #[test]
    pub(super) fn dashes_alternate_with_the_pattern() {
        let pieces = dash(&[(0.0, 0.0), (10.0, 0.0), (34.0, 0.0)], &[11.0, 6.0]);
        let spans: Vec<(f64, f64)> = pieces.iter().map(|p| (p[0].0, p[p.len() - 1].0)).collect();
        assert_eq!(spans, vec![(0.0, 11.0), (17.0, 28.0)]);
    }
}
