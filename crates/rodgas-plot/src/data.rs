//! The data behind a figure: a long-format CSV plus the figure's metadata as
//! JSON, from which the figure renders again to the same bytes.
//!
//! CSV columns: `panel` (`main` or `second`), `series` (the series label),
//! `x`, `y`, `yerr` (empty when the series has no error bars). Numbers are
//! written in Rust's shortest round-trip form (`0.1`, `1e-7`, `NaN`, `inf`),
//! so reading them back gives the same `f64` bits.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::spec::FigureSpec;
use crate::PlotError;

/// The file names (relative to the output folder) of one written figure.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct FigureFiles {
    pub png: String,
    pub svg: String,
    pub csv: String,
    pub json: String,
}

impl FigureFiles {
    /// The names `NAME.png`, `NAME.svg`, `NAME.csv`, `NAME.json`.
    pub fn for_name(name: &str) -> FigureFiles {
        FigureFiles {
            png: format!("{name}.png"),
            svg: format!("{name}.svg"),
            csv: format!("{name}.csv"),
            json: format!("{name}.json"),
        }
    }
}

/// A figure and the files it was written to: what the report shows.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RenderedFigure {
    pub spec: FigureSpec,
    pub files: FigureFiles,
}

fn num(v: f64) -> String {
    format!("{v:?}")
}

/// The figure's data as long-format CSV text.
pub fn figure_csv(spec: &FigureSpec) -> Result<String, PlotError> {
    spec.validate()?;
    let mut w = csv::WriterBuilder::new().from_writer(Vec::new());
    let csv_err = |e: csv::Error| PlotError::Csv {
        path: PathBuf::from(format!("{}.csv", spec.name)),
        message: e.to_string(),
    };
    w.write_record(["panel", "series", "x", "y", "yerr"])
        .map_err(csv_err)?;
    for (pname, panel) in spec.panels() {
        for s in &panel.series {
            for i in 0..s.x.len() {
                let e = s.yerr.as_ref().map_or(String::new(), |e| num(e[i]));
                w.write_record([pname, &s.label, &num(s.x[i]), &num(s.y[i]), &e])
                    .map_err(csv_err)?;
            }
        }
    }
    let bytes = w.into_inner().map_err(|e| PlotError::Csv {
        path: PathBuf::from(format!("{}.csv", spec.name)),
        message: e.to_string(),
    })?;
    Ok(String::from_utf8(bytes).expect("CSV of UTF-8 strings is UTF-8"))
}

/// Fills the series of `meta` (a figure whose data may be absent, as read from
/// its JSON) with the data of `csv_text`. `origin` names the CSV in errors.
pub fn figure_from_csv(
    meta: &FigureSpec,
    csv_text: &str,
    origin: &Path,
) -> Result<FigureSpec, PlotError> {
    let bad = |line: u64, message: String| PlotError::Csv {
        path: origin.to_path_buf(),
        message: format!("line {line}: {message}"),
    };
    let mut spec = meta.without_data();
    let mut has_err: Vec<Vec<bool>> = spec
        .panels()
        .iter()
        .map(|(_, p)| vec![false; p.series.len()])
        .collect();
    let mut r = csv::ReaderBuilder::new().from_reader(csv_text.as_bytes());
    let header = r.headers().map_err(|e| bad(1, e.to_string()))?.clone();
    if header.iter().collect::<Vec<_>>() != ["panel", "series", "x", "y", "yerr"] {
        return Err(bad(
            1,
            format!(
                "header must be panel,series,x,y,yerr, got {:?}",
                header.iter().collect::<Vec<_>>()
            ),
        ));
    }
    for (row, rec) in r.records().enumerate() {
        let line = row as u64 + 2;
        let rec = rec.map_err(|e| bad(line, e.to_string()))?;
        if rec.len() != 5 {
            return Err(bad(line, format!("expected 5 fields, got {}", rec.len())));
        }
        let parse = |i: usize, what: &str| -> Result<f64, PlotError> {
            rec[i]
                .trim()
                .parse::<f64>()
                .map_err(|_| bad(line, format!("{what} must be a number, got {:?}", &rec[i])))
        };
        let (x, y) = (parse(2, "x")?, parse(3, "y")?);
        let yerr = if rec[4].trim().is_empty() {
            None
        } else {
            Some(parse(4, "yerr")?)
        };
        let mut panels = spec.panels_mut();
        let Some(pi) = panels.iter().position(|(n, _)| *n == &rec[0]) else {
            return Err(bad(
                line,
                format!(
                    "panel must be one of the figure's panels, got {:?}",
                    &rec[0]
                ),
            ));
        };
        let panel = &mut panels[pi].1;
        let Some(si) = panel.series.iter().position(|s| s.label == rec[1]) else {
            return Err(bad(
                line,
                format!(
                    "series {:?} is not in the figure's {} panel",
                    &rec[1], &rec[0]
                ),
            ));
        };
        let s = &mut panel.series[si];
        s.x.push(x);
        s.y.push(y);
        match yerr {
            Some(e) => {
                let errs = s.yerr.get_or_insert_with(Vec::new);
                errs.resize(s.y.len() - 1, f64::NAN);
                errs.push(e);
                has_err[pi][si] = true;
            }
            None => {
                if let Some(errs) = &mut s.yerr {
                    errs.push(f64::NAN);
                }
            }
        }
    }
    for (pi, (_, panel)) in spec.panels_mut().into_iter().enumerate() {
        for (si, s) in panel.series.iter_mut().enumerate() {
            if !has_err[pi][si] {
                s.yerr = None;
            }
        }
    }
    spec.validate()?;
    Ok(spec)
}

/// The figure's metadata (everything but the data) as pretty JSON.
pub fn metadata_json(spec: &FigureSpec) -> Result<String, PlotError> {
    serde_json::to_string_pretty(&spec.without_data()).map_err(|source| PlotError::Json {
        path: PathBuf::from(format!("{}.json", spec.name)),
        source,
    })
}

/// Writes `bytes` to `path` atomically ([`rodgas::results::write_atomic`]:
/// a temporary file in the same folder, fsync, rename), so a reader never
/// sees a partial file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), PlotError> {
    rodgas::results::write_atomic(path, bytes).map_err(|source| PlotError::Write {
        path: path.to_path_buf(),
        source,
    })
}

fn read_text(path: &Path) -> Result<String, PlotError> {
    std::fs::read_to_string(path).map_err(|source| PlotError::Read {
        path: path.to_path_buf(),
        source,
    })
}

/// Writes the figure's data CSV to `path`.
pub fn write_csv(spec: &FigureSpec, path: &Path) -> Result<(), PlotError> {
    write_atomic(path, figure_csv(spec)?.as_bytes())
}

/// Reads a figure back from its metadata JSON and its data CSV.
pub fn read_csv(json_path: &Path, csv_path: &Path) -> Result<FigureSpec, PlotError> {
    let meta: FigureSpec =
        serde_json::from_str(&read_text(json_path)?).map_err(|source| PlotError::Json {
            path: json_path.to_path_buf(),
            source,
        })?;
    figure_from_csv(&meta, &read_text(csv_path)?, csv_path)
}

/// Writes the metadata JSON (the figure without its data) to `path`.
pub fn write_spec_json(spec: &FigureSpec, path: &Path) -> Result<(), PlotError> {
    write_atomic(path, metadata_json(spec)?.as_bytes())
}

/// Renders to PNG and writes it to `path`.
pub fn write_png(spec: &FigureSpec, path: &Path) -> Result<(), PlotError> {
    write_atomic(path, &crate::render_png(spec)?)
}

/// Renders to SVG and writes it to `path`.
pub fn write_svg(spec: &FigureSpec, path: &Path) -> Result<(), PlotError> {
    write_atomic(path, crate::render_svg(spec)?.as_bytes())
}

/// Writes `NAME.png`, `NAME.svg`, `NAME.csv` and `NAME.json` into `dir`
/// (which must exist). Everything is rendered before the first file is written.
pub fn write_figure(spec: &FigureSpec, dir: &Path) -> Result<RenderedFigure, PlotError> {
    let png = crate::render_png(spec)?;
    let svg = crate::render_svg(spec)?;
    let csv = figure_csv(spec)?;
    let json = metadata_json(spec)?;
    let files = FigureFiles::for_name(&spec.name);
    write_atomic(&dir.join(&files.csv), csv.as_bytes())?;
    write_atomic(&dir.join(&files.json), json.as_bytes())?;
    write_atomic(&dir.join(&files.svg), svg.as_bytes())?;
    write_atomic(&dir.join(&files.png), &png)?;
    Ok(RenderedFigure {
        spec: spec.clone(),
        files,
    })
}

/// Reads figure `name` back from `dir/NAME.json` and `dir/NAME.csv`.
pub fn read_figure(dir: &Path, name: &str) -> Result<FigureSpec, PlotError> {
    let files = FigureFiles::for_name(name);
    read_csv(&dir.join(files.json), &dir.join(files.csv))
}
