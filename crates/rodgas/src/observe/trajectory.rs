//! A window of the trajectory: positions and velocities of every rod at
//! regular times, for space-time pictures (rods' positions against time)
//! and for analysis outside rodgas.

use super::{Layout, Observer, Report, StepInfo, Table};
use crate::params::Params;
use crate::state::State;

/// Positions (unwrapped, as in [`State::x`]) \[length\] and velocities
/// [length/time] of all N rods every `every` bath steps from the start of
/// production, at most `max_frames` frames (the memory is bounded by
/// 16 N `max_frames` bytes; later steps are not recorded).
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
    rods: usize,
}

impl Trajectory {
    /// Frames every `every` (>= 1) bath steps, at most `max_frames` (>= 1).
    pub fn new(_layout: &Layout, every: u64, max_frames: usize) -> Self {
        assert!(every > 0 && max_frames > 0);
        Self {
            every,
            max_frames,
            times: Vec::new(),
            x: Vec::new(),
            v: Vec::new(),
            rods: 0,
        }
    }

    /// Frames recorded so far.
    pub fn frames(&self) -> usize {
        self.times.len()
    }

    /// Rods per frame.
    pub fn rods(&self) -> usize {
        self.rods
    }

    /// Time of each frame \[time\].
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// Unwrapped positions, frame-major: frame f, rod i at f N + i \[length\].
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

    fn observe(&mut self, state: &State, step: &StepInfo) {
        if !step.step.is_multiple_of(self.every) || self.times.len() >= self.max_frames {
            return;
        }
        self.rods = state.n();
        self.times.push(state.time);
        self.x.extend_from_slice(&state.x);
        self.v.extend_from_slice(&state.v);
    }

    fn report(&self, _p: &Params, _layout: &Layout) -> Report {
        let n = self.rods;
        let t = self
            .times
            .iter()
            .flat_map(|&t| std::iter::repeat_n(t, n))
            .collect();
        let rod = (0..self.times.len())
            .flat_map(|_| (0..n).map(|i| i as f64))
            .collect();
        let mut r = Report::default();
        r.tables.push(
            Table::new("trajectory")
                .with("t", "time", t)
                .with("rod", "label", rod)
                .with("x", "length", self.x.clone())
                .with("v", "length/time", self.v.clone()),
        );
        r
    }
}
