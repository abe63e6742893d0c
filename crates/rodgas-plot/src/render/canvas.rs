//! The drawing surface in logical pixels: lines, polygons, rectangles,
//! circles and markup text, mapped onto a plotters backend; the panel fonts.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{FontDesc, FontFamily, FontStyle, FontTransform};

use super::{draw_err, Rect, P};
use crate::font::{self, FONT_FAMILY};
use crate::rich;
use crate::PlotError;

#[derive(Clone, Copy)]
pub(super) enum Align {
    Left,
    Center,
    Right,
}

/// A drawing surface in logical pixels.
pub(super) struct Canvas<'a, DB: DrawingBackend> {
    pub(super) area: &'a DrawingArea<DB, Shift>,
    /// Backend pixels per logical pixel.
    pub(super) k: f64,
    pub(super) svg: bool,
    /// plotters font size per logical font size.
    pub(super) size_factor: f64,
    /// Baseline below a top-anchored text's position, per logical font size.
    pub(super) baseline_offset: f64,
}

impl<DB: DrawingBackend> Canvas<'_, DB>
where
    DB::ErrorType: 'static,
{
    pub(super) fn px(&self, (x, y): P) -> (i32, i32) {
        ((x * self.k).round() as i32, (y * self.k).round() as i32)
    }

    pub(super) fn width(&self, w: f64) -> u32 {
        ((w * self.k).round() as u32).max(1)
    }

    pub(super) fn polyline(&self, pts: &[P], color: RGBColor, width: f64) -> Result<(), PlotError> {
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

    pub(super) fn polygon(&self, pts: &[P], color: RGBColor) -> Result<(), PlotError> {
        let v: Vec<(i32, i32)> = pts.iter().map(|&p| self.px(p)).collect();
        self.area
            .draw(&Polygon::new(v, color.filled()))
            .map_err(draw_err)
    }

    pub(super) fn fill_rect(&self, r: Rect, color: RGBColor) -> Result<(), PlotError> {
        self.area
            .draw(&Rectangle::new(
                [self.px((r.x0, r.y0)), self.px((r.x1, r.y1))],
                color.filled(),
            ))
            .map_err(draw_err)
    }

    pub(super) fn stroke_rect(
        &self,
        r: Rect,
        color: RGBColor,
        width: f64,
    ) -> Result<(), PlotError> {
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

    pub(super) fn circle(&self, c: P, r: f64, color: RGBColor) -> Result<(), PlotError> {
        let radius = ((r * self.k).round() as i32).max(1);
        self.area
            .draw(&Circle::new(self.px(c), radius, color.filled()))
            .map_err(draw_err)
    }

    /// Draws markup text. Unrotated: `(x, baseline)` is on the baseline, and
    /// `align` is horizontal. Rotated (reading upwards): `x` is the baseline's
    /// abscissa and `align` applies along the text direction about `y`.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn text(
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
pub(super) struct Fonts {
    pub(super) tick: f64,
    pub(super) label: f64,
    pub(super) legend: f64,
    pub(super) title: f64,
}

impl Fonts {
    pub(super) fn scaled(f: f64) -> Fonts {
        Fonts {
            tick: 21.0 * f,
            label: 24.0 * f,
            legend: 20.0 * f,
            title: 23.0 * f,
        }
    }
}
