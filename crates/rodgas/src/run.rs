//! The run loop: warm-up, production, observers, progress and interruption.

use crate::engine::{Counters, Engine, EngineError};
use crate::observe::{Observer, ObserverConfig, StepInfo};
use crate::params::{Controls, ParamError, Params};
use crate::results::{Observable, Report, Table, TableKind};
use crate::stats::Estimate;
use serde::{Deserialize, Serialize};

/// How the production run is laid out in time; fixed before it starts so
/// observers can size their accumulators.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Layout {
    /// Bath step tau \[time\].
    pub dt: f64,
    /// Warm-up steps (not observed).
    pub warmup_steps: u64,
    /// Number of blocks for error bars.
    pub blocks: usize,
    /// Steps per block; production = blocks * steps_per_block steps.
    pub steps_per_block: u64,
}

impl Layout {
    pub fn production_steps(&self) -> u64 {
        self.blocks as u64 * self.steps_per_block
    }
    /// Observed time t_obs \[time\].
    pub fn production_time(&self) -> f64 {
        self.production_steps() as f64 * self.dt
    }
    /// Block of a production step.
    #[inline]
    pub fn block_of(&self, production_step: u64) -> usize {
        ((production_step / self.steps_per_block) as usize).min(self.blocks - 1)
    }
}

/// The time layout of a run from its parameters: warm-up steps, blocks and
/// steps per block (production is rounded to whole blocks).
pub fn layout(p: &Params, c: &Controls) -> Result<Layout, ParamError> {
    p.validate()?;
    c.validate(p)?;
    let dt = c.resolved_dt(p);
    let production = (c.time / dt).round().max(c.blocks as f64) as u64;
    Ok(Layout {
        dt,
        warmup_steps: (c.warmup / dt).round() as u64,
        blocks: c.blocks,
        steps_per_block: production / c.blocks as u64,
    })
}

/// How far a run has got.
#[derive(Debug, Clone, Copy)]
pub struct Progress {
    /// Steps done (warm-up included).
    pub steps_done: u64,
    pub steps_total: u64,
    pub in_warmup: bool,
}

/// Information about the run itself (not physics).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunInfo {
    pub seed: u64,
    /// Bath step tau actually used \[time\].
    pub dt: f64,
    /// Whether dt was chosen automatically.
    pub dt_automatic: bool,
    /// TC guard contact time t_c actually used \[time\].
    pub guard_tc: f64,
    pub warmup_time: f64,
    /// Observed time t_obs \[time\].
    pub production_time: f64,
    pub warmup_steps: u64,
    pub production_steps: u64,
    pub blocks: usize,
    pub steps_per_block: u64,
    /// False when the run was interrupted: results then cover the
    /// production steps done so far (`production_steps_done`).
    pub complete: bool,
    pub production_steps_done: u64,
    pub version: String,
}

/// The outcome of a run: run info, engine counters and each observer's report.
#[derive(Debug, Clone)]
pub struct RunOutcome {
    pub run: RunInfo,
    pub counters: Counters,
    pub reports: Vec<Report>,
}

impl RunOutcome {
    /// A scalar's value from the first observer that reported it (as in
    /// `summary.json`).
    pub fn get(&self, observable: Observable) -> Option<Estimate> {
        self.reports.iter().find_map(|r| r.get(observable))
    }

    /// A table from the first observer that reported it.
    pub fn table(&self, kind: TableKind) -> Option<&Table> {
        self.reports.iter().find_map(|r| r.table(kind))
    }
}

/// Run a state point: warm-up, then `layout.production_steps()` observed
/// steps. `progress` is called every few thousand steps and returns whether
/// to go on; stopping early yields an outcome marked incomplete.
pub fn run(
    p: &Params,
    c: &Controls,
    observers: &mut [&mut dyn Observer],
    mut progress: impl FnMut(Progress) -> bool,
) -> Result<RunOutcome, EngineError> {
    let lay = layout(p, c)?;
    let mut engine = Engine::new(p, c)?;
    let record = observers.iter().any(|o| o.wants_collisions());
    let total = lay.warmup_steps + lay.production_steps();
    let report_every = (total / 1000).clamp(1, 10_000);
    let mut done = 0u64;
    let mut stopped = false;
    for _ in 0..lay.warmup_steps {
        engine.step()?;
        done += 1;
        if done.is_multiple_of(report_every)
            && !progress(Progress {
                steps_done: done,
                steps_total: total,
                in_warmup: true,
            })
        {
            stopped = true;
            break;
        }
    }
    engine.set_record_collisions(record);
    let mut produced = 0u64;
    if !stopped {
        for k in 0..lay.production_steps() {
            let totals = engine.step()?;
            let info = StepInfo {
                step: k,
                block: lay.block_of(k),
                dt: lay.dt,
                collisions: engine.last_collisions(),
                n_collisions: totals.collisions,
                n_fast_collisions: totals.fast_collisions,
                impulse_sum: totals.impulse_sum,
                kinetic_integral: totals.kinetic_integral,
            };
            for o in observers.iter_mut() {
                o.observe(engine.state(), &info);
            }
            produced += 1;
            done += 1;
            if done.is_multiple_of(report_every)
                && !progress(Progress {
                    steps_done: done,
                    steps_total: total,
                    in_warmup: false,
                })
            {
                break;
            }
        }
    }
    let complete = produced == lay.production_steps();
    let reports = observers.iter().map(|o| o.report(p, &lay)).collect();
    Ok(RunOutcome {
        run: RunInfo {
            seed: c.seed,
            dt: lay.dt,
            dt_automatic: c.dt.is_none(),
            guard_tc: c.resolved_tc(p),
            warmup_time: lay.warmup_steps as f64 * lay.dt,
            production_time: produced as f64 * lay.dt,
            warmup_steps: lay.warmup_steps,
            production_steps: lay.production_steps(),
            blocks: lay.blocks,
            steps_per_block: lay.steps_per_block,
            complete,
            production_steps_done: produced,
            version: env!("CARGO_PKG_VERSION").to_string(),
        },
        counters: engine.counters(),
        reports,
    })
}

/// [`run`] with the observers of `cfg` ([`crate::observe::build`]: Thermo
/// and the enabled ones); an invalid `cfg` is an error.
pub fn run_configured(
    p: &Params,
    c: &Controls,
    cfg: &ObserverConfig,
    progress: impl FnMut(Progress) -> bool,
) -> Result<RunOutcome, EngineError> {
    cfg.validate()?;
    let lay = layout(p, c)?;
    let mut observers = crate::observe::build(p, &lay, cfg);
    let mut refs: Vec<&mut dyn Observer> = observers
        .iter_mut()
        .map(|o| o.as_mut() as &mut dyn Observer)
        .collect();
    run(p, c, &mut refs, progress)
}

/// The seed of point `k` (0-based) of a sweep with master seed `master`
/// (`rodgas sweep` and the Python `rodgas.sweep`, so both give one point the
/// same numbers whatever the thread count or shard):
/// the (k+1)-th output of the SplitMix64 generator seeded with `master`
/// (Steele, Lea & Flood, OOPSLA 2014):
/// `z = master + (k+1) * 0x9E3779B97F4A7C15 (mod 2^64)`, then
/// `z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9; z = (z ^ (z >> 27)) * 0x94D049BB133111EB; z ^ (z >> 31)`.
pub fn point_seed(master: u64, k: u64) -> u64 {
    let mut z = master.wrapping_add(k.wrapping_add(1).wrapping_mul(0x9E37_79B9_7F4A_7C15));
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}
