//! How a run is laid out in time: the bath step, the warm-up, the blocks
//! of the error bars. Fixed before the run starts (by the plan,
//! [`crate::plan`]), so that the observers can size their accumulators.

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
    /// Bath steps of the whole run, warm-up included.
    pub fn total_steps(&self) -> u64 {
        self.warmup_steps.saturating_add(self.production_steps())
    }
    /// Observed time t_obs \[time\].
    pub fn production_time(&self) -> f64 {
        self.production_steps() as f64 * self.dt
    }
    /// The blocks and their sub-blocks ([`crate::stats::blocking`]).
    pub fn grid(&self) -> crate::stats::Grid {
        crate::stats::Grid::new(self.blocks, self.steps_per_block, self.dt)
    }
    /// Block of a production step.
    #[inline]
    pub fn block_of(&self, production_step: u64) -> usize {
        ((production_step / self.steps_per_block) as usize).min(self.blocks - 1)
    }
}
