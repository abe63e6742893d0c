//! One state point: build the observers, run, collect the run folder
//! (summary and tables).

use anyhow::Result;
use rodgas::observe::ObserverConfig;
use rodgas::results::RunFolder;
use rodgas::run::Progress;
use rodgas::{Controls, Params};
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// Check the observer settings (histogram bins, ranges, ...); the message
/// names the setting as `observers.<name>`.
pub fn validate_observers(cfg: &ObserverConfig) -> Result<()> {
    cfg.validate().map_err(|e| anyhow::anyhow!("observers.{e}"))
}

/// A state point to run: its folder name (under the sweep's point folder),
/// its physics, its run controls (including the seed actually used) and its
/// observers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PointSpec {
    /// Folder name, e.g. `03_restitution=0.9`.
    pub name: String,
    pub params: Params,
    pub controls: Controls,
    pub observers: ObserverConfig,
}

/// Run one state point. `progress` is called every few thousand steps and
/// returns whether to go on (false: stop, the outcome is marked incomplete).
pub fn simulate(
    params: &Params,
    controls: &Controls,
    observers: &ObserverConfig,
    progress: impl FnMut(Progress) -> bool,
) -> Result<RunFolder> {
    rodgas::run::layout(params, controls)?;
    validate_observers(observers)?;
    let t0 = Instant::now();
    let outcome = rodgas::run::run_configured(params, controls, observers, progress)?;
    let wall = t0.elapsed().as_secs_f64();
    Ok(RunFolder::from_outcome(
        params, controls, observers, outcome, wall,
    ))
}
