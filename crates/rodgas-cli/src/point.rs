//! One state point: build the observers, run, collect the run folder
//! (summary and tables).

use anyhow::Result;
use rodgas::observe::ObserverConfig;
use rodgas::results::RunFolder;
use rodgas::run::Progress;
use rodgas::{Controls, Params, Plan};
use serde::{Deserialize, Serialize};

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

impl PointSpec {
    /// The plan of this point (validated here).
    pub fn plan(&self) -> Result<Plan> {
        Ok(Plan::new(&self.params, &self.controls, &self.observers)?)
    }
}

/// Run one planned state point into its run folder
/// ([`rodgas::results::run_to_folder`]). `progress` is called every few
/// thousand steps and returns whether to go on (false: stop, the outcome is
/// marked incomplete).
pub fn simulate(plan: &Plan, progress: impl FnMut(Progress) -> bool) -> Result<RunFolder> {
    Ok(rodgas::results::run_to_folder(plan, progress)?)
}
