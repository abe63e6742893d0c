//! Numbers for people: counts, 3 significant digits, bytes, durations
//! (in the warnings, refusals and estimates printed before a run).

/// A count for people: exact below 10^6, else 3 significant digits
/// (1.4e12, 1.05e10, 1e10).
pub fn sci(x: f64) -> String {
    if x.is_finite() && x.abs() < 1e6 {
        return format!("{x}");
    }
    let s = format!("{x:.2e}");
    match s.split_once('e') {
        Some((m, e)) if m.contains('.') => {
            format!("{}e{e}", m.trim_end_matches('0').trim_end_matches('.'))
        }
        _ => s,
    }
}

/// A number to 3 significant digits (2, 1.64, 0.00392, 3.9e-9).
pub fn sig3(x: f64) -> String {
    if x != 0.0 && x.is_finite() && !(1e-3..1e6).contains(&x.abs()) {
        return format!("{x:.2e}");
    }
    let d = (2 - x.abs().log10().floor() as i32).clamp(0, 6) as usize;
    let t = format!("{x:.d$}");
    if t.contains('.') {
        t.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        t
    }
}

/// Bytes for people: 512 B, 3.2 MB, 1.5 GB, 2.0e3 TB (powers of 1000).
pub fn bytes_text(b: f64) -> String {
    if !b.is_finite() {
        return format!("{b} B");
    }
    let units = ["B", "kB", "MB", "GB", "TB"];
    let mut x = b;
    let mut u = 0;
    while x >= 1000.0 && u + 1 < units.len() {
        x /= 1000.0;
        u += 1;
    }
    if u == 0 {
        format!("{x:.0} B")
    } else if x < 100.0 {
        format!("{x:.1} {}", units[u])
    } else if x < 1e4 {
        format!("{x:.0} {}", units[u])
    } else {
        format!("{x:.1e} {}", units[u])
    }
}

/// Seconds for people: 40 s, 12 min, 3.5 h, 2.1 days.
pub fn seconds_text(s: f64) -> String {
    if !s.is_finite() {
        format!("{s} s")
    } else if s < 120.0 {
        format!("{s:.0} s")
    } else if s < 7200.0 {
        format!("{:.0} min", s / 60.0)
    } else if s < 172_800.0 {
        format!("{:.1} h", s / 3600.0)
    } else {
        format!("{:.1} days", s / 86_400.0)
    }
}
