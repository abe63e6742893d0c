//! Axis ranges, tick positions and tick labels.
//!
//! Everything is computed in "axis space": the value itself on a linear axis,
//! log10 of it on a log axis.

use crate::spec::{Axis, Scale};

/// A major tick: position in axis space and its label (markup, may be empty).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Tick {
    pub at: f64,
    pub label: String,
}

/// The resolved axis: range in axis space plus ticks.
#[derive(Clone, Debug)]
pub(crate) struct ResolvedAxis {
    pub scale: Scale,
    pub lo: f64,
    pub hi: f64,
    pub major: Vec<Tick>,
    pub minor: Vec<f64>,
}

impl ResolvedAxis {
    /// A data value in axis space, or `None` if it cannot be drawn.
    pub fn to_axis(&self, v: f64) -> Option<f64> {
        to_axis(self.scale, v)
    }
}

pub(crate) fn to_axis(scale: Scale, v: f64) -> Option<f64> {
    match scale {
        Scale::Linear if v.is_finite() => Some(v),
        Scale::Log if v.is_finite() && v > 0.0 => Some(v.log10()),
        _ => None,
    }
}

/// Resolves an axis from its explicit range or from the data values.
pub(crate) fn resolve(axis: &Axis, data: &[f64]) -> ResolvedAxis {
    let (lo, hi) = match axis.range {
        Some([a, b]) => (
            to_axis(axis.scale, a).unwrap_or(0.0),
            to_axis(axis.scale, b).unwrap_or(1.0),
        ),
        None => auto_range(axis.scale, data),
    };
    let (major, minor) = match axis.scale {
        Scale::Linear => linear_ticks(lo, hi),
        Scale::Log => log_ticks(lo, hi),
    };
    ResolvedAxis {
        scale: axis.scale,
        lo,
        hi,
        major,
        minor,
    }
}

/// Range in axis space covering the drawable values with a small margin.
fn auto_range(scale: Scale, data: &[f64]) -> (f64, f64) {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    let mut data_min = f64::INFINITY;
    for &v in data {
        if let Some(u) = to_axis(scale, v) {
            lo = lo.min(u);
            hi = hi.max(u);
            data_min = data_min.min(v);
        }
    }
    if !lo.is_finite() {
        return match scale {
            Scale::Linear => (0.0, 1.0),
            Scale::Log => (0.0, 1.0),
        };
    }
    if hi - lo < 1e-12 * (1.0 + lo.abs().max(hi.abs())) {
        let d = match scale {
            Scale::Linear => (0.1 * lo.abs()).max(1e-9),
            Scale::Log => 0.5,
        };
        return (lo - d, hi + d);
    }
    let pad = 0.04 * (hi - lo);
    let mut a = lo - pad;
    let b = hi + pad;
    if scale == Scale::Linear && data_min >= 0.0 && a < 0.0 {
        a = 0.0;
    }
    (a, b)
}

/// Formats a number for a tick label (markup): U+2212 minus, and
/// `m×10^{e}` when a plain decimal would be too long.
pub(crate) fn format_number(v: f64, decimals: usize) -> String {
    if v == 0.0 {
        return format!("{:.*}", decimals, 0.0);
    }
    let s = format!("{:.*}", decimals, v.abs());
    let sign = if v < 0.0 { "\u{2212}" } else { "" };
    format!("{sign}{s}")
}

/// Decimal places needed to print multiples of `step` exactly.
fn decimals_for(step: f64) -> usize {
    for d in 0..12 {
        let scaled = step * 10f64.powi(d);
        if (scaled - scaled.round()).abs() < 1e-6 * scaled.abs().max(1.0) {
            return d as usize;
        }
    }
    12
}

/// Formats `10^{e}` as markup with a true minus sign.
fn decade_label(e: i32) -> String {
    if e < 0 {
        format!("10^{{\u{2212}{}}}", -e)
    } else {
        format!("10^{{{e}}}")
    }
}

/// A plain label for `m × 10^e` (m = 1..9) on a narrow log axis.
fn mantissa_label(m: u32, e: i32) -> String {
    if (-4..=4).contains(&e) {
        let v = f64::from(m) * 10f64.powi(e);
        format_number(v, if e < 0 { (-e) as usize } else { 0 })
    } else {
        format!("{m}×{}", decade_label(e))
    }
}

fn linear_ticks(lo: f64, hi: f64) -> (Vec<Tick>, Vec<f64>) {
    let span = hi - lo;
    if !(span.is_finite() && span > 0.0) {
        return (Vec::new(), Vec::new());
    }
    let raw = span / 6.0;
    let mag = 10f64.powf(raw.log10().floor());
    let (step_m, minor_div) = [(1.0, 5.0), (2.0, 4.0), (2.5, 5.0), (5.0, 5.0), (10.0, 5.0)]
        .into_iter()
        .find(|(m, _)| m * mag >= raw * (1.0 - 1e-9))
        .unwrap_or((10.0, 5.0));
    let step = step_m * mag;
    let max_abs = lo.abs().max(hi.abs());
    let sci = !(1e-3..1e5).contains(&max_abs);
    let exp = if sci {
        max_abs.log10().floor() as i32
    } else {
        0
    };
    let unit = 10f64.powi(exp);
    let decimals = decimals_for(step / unit);
    let eps = 1e-9 * step;
    let first = (lo / step - 1e-9).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    let mut major = Vec::new();
    for i in first..=last {
        let mut v = i as f64 * step;
        if v.abs() < eps {
            v = 0.0;
        }
        let label = if sci && v != 0.0 {
            format!(
                "{}×{}",
                format_number(v / unit, decimals),
                decade_label(exp)
            )
        } else {
            format_number(v / if sci { unit } else { 1.0 }, decimals)
        };
        major.push(Tick { at: v, label });
    }
    let mstep = step / minor_div;
    let mfirst = (lo / mstep - 1e-9).ceil() as i64;
    let mlast = (hi / mstep + 1e-9).floor() as i64;
    let minor = (mfirst..=mlast)
        .map(|i| i as f64 * mstep)
        .filter(|v| major.iter().all(|t| (t.at - v).abs() > 1e-6 * mstep))
        .collect();
    (major, minor)
}

fn log_ticks(lo: f64, hi: f64) -> (Vec<Tick>, Vec<f64>) {
    if !(hi - lo).is_finite() || hi <= lo {
        return (Vec::new(), Vec::new());
    }
    let inside = |u: f64| u >= lo - 1e-9 && u <= hi + 1e-9;
    let d0 = (lo - 1e-9).ceil() as i32;
    let d1 = (hi + 1e-9).floor() as i32;
    let n_decades = (d1 - d0 + 1).max(0);
    let mut major = Vec::new();
    let mut minor = Vec::new();
    if hi - lo >= 2.2 && n_decades >= 2 {
        let stride = ((n_decades + 6) / 7).max(1);
        for e in d0..=d1 {
            let label = if e.rem_euclid(stride) == 0 {
                decade_label(e)
            } else {
                String::new()
            };
            major.push(Tick {
                at: f64::from(e),
                label,
            });
        }
        if hi - lo <= 7.0 {
            for e in (lo.floor() as i32)..=(hi.ceil() as i32) {
                for m in 2..=9 {
                    let u = f64::from(e) + f64::from(m).log10();
                    if inside(u) {
                        minor.push(u);
                    }
                }
            }
        }
    } else {
        // Narrow range: label 1, 2, 5 (or every mantissa when that is too few).
        let candidates: Vec<(u32, i32, f64)> = ((lo.floor() as i32)..=(hi.ceil() as i32))
            .flat_map(|e| (1..=9).map(move |m| (m, e, f64::from(e) + f64::from(m).log10())))
            .filter(|&(_, _, u)| inside(u))
            .collect();
        let labelled: Vec<u32> = if candidates
            .iter()
            .filter(|(m, _, _)| matches!(m, 1 | 2 | 5))
            .count()
            >= 3
        {
            vec![1, 2, 5]
        } else {
            (1..=9).collect()
        };
        let stride = if labelled.len() == 9 {
            (candidates.len() as f64 / 7.0).ceil().max(1.0) as usize
        } else {
            1
        };
        let mut k = 0;
        for (m, e, u) in candidates {
            if labelled.contains(&m) {
                let label = if k % stride == 0 {
                    mantissa_label(m, e)
                } else {
                    String::new()
                };
                k += 1;
                major.push(Tick { at: u, label });
            } else {
                minor.push(u);
            }
        }
    }
    (major, minor)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn labels(t: &[Tick]) -> Vec<&str> {
        t.iter().map(|t| t.label.as_str()).collect()
    }

    #[test]
    fn linear_ticks_are_round_numbers() {
        let (major, minor) = linear_ticks(0.0, 0.83);
        assert_eq!(labels(&major), ["0.0", "0.2", "0.4", "0.6", "0.8"]);
        assert!(minor.len() > 10);
        let (major, _) = linear_ticks(-3.1, 3.1);
        assert_eq!(labels(&major), ["\u{2212}2", "0", "2"]);
        assert!(major.iter().any(|t| t.label == "0"));
    }

    #[test]
    fn log_ticks_label_decades() {
        let (major, minor) = log_ticks(-5.2, 0.3);
        assert_eq!(
            labels(&major),
            [
                "10^{−5}",
                "10^{−4}",
                "10^{−3}",
                "10^{−2}",
                "10^{−1}",
                "10^{0}"
            ]
        );
        assert!(minor.len() >= 40);
        // many decades: some labels are skipped, every decade still ticked
        let (major, minor) = log_ticks(-12.0, 3.0);
        assert_eq!(major.len(), 16);
        assert!(major.iter().filter(|t| !t.label.is_empty()).count() <= 8);
        assert!(minor.is_empty());
    }

    #[test]
    fn narrow_log_axis_gets_mantissa_labels() {
        let (major, _) = log_ticks(0.2f64.log10(), 3f64.log10());
        assert_eq!(labels(&major), ["0.2", "0.5", "1", "2"]);
    }

    #[test]
    fn auto_range_ignores_undrawable_values() {
        let (lo, hi) = auto_range(Scale::Log, &[0.0, -1.0, f64::NAN, 1e-3, 10.0]);
        assert!(lo < -3.0 && lo > -3.5 && hi > 1.0 && hi < 1.5, "{lo} {hi}");
        let (lo, _) = auto_range(Scale::Linear, &[0.01, 1.0]);
        assert_eq!(lo, 0.0);
        assert_eq!(auto_range(Scale::Log, &[0.0, -2.0]), (0.0, 1.0));
    }
}
