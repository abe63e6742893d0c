//! The embedded font (DejaVu Sans, see `assets/LICENSE-DejaVu`) and text metrics.
//!
//! The font is compiled into the binary and registered with plotters' `ab_glyph`
//! font table, so rendering needs no system font library and gives the same
//! pixels on every machine.

use std::sync::OnceLock;

use ab_glyph::{Font, FontRef, ScaleFont};

use crate::PlotError;

/// The TTF bytes of DejaVu Sans, embedded at compile time.
pub const FONT_BYTES: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

/// The family name under which the font is registered with plotters. It is also
/// the SVG `font-family` attribute, so an SVG viewer uses DejaVu Sans where it
/// is installed and falls back to its own sans-serif face elsewhere.
pub const FONT_FAMILY: &str = "DejaVu Sans, sans-serif";

fn font() -> &'static FontRef<'static> {
    static FONT: OnceLock<FontRef<'static>> = OnceLock::new();
    FONT.get_or_init(|| FontRef::try_from_slice(FONT_BYTES).expect("embedded DejaVu Sans parses"))
}

/// Registers the embedded font with plotters (once per process).
pub(crate) fn ensure_registered() -> Result<(), PlotError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font(FONT_FAMILY, plotters::style::FontStyle::Normal, FONT_BYTES)
            .is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(PlotError::Draw(
            "the embedded font could not be registered".into(),
        ))
    }
}

/// Width in pixels of `text` at plotters font size `size`, measured exactly as
/// plotters' `ab_glyph` backend lays it out (advances plus kerning).
pub fn text_width(text: &str, size: f64) -> f64 {
    let font = font().as_scaled(size as f32);
    let mut width = 0f32;
    let mut prev = None;
    for c in text.chars() {
        let id = font.glyph_id(c);
        width += font.h_advance(id);
        if let Some(p) = prev {
            width += font.kern(p, id);
        }
        prev = Some(id);
    }
    f64::from(width)
}

/// The characters of `text` that the embedded font has no glyph for (they
/// would render as nothing). Useful to test labels before a long run.
pub fn missing_glyphs(text: &str) -> Vec<char> {
    let f = font();
    let mut missing: Vec<char> = text
        .chars()
        .filter(|&c| !c.is_control() && f.glyph_id(c).0 == 0)
        .collect();
    missing.dedup();
    missing
}

/// The em size (px) of the font at plotters size `size` divided by `size`:
/// plotters' `ab_glyph` backend scales glyphs so that ascent - descent = size.
pub(crate) fn em_per_size() -> f64 {
    let f = font();
    let upm = f.units_per_em().unwrap_or(2048.0);
    f64::from(upm / f.height_unscaled())
}
