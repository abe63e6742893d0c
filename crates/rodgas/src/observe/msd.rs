//! Mean-square displacement R(t) = (1/N) sum_i <(x_i(t) - x_i(0))^2>
//! (paper Eq. msd) from unwrapped positions, averaged over rods and time
//! origins, on log-spaced lags, with memory independent of the run length.
//!
//! Scheme: the "order-n" algorithm of Frenkel & Smit (Understanding
//! Molecular Simulation, 2nd ed., §4.4.2, Algorithm 9), kept exact for
//! displacements: level l works on every m^l-th sample and gives the
//! exact displacements at lags j m^l samples, j = 1..m-1, each new level-l
//! sample being paired with the stored positions (per rod) of the earlier
//! level-l samples that are time origins. No coarse-graining
//! (block-averaged positions) is used, so there is no bias: the result at
//! each lag equals the O(T^2) average over its origins.
//!
//! Origins: with an origin spacing of s samples, the origins of level l
//! are the multiples of m^l ceil(s / m^l) samples, i.e. every level-l
//! sample once m^l >= s (the plain scheme, s = 1), and every ceil(s/m^l)-th
//! below. Consecutive origins much closer than the velocity correlation
//! time (the mean free time, or the bath's time if shorter) carry nearly
//! the same information, so a spacing of a small fraction of it costs no
//! statistics worth having but removes most of the work: the finest
//! levels, which dominate it, pair every sample with m - 1 stored ones.
//! Memory N ceil(J_l / ceil(s/m^l)) at level l, J_l = min(m-1, (T-1)/m^l)
//! for T samples (no lag longer than the run is stored), N (m-1) at most,
//! so N (m-1) more per factor m of run length; work
//! about N (m-1) sum_l 1/max(m^l, s) per sample.
//!
//! Errors: a (origin, end) pair belongs to the block of the run where it
//! ends. For lag t the blocks are merged into groups of g = ceil(t / t_block)
//! consecutive blocks (from the end of the run backwards), so that each
//! group is at least as long as the lag and the estimates of different
//! groups share little of the trajectory; the standard error is the
//! delete-one-group jackknife of the ratio (sum of squared displacements) /
//! (number of origins) over groups that have origins. It is NaN when fewer
//! than [`MIN_ERROR_GROUPS`] groups have origins (lags above about a fifth
//! of the run with 32 blocks): with so few groups the error of the error
//! is itself of order one, and a single run cannot tell it. Rods' spread is not used: in
//! single file neighbouring rods move together, so it would underestimate.
//! In single file R(t) at lag t is carried by density modes of wavelength
//! ~ sqrt(D t), which relax in ~ t themselves: the error at long lags is
//! only as good as the run is long against them, and a lattice start biases
//! long lags low until the warm-up exceeds the lag (see
//! [`super::StructureFactor`]).

use super::{correlator_levels, positive_steps, Context, Describe, MemoryTerm, Options};
use super::{Layout, Observer, StepInfo};
use crate::observables::TableKind;
use crate::params::Params;
use crate::report::{Report, Table};
use crate::rules::ParamError;
use crate::state::State;
use crate::stats::jackknife;
use serde::{Deserialize, Serialize};

/// Fewest groups of blocks behind a reported MSD standard error.
pub const MIN_ERROR_GROUPS: usize = 4;

/// Multiple-tau ("order-n", exact) mean-square displacement.
///
/// Table `msd`: `t` \[time\], `msd` \[length^2\], `stderr`, `n_origins` (time
/// origins at that lag, each averaged over all rods), `error_groups`
/// (groups of blocks behind the stderr).
#[derive(Debug, Clone)]
pub struct Msd {
    n: usize,
    base: usize,
    levels: usize,
    every: u64,
    /// Requested origin spacing s [samples].
    spacing: u64,
    dt: f64,
    blocks: usize,
    steps_per_block: u64,
    /// Per level: level-l samples between origins, ceil(s / m^l).
    stride: Vec<u64>,
    /// Per level: ring of the last stored origins, slot-major (slot * N + rod).
    hist: Vec<Vec<f64>>,
    /// Per level: next slot to write and number of filled slots.
    head: Vec<usize>,
    filled: Vec<usize>,
    /// Samples taken so far.
    samples: u64,
    /// Per (level, j) and block: sum of (1/N) sum_i dx_i^2, and origins.
    sums: Vec<f64>,
    counts: Vec<u64>,
}

/// sum_i (a_i - b_i)^2, eight rods at a time into eight independent
/// accumulators (vectorises and hides the latency of the additions).
#[inline]
fn squared_distance(a: &[f64], b: &[f64]) -> f64 {
    let mut acc = [0.0f64; 8];
    let (ca, cb) = (a.chunks_exact(8), b.chunks_exact(8));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        let x: &[f64; 8] = x.try_into().unwrap();
        let y: &[f64; 8] = y.try_into().unwrap();
        for k in 0..8 {
            let d = x[k] - y[k];
            acc[k] += d * d;
        }
    }
    let mut s = acc.iter().sum::<f64>();
    for (x, y) in ra.iter().zip(rb) {
        let d = x - y;
        s += d * d;
    }
    s
}

impl Msd {
    /// For `n` rods; level base `base` (m >= 2); a sample every `every`
    /// bath steps; every sample is a time origin at every level. Enough
    /// levels are made to reach the run length.
    pub fn new(layout: &Layout, n: usize, base: usize, every: u64) -> Self {
        Self::with_origin_spacing(layout, n, base, every, 1)
    }

    /// As [`Msd::new`], with time origins at least `spacing` samples apart
    /// (>= 1): level l takes its origins every m^l ceil(spacing / m^l)
    /// samples (see the module documentation). The lags are the same for
    /// any spacing; `spacing = 1` is [`Msd::new`].
    pub fn with_origin_spacing(
        layout: &Layout,
        n: usize,
        base: usize,
        every: u64,
        spacing: u64,
    ) -> Self {
        assert!(base >= 2 && every > 0 && n > 0 && spacing > 0);
        let samples = layout.production_steps().div_ceil(every);
        // Smallest number of levels whose longest lag (m-1) m^(L-1) covers
        // samples - 1.
        let mut levels = 1;
        let mut longest = (base - 1) as u64;
        while longest < samples.saturating_sub(1) {
            levels += 1;
            longest = longest.saturating_mul(base as u64);
        }
        let mut stride = Vec::with_capacity(levels);
        let mut scale = 1u64;
        for _ in 0..levels {
            stride.push(spacing.div_ceil(scale));
            scale = scale.saturating_mul(base as u64);
        }
        // Level l stores the origins of its lags j m^l, j <= J_l, where
        // J_l = min(m - 1, (samples - 1)/m^l) (no longer lag fits in the
        // run): with origins k apart, ceil(J_l/k) of them (at least 1).
        // Only the top levels of a run hold fewer than m - 1.
        let mut scale = 1u64;
        let hist = stride
            .iter()
            .map(|&k| {
                let longest = ((base - 1) as u64).min(samples.saturating_sub(1) / scale);
                scale = scale.saturating_mul(base as u64);
                vec![0.0; n * longest.div_ceil(k).max(1) as usize]
            })
            .collect();
        let width = levels * (base - 1);
        Self {
            n,
            base,
            levels,
            every,
            spacing,
            dt: layout.dt,
            blocks: layout.blocks,
            steps_per_block: layout.steps_per_block,
            stride,
            hist,
            head: vec![0; levels],
            filled: vec![0; levels],
            samples: 0,
            sums: vec![0.0; width * layout.blocks],
            counts: vec![0; width * layout.blocks],
        }
    }

    /// Bath steps between samples (the shortest lag).
    pub fn every(&self) -> u64 {
        self.every
    }

    /// Requested spacing of the time origins \[samples\].
    pub fn origin_spacing(&self) -> u64 {
        self.spacing
    }

    /// Lags j m^l (in samples) in increasing order, with their (level, j).
    fn lags(&self) -> Vec<(usize, usize, u64)> {
        let mut out = Vec::with_capacity(self.levels * (self.base - 1));
        let mut scale = 1u64;
        for l in 0..self.levels {
            for j in 1..self.base {
                out.push((l, j, j as u64 * scale));
            }
            scale = scale.saturating_mul(self.base as u64);
        }
        out
    }

    /// Number of levels in use.
    pub fn levels(&self) -> usize {
        self.levels
    }
}

impl Observer for Msd {
    crate::accumulators!(hist, head, filled, samples, sums, counts);

    fn name(&self) -> &str {
        "msd"
    }

    fn observe(&mut self, state: &State, step: &StepInfo) {
        if !step.step.is_multiple_of(self.every) {
            return;
        }
        let c = self.samples;
        self.samples += 1;
        let n = self.n;
        let slots = self.base - 1;
        let inv_n = 1.0 / n as f64;
        let mut scale = 1u64;
        for l in 0..self.levels {
            if !c.is_multiple_of(scale) {
                break;
            }
            // Level-l sample q; origins are the level-l samples that are
            // multiples of k, the newest `filled` of them stored, newest
            // last. The newest stored one is j0 = (q-1) mod k + 1 level-l
            // samples back, the next ones k, 2k, ... further.
            let q = c / scale;
            let k = self.stride[l];
            let hist = &mut self.hist[l];
            let cap = hist.len() / n;
            let head = self.head[l];
            if q > 0 {
                let mut j = ((q - 1) % k + 1) as usize;
                for i in 0..self.filled[l] {
                    if j > slots {
                        break;
                    }
                    let slot = (head + cap - 1 - i) % cap;
                    let d2 = squared_distance(&state.x, &hist[slot * n..(slot + 1) * n]);
                    let idx = (l * slots + j - 1) * self.blocks + step.block;
                    self.sums[idx] += d2 * inv_n;
                    self.counts[idx] += 1;
                    j = j.saturating_add(k as usize);
                }
            }
            if q.is_multiple_of(k) {
                hist[head * n..(head + 1) * n].copy_from_slice(&state.x);
                self.head[l] = (head + 1) % cap;
                self.filled[l] = (self.filled[l] + 1).min(cap);
            }
            scale = scale.saturating_mul(self.base as u64);
        }
    }

    fn report(&self, _p: &Params, _layout: &Layout) -> Report {
        let slots = self.base - 1;
        let (mut t, mut msd, mut err, mut origins, mut groups) =
            (vec![], vec![], vec![], vec![], vec![]);
        for (l, j, lag) in self.lags() {
            let row = (l * slots + j - 1) * self.blocks;
            let sums = &self.sums[row..row + self.blocks];
            let counts = &self.counts[row..row + self.blocks];
            let total: u64 = counts.iter().sum();
            if total == 0 {
                continue;
            }
            let lag_steps = lag * self.every;
            let g = (lag_steps.div_ceil(self.steps_per_block) as usize).clamp(1, self.blocks);
            let mut grouped: Vec<Vec<f64>> = Vec::new();
            let mut end = self.blocks;
            while end > 0 {
                let start = end.saturating_sub(g);
                let s: f64 = sums[start..end].iter().sum();
                let c: u64 = counts[start..end].iter().sum();
                if c > 0 {
                    grouped.push(vec![s, c as f64]);
                }
                end = start;
            }
            let value = sums.iter().sum::<f64>() / total as f64;
            let stderr = if grouped.len() >= MIN_ERROR_GROUPS {
                jackknife(&grouped, |m| m[0] / m[1]).stderr
            } else {
                f64::NAN
            };
            t.push(lag_steps as f64 * self.dt);
            msd.push(value);
            err.push(stderr);
            origins.push(total as f64);
            groups.push(grouped.len() as f64);
        }
        let mut r = Report::default();
        r.push_table(Table::new(
            TableKind::Msd,
            vec![t, msd, err, origins, groups],
        ));
        r
    }
}

/// The options of the MSD (also the lags, sampling and origins of the
/// VACF, [`super::Vacf`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MsdOptions {
    /// Base m of the multiple-tau MSD: level l keeps positions every m^l
    /// samples, and gives lags j m^l samples, j = 1..m-1. Default 8.
    pub msd_base: usize,
    /// Bath steps between the finest MSD samples (the shortest lag). Default 1.
    pub msd_every: u64,
    /// Least bath steps between the MSD's time origins: lags j m^l samples
    /// use origins every m^l ceil(s/m^l) samples, s = `msd_origin_every` /
    /// `msd_every` rounded up (every sample once m^l >= s). The lags are the
    /// same for any value; 1 takes every sample as an origin at every lag.
    /// Default (None): t_v/20, at least 1, with t_v the smaller of tau_c
    /// and the bath's time 1/gamma or 1/nu ([`super::Scales::velocity_time`]; 13
    /// bath steps at the paper point, where t_v = tau_c = 0.8): origins
    /// much closer than the velocity correlation time add nothing (at the
    /// paper point every error bar is the same within 0.5% as with every
    /// sample an origin), and the finest levels, pairing every sample with
    /// m - 1 stored ones, would otherwise be most of the observers' cost.
    pub msd_origin_every: Option<u64>,
}

impl Default for MsdOptions {
    fn default() -> Self {
        Self {
            msd_base: 8,
            msd_every: 1,
            msd_origin_every: None,
        }
    }
}

/// Default spacing of the MSD's time origins in units of
/// [`Scales::velocity_time`].
const MSD_ORIGIN_SPACING: f64 = 0.05;

impl Options for MsdOptions {
    fn validate(&self) -> Result<(), ParamError> {
        positive_steps("msd_every", Some(self.msd_every))?;
        positive_steps("msd_origin_every", self.msd_origin_every)?;
        if self.msd_base < 2 {
            return Err(ParamError::new(
                "msd_base",
                format!("must be >= 2, got {}", self.msd_base),
            ));
        }
        Ok(())
    }
}

impl MsdOptions {
    /// The spacing of the time origins in samples (`msd_origin_every`, or
    /// its default, over `msd_every`, rounded up).
    pub fn origin_spacing(&self, cx: &Context) -> u64 {
        self.msd_origin_every
            .unwrap_or_else(|| cx.steps_for(MSD_ORIGIN_SPACING * cx.scales.velocity_time))
            .div_ceil(self.msd_every)
    }

    /// The memory of one multiple-tau history of N rods at these options:
    /// per-rod history (sized by `n`, or by the base when it is far above
    /// its default) and the per-block sums of `rows_extra` + its lags.
    pub(crate) fn memory(
        &self,
        cx: &Context,
        what: &'static str,
        rows_extra: f64,
        out: &mut Vec<MemoryTerm>,
    ) {
        let n = cx.params.n as f64;
        let blocks = cx.layout.blocks as f64;
        let production = cx.layout.production_steps() as f64;
        let base = self.msd_base as f64;
        let samples = (production / self.msd_every.max(1) as f64).max(1.0);
        let rows = correlator_levels(samples, base) * (base - 1.0);
        let history = if self.msd_base > 64 {
            "observers.msd_base"
        } else {
            "n"
        };
        out.push(MemoryTerm::new(history, what, 8.0 * n * rows));
        out.push(MemoryTerm::new(
            "observers.msd_base",
            what,
            16.0 * (rows + rows_extra) * blocks,
        ));
    }
}

impl Describe for Msd {
    const NAME: &'static str = "msd";
    type Options = MsdOptions;
    fn memory(o: &MsdOptions, cx: &Context, out: &mut Vec<MemoryTerm>) {
        o.memory(cx, Self::NAME, 0.0, out);
    }
    fn build(o: &MsdOptions, cx: &Context) -> Option<Box<dyn Observer + Send>> {
        Some(Box::new(Msd::with_origin_spacing(
            cx.layout,
            cx.params.n,
            o.msd_base,
            o.msd_every,
            o.origin_spacing(cx),
        )))
    }
}
