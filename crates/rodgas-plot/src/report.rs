//! Simulation-vs-theory checks (`checks.json`) and the self-contained HTML
//! report (`index.html`).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::data::{write_atomic, RenderedFigure};
use crate::rich::{escape_html, to_html};
use crate::PlotError;

/// Whether the theory of a check is exact (elastic equilibrium results) or the
/// paper's approximate theory, which agrees only "fairly well".
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CheckKind {
    Exact,
    Approximate,
}

/// One comparison of a measured value with its theory.
///
/// Non-finite numbers are written to JSON as `null` and read back as NaN.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Check {
    /// What is compared, e.g. "temperature r=1 rho sigma=0.4".
    pub name: String,
    /// Name of the figure it belongs to (its `FigureSpec::name`).
    pub figure: String,
    pub kind: CheckKind,
    /// Measured value.
    #[serde(with = "rodgas::results::nan_as_null")]
    pub value: f64,
    /// Its standard error.
    #[serde(with = "rodgas::results::nan_as_null")]
    pub stderr: f64,
    /// The theory's value.
    #[serde(with = "rodgas::results::nan_as_null")]
    pub theory: f64,
    /// (value - theory) / stderr.
    #[serde(with = "rodgas::results::nan_as_null")]
    pub z: f64,
    pub pass: bool,
    #[serde(default)]
    pub note: String,
}

impl Check {
    /// A check with z = (value - theory)/stderr, passing when |z| <= `max_abs_z`
    /// (a NaN z fails).
    pub fn new(
        name: &str,
        figure: &str,
        kind: CheckKind,
        value: f64,
        stderr: f64,
        theory: f64,
        max_abs_z: f64,
    ) -> Check {
        let z = (value - theory) / stderr;
        Check {
            name: name.into(),
            figure: figure.into(),
            kind,
            value,
            stderr,
            theory,
            z,
            pass: z.abs() <= max_abs_z,
            note: String::new(),
        }
    }

    /// Sets the note (e.g. the pass rule, or why an approximate theory misses).
    pub fn note(mut self, note: &str) -> Check {
        self.note = note.into();
        self
    }

    /// Overrides the pass verdict (e.g. for a rule on the relative error).
    pub fn pass(mut self, pass: bool) -> Check {
        self.pass = pass;
        self
    }
}

/// The checks as a pretty JSON array.
pub fn checks_json(checks: &[Check]) -> String {
    serde_json::to_string_pretty(checks).expect("checks serialise")
}

/// Writes `checks.json`-style output to `path`.
pub fn write_checks_json(path: &Path, checks: &[Check]) -> Result<(), PlotError> {
    write_atomic(path, checks_json(checks).as_bytes())
}

/// Reads checks written by [`write_checks_json`].
pub fn read_checks_json(path: &Path) -> Result<Vec<Check>, PlotError> {
    let text = std::fs::read_to_string(path).map_err(|source| PlotError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    serde_json::from_str(&text).map_err(|source| PlotError::Json {
        path: path.to_path_buf(),
        source,
    })
}

/// What the report says about the run as a whole.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ReportMeta {
    /// Page title, e.g. "rodgas reproduce: Cecconi et al., fluid-like 1D granular gas".
    pub title: String,
    /// A paragraph under the title (markup).
    #[serde(default)]
    pub description: String,
    /// Program and version, e.g. "rodgas 0.1.0".
    #[serde(default)]
    pub generator: String,
    /// When the results were produced (any text; the caller formats it).
    #[serde(default)]
    pub created: String,
    /// Wall time of the run in seconds.
    #[serde(default)]
    pub wall_time_seconds: Option<f64>,
    /// Key-value facts: preset, seed, common parameters, ...
    #[serde(default)]
    pub parameters: Vec<(String, String)>,
}

/// A number for the table with `digits` significant digits, "—" when not finite.
fn fmt_sig(v: f64, digits: i32) -> String {
    if !v.is_finite() {
        return "—".into();
    }
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    let s = if (1e-3..1e5).contains(&a) {
        let decimals = (digits - 1 - a.log10().floor() as i32).max(0) as usize;
        format!("{:.*}", decimals, v)
    } else {
        format!("{:.*e}", (digits - 1) as usize, v)
    };
    s.replace('-', "\u{2212}")
}

const CSS: &str = r#"
body { font-family: "DejaVu Sans", Helvetica, Arial, sans-serif; color: #1a1a1a; background: #fff;
       max-width: 1100px; margin: 0 auto; padding: 1.5em; line-height: 1.45; }
h1 { font-size: 1.6em; margin-bottom: 0.2em; }
h2 { font-size: 1.25em; margin-top: 2.2em; border-bottom: 1px solid #ddd; padding-bottom: 0.2em; }
.meta { color: #555; font-size: 0.92em; }
.meta td { padding: 0 1.2em 0 0; }
nav ol { columns: 2; font-size: 0.95em; }
figure { margin: 0; }
figure img { width: 100%; max-width: 1000px; height: auto; border: 1px solid #eee; }
figcaption { margin-top: 0.5em; }
.files { font-size: 0.9em; color: #555; }
.files a { margin-right: 0.8em; }
table.checks { border-collapse: collapse; font-size: 0.9em; width: 100%; margin-top: 0.6em; }
table.checks th, table.checks td { border-bottom: 1px solid #e4e4e4; padding: 0.25em 0.5em; text-align: left; vertical-align: top; }
table.checks td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
table.checks th { background: #f5f5f5; }
.pass { color: #006d43; font-weight: bold; }
.fail { color: #b00020; font-weight: bold; }
.kind-exact { color: #0072B2; }
.kind-approximate { color: #a05a00; }
.summary { font-size: 1.05em; padding: 0.6em 0.9em; background: #f7f7f7; border-left: 4px solid #0072B2; }
"#;

fn checks_table(out: &mut String, checks: &[&Check], with_figure: bool) {
    out.push_str("<table class=\"checks\">\n<thead><tr><th>check</th>");
    if with_figure {
        out.push_str("<th>figure</th>");
    }
    out.push_str(
        "<th>kind</th><th>measured</th><th>± stderr</th><th>theory</th><th>z</th><th>result</th><th>note</th></tr></thead>\n<tbody>\n",
    );
    for c in checks {
        let kind = match c.kind {
            crate::CheckKind::Exact => "exact",
            crate::CheckKind::Approximate => "approximate",
        };
        let _ = write!(out, "<tr><td>{}</td>", to_html(&c.name));
        if with_figure {
            let _ = write!(
                out,
                "<td><a href=\"#fig-{0}\">{0}</a></td>",
                escape_html(&c.figure)
            );
        }
        let _ = writeln!(
            out,
            "<td class=\"kind-{kind}\">{kind}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"{}\">{}</td><td>{}</td></tr>",
            fmt_sig(c.value, 4),
            fmt_sig(c.stderr, 2),
            fmt_sig(c.theory, 4),
            if c.z.is_finite() { format!("{:.2}", c.z).replace('-', "\u{2212}") } else { "—".into() },
            if c.pass { "pass" } else { "fail" },
            if c.pass { "pass" } else { "FAIL" },
            to_html(&c.note),
        );
    }
    out.push_str("</tbody>\n</table>\n");
}

fn paragraphs(text: &str) -> String {
    text.split("\n\n")
        .map(str::trim)
        .filter(|p| !p.is_empty())
        .map(|p| format!("<p>{}</p>\n", to_html(p)))
        .collect()
}

fn tally(checks: &[Check], kind: Option<crate::CheckKind>) -> (usize, usize) {
    let sel: Vec<&Check> = checks
        .iter()
        .filter(|c| kind.is_none_or(|k| c.kind == k))
        .collect();
    (sel.iter().filter(|c| c.pass).count(), sel.len())
}

/// The report page: every figure (PNG linking to its SVG, CSV and JSON) with
/// its caption and its checks, then the table of all checks. Self-contained:
/// inline CSS, no scripts, images referenced by their relative file names.
pub fn index_html(figures: &[RenderedFigure], checks: &[Check], meta: &ReportMeta) -> String {
    let mut out = String::new();
    let title = if meta.title.is_empty() {
        "rodgas report"
    } else {
        &meta.title
    };
    let _ = writeln!(
        out,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>{}</title>\n<style>{CSS}</style>\n</head>\n<body>\n<header>\n<h1>{}</h1>",
        escape_html(&crate::rich::plain(title)),
        to_html(title)
    );
    out.push_str(&paragraphs(&meta.description));
    out.push_str("<table class=\"meta\">\n");
    let mut facts: Vec<(String, String)> = Vec::new();
    if !meta.generator.is_empty() {
        facts.push(("generated by".into(), meta.generator.clone()));
    }
    if !meta.created.is_empty() {
        facts.push(("created".into(), meta.created.clone()));
    }
    if let Some(t) = meta.wall_time_seconds {
        facts.push(("wall time".into(), format!("{t:.1} s")));
    }
    facts.extend(meta.parameters.iter().cloned());
    for (k, v) in &facts {
        let _ = writeln!(
            out,
            "<tr><td>{}</td><td>{}</td></tr>",
            to_html(k),
            to_html(v)
        );
    }
    out.push_str("</table>\n</header>\n");

    let (p, n) = tally(checks, None);
    let (pe, ne) = tally(checks, Some(crate::CheckKind::Exact));
    let (pa, na) = tally(checks, Some(crate::CheckKind::Approximate));
    let _ = writeln!(
        out,
        "<p class=\"summary\" id=\"summary\">Checks: <b>{p} of {n} pass</b> — exact (elastic) theory {pe}/{ne}, approximate theory {pa}/{na}. <a href=\"#checks\">Table</a>, <a href=\"checks.json\">checks.json</a>.</p>"
    );

    out.push_str("<nav><h2>Figures</h2><ol>\n");
    for f in figures {
        let _ = writeln!(
            out,
            "<li><a href=\"#fig-{}\">{}</a></li>",
            escape_html(&f.spec.name),
            to_html(if f.spec.title.is_empty() {
                &f.spec.name
            } else {
                &f.spec.title
            })
        );
    }
    out.push_str("</ol></nav>\n");

    for f in figures {
        let s = &f.spec;
        let name = escape_html(&s.name);
        let heading = if s.title.is_empty() {
            &s.name
        } else {
            &s.title
        };
        let _ = writeln!(
            out,
            "<section class=\"figure\" id=\"fig-{name}\">\n<h2>{}</h2>\n<figure>\n<a href=\"{svg}\"><img src=\"{png}\" width=\"{w}\" height=\"{h}\" alt=\"{alt}\"></a>\n<figcaption>\n<div class=\"files\"><a href=\"{png}\">PNG</a><a href=\"{svg}\">SVG</a><a href=\"{csv}\">data (CSV)</a><a href=\"{json}\">figure (JSON)</a></div>\n{}</figcaption>\n</figure>",
            to_html(heading),
            paragraphs(&s.caption),
            svg = escape_html(&f.files.svg),
            png = escape_html(&f.files.png),
            csv = escape_html(&f.files.csv),
            json = escape_html(&f.files.json),
            w = s.width,
            h = s.height,
            alt = escape_html(&crate::rich::plain(heading)),
        );
        let own: Vec<&Check> = checks.iter().filter(|c| c.figure == s.name).collect();
        if !own.is_empty() {
            checks_table(&mut out, &own, false);
        }
        out.push_str("</section>\n");
    }

    out.push_str("<section id=\"checks\">\n<h2>All checks</h2>\n");
    out.push_str("<p>z = (measured − theory)/stderr. <span class=\"kind-exact\">exact</span>: closed forms that hold exactly for elastic rods with the bath (equilibrium hard rods); <span class=\"kind-approximate\">approximate</span>: the paper's mean-field theory for inelastic rods, expected to agree only approximately.</p>\n");
    let all: Vec<&Check> = checks.iter().collect();
    checks_table(&mut out, &all, true);
    out.push_str("</section>\n</body>\n</html>\n");
    out
}

/// Writes `out_dir/index.html` and returns its path.
pub fn write_index_html(
    out_dir: &Path,
    figures: &[RenderedFigure],
    checks: &[Check],
    meta: &ReportMeta,
) -> Result<PathBuf, PlotError> {
    let path = out_dir.join("index.html");
    write_atomic(&path, index_html(figures, checks, meta).as_bytes())?;
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn z_and_pass() {
        let c = Check::new("T", "f", CheckKind::Exact, 1.02, 0.01, 1.0, 3.0);
        assert!((c.z - 2.0).abs() < 1e-9 && c.pass);
        let c = Check::new("T", "f", CheckKind::Exact, 1.05, 0.01, 1.0, 3.0);
        assert!(!c.pass);
        let c = Check::new("T", "f", CheckKind::Exact, 1.0, 0.0, 1.0, 3.0);
        assert!(c.z.is_nan() && !c.pass);
    }

    #[test]
    fn non_finite_numbers_survive_json() {
        let c = Check::new("T", "f", CheckKind::Approximate, 1.0, 0.0, 2.0, 3.0);
        let text = checks_json(std::slice::from_ref(&c));
        assert!(text.contains("\"z\": null"), "{text}");
        assert!(text.contains("\"kind\": \"approximate\""));
        let back: Vec<Check> = serde_json::from_str(&text).unwrap();
        assert!(back[0].z.is_nan() && back[0].value == 1.0 && !back[0].pass);
    }

    #[test]
    fn numbers_are_formatted_for_people() {
        assert_eq!(fmt_sig(1.23456, 4), "1.235");
        assert_eq!(fmt_sig(-0.012345, 4), "\u{2212}0.01235");
        assert_eq!(fmt_sig(1.5e-6, 4), "1.500e\u{2212}6");
        assert_eq!(fmt_sig(0.003, 2), "0.0030");
        assert_eq!(fmt_sig(f64::NAN, 4), "—");
    }
}
