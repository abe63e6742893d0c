//! The driver of every run the CLI makes (`rodgas run`, each point of
//! `rodgas sweep`, `rodgas resume`): [`drive`] takes one state point's
//! [`rodgas::run::Runner`] to its end, with a checkpoint in its run folder
//! every `--checkpoint-every` of wall-clock time and on SIGINT/SIGTERM, and
//! writes its results. [`load`] and [`matching_checkpoint`] take a
//! checkpointed run up again (`rodgas resume DIR`, a re-run sweep).
//!
//! In a run folder `DIR`: `checkpoint.rodgas` ([`rodgas::checkpoint`])
//! while the run is unfinished, written atomically (a `kill -9` loses at
//! most the last interval, and never leaves a truncated file); removed once
//! the run has ended (finished, or stopped by an engine error).

use crate::progress::Bar;
use anyhow::{anyhow, bail, Result};
use rodgas::checkpoint::{self, CHECKPOINT};
use rodgas::results::{RunFolder, Staging, Summary, SUMMARY};
use rodgas::run::{Advance, Progress, Runner};
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// Parse a wall-clock duration: a positive number followed by `s`, `m` or
/// `h` (`30s`, `10m`, `1.5h`); a bare number is seconds.
pub fn parse_duration(flag: &str, text: &str) -> Result<Duration> {
    let t = text.trim();
    let (num, scale) = match t.char_indices().last() {
        Some((i, 's')) => (&t[..i], 1.0),
        Some((i, 'm')) => (&t[..i], 60.0),
        Some((i, 'h')) => (&t[..i], 3600.0),
        _ => (t, 1.0),
    };
    match num.trim().parse::<f64>() {
        Ok(x) if x.is_finite() && x > 0.0 && x * scale < 1e9 => {
            Ok(Duration::from_secs_f64(x * scale))
        }
        _ => {
            bail!("{flag} must be a wall-clock duration > 0 such as 30s, 10m or 1h, got \"{text}\"")
        }
    }
}

/// How a run is driven.
pub struct Drive<'a> {
    /// The run folder (checkpoints and results), if any.
    pub dir: Option<&'a Path>,
    /// Wall-clock time between checkpoints (with `dir` only).
    pub every: Option<Duration>,
    /// Set by SIGINT/SIGTERM: stop after the current bath step.
    pub stop: &'a AtomicBool,
    /// Wall-clock time the run took before this process \[s\].
    pub wall_before: f64,
}

/// Remove a run folder's checkpoint (the run has ended).
fn remove_checkpoint(dir: &Path) -> Result<()> {
    let path = dir.join(CHECKPOINT);
    match std::fs::remove_file(&path) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
            Err(anyhow!("cannot remove {}: {e}", path.display()))
        }
        _ => Ok(()),
    }
}

/// Run `runner` to its end, or until `drive.stop` is set; with a folder,
/// checkpoint into it every `drive.every` and when stopped, and write the
/// results there (`staging`, made for the folder before the run started).
/// The returned folder is complete unless stopped or ended by an engine
/// error (then `run.error` says which).
pub fn drive(
    mut runner: Runner,
    drive: &Drive,
    staging: Option<Staging>,
    mut progress: impl FnMut(Progress),
) -> Result<RunFolder> {
    let t0 = Instant::now();
    let mut last = Instant::now();
    let every = drive.dir.and(drive.every);
    loop {
        let r = runner.advance(Some(drive.stop), |p| {
            progress(p);
            every.is_none_or(|e| last.elapsed() < e)
        })?;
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
                .map_err(|e| anyhow!("cannot create {}: {e}", dir.display()))?;
            checkpoint::write(&dir.join(CHECKPOINT), &ck)?;
        }
        last = Instant::now();
        if drive.stop.load(Ordering::SeqCst) {
            break;
        }
    }
    let wall = drive.wall_before + t0.elapsed().as_secs_f64();
    let folder = RunFolder::from_outcome(
        runner.params(),
        runner.controls(),
        runner.observer_config(),
        runner.outcome(),
        wall,
    );
    if let Some(staging) = staging {
        staging.write(&folder)?;
    }
    let info = &folder.summary.run.info;
    if let Some(dir) = drive.dir {
        if info.complete || info.error.is_some() {
            remove_checkpoint(dir)?;
        }
    }
    Ok(folder)
}

/// The runner of a checkpoint in `dir` and its checkpoint settings, or an
/// error saying why there is nothing to resume.
pub fn load(dir: &Path) -> Result<(Runner, f64, Option<Duration>)> {
    let path = dir.join(CHECKPOINT);
    if !path.exists() {
        if let Ok(s) = Summary::read(&dir.join(SUMMARY)) {
            if s.run.info.complete {
                bail!("{} holds a finished run: nothing to resume", dir.display());
            }
            if let Some(e) = &s.run.info.error {
                bail!(
                    "{} holds a run ended by an engine error ({e}): nothing to resume",
                    dir.display()
                );
            }
        }
        bail!(
            "no checkpoint to resume: {} does not exist (runs write it with --checkpoint-every or when interrupted)",
            path.display()
        );
    }
    let ck = checkpoint::read(&path)?;
    let wall = ck.wall_time_s;
    let every = ck.checkpoint_every_s.map(Duration::from_secs_f64);
    Ok((rodgas::run::Runner::resume(ck)?, wall, every))
}

/// The checkpoint in a sweep point's folder if it is one of exactly this
/// run (parameters, controls, observers); anything else there is ignored
/// (the point then starts again).
pub fn matching_checkpoint(dir: &Path, spec: &crate::point::PointSpec) -> Option<(Runner, f64)> {
    let ck = checkpoint::read(&dir.join(CHECKPOINT)).ok()?;
    if ck.params != spec.params || ck.controls != spec.controls || ck.observers != spec.observers {
        return None;
    }
    let wall = ck.wall_time_s;
    Some((Runner::resume(ck).ok()?, wall))
}

/// A bar over the run's steps, starting where the runner is.
pub fn bar_for(runner: &Runner) -> Bar {
    let lay = runner.layout();
    let bar = Bar::new(lay.warmup_steps + lay.production_steps(), true);
    bar.set_position(runner.steps_done());
    bar
}
