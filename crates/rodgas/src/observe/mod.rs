//! Read-only observers plugged into the run loop.
//!
//! The engine changes the state; an [`Observer`] only reads it: after every
//! production bath step it gets `&State` (positions, velocities) and a
//! [`StepInfo`] (the step's collisions and time integrals). When the run is
//! over, [`Observer::report`] turns what it accumulated into a [`Report`]:
//! scalars with standard errors and tables with standard errors.

use crate::params::Params;
use crate::state::State;
use crate::stats::Estimate;
use serde::{Deserialize, Serialize};

pub mod thermo;
pub use thermo::Thermo;

/// Which observers a run carries, and their settings. The thermodynamic
/// scalars ([`Thermo`]) are always on. TOML/JSON keys are the field names.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ObserverConfig {
    pub velocity_pdf: bool,
    pub spacing_pdf: bool,
    pub collision_time_pdf: bool,
    pub structure_factor: bool,
    pub velocity_structure: bool,
    pub msd: bool,
}

impl Default for ObserverConfig {
    /// Everything on (a single run); sweeps use [`ObserverConfig::scalars_only`].
    fn default() -> Self {
        Self::all()
    }
}

impl ObserverConfig {
    pub fn all() -> Self {
        Self {
            velocity_pdf: true,
            spacing_pdf: true,
            collision_time_pdf: true,
            structure_factor: true,
            velocity_structure: true,
            msd: true,
        }
    }
    pub fn scalars_only() -> Self {
        Self {
            velocity_pdf: false,
            spacing_pdf: false,
            collision_time_pdf: false,
            structure_factor: false,
            velocity_structure: false,
            msd: false,
        }
    }
}

/// The observers of a run, [`Thermo`] first. The caller owns them and passes
/// `&mut` references to [`crate::run::run`].
pub fn build(_p: &Params, layout: &Layout, _cfg: &ObserverConfig) -> Vec<Box<dyn Observer + Send>> {
    let v: Vec<Box<dyn Observer + Send>> = vec![Box::new(Thermo::new(layout))];
    v
}

/// How the production run is laid out in time; fixed before it starts so
/// observers can size their accumulators.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Layout {
    /// Bath step tau [time].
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
    /// Observed time t_obs [time].
    pub fn production_time(&self) -> f64 {
        self.production_steps() as f64 * self.dt
    }
    /// Block of a production step.
    #[inline]
    pub fn block_of(&self, production_step: u64) -> usize {
        ((production_step / self.steps_per_block) as usize).min(self.blocks - 1)
    }
}

/// One collision, as the engine resolved it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Collision {
    /// Absolute time of contact [time].
    pub time: f64,
    /// Left rod (label i-1, wrapping).
    pub left: u32,
    /// Right rod (label i).
    pub right: u32,
    /// Approach speed u = v_left - v_right before contact [length/time].
    pub approach_speed: f64,
    /// Impulse transferred m (1+r)/2 u [mass length/time].
    pub impulse: f64,
    /// Whether the collapse guard made it elastic.
    pub guarded: bool,
}

/// What happened during one bath step.
#[derive(Debug, Clone, Copy)]
pub struct StepInfo<'a> {
    /// Index of the step within production (0-based).
    pub step: u64,
    /// Block the step belongs to.
    pub block: usize,
    /// Bath step tau [time].
    pub dt: f64,
    /// Collisions of the step in time order (empty unless some observer
    /// asked for them through [`Observer::wants_collisions`]).
    pub collisions: &'a [Collision],
    /// Number of collisions in the step.
    pub n_collisions: u64,
    /// Collisions faster than the reporting threshold (see `Counters`).
    pub n_fast_collisions: u64,
    /// Sum of collision impulses in the step [mass length/time].
    pub impulse_sum: f64,
    /// Exact time integral over the step of sum_i m v_i(t)^2 [energy time]
    /// along the simulated trajectory (friction flights and collisions).
    pub kinetic_integral: f64,
}

/// A read-only measurement.
pub trait Observer {
    /// Short name, used in messages.
    fn name(&self) -> &str;
    /// Whether the engine should record every collision for this observer.
    fn wants_collisions(&self) -> bool {
        false
    }
    /// Called after every production bath step (after the kicks).
    fn observe(&mut self, state: &State, step: &StepInfo);
    /// The finished measurement.
    fn report(&self, params: &Params, layout: &Layout) -> Report;
}

/// A named scalar with its units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Scalar {
    pub name: String,
    pub unit: String,
    pub value: Estimate,
}

/// A named table: columns of equal length, each with units. Written as
/// `NAME.csv` (header row) and `NAME.npy` (2-D float64, same columns).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Table {
    pub name: String,
    pub columns: Vec<Column>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Column {
    pub name: String,
    pub unit: String,
    pub values: Vec<f64>,
}

impl Table {
    pub fn new(name: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            columns: Vec::new(),
        }
    }
    pub fn with(mut self, name: &str, unit: &str, values: Vec<f64>) -> Self {
        if let Some(c) = self.columns.first() {
            assert_eq!(
                c.values.len(),
                values.len(),
                "column {name} has the wrong length"
            );
        }
        self.columns.push(Column {
            name: name.into(),
            unit: unit.into(),
            values,
        });
        self
    }
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, |c| c.values.len())
    }
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.columns
            .iter()
            .find(|c| c.name == name)
            .map(|c| c.values.as_slice())
    }
}

/// What an observer reports.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Report {
    pub scalars: Vec<Scalar>,
    pub tables: Vec<Table>,
}

impl Report {
    pub fn scalar(&mut self, name: &str, unit: &str, value: Estimate) {
        self.scalars.push(Scalar {
            name: name.into(),
            unit: unit.into(),
            value,
        });
    }
}
