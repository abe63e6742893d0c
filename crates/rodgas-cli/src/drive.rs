//! The driver of every run the CLI makes (`rodgas run`, each point of
//! `rodgas sweep`, `rodgas resume`), on the library's
//! [`rodgas::drive`]: [`drive`] takes one state point's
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
use anyhow::Result;
use rodgas::results::{RunFolder, Staging};
use rodgas::run::{Progress, Runner};
use std::path::Path;
use std::time::Duration;

pub use rodgas::drive::Drive;

/// Parse a wall-clock duration given to `flag` ([`rodgas::drive::parse_duration`]).
pub fn parse_duration(flag: &str, text: &str) -> Result<Duration> {
    Ok(rodgas::drive::parse_duration(flag, text)?)
}

/// Run `runner` to its end, or until `drive.stop` is set
/// ([`rodgas::drive::drive`]); `progress` sees every progress report.
pub fn drive(
    runner: Runner,
    drive: &Drive,
    staging: Option<Staging>,
    mut progress: impl FnMut(Progress),
) -> Result<RunFolder> {
    Ok(rodgas::drive::drive(runner, drive, staging, |p| {
        progress(p);
        true
    })?)
}

/// The runner of a checkpoint in `dir` and its checkpoint settings, or an
/// error saying why there is nothing to resume ([`rodgas::drive::load`]).
pub fn load(dir: &Path) -> Result<(Runner, f64, Option<Duration>)> {
    Ok(rodgas::drive::load(dir, "--checkpoint-every")?)
}

/// The checkpoint in a sweep point's folder if it is one of exactly this
/// run (parameters, controls, observers); anything else there is ignored
/// (the point then starts again).
pub fn matching_checkpoint(dir: &Path, spec: &crate::point::PointSpec) -> Option<(Runner, f64)> {
    rodgas::drive::matching_checkpoint(dir, &spec.params, &spec.controls, &spec.observers)
}

/// A bar over the run's steps, starting where the runner is.
pub fn bar_for(runner: &Runner) -> Bar {
    let lay = runner.layout();
    let bar = Bar::new(lay.warmup_steps + lay.production_steps(), true);
    bar.set_position(runner.steps_done());
    bar
}
