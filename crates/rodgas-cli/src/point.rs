//! One state point: build the observers, run, collect the summary and tables.

use crate::output::{table_info, Derived, Named, ObservableEntry, RunSection, Summary};
use anyhow::Result;
use rodgas::observe::{self, Observer, ObserverConfig, Table};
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

/// A finished (or interrupted) run in memory.
#[derive(Debug, Clone)]
pub struct Simulated {
    pub summary: Summary,
    pub tables: Vec<Table>,
}

/// Run one state point. `progress` is called every few thousand steps and
/// returns whether to go on (false: stop, the outcome is marked incomplete).
pub fn simulate(
    params: &Params,
    controls: &Controls,
    observers: &ObserverConfig,
    progress: impl FnMut(Progress) -> bool,
) -> Result<Simulated> {
    let layout = rodgas::run::layout(params, controls)?;
    validate_observers(observers)?;
    let mut obs = observe::build(params, &layout, observers);
    let mut refs: Vec<&mut dyn Observer> = obs
        .iter_mut()
        .map(|o| o.as_mut() as &mut dyn Observer)
        .collect();
    let t0 = Instant::now();
    let outcome = rodgas::run::run(params, controls, &mut refs, progress)?;
    let wall = t0.elapsed().as_secs_f64();
    let mut observables = Named::default();
    let mut tables: Vec<Table> = Vec::new();
    for report in outcome.reports {
        for s in report.scalars {
            observables.push(
                &s.name,
                ObservableEntry {
                    mean: s.value.mean,
                    stderr: s.value.stderr,
                    unit: s.unit,
                },
            );
        }
        for t in report.tables {
            if !tables.iter().any(|u| u.name == t.name) {
                tables.push(t);
            }
        }
    }
    let mut infos = Named::default();
    for t in &tables {
        infos.push(&t.name, table_info(t));
    }
    Ok(Simulated {
        summary: Summary {
            params: params.clone(),
            derived: Derived::of(params),
            controls: controls.clone(),
            observers: observers.clone(),
            run: RunSection {
                info: outcome.run,
                wall_time_s: wall,
            },
            observables,
            counters: outcome.counters,
            tables: infos,
        },
        tables,
    })
}
