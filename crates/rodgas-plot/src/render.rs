//! Rendering a [`FigureSpec`] to SVG text or PNG bytes.
//!
//! plotters supplies the backends (bitmap and SVG), the font rasteriser and the
//! primitive elements; the layout (axes, ticks, labels with sub/superscripts,
//! clipping, dashes, legend placement) is done here in logical pixels, so the
//! SVG and the PNG are the same drawing. The PNG is drawn at twice its size and
//! averaged down 2x2, which anti-aliases lines, markers and text.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{FontDesc, FontFamily, FontStyle, FontTransform};

use crate::axis::{self, ResolvedAxis};
use crate::font::{self, FONT_FAMILY};
use crate::rich;
use crate::spec::{FigureSpec, Legend, Marker, Panel, Placement, Scale, Series, SeriesKind};
use crate::PlotError;

/// The Okabe–Ito colour-blind-safe palette, in the order series colours index
/// it (yellow last: it is weak on white).
pub const PALETTE: [&str; 8] = [
    "#0072B2", // blue
    "#D55E00", // vermillion
    "#009E73", // bluish green
    "#CC79A7", // reddish purple
    "#E69F00", // orange
    "#56B4E9", // sky blue
    "#000000", // black
    "#F0E442", // yellow
];

const OKABE_ITO: [RGBColor; 8] = [
    RGBColor(0x00, 0x72, 0xB2),
    RGBColor(0xD5, 0x5E, 0x00),
    RGBColor(0x00, 0x9E, 0x73),
    RGBColor(0xCC, 0x79, 0xA7),
    RGBColor(0xE6, 0x9F, 0x00),
    RGBColor(0x56, 0xB4, 0xE9),
    RGBColor(0x00, 0x00, 0x00),
    RGBColor(0xF0, 0xE4, 0x42),
];

/// Pixels per logical pixel: fonts, lines and markers are sized for a
/// 1000 x 750 figure and scale with the figure (within limits, so that small
/// figures keep legible text).
fn zoom(spec: &FigureSpec) -> f64 {
    (f64::from(spec.width) / f64::from(crate::spec::DEFAULT_WIDTH))
        .min(f64::from(spec.height) / f64::from(crate::spec::DEFAULT_HEIGHT))
        .clamp(0.6, 4.0)
}

/// Supersampling factor of the PNG.
const SUPERSAMPLE: u32 = 2;

const INK: RGBColor = RGBColor(0x1a, 0x1a, 0x1a);
const GRID_MAJOR: RGBColor = RGBColor(0xe4, 0xe4, 0xe4);
const GRID_MINOR: RGBColor = RGBColor(0xf2, 0xf2, 0xf2);
const LEGEND_EDGE: RGBColor = RGBColor(0xa0, 0xa0, 0xa0);

const DASH: [f64; 2] = [11.0, 6.0];
const DASH_DOT: [f64; 4] = [9.0, 4.0, 2.0, 4.0];

fn series_color(i: usize) -> RGBColor {
    OKABE_ITO[i % OKABE_ITO.len()]
}

/// Renders the figure as an SVG document.
pub fn render_svg(spec: &FigureSpec) -> Result<String, PlotError> {
    spec.validate()?;
    font::ensure_registered()?;
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (spec.width, spec.height)).into_drawing_area();
        let em = font::em_per_size();
        let canvas = Canvas {
            area: &root,
            k: zoom(spec),
            svg: true,
            size_factor: 1.24 * em,
            baseline_offset: 0.76 * em,
        };
        draw_figure(&canvas, spec)?;
        root.present().map_err(draw_err)?;
    }
    // round joins: SVG's default miter joins spike at the sharp turns of noisy data
    Ok(out.replace(
        "<polyline fill=\"none\" ",
        "<polyline fill=\"none\" stroke-linejoin=\"round\" ",
    ))
}

/// Renders the figure as RGB pixels (`width * height * 3` bytes, row-major).
pub fn render_rgb(spec: &FigureSpec) -> Result<Vec<u8>, PlotError> {
    spec.validate()?;
    font::ensure_registered()?;
    let (w, h) = (spec.width as usize, spec.height as usize);
    let s = SUPERSAMPLE as usize;
    let mut big = vec![255u8; w * s * h * s * 3];
    {
        let root = BitMapBackend::with_buffer(
            &mut big,
            (spec.width * SUPERSAMPLE, spec.height * SUPERSAMPLE),
        )
        .into_drawing_area();
        let canvas = Canvas {
            area: &root,
            k: f64::from(SUPERSAMPLE) * zoom(spec),
            svg: false,
            size_factor: 1.0,
            baseline_offset: 0.5,
        };
        draw_figure(&canvas, spec)?;
        root.present().map_err(draw_err)?;
    }
    // average each s x s block (a box filter)
    let mut small = vec![0u8; w * h * 3];
    let row = w * s * 3;
    let n = (s * s) as u32;
    let mut sums = vec![0u32; w * 3];
    for (y, out_row) in small.chunks_exact_mut(w * 3).enumerate() {
        sums.iter_mut().for_each(|v| *v = 0);
        for big_row in big[y * s * row..(y + 1) * s * row].chunks_exact(row) {
            for (x, px) in big_row.chunks_exact(3 * s).enumerate() {
                for sub in px.chunks_exact(3) {
                    sums[3 * x] += u32::from(sub[0]);
                    sums[3 * x + 1] += u32::from(sub[1]);
                    sums[3 * x + 2] += u32::from(sub[2]);
                }
            }
        }
        for (o, &v) in out_row.iter_mut().zip(&sums) {
            *o = ((v + n / 2) / n) as u8;
        }
    }
    Ok(small)
}

/// Renders the figure as PNG bytes (8-bit RGB, `width x height`).
pub fn render_png(spec: &FigureSpec) -> Result<Vec<u8>, PlotError> {
    let rgb = render_rgb(spec)?;
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, spec.width, spec.height);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut writer = enc
            .write_header()
            .map_err(|e| PlotError::Png(e.to_string()))?;
        writer
            .write_image_data(&rgb)
            .map_err(|e| PlotError::Png(e.to_string()))?;
        writer.finish().map_err(|e| PlotError::Png(e.to_string()))?;
    }
    Ok(out)
}

fn draw_err<E: std::error::Error + Send + Sync>(e: DrawingAreaErrorKind<E>) -> PlotError {
    PlotError::Draw(e.to_string())
}

type P = (f64, f64);

#[derive(Clone, Copy, Debug, PartialEq)]
struct Rect {
    x0: f64,
    y0: f64,
    x1: f64,
    y1: f64,
}

impl Rect {
    fn contains(&self, (x, y): P, tol: f64) -> bool {
        x >= self.x0 - tol && x <= self.x1 + tol && y >= self.y0 - tol && y <= self.y1 + tol
    }
    fn overlaps(&self, o: &Rect) -> bool {
        self.x0 < o.x1 && o.x0 < self.x1 && self.y0 < o.y1 && o.y0 < self.y1
    }
}

#[derive(Clone, Copy)]
enum Align {
    Left,
    Center,
    Right,
}

/// A drawing surface in logical pixels.
struct Canvas<'a, DB: DrawingBackend> {
    area: &'a DrawingArea<DB, Shift>,
    /// Backend pixels per logical pixel.
    k: f64,
    svg: bool,
    /// plotters font size per logical font size.
    size_factor: f64,
    /// Baseline below a top-anchored text's position, per logical font size.
    baseline_offset: f64,
}

impl<DB: DrawingBackend> Canvas<'_, DB>
where
    DB::ErrorType: 'static,
{
    fn px(&self, (x, y): P) -> (i32, i32) {
        ((x * self.k).round() as i32, (y * self.k).round() as i32)
    }

    fn width(&self, w: f64) -> u32 {
        ((w * self.k).round() as u32).max(1)
    }

    fn polyline(&self, pts: &[P], color: RGBColor, width: f64) -> Result<(), PlotError> {
        if pts.len() < 2 {
            return Ok(());
        }
        let w = self.width(width);
        if self.svg || w == 1 || pts.len() == 2 {
            let v: Vec<(i32, i32)> = pts.iter().map(|&p| self.px(p)).collect();
            return self
                .area
                .draw(&PathElement::new(v, color.stroke_width(w)))
                .map_err(draw_err);
        }
        // plotters strokes a wide bitmap path as one polygon with unlimited
        // miter joins: split it at sharp turns and round those joins instead.
        let mut start = 0;
        for i in 1..pts.len() - 1 {
            let (a, b, c) = (pts[i - 1], pts[i], pts[i + 1]);
            let (d1, d2) = ((b.0 - a.0, b.1 - a.1), (c.0 - b.0, c.1 - b.1));
            let n = (d1.0.hypot(d1.1) * d2.0.hypot(d2.1)).max(1e-12);
            if (d1.0 * d2.0 + d1.1 * d2.1) / n < 0.82 {
                let v: Vec<(i32, i32)> = pts[start..=i].iter().map(|&p| self.px(p)).collect();
                self.area
                    .draw(&PathElement::new(v, color.stroke_width(w)))
                    .map_err(draw_err)?;
                self.area
                    .draw(&Circle::new(self.px(b), (w / 2) as i32, color.filled()))
                    .map_err(draw_err)?;
                start = i;
            }
        }
        let v: Vec<(i32, i32)> = pts[start..].iter().map(|&p| self.px(p)).collect();
        self.area
            .draw(&PathElement::new(v, color.stroke_width(w)))
            .map_err(draw_err)
    }

    fn polygon(&self, pts: &[P], color: RGBColor) -> Result<(), PlotError> {
        let v: Vec<(i32, i32)> = pts.iter().map(|&p| self.px(p)).collect();
        self.area
            .draw(&Polygon::new(v, color.filled()))
            .map_err(draw_err)
    }

    fn fill_rect(&self, r: Rect, color: RGBColor) -> Result<(), PlotError> {
        self.area
            .draw(&Rectangle::new(
                [self.px((r.x0, r.y0)), self.px((r.x1, r.y1))],
                color.filled(),
            ))
            .map_err(draw_err)
    }

    fn stroke_rect(&self, r: Rect, color: RGBColor, width: f64) -> Result<(), PlotError> {
        self.polyline(
            &[
                (r.x0, r.y0),
                (r.x1, r.y0),
                (r.x1, r.y1),
                (r.x0, r.y1),
                (r.x0, r.y0),
            ],
            color,
            width,
        )
    }

    fn circle(&self, c: P, r: f64, color: RGBColor) -> Result<(), PlotError> {
        let radius = ((r * self.k).round() as i32).max(1);
        self.area
            .draw(&Circle::new(self.px(c), radius, color.filled()))
            .map_err(draw_err)
    }

    /// Draws markup text. Unrotated: `(x, baseline)` is on the baseline, and
    /// `align` is horizontal. Rotated (reading upwards): `x` is the baseline's
    /// abscissa and `align` applies along the text direction about `y`.
    #[allow(clippy::too_many_arguments)]
    fn text(
        &self,
        markup: &str,
        (x, y): P,
        size: f64,
        align: Align,
        rotated: bool,
        color: RGBColor,
    ) -> Result<(), PlotError> {
        let spans = rich::parse(markup);
        let total = rich::spans_width(&spans, size);
        let mut adv = match align {
            Align::Left => 0.0,
            Align::Center => -total / 2.0,
            Align::Right => -total,
        };
        for span in &spans {
            let s = rich::span_size(span.script, size);
            let top = rich::span_shift(span.script, size) - self.baseline_offset * s;
            // SVG viewers drop leading white space: skip it by position, and
            // keep inner runs of spaces with no-break spaces
            let body = span.text.trim_start();
            let lead = font::text_width(&span.text[..span.text.len() - body.len()], s);
            let pos = if rotated {
                (x + top, y - adv - lead)
            } else {
                (x + adv + lead, y + top)
            };
            let w = font::text_width(&span.text, s);
            let text = if self.svg {
                body.replace(' ', "\u{a0}")
            } else {
                body.to_string()
            };
            let mut font = FontDesc::new(
                FontFamily::Name(FONT_FAMILY),
                s * self.size_factor * self.k,
                FontStyle::Normal,
            );
            if rotated {
                font = font.transform(FontTransform::Rotate270);
            }
            let style = TextStyle::from(font)
                .color(&color)
                .pos(Pos::new(HPos::Left, VPos::Top));
            if !text.trim().is_empty() {
                self.area
                    .draw_text(&text, &style, self.px(pos))
                    .map_err(draw_err)?;
            }
            adv += w;
        }
        Ok(())
    }
}

/// Font sizes (logical px) of a panel.
#[derive(Clone, Copy)]
struct Fonts {
    tick: f64,
    label: f64,
    legend: f64,
    title: f64,
}

impl Fonts {
    fn scaled(f: f64) -> Fonts {
        Fonts {
            tick: 21.0 * f,
            label: 24.0 * f,
            legend: 20.0 * f,
            title: 23.0 * f,
        }
    }
}

const FIGURE_TITLE_SIZE: f64 = 25.0;

fn draw_figure<DB: DrawingBackend>(c: &Canvas<DB>, spec: &FigureSpec) -> Result<(), PlotError>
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

/// Where a panel's parts go.
struct Layout {
    region: Rect,
    plot: Rect,
    x: ResolvedAxis,
    y: ResolvedAxis,
    fonts: Fonts,
}

impl Layout {
    fn map(&self, (u, v): P) -> P {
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

fn layout(panel: &Panel, region: Rect, fonts: Fonts) -> Layout {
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

/// A series in logical pixels, clipped to the plotting area.
#[derive(Default)]
struct Geometry {
    lines: Vec<Vec<P>>,
    markers: Vec<P>,
    /// (x, y_top, y_bottom, cap_top, cap_bottom)
    bars: Vec<(f64, f64, f64, bool, bool)>,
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

fn geometry(s: &Series, l: &Layout) -> Geometry {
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
fn dash(line: &[P], pattern: &[f64]) -> Vec<Vec<P>> {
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

fn line_style(kind: SeriesKind) -> Option<(f64, Option<&'static [f64]>)> {
    match kind {
        SeriesKind::Points => None,
        SeriesKind::LineMarkers => Some((1.3, None)),
        SeriesKind::Line => Some((2.6, None)),
        SeriesKind::Dashed => Some((2.2, Some(&DASH))),
        SeriesKind::Guide => Some((1.7, Some(&DASH_DOT))),
    }
}

fn draw_line<DB: DrawingBackend>(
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

fn draw_marker<DB: DrawingBackend>(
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

const DEFAULT_MARKER: f64 = 6.0;

fn draw_series<DB: DrawingBackend>(
    c: &Canvas<DB>,
    s: &Series,
    g: &Geometry,
    f: Fonts,
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    let col = series_color(s.color);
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
const CAP: f64 = 4.5;

fn draw_panel<DB: DrawingBackend>(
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
        &|k| k == SeriesKind::LineMarkers,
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

fn legend_box(panel: &Panel, l: &Layout, pos: Legend) -> Option<Rect> {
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
fn legend_cost(b: &Rect, geoms: &[Geometry], avoid: Option<Rect>) -> f64 {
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
fn choose_legend(panel: &Panel, l: &Layout, geoms: &[Geometry], avoid: Option<Rect>) -> Legend {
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

fn draw_legend<DB: DrawingBackend>(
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
    use super::*;

    #[test]
    fn clipping_keeps_inside_and_cuts_at_edges() {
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

    fn full() -> Rect {
        Rect {
            x0: 0.0,
            y0: 0.0,
            x1: 1000.0,
            y1: 750.0,
        }
    }

    #[test]
    fn log_error_bars_below_zero_are_clipped_at_the_frame() {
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
        let l = layout(&panel, full(), Fonts::scaled(1.0));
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
    fn lines_break_at_undrawable_points_and_are_clipped() {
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
        let l = layout(&panel, full(), Fonts::scaled(1.0));
        let g = geometry(&panel.series[0], &l);
        // 0.5 -> 2 -> 3 (clipped at x = 1), then a break at x = 0; 4 alone; 5 is NaN
        assert_eq!(g.lines.len(), 1, "{:?}", g.lines);
        assert_eq!(g.lines[0].len(), 3);
        assert!((g.lines[0][0].0 - l.plot.x0).abs() < 1e-9);
    }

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
        let l = layout(&panel, full(), Fonts::scaled(1.0));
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

    #[test]
    fn dashes_alternate_with_the_pattern() {
        let pieces = dash(&[(0.0, 0.0), (10.0, 0.0), (34.0, 0.0)], &[11.0, 6.0]);
        let spans: Vec<(f64, f64)> = pieces.iter().map(|p| (p[0].0, p[p.len() - 1].0)).collect();
        assert_eq!(spans, vec![(0.0, 11.0), (17.0, 28.0)]);
    }
}
