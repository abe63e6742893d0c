//! Runs with a run folder, as `rodgas run --out DIR [--checkpoint-every
//! DURATION]` and `rodgas resume DIR`: one state point driven through
//! [`rodgas::run::Runner`], a checkpoint ([`rodgas::checkpoint`]) written
//! into the folder every `checkpoint_every` of wall-clock time and when the
//! run is stopped (Ctrl-C, an exception in the progress callback, or the
//! callback returning False), the results so far written there too; the
//! checkpoint is removed once the run has ended (finished, or ended by an
//! engine error). `rodgas.resume(DIR)` takes such a run up again and ends
//! with the numbers of the same run uninterrupted, bit for bit.

use crate::detach::Watch;
use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyFloat, PyInt, PyString};
use rodgas::checkpoint::{self, CheckpointError, CHECKPOINT};
use rodgas::results::{ResultsError, RunFolder, Staging, Summary, SUMMARY};
use rodgas::run::{Advance, Runner};
use rodgas::EngineError;
use std::path::Path;
use std::time::{Duration, Instant};

/// `checkpoint_every`: seconds as a number, or a number followed by `s`,
/// `m` or `h` (`"30s"`, `"10m"`, `"1.5h"`; a bare number is seconds), as
/// `rodgas run --checkpoint-every` reads it.
pub fn duration(v: &Bound<'_, PyAny>) -> PyResult<Duration> {
    let (text, seconds) = if let Ok(s) = v.cast::<PyString>() {
        let text = s.to_string_lossy().into_owned();
        let t = text.trim();
        let (num, scale) = match t.char_indices().last() {
            Some((i, 's')) => (&t[..i], 1.0),
            Some((i, 'm')) => (&t[..i], 60.0),
            Some((i, 'h')) => (&t[..i], 3600.0),
            _ => (t, 1.0),
        };
        let x = num.trim().parse::<f64>().map_or(f64::NAN, |x| x * scale);
        (format!("\"{text}\""), x)
    } else if (v.is_instance_of::<PyInt>() || v.is_instance_of::<PyFloat>())
        && !v.is_instance_of::<pyo3::types::PyBool>()
    {
        let x: f64 = v.extract()?;
        (x.to_string(), x)
    } else {
        (v.repr()?.to_string_lossy().into_owned(), f64::NAN)
    };
    if seconds.is_finite() && seconds > 0.0 && seconds < 1e9 {
        Ok(Duration::from_secs_f64(seconds))
    } else {
        Err(PyValueError::new_err(format!(
            "checkpoint_every must be a wall-clock duration > 0 such as 30s, 10m or 1h (or a number of seconds), got {text}"
        )))
    }
}

/// Why a driven run failed (an error raised in Python afterwards).
pub enum Failure {
    Engine(EngineError),
    Results(ResultsError),
    Checkpoint(CheckpointError),
    Io(String),
}

impl Failure {
    pub fn into_py(self) -> PyErr {
        match self {
            Failure::Engine(e) => crate::simulation::engine_error(e),
            Failure::Results(e) => crate::results::results_error(e),
            Failure::Checkpoint(e) => checkpoint_error(e),
            Failure::Io(msg) => PyOSError::new_err(msg),
        }
    }
}

/// A checkpoint that cannot be read is an `OSError`; one that is no
/// checkpoint of this version, or does not fit its run, a `ValueError`.
fn checkpoint_error(e: CheckpointError) -> PyErr {
    match e {
        CheckpointError::Read { .. } | CheckpointError::Write { .. } => {
            PyOSError::new_err(e.to_string())
        }
        other => PyValueError::new_err(other.to_string()),
    }
}

/// How a run is driven.
pub struct Drive<'a> {
    /// The run folder (checkpoints and results), if any.
    pub dir: Option<&'a Path>,
    /// Wall-clock time between checkpoints (with `dir` only).
    pub every: Option<Duration>,
    /// Wall-clock time the run took before this call \[s\].
    pub wall_before: f64,
}

/// Run `runner` to its end or until `watch` stops it; with a folder,
/// checkpoint into it every `drive.every` and when stopped, and write the
/// results there (`staging`, made for the folder before the run started).
/// The returned folder is complete unless stopped or ended by an engine
/// error. `watch` sees the steps done and the run's total steps.
pub fn drive(
    mut runner: Runner,
    drive: &Drive,
    staging: Option<Staging>,
    watch: &mut Watch,
) -> Result<RunFolder, Failure> {
    let t0 = Instant::now();
    let mut last = Instant::now();
    let every = drive.dir.and(drive.every);
    let total = runner.layout().total_steps();
    loop {
        let r = runner
            .advance(None, |p| {
                watch.tick(p.steps_done, p.steps_total) && every.is_none_or(|e| last.elapsed() < e)
            })
            .map_err(Failure::Engine)?;
        if r == Advance::Finished {
            break;
        }
        if let Some(dir) = drive.dir {
            let mut ck = runner
                .checkpoint()
                .expect("a paused run without error has a checkpoint");
            ck.wall_time_s = drive.wall_before + t0.elapsed().as_secs_f64();
            ck.checkpoint_every_s = drive.every.map(|d| d.as_secs_f64());
            std::fs::create_dir_all(dir)
                .map_err(|e| Failure::Io(format!("cannot create {}: {e}", dir.display())))?;
            checkpoint::write(&dir.join(CHECKPOINT), &ck).map_err(Failure::Checkpoint)?;
        }
        last = Instant::now();
        if watch.halted() {
            break;
        }
    }
    let wall = drive.wall_before + t0.elapsed().as_secs_f64();
    let done = runner.steps_done();
    let folder = RunFolder::from_outcome(
        runner.params(),
        runner.controls(),
        runner.observer_config(),
        runner.outcome(),
        wall,
    );
    if let Some(staging) = staging {
        staging.write(&folder).map_err(Failure::Results)?;
    }
    let info = &folder.summary.run.info;
    if let Some(dir) = drive.dir {
        if info.complete || info.error.is_some() {
            remove_checkpoint(dir)?;
        }
    }
    watch.finish(if info.complete { total } else { done }, total);
    Ok(folder)
}

/// Remove a run folder's checkpoint (the run has ended).
fn remove_checkpoint(dir: &Path) -> Result<(), Failure> {
    let path = dir.join(CHECKPOINT);
    match std::fs::remove_file(&path) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(Failure::Io(format!(
            "cannot remove {}: {e}",
            path.display()
        ))),
        _ => Ok(()),
    }
}

/// The runner of the checkpoint in `dir`, the wall-clock time the run has
/// taken and its checkpoint interval; a `ValueError` saying why there is
/// nothing to resume (the messages of `rodgas resume`).
pub fn load(dir: &Path) -> PyResult<(Runner, f64, Option<Duration>)> {
    let path = dir.join(CHECKPOINT);
    if !path.exists() {
        if let Ok(s) = Summary::read(&dir.join(SUMMARY)) {
            if s.run.info.complete {
                return Err(PyValueError::new_err(format!(
                    "{} holds a finished run: nothing to resume",
                    dir.display()
                )));
            }
            if let Some(e) = &s.run.info.error {
                return Err(PyValueError::new_err(format!(
                    "{} holds a run ended by an engine error ({e}): nothing to resume",
                    dir.display()
                )));
            }
        }
        return Err(PyValueError::new_err(format!(
            "no checkpoint to resume: {} does not exist (runs with out=DIR write it with checkpoint_every or when stopped)",
            path.display()
        )));
    }
    let ck = checkpoint::read(&path).map_err(checkpoint_error)?;
    let wall = ck.wall_time_s;
    let every = ck.checkpoint_every_s.map(Duration::from_secs_f64);
    let runner = Runner::resume(ck).map_err(checkpoint_error)?;
    Ok((runner, wall, every))
}
