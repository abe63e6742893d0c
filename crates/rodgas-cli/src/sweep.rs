//! State points in parallel: the machinery behind `rodgas sweep` (and the
//! figures of `rodgas reproduce`).
//!
//! [`run_points`] runs a list of [`PointSpec`]s on a rayon pool, one folder
//! per point with the same files as `rodgas run --out`, skipping points whose
//! `summary.json` already holds a finished run of the same parameters,
//! controls and observers. Each point's seed is in its spec; a sweep derives
//! them from one master seed with [`point_seed`], so results do not depend
//! on the thread count or on how the points are cut into shards.
//!
//! Layout of a sweep folder:
//! ```text
//! OUT/sweep.json                 the manifest: swept key, every PointSpec
//! OUT/sweep.csv                  one row per point (written when all are finished)
//! OUT/points/<k>_<key>=<value>/  summary.json, NAME.csv, NAME.npy per point
//! ```

use crate::drive::{matching_checkpoint, Drive};
use crate::point::PointSpec;
use crate::progress::Bar;
use anyhow::{anyhow, bail, Context, Result};
use rayon::prelude::*;
use rodgas::results::{fmt_csv, load_table, Staging, Summary, Table, TableKind, SUMMARY};
use rodgas::run::Runner;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;
use std::time::Duration;

pub use rodgas::run::point_seed;

/// What happened to a point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PointStatus {
    /// Simulated now, finished.
    Ran,
    /// A finished run of the same spec was found on disk and reused.
    Skipped,
    /// Simulated now, stopped early by the stop flag (written with complete: false).
    Interrupted,
}

/// A point's outcome: its folder and its summary (as read back from or
/// written to `summary.json`).
#[derive(Debug, Clone)]
pub struct PointResult {
    /// Index of the point in the list given to [`run_points`].
    pub index: usize,
    pub dir: PathBuf,
    pub summary: Summary,
    pub status: PointStatus,
}

impl PointResult {
    /// A table of this point, read back from its folder.
    pub fn table(&self, kind: TableKind) -> Result<Table> {
        Ok(load_table(&self.dir, &self.summary, kind)?)
    }
}

/// Write a file atomically (see [`rodgas::results::write_atomic`]).
pub fn write_file(path: &Path, bytes: &[u8]) -> Result<()> {
    rodgas::results::write_atomic(path, bytes)
        .with_context(|| format!("cannot write {}", path.display()))
}

/// How [`run_points`] runs.
pub struct RunOptions<'a> {
    /// Worker threads; `None` or `Some(0)`: all cores.
    pub threads: Option<usize>,
    /// Reuse points whose summary.json holds a finished run of the same spec.
    pub reuse: bool,
    /// Set (e.g. by Ctrl-C) to stop: running points stop and are written
    /// as incomplete, points not started are not run.
    pub stop: &'a AtomicBool,
    /// Draw a progress bar on stderr (when it is a terminal and the work
    /// takes more than a couple of seconds).
    pub progress: bool,
    /// Print one line per point on stderr (skipped / finished).
    pub verbose: bool,
}

/// Whether `dir/summary.json` holds a finished run of `spec`.
pub fn finished_summary(dir: &Path, spec: &PointSpec) -> Option<Summary> {
    let s = Summary::read(&dir.join(SUMMARY)).ok()?;
    s.is_finished_run_of(&spec.params, &spec.controls, &spec.observers)
        .then_some(s)
}

/// Run state points in parallel, one folder `out/<spec.name>` each. Returns
/// the points that have a result (finished, reused or interrupted), in the
/// order of `points`; points not started because of `stop` are absent. A
/// point that fails does not stop the others; the first failure is returned
/// as the error once all are done (their folders are written).
pub fn run_points(points: &[PointSpec], out: &Path, opts: &RunOptions) -> Result<Vec<PointResult>> {
    run_points_checkpointed(points, out, opts, None)
}

/// [`run_points`], each running point writing a checkpoint into its folder
/// every `every` of wall-clock time and when stopped; a point whose folder
/// holds a checkpoint of exactly its run resumes from it.
pub fn run_points_checkpointed(
    points: &[PointSpec],
    out: &Path,
    opts: &RunOptions,
    every: Option<Duration>,
) -> Result<Vec<PointResult>> {
    std::fs::create_dir_all(out).map_err(|e| {
        anyhow!(
            "out must be a writable directory: cannot create {}: {e}",
            out.display()
        )
    })?;
    // Decide what to reuse first, so that the bar counts only real work.
    let reused: Vec<Option<Summary>> = points
        .iter()
        .map(|p| {
            if opts.reuse {
                finished_summary(&out.join(&p.name), p)
            } else {
                None
            }
        })
        .collect();
    let mut total = 0u64;
    for (p, r) in points.iter().zip(&reused) {
        if r.is_none() {
            let lay = rodgas::run::layout(&p.params, &p.controls)
                .with_context(|| format!("point {}", p.name))?;
            total += lay.warmup_steps + lay.production_steps();
        }
    }
    let bar = Bar::new(total, opts.progress);
    let to_run = reused.iter().filter(|r| r.is_none()).count();
    let finished = Mutex::new(0usize);
    bar.set_message(format!("0/{to_run} points"));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.threads.unwrap_or(0))
        .build()
        .context("cannot start the thread pool")?;
    let one = |k: usize| -> Option<Result<PointResult>> {
        let spec = &points[k];
        let dir = out.join(&spec.name);
        if let Some(summary) = &reused[k] {
            if opts.verbose {
                bar.println(&format!(
                    "skipped point {k} ({}): finished earlier",
                    dir.display()
                ));
            }
            return Some(Ok(PointResult {
                index: k,
                dir,
                summary: summary.clone(),
                status: PointStatus::Skipped,
            }));
        }
        if opts.stop.load(Ordering::SeqCst) {
            return None;
        }
        let res = (|| -> Result<PointResult> {
            let staging = Staging::new(&dir)?;
            let (runner, wall_before) = match matching_checkpoint(&dir, spec) {
                Some((r, wall)) => {
                    if opts.verbose {
                        bar.println(&format!(
                            "resuming point {k} ({}) at bath step {}",
                            dir.display(),
                            r.steps_done()
                        ));
                    }
                    (r, wall)
                }
                None => (Runner::from_plan(&spec.plan()?)?, 0.0),
            };
            let mut last = runner.steps_done();
            bar.inc(last);
            let drive = Drive {
                dir: Some(&dir),
                every,
                stop: Some(opts.stop),
                wall_before,
            };
            let sim = crate::drive::drive(runner, &drive, Some(staging), |p| {
                bar.inc(p.steps_done - last);
                last = p.steps_done;
            })?;
            if let Some(e) = &sim.summary.run.info.error {
                bail!("{e} (the results before it are written, marked \"complete\": false)");
            }
            let complete = sim.summary.run.info.complete;
            let mut n = finished.lock().unwrap();
            *n += 1;
            bar.set_message(format!("{}/{to_run} points", *n));
            if opts.verbose {
                bar.println(&format!(
                    "{} point {k} ({}) in {:.1} s",
                    if complete { "finished" } else { "interrupted" },
                    dir.display(),
                    sim.summary.run.wall_time_s
                ));
            }
            Ok(PointResult {
                index: k,
                dir: dir.clone(),
                summary: sim.summary,
                status: if complete {
                    PointStatus::Ran
                } else {
                    PointStatus::Interrupted
                },
            })
        })()
        .with_context(|| format!("point {k} ({})", spec.name));
        Some(res)
    };
    let results: Vec<Option<Result<PointResult>>> =
        pool.install(|| (0..points.len()).into_par_iter().map(one).collect());
    bar.finish();
    let mut out_v = Vec::new();
    let mut first_err = None;
    for r in results.into_iter().flatten() {
        match r {
            Ok(p) => out_v.push(p),
            Err(e) => {
                if first_err.is_none() {
                    first_err = Some(e);
                }
            }
        }
    }
    match first_err {
        Some(e) => Err(e),
        None => Ok(out_v),
    }
}

/// The manifest `OUT/sweep.json`: what the sweep is, point by point. Shards
/// of one sweep write identical manifests; `--merge` reads it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// The swept key (`n`, `restitution`, ...).
    pub swept: String,
    /// N at fixed density (L scaled with N).
    pub at_fixed_density: bool,
    /// The master seed; point k has seed `point_seed(master_seed, k)`.
    pub master_seed: u64,
    /// Point folders live in `OUT/points/<name>`.
    pub points: Vec<PointSpec>,
}

pub const MANIFEST: &str = "sweep.json";
pub const SWEEP_CSV: &str = "sweep.csv";
pub const POINTS: &str = "points";

impl Manifest {
    pub fn read(out: &Path) -> Result<Self> {
        let path = out.join(MANIFEST);
        let text = std::fs::read(&path).map_err(|e| {
            anyhow!(
                "merge needs a sweep folder: cannot read {}: {e}",
                path.display()
            )
        })?;
        serde_json::from_slice(&text)
            .map_err(|e| anyhow!("{} is not a rodgas sweep manifest: {e}", path.display()))
    }

    pub fn write(&self, out: &Path) -> Result<()> {
        let mut v = serde_json::to_vec_pretty(self)?;
        v.push(b'\n');
        write_file(&out.join(MANIFEST), &v)
    }

    /// The finished summaries of every point, or an error listing the
    /// missing or unfinished ones.
    pub fn collect(&self, out: &Path) -> Result<Vec<Summary>> {
        let mut found = Vec::new();
        let mut missing = Vec::new();
        for (k, p) in self.points.iter().enumerate() {
            match finished_summary(&out.join(POINTS).join(&p.name), p) {
                Some(s) => found.push(s),
                None => missing.push(format!("{k} ({})", p.name)),
            }
        }
        if !missing.is_empty() {
            bail!(
                "merge is missing {} of {} points (no finished summary.json matching the sweep): {}",
                missing.len(),
                self.points.len(),
                missing.join(", ")
            );
        }
        Ok(found)
    }
}

/// A column of sweep.csv: its name, section of summary.json and key there
/// ([`rodgas::params::ParamSpec::sweep_columns`]).
type Col = (&'static str, &'static str, &'static str);

/// A value of summary.json as a cell of sweep.csv: whole numbers and true
/// or false as written, other numbers by [`fmt_csv`], names as they are.
fn cell(v: &serde_json::Value) -> String {
    match v {
        serde_json::Value::Number(x) if x.is_u64() || x.is_i64() => x.to_string(),
        serde_json::Value::Number(x) => fmt_csv(x.as_f64().unwrap_or(f64::NAN)),
        serde_json::Value::String(t) => t.clone(),
        serde_json::Value::Bool(b) => b.to_string(),
        _ => fmt_csv(f64::NAN),
    }
}

/// sweep.csv: one row per point: `point`, the swept key, every other
/// parameter and run fact, then each scalar `NAME` and `NAME_stderr`.
pub fn sweep_csv(swept: &str, summaries: &[Summary]) -> Result<Vec<u8>> {
    let mut cols: Vec<Col> = rodgas::params::ParamSpec::sweep_columns();
    if let Some(i) = cols.iter().position(|c| c.0 == swept) {
        let c = cols.remove(i);
        cols.insert(0, c);
    }
    let mut scalars: Vec<String> = Vec::new();
    for s in summaries {
        for name in s.observables.names() {
            if !scalars.iter().any(|x| x == name) {
                scalars.push(name.to_string());
            }
        }
    }
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header: Vec<String> = vec!["point".into()];
    header.extend(cols.iter().map(|c| c.0.to_string()));
    for s in &scalars {
        header.push(s.clone());
        header.push(format!("{s}_stderr"));
    }
    w.write_record(&header)?;
    for (k, s) in summaries.iter().enumerate() {
        let mut row = vec![k.to_string()];
        let json = serde_json::to_value(s)?;
        for &(_, section, key) in &cols {
            let v = json.get(section).and_then(|x| x.get(key));
            row.push(cell(
                v.ok_or_else(|| anyhow!("summary.json has no {section}.{key}"))?,
            ));
        }
        for name in &scalars {
            let (m, e) = s
                .observables
                .get(name)
                .map_or((f64::NAN, f64::NAN), |o| (o.mean, o.stderr));
            row.push(fmt_csv(m));
            row.push(fmt_csv(e));
        }
        w.write_record(&row)?;
    }
    w.into_inner().map_err(|e| anyhow!("csv: {e}"))
}

/// Assemble `OUT/sweep.csv` from the point folders (`rodgas sweep --merge`).
pub fn merge(out: &Path) -> Result<(Manifest, Vec<Summary>)> {
    let m = Manifest::read(out)?;
    let summaries = m.collect(out)?;
    write_file(&out.join(SWEEP_CSV), &sweep_csv(&m.swept, &summaries)?)?;
    Ok((m, summaries))
}

/// `--shard K/M` (1-based K): the points with index % M == K - 1.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub k: usize,
    pub m: usize,
}

impl std::str::FromStr for Shard {
    type Err = anyhow::Error;
    fn from_str(s: &str) -> Result<Self> {
        let rule = || anyhow!("shard must be K/M with 1 <= K <= M, got \"{s}\"");
        let (k, m) = s.split_once('/').ok_or_else(rule)?;
        let k: usize = k.trim().parse().map_err(|_| rule())?;
        let m: usize = m.trim().parse().map_err(|_| rule())?;
        if k < 1 || k > m {
            return Err(rule());
        }
        Ok(Self { k, m })
    }
}

impl Shard {
    pub fn contains(&self, index: usize) -> bool {
        index % self.m == self.k - 1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix_reference_values() {
        // SplitMix64 seeded with 0: first outputs (reference implementation).
        assert_eq!(point_seed(0, 0), 0xE220_A839_7B1D_CDAF);
        assert_eq!(point_seed(0, 1), 0x6E78_9E6A_A1B9_65F4);
        assert_ne!(point_seed(1, 0), point_seed(0, 0));
    }

    #[test]
    fn shards_partition_points() {
        let s: Vec<Shard> = ["1/3", "2/3", "3/3"]
            .iter()
            .map(|s| s.parse().unwrap())
            .collect();
        for i in 0..10 {
            assert_eq!(s.iter().filter(|x| x.contains(i)).count(), 1);
        }
        assert!("0/2".parse::<Shard>().is_err());
        assert!("3/2".parse::<Shard>().is_err());
        assert!("x".parse::<Shard>().is_err());
    }
}
