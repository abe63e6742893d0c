//! Figures and the report of rodgas, as pure functions of result data.
//!
//! A figure is a [`FigureSpec`]: serde data with a title, a caption, a main
//! [`Panel`] (axes with names, symbols, units, linear or log scales, optional
//! ranges, and a list of [`Series`]: points with error bars, theory lines,
//! dashed references, guides) and optionally a second panel, side by side or
//! as an inset. From it:
//!
//! - [`render_png`] / [`render_svg`] give the image as bytes / text,
//! - [`figure_csv`] gives the data behind it (long format: `panel,series,x,y,yerr`)
//!   and [`metadata_json`] everything else, and [`figure_from_csv`] /
//!   [`read_figure`] rebuild the spec, which renders to the same files;
//! - [`write_figure`] writes `NAME.{png,svg,csv,json}` into a folder;
//! - [`Check`] records one simulation-vs-theory comparison with its z-score,
//!   [`write_checks_json`] writes them, and [`write_index_html`] writes the
//!   self-contained report.
//!
//! Labels use a small markup: `T_g`, `k^{-1/2}` (see [`rich`]). The font
//! (DejaVu Sans) is embedded, so nothing depends on system libraries.
//! This crate knows no physics; the caller computes the series.
//!
//! ```
//! use rodgas_plot::{Axis, FigureSpec, Panel, Scale, Series, SeriesKind};
//!
//! let rho = vec![0.1, 0.2, 0.4];
//! let fig = FigureSpec::new(
//!     "temperature",
//!     "Granular temperature",
//!     Panel::new(
//!         Axis::linear("density", "ρσ", ""),
//!         Axis::linear("granular temperature", "T_g", "T_b"),
//!     )
//!     .series(Series::points("r = 0.6", rho, vec![0.9, 0.8, 0.6], Some(vec![0.01; 3])))
//!     .series(
//!         Series::function("Eq. (Tg)", SeriesKind::Line, 0.05, 0.45, 50, Scale::Linear, |x| 1.0 - x)
//!             .color(1),
//!     ),
//! )
//! .caption("T_g falls with density.");
//! let svg = rodgas_plot::render_svg(&fig)?;
//! assert!(svg.starts_with("<svg") && svg.contains("Eq.\u{a0}(Tg)"));
//! let png = rodgas_plot::render_png(&fig)?;
//! assert_eq!(&png[1..4], b"PNG");
//! # Ok::<(), rodgas_plot::PlotError>(())
//! ```

mod axis;
mod data;
mod error;
pub mod font;
mod render;
mod report;
pub mod rich;
mod spec;

pub use data::{
    figure_csv, figure_from_csv, metadata_json, read_csv, read_figure, write_atomic, write_csv,
    write_figure, write_png, write_spec_json, write_svg, FigureFiles, RenderedFigure,
};
pub use error::PlotError;
pub use render::{render_png, render_rgb, render_svg, value_color, PALETTE};
pub use report::{
    checks_json, index_html, read_checks_json, write_checks_json, write_index_html, Check,
    CheckKind, ReportMeta,
};
pub use spec::{
    Axis, FigureSpec, Legend, Marker, Panel, Placement, Scale, SecondPanel, Series, SeriesKind,
    DEFAULT_HEIGHT, DEFAULT_WIDTH,
};
