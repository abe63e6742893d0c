//! The figure data model: serde data that fully determines a rendered figure.

use serde::{Deserialize, Serialize};

use crate::PlotError;

/// Default figure size in (SVG) pixels; the PNG has the same size.
pub const DEFAULT_WIDTH: u32 = 1000;
/// Default figure height in pixels.
pub const DEFAULT_HEIGHT: u32 = 750;

/// A whole figure: one main panel, optionally a second panel (side by side or
/// as an inset), a title, and a caption for the report.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FigureSpec {
    /// File stem of the figure's files (`NAME.png`, `NAME.svg`, `NAME.csv`,
    /// `NAME.json`): letters, digits, `_`, `-`, `.`.
    pub name: String,
    /// Title drawn above the figure (markup, see [`crate::rich`]); may be empty.
    #[serde(default)]
    pub title: String,
    /// Caption shown under the figure in the report: what the paper claims and
    /// what was measured (markup).
    #[serde(default)]
    pub caption: String,
    /// Width in pixels.
    #[serde(default = "default_width")]
    pub width: u32,
    /// Height in pixels.
    #[serde(default = "default_height")]
    pub height: u32,
    /// The main panel.
    pub panel: Panel,
    /// An optional second panel.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub second: Option<SecondPanel>,
}

fn default_width() -> u32 {
    DEFAULT_WIDTH
}
fn default_height() -> u32 {
    DEFAULT_HEIGHT
}

/// A second panel and where it goes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SecondPanel {
    pub placement: Placement,
    pub panel: Panel,
}

/// Where a second panel is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Placement {
    /// The figure is split in two halves, the main panel on the left.
    SideBySide,
    /// An inset drawn over the main panel's plotting area. `x`, `y` (upper-left
    /// corner), `w`, `h` are fractions of that area, measured from its upper left.
    Inset { x: f64, y: f64, w: f64, h: f64 },
    /// An inset of size `w` x `h` (fractions of the main plotting area) in the
    /// corner of the main panel where it hides the fewest data marks.
    InsetAuto { w: f64, h: f64 },
}

/// One set of axes with its series and legend.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Panel {
    /// Optional panel title such as "(a) pressure" (markup).
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub title: String,
    pub x: Axis,
    pub y: Axis,
    #[serde(default)]
    pub legend: Legend,
    pub series: Vec<Series>,
}

/// An axis: what is plotted (name, symbol, unit), its scale and optional range.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Axis {
    /// The quantity in words, e.g. "granular temperature" (may be empty).
    #[serde(default)]
    pub name: String,
    /// Its symbol in markup, e.g. "T_g" or "ρσ" (may be empty).
    #[serde(default)]
    pub symbol: String,
    /// Its unit in markup, e.g. "T_b" or "σ^{2}"; empty for dimensionless.
    #[serde(default)]
    pub unit: String,
    #[serde(default)]
    pub scale: Scale,
    /// Explicit `[min, max]`; otherwise computed from the data (guides excluded).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub range: Option<[f64; 2]>,
}

/// Linear or logarithmic (base 10) axis.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Scale {
    #[default]
    Linear,
    Log,
}

/// Where the legend box goes, inside the plotting area.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Legend {
    /// The corner whose box covers the fewest data marks (and no inset).
    #[default]
    Auto,
    UpperRight,
    UpperLeft,
    LowerRight,
    LowerLeft,
    /// No legend.
    Hidden,
}

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SeriesKind {
    /// Simulation data: markers with vertical error bars (`yerr`), no line.
    Points,
    /// Dense simulation data: a thin line through markers, with error bars.
    LineMarkers,
    /// A theory curve: solid line.
    Line,
    /// A reference curve (e.g. the elastic result): dashed line.
    Dashed,
    /// A guide to the eye (power laws): thin dash-dotted line. Guides do not
    /// enter the automatic axis ranges.
    Guide,
    /// A thin solid line (a trajectory in a space-time picture), coloured
    /// segment by segment by the series' `values` on the diverging map of
    /// [`crate::value_color`] over `value_range`; without values, in the
    /// series colour.
    Path,
}

/// Marker shape of a point series.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Marker {
    #[default]
    Circle,
    Square,
    TriangleUp,
    TriangleDown,
    Diamond,
    Cross,
    Plus,
    /// No marker (error bars only for points).
    None,
}

/// One data set of a panel. `x`, `y` and (when present) `yerr` have equal
/// lengths; non-finite values and, on log axes, values <= 0 are not drawn.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Series {
    /// Legend entry (markup); empty means "not in the legend". Labels are
    /// unique within a panel: they key the series in the CSV.
    pub label: String,
    pub kind: SeriesKind,
    /// Index into [`crate::PALETTE`] (taken modulo its length).
    #[serde(default)]
    pub color: usize,
    #[serde(default)]
    pub marker: Marker,
    /// Marker radius in pixels (default 6).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub marker_size: Option<f64>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub x: Vec<f64>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub y: Vec<f64>,
    /// One standard error per point, drawn as y ± yerr.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub yerr: Option<Vec<f64>>,
    /// For [`SeriesKind::Path`]: one value per point (e.g. the velocity
    /// along a trajectory) that colours the segment starting there. Kept in
    /// the figure's JSON metadata (it styles the line), not in its CSV.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub values: Option<Vec<f64>>,
    /// The `[min, max]` of `values` mapped onto the colour scale (values
    /// beyond it take the end colours).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub value_range: Option<[f64; 2]>,
}

impl Axis {
    /// A linear axis.
    pub fn linear(name: &str, symbol: &str, unit: &str) -> Axis {
        Axis {
            name: name.into(),
            symbol: symbol.into(),
            unit: unit.into(),
            scale: Scale::Linear,
            range: None,
        }
    }

    /// A logarithmic axis.
    pub fn log(name: &str, symbol: &str, unit: &str) -> Axis {
        Axis {
            scale: Scale::Log,
            ..Axis::linear(name, symbol, unit)
        }
    }

    /// Fixes the range to `[min, max]`.
    pub fn range(mut self, min: f64, max: f64) -> Axis {
        self.range = Some([min, max]);
        self
    }

    /// The label drawn along the axis: "name  symbol [unit]" (markup).
    pub fn label(&self) -> String {
        let mut s = self.name.clone();
        if !self.symbol.is_empty() {
            if !s.is_empty() {
                s.push_str("  ");
            }
            s.push_str(&self.symbol);
        }
        if !self.unit.is_empty() {
            s.push_str(&format!(" [{}]", self.unit));
        }
        s
    }
}

impl Series {
    fn new(label: &str, kind: SeriesKind, x: Vec<f64>, y: Vec<f64>) -> Series {
        Series {
            label: label.into(),
            kind,
            color: 0,
            marker: match kind {
                SeriesKind::Points | SeriesKind::LineMarkers => Marker::Circle,
                _ => Marker::None,
            },
            marker_size: None,
            x,
            y,
            yerr: None,
            values: None,
            value_range: None,
        }
    }

    /// A trajectory: a thin line coloured point by point by `values` over
    /// `range` ([`SeriesKind::Path`]). Non-finite x or y break the line.
    pub fn path(
        label: &str,
        x: Vec<f64>,
        y: Vec<f64>,
        values: Vec<f64>,
        range: [f64; 2],
    ) -> Series {
        Series {
            values: Some(values),
            value_range: Some(range),
            ..Series::new(label, SeriesKind::Path, x, y)
        }
    }

    /// Simulation points with error bars (`yerr`: one standard error per point).
    pub fn points(label: &str, x: Vec<f64>, y: Vec<f64>, yerr: Option<Vec<f64>>) -> Series {
        Series {
            yerr,
            ..Series::new(label, SeriesKind::Points, x, y)
        }
    }

    /// Dense simulation data: thin line through small markers.
    pub fn line_markers(label: &str, x: Vec<f64>, y: Vec<f64>, yerr: Option<Vec<f64>>) -> Series {
        Series {
            yerr,
            marker_size: Some(4.0),
            ..Series::new(label, SeriesKind::LineMarkers, x, y)
        }
    }

    /// A theory curve (solid line).
    pub fn line(label: &str, x: Vec<f64>, y: Vec<f64>) -> Series {
        Series::new(label, SeriesKind::Line, x, y)
    }

    /// A reference curve (dashed line).
    pub fn dashed(label: &str, x: Vec<f64>, y: Vec<f64>) -> Series {
        Series::new(label, SeriesKind::Dashed, x, y)
    }

    /// A guide to the eye (dash-dotted line).
    pub fn guide(label: &str, x: Vec<f64>, y: Vec<f64>) -> Series {
        Series::new(label, SeriesKind::Guide, x, y)
    }

    /// Samples `f` at `n` points from `x0` to `x1`, evenly spaced on `scale`
    /// (log spacing needs `0 < x0`), as a series of the given kind.
    pub fn function(
        label: &str,
        kind: SeriesKind,
        x0: f64,
        x1: f64,
        n: usize,
        scale: Scale,
        f: impl Fn(f64) -> f64,
    ) -> Series {
        let n = n.max(2);
        let x: Vec<f64> = (0..n)
            .map(|i| {
                let t = i as f64 / (n - 1) as f64;
                match scale {
                    Scale::Linear => x0 + t * (x1 - x0),
                    Scale::Log => (x0.ln() + t * (x1.ln() - x0.ln())).exp(),
                }
            })
            .collect();
        let y = x.iter().map(|&v| f(v)).collect();
        Series::new(label, kind, x, y)
    }

    /// Sets the colour index.
    pub fn color(mut self, color: usize) -> Series {
        self.color = color;
        self
    }

    /// Sets the marker shape.
    pub fn marker(mut self, marker: Marker) -> Series {
        self.marker = marker;
        self
    }

    /// Sets the marker radius in pixels.
    pub fn marker_size(mut self, radius: f64) -> Series {
        self.marker_size = Some(radius);
        self
    }

    /// The series without its data (what the JSON metadata keeps).
    pub fn without_data(&self) -> Series {
        Series {
            x: Vec::new(),
            y: Vec::new(),
            yerr: None,
            ..self.clone()
        }
    }
}

impl Panel {
    /// An empty panel with the given axes and an automatic legend.
    pub fn new(x: Axis, y: Axis) -> Panel {
        Panel {
            title: String::new(),
            x,
            y,
            legend: Legend::Auto,
            series: Vec::new(),
        }
    }

    /// Adds a series.
    pub fn series(mut self, series: Series) -> Panel {
        self.series.push(series);
        self
    }

    /// Sets the legend position.
    pub fn legend(mut self, legend: Legend) -> Panel {
        self.legend = legend;
        self
    }

    /// Sets the panel title.
    pub fn title(mut self, title: &str) -> Panel {
        self.title = title.into();
        self
    }
}

impl FigureSpec {
    /// A figure of default size with one panel.
    pub fn new(name: &str, title: &str, panel: Panel) -> FigureSpec {
        FigureSpec {
            name: name.into(),
            title: title.into(),
            caption: String::new(),
            width: DEFAULT_WIDTH,
            height: DEFAULT_HEIGHT,
            panel,
            second: None,
        }
    }

    /// Sets the caption.
    pub fn caption(mut self, caption: &str) -> FigureSpec {
        self.caption = caption.into();
        self
    }

    /// Sets the size in pixels.
    pub fn size(mut self, width: u32, height: u32) -> FigureSpec {
        self.width = width;
        self.height = height;
        self
    }

    /// Adds an inset over the main plotting area (fractions of it, from its upper left).
    pub fn inset(mut self, panel: Panel, x: f64, y: f64, w: f64, h: f64) -> FigureSpec {
        self.second = Some(SecondPanel {
            placement: Placement::Inset { x, y, w, h },
            panel,
        });
        self
    }

    /// Adds an inset of size `w` x `h` (fractions of the main plotting area) in
    /// the corner where it hides the least data.
    pub fn inset_auto(mut self, panel: Panel, w: f64, h: f64) -> FigureSpec {
        self.second = Some(SecondPanel {
            placement: Placement::InsetAuto { w, h },
            panel,
        });
        self
    }

    /// Adds a second panel to the right of the main one.
    pub fn side_by_side(mut self, panel: Panel) -> FigureSpec {
        self.second = Some(SecondPanel {
            placement: Placement::SideBySide,
            panel,
        });
        self
    }

    /// The panels with their CSV names: `("main", ..)` and `("second", ..)`.
    pub fn panels(&self) -> Vec<(&'static str, &Panel)> {
        let mut v = vec![("main", &self.panel)];
        if let Some(s) = &self.second {
            v.push(("second", &s.panel));
        }
        v
    }

    pub(crate) fn panels_mut(&mut self) -> Vec<(&'static str, &mut Panel)> {
        let mut v = vec![("main", &mut self.panel)];
        if let Some(s) = &mut self.second {
            v.push(("second", &mut s.panel));
        }
        v
    }

    /// Characters of the figure's drawn text (title, axis labels, legend
    /// labels, tick-free) that the embedded font cannot draw; empty when all is
    /// well. The caption is not drawn, so it is not checked.
    pub fn missing_glyphs(&self) -> Vec<char> {
        let mut text = crate::rich::plain(&self.title);
        for (_, p) in self.panels() {
            for t in [&p.title, &p.x.label(), &p.y.label()] {
                text.push_str(&crate::rich::plain(t));
            }
            for s in &p.series {
                text.push_str(&crate::rich::plain(&s.label));
            }
        }
        let mut missing = crate::font::missing_glyphs(&text);
        missing.sort_unstable();
        missing.dedup();
        missing
    }

    /// The figure without its data: what `NAME.json` holds next to `NAME.csv`.
    pub fn without_data(&self) -> FigureSpec {
        let mut s = self.clone();
        for (_, p) in s.panels_mut() {
            for series in &mut p.series {
                *series = series.without_data();
            }
        }
        s
    }

    /// Checks the rules every renderer and writer relies on.
    pub fn validate(&self) -> Result<(), PlotError> {
        let bad = |message: String| {
            Err(PlotError::Invalid {
                figure: self.name.clone(),
                message,
            })
        };
        if self.name.is_empty()
            || !self
                .name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'))
            || self.name.starts_with('.')
        {
            return bad(format!(
                "name must be a non-empty file stem of letters, digits, '_', '-', '.', got {:?}",
                self.name
            ));
        }
        for (what, v) in [("width", self.width), ("height", self.height)] {
            if !(200..=8000).contains(&v) {
                return bad(format!("{what} must lie in [200, 8000] pixels, got {v}"));
            }
        }
        if let Some(SecondPanel {
            placement: Placement::Inset { x, y, w, h },
            ..
        }) = &self.second
        {
            let ok = [x, y, w, h].iter().all(|v| v.is_finite())
                && *x >= 0.0
                && *y >= 0.0
                && *w >= 0.1
                && *h >= 0.1
                && x + w <= 1.0 + 1e-9
                && y + h <= 1.0 + 1e-9;
            if !ok {
                return bad(format!(
                    "inset must lie inside the plotting area (fractions x, y >= 0, w, h >= 0.1, x + w <= 1, y + h <= 1), got x={x}, y={y}, w={w}, h={h}"
                ));
            }
        }
        if let Some(SecondPanel {
            placement: Placement::InsetAuto { w, h },
            ..
        }) = &self.second
        {
            if !(w.is_finite()
                && h.is_finite()
                && (0.1..=0.9).contains(w)
                && (0.1..=0.9).contains(h))
            {
                return bad(format!(
                    "inset size must lie in [0.1, 0.9] of the plotting area, got w={w}, h={h}"
                ));
            }
        }
        for (pname, panel) in self.panels() {
            for (aname, axis) in [("x", &panel.x), ("y", &panel.y)] {
                if let Some([lo, hi]) = axis.range {
                    if !(lo.is_finite() && hi.is_finite() && lo < hi) {
                        return bad(format!(
                            "{pname} panel: {aname} range must be finite with min < max, got [{lo}, {hi}]"
                        ));
                    }
                    if axis.scale == Scale::Log && lo <= 0.0 {
                        return bad(format!(
                            "{pname} panel: log {aname} range must be positive, got [{lo}, {hi}]"
                        ));
                    }
                }
            }
            let mut labels: Vec<&str> = Vec::new();
            for s in &panel.series {
                if labels.contains(&s.label.as_str()) {
                    return bad(format!(
                        "{pname} panel: series labels must be unique within a panel, {:?} appears twice",
                        s.label
                    ));
                }
                labels.push(&s.label);
                if s.x.len() != s.y.len() {
                    return bad(format!(
                        "{pname} panel, series {:?}: x and y must have equal lengths, got {} and {}",
                        s.label,
                        s.x.len(),
                        s.y.len()
                    ));
                }
                if let Some(e) = &s.yerr {
                    if e.len() != s.y.len() {
                        return bad(format!(
                            "{pname} panel, series {:?}: yerr must have the length of y, got {} and {}",
                            s.label,
                            e.len(),
                            s.y.len()
                        ));
                    }
                }
                if let Some(v) = &s.values {
                    if v.len() != s.x.len() {
                        return bad(format!(
                            "{pname} panel, series {:?}: values must have the length of x, got {} and {}",
                            s.label,
                            v.len(),
                            s.x.len()
                        ));
                    }
                    match s.value_range {
                        Some([lo, hi]) if lo.is_finite() && hi.is_finite() && lo < hi => {}
                        other => {
                            return bad(format!(
                                "{pname} panel, series {:?}: values need a finite value_range with min < max, got {other:?}",
                                s.label
                            ))
                        }
                    }
                }
                if let Some(r) = s.marker_size {
                    if !(r.is_finite() && r > 0.0 && r <= 50.0) {
                        return bad(format!(
                            "{pname} panel, series {:?}: marker_size must lie in (0, 50] pixels, got {r}",
                            s.label
                        ));
                    }
                }
            }
        }
        Ok(())
    }
}
