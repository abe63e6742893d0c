//! A tiny markup for labels: `T_g`, `T_{b}`, `k^{-1/2}`, `10^{3}`.
//!
//! `_x` / `_{...}` make a subscript, `^x` / `^{...}` a superscript, and a
//! backslash takes the next character literally (`\_`). The same markup is
//! drawn in figures and turned into `<sub>`/`<sup>` in the HTML report, so a
//! caption and a figure say `T_g` the same way.

/// Vertical placement of a run of text.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Script {
    Normal,
    Sub,
    Sup,
}

/// A run of text with one placement.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Span {
    pub text: String,
    pub script: Script,
}

/// Font size of a sub/superscript relative to the surrounding text.
pub(crate) const SCRIPT_SCALE: f64 = 0.72;

/// Splits `markup` into runs of normal, subscript and superscript text.
pub fn parse(markup: &str) -> Vec<Span> {
    let mut spans: Vec<Span> = Vec::new();
    let mut push = |c: char, script: Script| match spans.last_mut() {
        Some(last) if last.script == script => last.text.push(c),
        _ => spans.push(Span {
            text: c.to_string(),
            script,
        }),
    };
    let mut chars = markup.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '\\' => {
                if let Some(n) = chars.next() {
                    push(n, Script::Normal);
                }
            }
            '_' | '^' => {
                let script = if c == '_' { Script::Sub } else { Script::Sup };
                match chars.next() {
                    Some('{') => {
                        for n in chars.by_ref() {
                            if n == '}' {
                                break;
                            }
                            push(n, script);
                        }
                    }
                    Some('\\') => {
                        if let Some(n) = chars.next() {
                            push(n, script);
                        }
                    }
                    Some(n) => push(n, script),
                    None => push(c, Script::Normal),
                }
            }
            _ => push(c, Script::Normal),
        }
    }
    spans
}

/// The text with the markup removed (`T_g` -> `Tg`), e.g. for search or alt text.
pub fn plain(markup: &str) -> String {
    parse(markup).into_iter().map(|s| s.text).collect()
}

/// Width in pixels of the markup at font size `size`.
pub fn width(markup: &str, size: f64) -> f64 {
    spans_width(&parse(markup), size)
}

pub(crate) fn spans_width(spans: &[Span], size: f64) -> f64 {
    spans
        .iter()
        .map(|s| crate::font::text_width(&s.text, span_size(s.script, size)))
        .sum()
}

pub(crate) fn span_size(script: Script, size: f64) -> f64 {
    match script {
        Script::Normal => size,
        Script::Sub | Script::Sup => size * SCRIPT_SCALE,
    }
}

/// Baseline shift (downward, px) of a run at font size `size`.
pub(crate) fn span_shift(script: Script, size: f64) -> f64 {
    match script {
        Script::Normal => 0.0,
        Script::Sub => 0.17 * size,
        Script::Sup => -0.33 * size,
    }
}

/// Escapes text for HTML (element content and attribute values).
pub fn escape_html(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            _ => out.push(c),
        }
    }
    out
}

/// The markup as escaped HTML with `<sub>`/`<sup>`.
pub fn to_html(markup: &str) -> String {
    parse(markup)
        .iter()
        .map(|s| {
            let t = escape_html(&s.text);
            match s.script {
                Script::Normal => t,
                Script::Sub => format!("<sub>{t}</sub>"),
                Script::Sup => format!("<sup>{t}</sup>"),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_sub_and_superscripts() {
        let s = parse("T_g/T_{b} k^{-1/2} a\\_b x^");
        let texts: Vec<(&str, Script)> = s.iter().map(|s| (s.text.as_str(), s.script)).collect();
        assert_eq!(
            texts,
            vec![
                ("T", Script::Normal),
                ("g", Script::Sub),
                ("/T", Script::Normal),
                ("b", Script::Sub),
                (" k", Script::Normal),
                ("-1/2", Script::Sup),
                (" a_b x^", Script::Normal),
            ]
        );
        assert_eq!(plain("χ_T ⟨v^4⟩"), "χT ⟨v4⟩");
    }

    #[test]
    fn html_is_escaped() {
        assert_eq!(
            to_html("<b>&T_g</b>"),
            "&lt;b&gt;&amp;T<sub>g</sub>&lt;/b&gt;"
        );
    }

    #[test]
    fn widths_are_positive_and_additive() {
        let a = width("T", 20.0);
        let b = width("T_g", 20.0);
        assert!(a > 5.0 && b > a && b < 2.0 * a + 20.0, "{a} {b}");
    }
}
