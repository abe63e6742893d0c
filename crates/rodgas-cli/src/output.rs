//! What a run writes: `summary.json`, each table as `NAME.csv` and `NAME.npy`,
//! and the readable table on stdout. Writers return bytes (so tests check
//! them directly); files are committed atomically (written into a hidden
//! temporary sibling, then renamed), so an error or an interruption never
//! leaves a partial or corrupt file.

use anyhow::{anyhow, bail, Context, Result};
use rodgas::engine::Counters;
use rodgas::observe::{ObserverConfig, Table};
use rodgas::run::RunInfo;
use rodgas::{Controls, Params};
use serde::de::{MapAccess, Visitor};
use serde::ser::SerializeMap;
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// A map that keeps its insertion order in JSON (observables in the order
/// the observers report them).
#[derive(Debug, Clone, PartialEq)]
pub struct Named<V>(pub Vec<(String, V)>);

impl<V> Default for Named<V> {
    fn default() -> Self {
        Self(Vec::new())
    }
}

impl<V> Named<V> {
    pub fn get(&self, name: &str) -> Option<&V> {
        self.0.iter().find(|(k, _)| k == name).map(|(_, v)| v)
    }
    /// Insert unless the name is already present (the first report wins).
    pub fn push(&mut self, name: &str, v: V) {
        if self.get(name).is_none() {
            self.0.push((name.to_string(), v));
        }
    }
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.0.iter().map(|(k, _)| k.as_str())
    }
    pub fn iter(&self) -> impl Iterator<Item = (&str, &V)> {
        self.0.iter().map(|(k, v)| (k.as_str(), v))
    }
}

impl<V: Serialize> Serialize for Named<V> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            m.serialize_entry(k, v)?;
        }
        m.end()
    }
}

impl<'de, V: Deserialize<'de>> Deserialize<'de> for Named<V> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V_<V>(std::marker::PhantomData<V>);
        impl<'de, V: Deserialize<'de>> Visitor<'de> for V_<V> {
            type Value = Named<V>;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a map")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut a: A) -> Result<Named<V>, A::Error> {
                let mut v = Vec::new();
                while let Some((k, x)) = a.next_entry::<String, V>()? {
                    v.push((k, x));
                }
                Ok(Named(v))
            }
        }
        d.deserialize_map(V_(std::marker::PhantomData))
    }
}

/// JSON has no NaN: a non-finite number is written as `null` and read back as NaN.
pub mod nan_as_null {
    use serde::{Deserialize, Deserializer, Serializer};
    pub fn serialize<S: Serializer>(x: &f64, s: S) -> Result<S::Ok, S::Error> {
        if x.is_finite() {
            s.serialize_f64(*x)
        } else {
            s.serialize_none()
        }
    }
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
    }
}

/// A scalar observable in summary.json: block-averaged mean, its standard
/// error, its unit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ObservableEntry {
    #[serde(with = "nan_as_null")]
    pub mean: f64,
    #[serde(with = "nan_as_null")]
    pub stderr: f64,
    pub unit: String,
}

/// Columns and units of a table written beside summary.json.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TableInfo {
    pub columns: Vec<String>,
    pub units: Vec<String>,
    pub rows: usize,
    /// The files holding it, relative to the run folder.
    pub files: Vec<String>,
}

/// Quantities derived from the parameters, for readers' convenience.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Derived {
    /// rho = N/L [1/length].
    pub density: f64,
    /// rho sigma (dimensionless).
    pub packing_fraction: f64,
    /// F = L - N sigma [length].
    pub free_length: f64,
    /// lambda = (1 - rho sigma)/rho [length].
    pub mean_free_path: f64,
}

impl Derived {
    pub fn of(p: &Params) -> Self {
        Self {
            density: p.density(),
            packing_fraction: p.density() * p.sigma,
            free_length: p.free_length(),
            mean_free_path: p.mean_free_path(),
        }
    }
}

/// The `run` section: the library's [`RunInfo`] plus the wall time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunSection {
    #[serde(flatten)]
    pub info: RunInfo,
    /// Wall-clock time of the run [s].
    pub wall_time_s: f64,
}

/// `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// The state point.
    pub params: Params,
    pub derived: Derived,
    /// The run controls as requested (dt: null = automatic; see run.dt).
    pub controls: Controls,
    pub observers: ObserverConfig,
    pub run: RunSection,
    pub observables: Named<ObservableEntry>,
    pub counters: Counters,
    pub tables: Named<TableInfo>,
}

impl Summary {
    pub fn to_json(&self) -> Result<Vec<u8>> {
        let mut v = serde_json::to_vec_pretty(self)?;
        v.push(b'\n');
        Ok(v)
    }

    pub fn read(path: &Path) -> Result<Self> {
        let text =
            std::fs::read(path).with_context(|| format!("cannot read {}", path.display()))?;
        serde_json::from_slice(&text)
            .map_err(|e| anyhow!("{} is not a rodgas summary: {e}", path.display()))
    }

    /// Whether this summary is a finished run of exactly this state point,
    /// controls and observers (used to skip finished points).
    pub fn is_finished_run_of(&self, p: &Params, c: &Controls, o: &ObserverConfig) -> bool {
        self.run.info.complete && &self.params == p && &self.controls == c && &self.observers == o
    }
}

/// Format a float for CSV: shortest round-trip form, exponent for very
/// large or small magnitudes (`NaN`, `inf` for non-finite values).
pub fn fmt_csv(x: f64) -> String {
    format!("{x:?}")
}

/// A table as CSV bytes: a header row of column names, then one row per entry.
pub fn table_csv(t: &Table) -> Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(t.columns.iter().map(|c| c.name.as_str()))?;
    for i in 0..t.rows() {
        w.write_record(t.columns.iter().map(|c| fmt_csv(c.values[i])))?;
    }
    w.into_inner().map_err(|e| anyhow!("csv: {e}"))
}

/// The header of a NumPy `.npy` file (format version 1.0) for a C-order,
/// little-endian float64 array of shape (rows, cols): magic, version, header
/// length, then the dict padded with spaces so that the data start at a
/// multiple of 64 bytes, ending in a newline.
pub fn npy_header(rows: usize, cols: usize) -> Vec<u8> {
    let dict = format!("{{'descr': '<f8', 'fortran_order': False, 'shape': ({rows}, {cols}), }}");
    let unpadded = 10 + dict.len() + 1;
    let total = unpadded.div_ceil(64) * 64;
    let header_len = total - 10;
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"\x93NUMPY\x01\x00");
    out.extend_from_slice(&(header_len as u16).to_le_bytes());
    out.extend_from_slice(dict.as_bytes());
    out.resize(total - 1, b' ');
    out.push(b'\n');
    out
}

/// A table as `.npy` bytes: float64 array rows x columns, same columns as the CSV.
pub fn table_npy(t: &Table) -> Vec<u8> {
    let (rows, cols) = (t.rows(), t.columns.len());
    let mut out = npy_header(rows, cols);
    out.reserve(rows * cols * 8);
    for i in 0..rows {
        for c in &t.columns {
            out.extend_from_slice(&c.values[i].to_le_bytes());
        }
    }
    out
}

/// Parse a `.npy` v1.0 header: (shape, data offset). For tests and readers.
pub fn parse_npy_header(bytes: &[u8]) -> Result<((usize, usize), usize)> {
    if bytes.len() < 10 || &bytes[..6] != b"\x93NUMPY" {
        bail!("npy: bad magic");
    }
    if bytes[6] != 1 || bytes[7] != 0 {
        bail!("npy: version {}.{} (expected 1.0)", bytes[6], bytes[7]);
    }
    let hl = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
    let end = 10 + hl;
    if end & 63 != 0 || bytes.len() < end || bytes[end - 1] != b'\n' {
        bail!("npy: header not padded to 64 bytes with a final newline");
    }
    let dict = std::str::from_utf8(&bytes[10..end])?.trim_end();
    if !dict.contains("'descr': '<f8'") || !dict.contains("'fortran_order': False") {
        bail!("npy: unexpected header {dict}");
    }
    let s = dict
        .split("'shape': (")
        .nth(1)
        .and_then(|r| r.split(')').next())
        .ok_or_else(|| anyhow!("npy: no shape in {dict}"))?;
    let dims: Vec<usize> = s
        .split(',')
        .map(str::trim)
        .filter(|x| !x.is_empty())
        .map(|x| x.parse())
        .collect::<Result<_, _>>()?;
    if dims.len() != 2 {
        bail!("npy: shape {s} is not 2-D");
    }
    Ok(((dims[0], dims[1]), end))
}

static STAGING_COUNTER: AtomicU64 = AtomicU64::new(0);

/// Unique among threads, processes and (for shards writing to a shared
/// file system) machines: pid, wall-clock nanoseconds and a counter.
fn unique_suffix() -> String {
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos());
    format!(
        "{}-{nanos:x}-{}",
        std::process::id(),
        STAGING_COUNTER.fetch_add(1, Ordering::Relaxed)
    )
}

/// Write a file atomically: a hidden temporary sibling, then a rename.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let name = path
        .file_name()
        .ok_or_else(|| anyhow!("{} has no file name", path.display()))?
        .to_string_lossy()
        .to_string();
    let tmp = path.with_file_name(format!(".{name}.tmp-{}", unique_suffix()));
    let res = std::fs::write(&tmp, bytes)
        .and_then(|_| std::fs::rename(&tmp, path))
        .with_context(|| format!("cannot write {}", path.display()));
    if res.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    res
}

/// An output folder being written: files go into a hidden staging folder
/// which [`Staging::commit`] moves into place (`summary.json` last). Dropped
/// without commit, the staging folder is removed and nothing is left.
#[derive(Debug)]
pub struct Staging {
    tmp: PathBuf,
    dest: PathBuf,
    committed: bool,
}

impl Staging {
    /// Prepare to write the folder `dest`: checks that it is (or can be
    /// created as) a writable folder, by creating the staging folder now.
    pub fn new(dest: &Path) -> Result<Self> {
        let unwritable = |what: &Path, e: std::io::Error| {
            anyhow!(
                "out must be a writable directory: cannot create {}: {e}",
                what.display()
            )
        };
        let tmp = if dest.exists() {
            if !dest.is_dir() {
                bail!("out must be a directory, {} is a file", dest.display());
            }
            dest.join(format!(".rodgas-tmp-{}", unique_suffix()))
        } else {
            let parent = match dest.parent() {
                Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
                _ => PathBuf::from("."),
            };
            if parent.exists() && !parent.is_dir() {
                bail!(
                    "out must be a writable directory: {} is a file",
                    parent.display()
                );
            }
            std::fs::create_dir_all(&parent).map_err(|e| unwritable(&parent, e))?;
            let name = dest
                .file_name()
                .ok_or_else(|| anyhow!("out must name a directory, got {}", dest.display()))?
                .to_string_lossy()
                .to_string();
            parent.join(format!(".{name}.rodgas-tmp-{}", unique_suffix()))
        };
        std::fs::create_dir(&tmp).map_err(|e| unwritable(&tmp, e))?;
        Ok(Self {
            tmp,
            dest: dest.to_path_buf(),
            committed: false,
        })
    }

    /// The staging folder (write files here).
    pub fn path(&self) -> &Path {
        &self.tmp
    }

    pub fn dest(&self) -> &Path {
        &self.dest
    }

    /// Move the staged files into `dest`. A new `dest` is one rename; into an
    /// existing folder the old summary.json goes first, then each file is
    /// renamed over its old version, stale tables of the old run are
    /// removed, and the new summary.json comes last. Other files in `dest`
    /// are left alone.
    pub fn commit(mut self) -> Result<()> {
        let ctx = || format!("cannot write {}", self.dest.display());
        if !self.dest.exists() && std::fs::rename(&self.tmp, &self.dest).is_ok() {
            self.committed = true;
            return Ok(());
        }
        std::fs::create_dir_all(&self.dest).with_context(ctx)?;
        let summary = self.dest.join("summary.json");
        let old_files: Vec<String> = Summary::read(&summary)
            .map(|s| s.tables.0.into_iter().flat_map(|(_, t)| t.files).collect())
            .unwrap_or_default();
        if summary.exists() {
            std::fs::remove_file(&summary).with_context(ctx)?;
        }
        let mut new_files = Vec::new();
        for entry in std::fs::read_dir(&self.tmp).with_context(ctx)? {
            let entry = entry.with_context(ctx)?;
            let name = entry.file_name().to_string_lossy().to_string();
            if name != "summary.json" {
                std::fs::rename(entry.path(), self.dest.join(&name)).with_context(ctx)?;
                new_files.push(name);
            }
        }
        for old in old_files {
            if !new_files.contains(&old) && !old.contains('/') && !old.contains("..") {
                let _ = std::fs::remove_file(self.dest.join(old));
            }
        }
        let staged = self.tmp.join("summary.json");
        if staged.exists() {
            std::fs::rename(staged, &summary).with_context(ctx)?;
        }
        std::fs::remove_dir(&self.tmp).with_context(ctx)?;
        self.committed = true;
        Ok(())
    }
}

impl Drop for Staging {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_dir_all(&self.tmp);
        }
    }
}

/// Write a run's files into a staging folder and commit them to `dest`.
pub fn write_run(staging: Staging, summary: &Summary, tables: &[Table]) -> Result<()> {
    let dir = staging.path().to_path_buf();
    let ctx = |f: &str| format!("cannot write {}", staging.dest().join(f).display());
    for t in tables {
        let csv_name = format!("{}.csv", t.name);
        let npy_name = format!("{}.npy", t.name);
        std::fs::write(dir.join(&csv_name), table_csv(t)?).with_context(|| ctx(&csv_name))?;
        std::fs::write(dir.join(&npy_name), table_npy(t)).with_context(|| ctx(&npy_name))?;
    }
    std::fs::write(dir.join("summary.json"), summary.to_json()?)
        .with_context(|| ctx("summary.json"))?;
    staging.commit()
}

/// Table metadata for summary.json.
pub fn table_info(t: &Table) -> TableInfo {
    TableInfo {
        columns: t.columns.iter().map(|c| c.name.clone()).collect(),
        units: t.columns.iter().map(|c| c.unit.clone()).collect(),
        rows: t.rows(),
        files: vec![format!("{}.csv", t.name), format!("{}.npy", t.name)],
    }
}

/// A number for people: 6 significant digits, exponent outside [1e-3, 1e6).
pub fn fmt_human(x: f64) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    let a = x.abs();
    if a == 0.0 || (1e-3..1e6).contains(&a) {
        let digits = if a == 0.0 {
            6
        } else {
            (5 - a.log10().floor() as i32).clamp(0, 9) as usize
        };
        format!("{x:.digits$}")
    } else {
        format!("{x:.5e}")
    }
}

/// A parameter for people: as typed when short (`40`, `0.2`), else [`fmt_human`].
pub fn fmt_short(x: f64) -> String {
    let s = format!("{x}");
    if s.len() <= 10 {
        s
    } else {
        fmt_human(x)
    }
}

/// A mean and its standard error for people: the error to 2 significant
/// digits and the mean to the same decimal place.
pub fn fmt_estimate(mean: f64, stderr: f64) -> (String, String) {
    if mean.is_finite() && stderr.is_finite() && stderr > 1e-12 && mean.abs() < 1e6 {
        let d = (1 - stderr.log10().floor() as i32).clamp(0, 12) as usize;
        (format!("{mean:.d$}"), format!("{stderr:.d$}"))
    } else {
        (fmt_human(mean), fmt_human(stderr))
    }
}

/// One line naming a state point (head of `run` and `theory` output).
pub fn state_point_line(p: &Params) -> String {
    format!(
        "N = {}, L = {}, rho sigma = {}, r = {}, gamma = {}, T_b = {}, m = {}, bath {}{}",
        p.n,
        fmt_short(p.length),
        fmt_short(p.density() * p.sigma),
        p.restitution,
        p.gamma,
        p.bath_temperature,
        p.mass,
        p.bath.name(),
        if p.collisions { "" } else { ", collisions off" }
    )
}

/// The readable report of a run (stdout).
pub fn render(summary: &Summary) -> String {
    let p = &summary.params;
    let r = &summary.run.info;
    let c = &summary.counters;
    let mut s = String::new();
    let _ = writeln!(s, "{}", state_point_line(p));
    let _ = writeln!(
        s,
        "dt = {}{}, warm-up {} + production {} ({} blocks), seed {}",
        fmt_short(r.dt),
        if r.dt_automatic { " (automatic)" } else { "" },
        fmt_short(r.warmup_time),
        fmt_short(r.production_time),
        r.blocks,
        r.seed
    );
    let _ = writeln!(
        s,
        "collisions {} (fast {}), guard triggers {}, wall time {:.2} s{}",
        c.collisions,
        c.fast_collisions,
        c.guard_triggers,
        summary.run.wall_time_s,
        if r.complete {
            String::new()
        } else {
            format!(
                ", INTERRUPTED after {} of {} production steps",
                r.production_steps_done, r.production_steps
            )
        }
    );
    let _ = writeln!(s);
    let w = summary
        .observables
        .names()
        .map(str::len)
        .max()
        .unwrap_or(8)
        .max(8);
    let _ = writeln!(
        s,
        "{:w$}  {:>14}   {:<12}  unit",
        "quantity", "mean", "± stderr"
    );
    for (name, o) in summary.observables.iter() {
        let (m, e) = fmt_estimate(o.mean, o.stderr);
        let _ = writeln!(s, "{name:w$}  {m:>14} ± {e:<12}  {}", o.unit);
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn npy_header_is_aligned_and_parses() {
        for (r, c) in [(0, 0), (3, 2), (123456789, 17)] {
            let h = npy_header(r, c);
            assert_eq!(h.len() % 64, 0);
            let (shape, off) = parse_npy_header(&h).unwrap();
            assert_eq!(shape, (r, c));
            assert_eq!(off, h.len());
        }
    }

    #[test]
    fn npy_data_row_major() {
        let t = Table::new("x")
            .with("a", "1", vec![1.0, 2.0])
            .with("b", "1", vec![3.0, 4.0]);
        let b = table_npy(&t);
        let (_, off) = parse_npy_header(&b).unwrap();
        let vals: Vec<f64> = b[off..]
            .chunks(8)
            .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
            .collect();
        assert_eq!(vals, vec![1.0, 3.0, 2.0, 4.0]);
    }

    #[test]
    fn csv_has_header_and_exact_numbers() {
        let t = Table::new("x").with("k", "1/length", vec![0.1, 1e-300, f64::NAN]);
        let s = String::from_utf8(table_csv(&t).unwrap()).unwrap();
        assert_eq!(s, "k\n0.1\n1e-300\nNaN\n");
    }

    #[test]
    fn nan_roundtrips_as_null() {
        let o = ObservableEntry {
            mean: 1.0,
            stderr: f64::NAN,
            unit: "1".into(),
        };
        let j = serde_json::to_string(&o).unwrap();
        assert_eq!(j, r#"{"mean":1.0,"stderr":null,"unit":"1"}"#);
        let back: ObservableEntry = serde_json::from_str(&j).unwrap();
        assert!(back.stderr.is_nan());
    }
}
