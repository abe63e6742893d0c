//! Rendering a [`FigureSpec`] to SVG text or PNG bytes.
//!
//! plotters supplies the backends (bitmap and SVG), the font rasteriser and the
//! primitive elements; the layout (axes, ticks, labels with sub/superscripts,
//! clipping, dashes, legend placement) is done here in logical pixels, so the
//! SVG and the PNG are the same drawing. The PNG is drawn at twice its size and
//! averaged down 2x2, which anti-aliases lines, markers and text.

mod canvas;
mod figure;
mod geometry;
mod layout;
mod legend;
mod panel;
mod series;

use plotters::prelude::*;

use crate::font;
use crate::spec::FigureSpec;
use crate::PlotError;
use canvas::Canvas;
use figure::draw_figure;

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

/// The diverging colour scale of [`crate::SeriesKind::Path`] lines at
/// t in [0, 1] (clamped; NaN is the middle): blue (0x2166AC) at 0 through
/// grey (0xBEBEBE, visible on white) at 1/2 to red (0xB2182B) at 1, linear
/// in RGB between (the end colours of ColorBrewer's RdBu).
pub fn value_color(t: f64) -> [u8; 3] {
    const LOW: [f64; 3] = [33.0, 102.0, 172.0];
    const MID: [f64; 3] = [190.0, 190.0, 190.0];
    const HIGH: [f64; 3] = [178.0, 24.0, 43.0];
    let t = if t.is_nan() { 0.5 } else { t.clamp(0.0, 1.0) };
    let (a, b, u) = if t < 0.5 {
        (LOW, MID, 2.0 * t)
    } else {
        (MID, HIGH, 2.0 * t - 1.0)
    };
    [0, 1, 2].map(|i| (a[i] + u * (b[i] - a[i])).round() as u8)
}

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

#[cfg(test)]
impl Rect {
    /// The logical frame of a figure of the default size.
    pub(super) fn default_figure() -> Rect {
        Rect {
            x0: 0.0,
            y0: 0.0,
            x1: 1000.0,
            y1: 750.0,
        }
    }
}
