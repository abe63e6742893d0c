//! An exact multiple-tau time correlator with block-resolved sums, shared
//! by the mean-square displacement ([`super::Msd`]), the velocity
//! autocorrelation ([`super::Vacf`]) and the intermediate scattering
//! function ([`super::Scattering`]).
//!
//! Each sample is a vector of `width` numbers (the N unwrapped positions,
//! the N velocities, or the real and imaginary parts of a few density
//! modes). A pair function maps (sample now, sample at a time origin) to
//! `channels` numbers (for the MSD one: (1/N) sum_i (x_i(t) - x_i(0))^2;
//! for the VACF one: (1/N) sum_i v_i(t) v_i(0); for F(k,t) one per mode:
//! Re rho_k(t) rho_k(0)^* / N); the correlator sums them per lag and per
//! block of the run.
//!
//! Scheme: the "order-n" algorithm of Frenkel & Smit (Understanding
//! Molecular Simulation, 2nd ed., §4.4.2, Algorithm 9), kept exact: level
//! l works on every m^l-th sample and gives the lags j m^l samples,
//! j = 1..m-1, pairing each new level-l sample with the stored level-l
//! samples that are time origins. Nothing is coarse-grained (no
//! block-averaged samples), so every lag's sum equals the O(T^2) sum over
//! its origins. With lag 0 ([`MultipleTau::new`]) every sample is also
//! paired with itself; [`MultipleTau::without_lag_zero`] leaves that out.
//!
//! Origins: with an origin spacing of s samples, the origins of level l
//! are the multiples of m^l ceil(s / m^l) samples, i.e. every level-l
//! sample once m^l >= s (the plain scheme, s = 1), and every
//! ceil(s/m^l)-th below. The lags do not depend on s. Memory: `width`
//! ceil(J_l / ceil(s/m^l)) numbers at level l, J_l = min(m-1, (T-1)/m^l)
//! for T samples (no lag longer than the run is stored), so `width` (m-1)
//! more per factor m of run length; work about (m-1) sum_l 1/max(m^l, s)
//! pairs per sample.
//!
//! Errors: a pair belongs to the block of the run where it ends; for lag
//! t the blocks are merged, from the end of the run backwards, into
//! groups of g = ceil(t/t_block) consecutive blocks (each group at least
//! as long as the lag, so that different groups share little of the
//! trajectory), and an estimate's error is the delete-one-group jackknife
//! over the groups that hold pairs; NaN with fewer than
//! [`MIN_ERROR_GROUPS`] groups (with so few the error of the error is
//! itself of order one).

use super::{Layout, RestoreError};
use crate::stats::{jackknife, Estimate};

/// Fewest groups of blocks behind a reported standard error.
pub const MIN_ERROR_GROUPS: usize = 4;

/// One lag of a [`MultipleTau`]: its length in samples and the index of
/// its sums.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Lag {
    /// Lag in samples (0 for the equal-time row).
    pub samples: u64,
    /// Row of the lag in the sums (0 = lag 0).
    row: usize,
}

/// Exact multiple-tau correlator (see the module documentation). An
/// observer's checkpoint holds what [`MultipleTau::save`] writes.
#[derive(Debug, Clone)]
pub struct MultipleTau {
    width: usize,
    channels: usize,
    base: usize,
    levels: usize,
    every: u64,
    dt: f64,
    blocks: usize,
    steps_per_block: u64,
    /// Row of lag m^0 = 1 sample: 1 with a lag-0 row, 0 without.
    first: usize,
    /// Per level: level-l samples between origins, ceil(s / m^l).
    stride: Vec<u64>,
    /// Per level: ring of the last stored origins, slot-major (slot *
    /// width + element).
    hist: Vec<Vec<f64>>,
    /// Per level: next slot to write and number of filled slots.
    head: Vec<usize>,
    filled: Vec<usize>,
    /// Samples taken so far.
    samples: u64,
    /// (row * channels + channel) * blocks + block; row 0 is lag 0 (if
    /// kept), row first + l (m-1) + j - 1 is lag j m^l.
    sums: Vec<f64>,
    /// row * blocks + block: pairs summed.
    counts: Vec<u64>,
    scratch: Vec<f64>,
}

impl MultipleTau {
    /// Samples of `width` numbers, `channels` outputs per pair, level base
    /// `base` (>= 2), a sample every `every` bath steps, time origins at
    /// least `spacing` (>= 1) samples apart, lag 0 included. Enough levels
    /// are made to reach the run's length.
    pub fn new(
        layout: &Layout,
        width: usize,
        channels: usize,
        base: usize,
        every: u64,
        spacing: u64,
    ) -> Self {
        Self::build(layout, width, channels, base, every, spacing, true)
    }

    /// As [`MultipleTau::new`] without lag 0 (a sample is not paired with
    /// itself): the lags start at one sample.
    pub fn without_lag_zero(
        layout: &Layout,
        width: usize,
        channels: usize,
        base: usize,
        every: u64,
        spacing: u64,
    ) -> Self {
        Self::build(layout, width, channels, base, every, spacing, false)
    }

    fn build(
        layout: &Layout,
        width: usize,
        channels: usize,
        base: usize,
        every: u64,
        spacing: u64,
        lag_zero: bool,
    ) -> Self {
        assert!(base >= 2 && every > 0 && width > 0 && channels > 0 && spacing > 0);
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
        let mut hist = Vec::with_capacity(levels);
        let mut scale = 1u64;
        for _ in 0..levels {
            // Level l stores the origins of its lags j m^l, j <= J_l: with
            // origins k apart, ceil(J_l/k) of them (at least 1).
            let k = spacing.div_ceil(scale);
            let longest = ((base - 1) as u64).min(samples.saturating_sub(1) / scale);
            stride.push(k);
            hist.push(vec![0.0; width * longest.div_ceil(k).max(1) as usize]);
            scale = scale.saturating_mul(base as u64);
        }
        let first = usize::from(lag_zero);
        let rows = first + levels * (base - 1);
        Self {
            width,
            channels,
            base,
            levels,
            every,
            dt: layout.dt,
            blocks: layout.blocks,
            steps_per_block: layout.steps_per_block,
            first,
            stride,
            hist,
            head: vec![0; levels],
            filled: vec![0; levels],
            samples: 0,
            sums: vec![0.0; rows * channels * layout.blocks],
            counts: vec![0; rows * layout.blocks],
            scratch: vec![0.0; channels],
        }
    }

    /// Bath steps between samples (the shortest non-zero lag).
    pub fn every(&self) -> u64 {
        self.every
    }

    /// Requested spacing of the time origins \[samples\] (the level-0
    /// stride).
    pub fn origin_spacing(&self) -> u64 {
        self.stride[0]
    }

    /// Number of levels.
    pub fn levels(&self) -> usize {
        self.levels
    }

    /// The run's accumulators as bytes ([`super::save_state`]): the stored
    /// origins with their ring positions, the number of samples, the sums
    /// and the pair counts. The configuration is the constructor's.
    pub fn save(&self) -> Vec<u8> {
        super::save_state(&(
            &self.hist,
            &self.head,
            &self.filled,
            &self.samples,
            &self.sums,
            &self.counts,
        ))
    }

    /// Take back what [`MultipleTau::save`] wrote, into a correlator built
    /// by the same constructor with the same arguments; accumulators of
    /// another shape are refused.
    pub fn restore(&mut self, bytes: &[u8]) -> Result<(), RestoreError> {
        type Saved = (
            Vec<Vec<f64>>,
            Vec<usize>,
            Vec<usize>,
            u64,
            Vec<f64>,
            Vec<u64>,
        );
        let (hist, head, filled, samples, sums, counts): Saved = super::restore_state(bytes)?;
        let same_rings = hist.len() == self.levels
            && head.len() == self.levels
            && filled.len() == self.levels
            && hist.iter().zip(&self.hist).all(|(a, b)| a.len() == b.len())
            && hist
                .iter()
                .zip(head.iter().zip(&filled))
                .all(|(h, (&at, &n))| at < h.len() / self.width && n <= h.len() / self.width);
        if !same_rings || sums.len() != self.sums.len() || counts.len() != self.counts.len() {
            return Err(RestoreError(
                "correlator accumulators of another shape (lags, origins or blocks)".into(),
            ));
        }
        (self.hist, self.head, self.filled) = (hist, head, filled);
        (self.samples, self.sums, self.counts) = (samples, sums, counts);
        Ok(())
    }

    /// Whether production step `step` is a sampling step.
    #[inline]
    pub fn samples_at(&self, step: u64) -> bool {
        step.is_multiple_of(self.every)
    }

    /// Add one sample (taken in `block`); `pair(now, origin, out)` writes
    /// the `channels` outputs of a pair into `out` (zeroed before).
    pub fn push(
        &mut self,
        sample: &[f64],
        block: usize,
        mut pair: impl FnMut(&[f64], &[f64], &mut [f64]),
    ) {
        assert_eq!(sample.len(), self.width, "sample of the wrong width");
        let (w, ch, nb) = (self.width, self.channels, self.blocks);
        let slots = self.base - 1;
        let c = self.samples;
        self.samples += 1;
        let mut scratch = std::mem::take(&mut self.scratch);
        let add = |sums: &mut [f64], counts: &mut [u64], row: usize, out: &[f64]| {
            for (q, o) in out.iter().enumerate() {
                sums[(row * ch + q) * nb + block] += o;
            }
            counts[row * nb + block] += 1;
        };
        if self.first == 1 {
            scratch.fill(0.0);
            pair(sample, sample, &mut scratch);
            add(&mut self.sums, &mut self.counts, 0, &scratch);
        }
        let mut scale = 1u64;
        for l in 0..self.levels {
            if !c.is_multiple_of(scale) {
                break;
            }
            // Level-l sample q; origins are the level-l samples that are
            // multiples of k, the newest `filled` of them stored, newest
            // last.
            let q = c / scale;
            let k = self.stride[l];
            let hist = &mut self.hist[l];
            let cap = hist.len() / w;
            let head = self.head[l];
            if q > 0 {
                // The newest stored origin is (q-1) mod k + 1 level-l
                // samples back, the next ones k, 2k, ... further.
                let mut j = ((q - 1) % k + 1) as usize;
                for i in 0..self.filled[l] {
                    if j > slots {
                        break;
                    }
                    let slot = (head + cap - 1 - i) % cap;
                    scratch.fill(0.0);
                    pair(sample, &hist[slot * w..(slot + 1) * w], &mut scratch);
                    add(
                        &mut self.sums,
                        &mut self.counts,
                        self.first + l * slots + j - 1,
                        &scratch,
                    );
                    j = j.saturating_add(k as usize);
                }
            }
            if q.is_multiple_of(k) {
                hist[head * w..(head + 1) * w].copy_from_slice(sample);
                self.head[l] = (head + 1) % cap;
                self.filled[l] = (self.filled[l] + 1).min(cap);
            }
            scale = scale.saturating_mul(self.base as u64);
        }
        self.scratch = scratch;
    }

    /// The lags that hold pairs in increasing order (lag 0 first, if
    /// kept).
    pub fn lags(&self) -> Vec<Lag> {
        let mut out = Vec::with_capacity(self.first + self.levels * (self.base - 1));
        if self.first == 1 {
            out.push(Lag { samples: 0, row: 0 });
        }
        let mut scale = 1u64;
        for l in 0..self.levels {
            for j in 1..self.base {
                out.push(Lag {
                    samples: j as u64 * scale,
                    row: self.first + l * (self.base - 1) + j - 1,
                });
            }
            scale = scale.saturating_mul(self.base as u64);
        }
        out.retain(|lag| self.pairs(*lag) > 0);
        out
    }

    /// Lag length \[time\].
    pub fn time(&self, lag: Lag) -> f64 {
        (lag.samples * self.every) as f64 * self.dt
    }

    /// Pairs (time origins) summed at `lag`.
    pub fn pairs(&self, lag: Lag) -> u64 {
        let nb = self.blocks;
        self.counts[lag.row * nb..(lag.row + 1) * nb].iter().sum()
    }

    /// Mean of `channel` at `lag` over all its pairs.
    pub fn mean(&self, lag: Lag, channel: usize) -> f64 {
        let nb = self.blocks;
        let i = (lag.row * self.channels + channel) * nb;
        self.sums[i..i + nb].iter().sum::<f64>() / self.pairs(lag) as f64
    }

    /// Blocks per error group for lags up to `longest` samples:
    /// ceil(longest / t_block), within 1..=blocks.
    pub fn group_size(&self, longest: u64) -> usize {
        ((longest * self.every).div_ceil(self.steps_per_block) as usize).clamp(1, self.blocks)
    }

    /// Per group of `g` consecutive blocks (from the end of the run
    /// backwards), for each of `lags` in turn: the sum of each of
    /// `channels` and the number of pairs. Groups without any pair are
    /// left out; also returns how many groups hold pairs of every lag.
    pub fn grouped(&self, lags: &[Lag], channels: &[usize], g: usize) -> (Vec<Vec<f64>>, usize) {
        let nb = self.blocks;
        let mut out = Vec::new();
        let mut full = 0;
        let mut end = nb;
        while end > 0 {
            let start = end.saturating_sub(g);
            let mut row = Vec::with_capacity(lags.len() * (channels.len() + 1));
            let (mut complete, mut any) = (true, false);
            for lag in lags {
                for &q in channels {
                    let i = (lag.row * self.channels + q) * nb;
                    row.push(self.sums[i + start..i + end].iter().sum::<f64>());
                }
                let c: u64 = self.counts[lag.row * nb + start..lag.row * nb + end]
                    .iter()
                    .sum();
                complete &= c > 0;
                any |= c > 0;
                row.push(c as f64);
            }
            if any {
                out.push(row);
            }
            full += complete as usize;
            end = start;
        }
        (out, full)
    }

    /// f of the per-lag channel means, with its delete-one-group jackknife
    /// error over groups sized for the longest of `lags`. f gets, for each
    /// lag in turn, the means of `channels` (lag-major). Also returns the
    /// number of groups that hold pairs of every lag; the error is NaN
    /// when that is below [`MIN_ERROR_GROUPS`].
    pub fn estimate(
        &self,
        lags: &[Lag],
        channels: &[usize],
        f: impl Fn(&[f64]) -> f64,
    ) -> (Estimate, usize) {
        let longest = lags.iter().map(|l| l.samples).max().unwrap_or(0);
        let (groups, full) = self.grouped(lags, channels, self.group_size(longest));
        let per = channels.len() + 1;
        let means = |row: &[f64]| -> Vec<f64> {
            row.chunks_exact(per)
                .flat_map(|c| {
                    let n = c[per - 1];
                    c[..per - 1].iter().map(move |s| s / n)
                })
                .collect()
        };
        if groups.is_empty() {
            return (Estimate::new(f64::NAN, f64::NAN), 0);
        }
        let est = jackknife(&groups, |m| f(&means(m)));
        let stderr = if full >= MIN_ERROR_GROUPS {
            est.stderr
        } else {
            f64::NAN
        };
        (Estimate::new(est.mean, stderr), full)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::rngs::StdRng;
    use rand::{Rng, SeedableRng};

    const WIDTH: usize = 7;

    fn layout() -> Layout {
        Layout {
            dt: 0.01,
            warmup_steps: 0,
            blocks: 5,
            steps_per_block: 37,
        }
    }

    /// Two channels: (1/W) sum (a - b)^2 and (1/W) sum a b.
    fn pair(a: &[f64], b: &[f64], out: &mut [f64]) {
        for (x, y) in a.iter().zip(b) {
            out[0] += (x - y) * (x - y) / WIDTH as f64;
            out[1] += x * y / WIDTH as f64;
        }
    }

    /// A random sample for every production step.
    fn samples(seed: u64) -> Vec<Vec<f64>> {
        let mut rng = StdRng::seed_from_u64(seed);
        (0..layout().production_steps())
            .map(|_| (0..WIDTH).map(|_| rng.random::<f64>()).collect())
            .collect()
    }

    fn feed(c: &mut MultipleTau, samples: &[Vec<f64>], steps: std::ops::Range<usize>) {
        let lay = layout();
        for s in steps {
            if c.samples_at(s as u64) {
                c.push(&samples[s], lay.block_of(s as u64), pair);
            }
        }
    }

    /// Every reported number of `c` at each of its lags, as bits.
    fn fingerprint(c: &MultipleTau) -> Vec<(u64, u64, u64, u64, u64)> {
        c.lags()
            .into_iter()
            .map(|lag| {
                let (e, groups) = c.estimate(&[lag], &[0, 1], |m| m[0] / m[1]);
                (
                    c.time(lag).to_bits(),
                    c.pairs(lag),
                    c.mean(lag, 1).to_bits(),
                    e.stderr.to_bits(),
                    groups as u64,
                )
            })
            .collect()
    }

    #[test]
    fn without_lag_zero_keeps_every_other_lag_bit_for_bit() {
        let (lay, x) = (layout(), samples(1));
        let mut with = MultipleTau::new(&lay, WIDTH, 2, 3, 2, 5);
        let mut without = MultipleTau::without_lag_zero(&lay, WIDTH, 2, 3, 2, 5);
        feed(&mut with, &x, 0..x.len());
        feed(&mut without, &x, 0..x.len());
        assert_eq!(with.lags()[0].samples, 0);
        assert_eq!(without.lags()[0].samples, 1);
        let (a, b) = (fingerprint(&with), fingerprint(&without));
        assert!(b.len() > 5);
        assert_eq!(a[1..], b[..]);
    }

    #[test]
    fn restore_continues_bit_for_bit_and_refuses_other_shapes() {
        let (lay, x) = (layout(), samples(2));
        for lag_zero in [true, false] {
            let make = |base| {
                if lag_zero {
                    MultipleTau::new(&lay, WIDTH, 2, base, 1, 3)
                } else {
                    MultipleTau::without_lag_zero(&lay, WIDTH, 2, base, 1, 3)
                }
            };
            let mut whole = make(4);
            feed(&mut whole, &x, 0..x.len());
            let mut first = make(4);
            feed(&mut first, &x, 0..70);
            let bytes = first.save();
            let mut resumed = make(4);
            resumed.restore(&bytes).unwrap();
            feed(&mut resumed, &x, 70..x.len());
            assert_eq!(fingerprint(&whole), fingerprint(&resumed));
            assert!(make(3).restore(&bytes).is_err());
            let mut other = if lag_zero {
                MultipleTau::without_lag_zero(&lay, WIDTH, 2, 4, 1, 3)
            } else {
                MultipleTau::new(&lay, WIDTH, 2, 4, 1, 3)
            };
            assert!(other.restore(&bytes).is_err());
        }
    }
}
