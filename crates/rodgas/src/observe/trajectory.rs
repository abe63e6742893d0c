//! A window of the trajectory: positions and velocities of every rod at
//! regular times, for space-time pictures (rods' positions against time)
//! and for analysis outside rodgas.

use super::{positive_steps, Context, Describe, MemoryTerm, Options, Switch};
use super::{Layout, Observer, StepInfo};
use crate::observables::TableKind;
use crate::params::Params;
use crate::report::{Report, Table};
use crate::rules::ParamError;
use crate::state::State;
use serde::{Deserialize, Serialize};

/// Positions (unwrapped, as in [`State::x`]) \[length\] and velocities
/// [length/time] of the rods with labels in `rods` (all of them by
/// default: [`Trajectory::new`]) every `every` bath steps from the start of
/// production, at most `max_frames` frames (the memory is bounded by
/// 16 `rods.len()` `max_frames` bytes; later steps are not recorded). Rods
/// with collisions keep their order, so a block of consecutive labels is a
/// stretch of the ring (it moves only as the rods diffuse).
///
/// Table `trajectory`, one row per rod and frame (frame-major): `t` \[time\]
/// (simulated time since the start of the run), `rod` (label), `x`
/// \[length\] (unwrapped; x mod L is the ring position), `v` [length/time].
#[derive(Debug, Clone)]
pub struct Trajectory {
    every: u64,
    max_frames: usize,
    times: Vec<f64>,
    x: Vec<f64>,
    v: Vec<f64>,
    /// Labels recorded (clipped to the rods present).
    rods: std::ops::Range<usize>,
}

impl Trajectory {
    /// All rods, frames every `every` (>= 1) bath steps, at most
    /// `max_frames` (>= 1).
    pub fn new(layout: &Layout, every: u64, max_frames: usize) -> Self {
        Self::of_rods(layout, 0..usize::MAX, every, max_frames)
    }

    /// The rods with labels in `rods` only (clipped to 0..N).
    pub fn of_rods(
        _layout: &Layout,
        rods: std::ops::Range<usize>,
        every: u64,
        max_frames: usize,
    ) -> Self {
        assert!(every > 0 && max_frames > 0);
        Self {
            every,
            max_frames,
            times: Vec::new(),
            x: Vec::new(),
            v: Vec::new(),
            rods,
        }
    }

    /// Frames recorded so far.
    pub fn frames(&self) -> usize {
        self.times.len()
    }

    /// Labels of the rods recorded, in the order of each frame.
    pub fn rods(&self) -> std::ops::Range<usize> {
        self.rods.clone()
    }

    /// Time of each frame \[time\].
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// Unwrapped positions, frame-major: frame f, the i-th recorded rod at
    /// f n + i, n = `rods().len()` \[length\].
    pub fn positions(&self) -> &[f64] {
        &self.x
    }

    /// Velocities, frame-major like [`Trajectory::positions`] [length/time].
    pub fn velocities(&self) -> &[f64] {
        &self.v
    }
}

impl Observer for Trajectory {
    fn name(&self) -> &str {
        "trajectory"
    }

    crate::accumulators!(times, x, v, rods);

    fn observe(&mut self, state: &State, step: &StepInfo) {
        if !step.step.is_multiple_of(self.every) || self.times.len() >= self.max_frames {
            return;
        }
        let rods = self.rods.start.min(state.n())..self.rods.end.min(state.n());
        self.rods = rods.clone();
        self.times.push(state.time);
        self.x.extend_from_slice(&state.x[rods.clone()]);
        self.v.extend_from_slice(&state.v[rods]);
    }

    fn report(&self, _p: &Params, _layout: &Layout) -> Report {
        let n = self.rods.len();
        let t = self
            .times
            .iter()
            .flat_map(|&t| std::iter::repeat_n(t, n))
            .collect();
        let rod = (0..self.times.len())
            .flat_map(|_| self.rods.clone().map(|i| i as f64))
            .collect();
        let mut r = Report::default();
        r.push_table(Table::new(
            TableKind::Trajectory,
            vec![t, rod, self.x.clone(), self.v.clone()],
        ));
        r
    }
}

/// Largest trajectory window, in frames.
pub const MAX_TRAJECTORY_FRAMES: usize = 1_000_000;

/// The options of the trajectory window (on when it has frames).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TrajectoryOptions {
    /// Frames recorded from the start of production, 0 for none (at most
    /// [`MAX_TRAJECTORY_FRAMES`]). Default 0.
    pub trajectory_frames: usize,
    /// Bath steps between trajectory frames. Default (None): tau_c/2.
    pub trajectory_every: Option<u64>,
    /// Rods recorded: labels 0..`trajectory_rods` (a stretch of the ring).
    /// Default (None): all.
    pub trajectory_rods: Option<usize>,
}

impl Options for TrajectoryOptions {
    fn validate(&self) -> Result<(), ParamError> {
        positive_steps("trajectory_every", self.trajectory_every)?;
        if self.trajectory_frames > MAX_TRAJECTORY_FRAMES {
            return Err(ParamError::new(
                "trajectory_frames",
                format!(
                    "must be at most {MAX_TRAJECTORY_FRAMES}, got {}",
                    self.trajectory_frames
                ),
            ));
        }
        if self.trajectory_rods == Some(0) {
            return Err(ParamError::new("trajectory_rods", "must be >= 1, got 0"));
        }
        Ok(())
    }
}

impl Describe for Trajectory {
    const NAME: &'static str = "trajectory";
    const SWITCH: Switch = Switch::ByOptions;
    type Options = TrajectoryOptions;
    fn on_by_options(o: &TrajectoryOptions) -> bool {
        o.trajectory_frames > 0
    }
    fn memory(o: &TrajectoryOptions, cx: &Context, out: &mut Vec<MemoryTerm>) {
        let n = cx.params.n as f64;
        let rods = o.trajectory_rods.map_or(n, |r| (r as f64).min(n));
        out.push(MemoryTerm::new(
            "observers.trajectory_frames",
            Self::NAME,
            o.trajectory_frames as f64 * (16.0 * rods + 8.0),
        ));
    }
    fn build(o: &TrajectoryOptions, cx: &Context) -> Option<Box<dyn Observer + Send>> {
        let every = o
            .trajectory_every
            .unwrap_or_else(|| cx.steps_for(0.5 * cx.scales.mean_free_time));
        Some(Box::new(Trajectory::of_rods(
            cx.layout,
            0..o.trajectory_rods.unwrap_or(cx.params.n),
            every,
            o.trajectory_frames,
        )))
    }
}
