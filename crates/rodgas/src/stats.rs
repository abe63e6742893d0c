//! Block averages, jackknife errors and blocked histograms.
//!
//! A production run is cut into B blocks of equal length (B = 32 by
//! default). Every scalar is the mean over blocks with the standard error of
//! the mean of the B block values; ratios and other non-linear functions of
//! means get a delete-one-block jackknife error (Efron & Stein 1981; see
//! Flyvbjerg & Petersen, J. Chem. Phys. 91, 461 (1989) for block averaging).
//! Blocks much longer than the correlation time make the error honest.

use serde::{Deserialize, Serialize};

/// A mean and its standard error, in the units of the quantity.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Estimate {
    pub mean: f64,
    pub stderr: f64,
}

impl Estimate {
    pub fn new(mean: f64, stderr: f64) -> Self {
        Self { mean, stderr }
    }

    /// z-score of the difference to a reference value.
    pub fn z(&self, reference: f64) -> f64 {
        (self.mean - reference) / self.stderr
    }

    /// Mean and standard error of the mean of independent values.
    pub fn of_samples(values: &[f64]) -> Self {
        let b = values.len() as f64;
        if values.is_empty() {
            return Self::new(f64::NAN, f64::NAN);
        }
        let mean = values.iter().sum::<f64>() / b;
        if values.len() < 2 {
            return Self::new(mean, f64::NAN);
        }
        let var = values.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (b - 1.0);
        Self::new(mean, (var / b).sqrt())
    }
}

/// Block means of several time series sampled together.
#[derive(Debug, Clone)]
pub struct BlockAverager {
    width: usize,
    sums: Vec<f64>,
    count: Vec<u64>,
}

impl BlockAverager {
    /// `width` series, `n_blocks` blocks.
    pub fn new(width: usize, n_blocks: usize) -> Self {
        Self {
            width,
            sums: vec![0.0; width * n_blocks],
            count: vec![0; n_blocks],
        }
    }

    pub fn n_blocks(&self) -> usize {
        self.count.len()
    }

    /// Add one sample of every series to block `block`.
    #[inline]
    pub fn push(&mut self, block: usize, values: &[f64]) {
        debug_assert_eq!(values.len(), self.width);
        let row = &mut self.sums[block * self.width..(block + 1) * self.width];
        for (s, v) in row.iter_mut().zip(values) {
            *s += v;
        }
        self.count[block] += 1;
    }

    /// Means of every series in each non-empty block.
    pub fn block_means(&self) -> Vec<Vec<f64>> {
        self.count
            .iter()
            .enumerate()
            .filter(|(_, &c)| c > 0)
            .map(|(b, &c)| {
                self.sums[b * self.width..(b + 1) * self.width]
                    .iter()
                    .map(|s| s / c as f64)
                    .collect()
            })
            .collect()
    }

    /// Mean of series `j` with the standard error over blocks.
    pub fn mean(&self, j: usize) -> Estimate {
        let vals: Vec<f64> = self.block_means().iter().map(|m| m[j]).collect();
        Estimate::of_samples(&vals)
    }

    /// A function of the series means, with a delete-one-block jackknife error.
    pub fn jackknife(&self, f: impl Fn(&[f64]) -> f64) -> Estimate {
        jackknife(&self.block_means(), f)
    }
}

/// Jackknife over blocks: `blocks[b][j]` is the mean of series j in block b
/// (blocks of equal weight); returns f(overall means) and its jackknife error.
pub fn jackknife(blocks: &[Vec<f64>], f: impl Fn(&[f64]) -> f64) -> Estimate {
    let b = blocks.len();
    if b == 0 {
        return Estimate::new(f64::NAN, f64::NAN);
    }
    let width = blocks[0].len();
    let total: Vec<f64> = (0..width)
        .map(|j| blocks.iter().map(|m| m[j]).sum::<f64>())
        .collect();
    let full: Vec<f64> = total.iter().map(|t| t / b as f64).collect();
    let value = f(&full);
    if b < 2 {
        return Estimate::new(value, f64::NAN);
    }
    let mut leave = vec![0.0; width];
    let loo: Vec<f64> = blocks
        .iter()
        .map(|m| {
            for j in 0..width {
                leave[j] = (total[j] - m[j]) / (b - 1) as f64;
            }
            f(&leave)
        })
        .collect();
    let mean_loo = loo.iter().sum::<f64>() / b as f64;
    let var = loo.iter().map(|x| (x - mean_loo).powi(2)).sum::<f64>() * (b - 1) as f64 / b as f64;
    Estimate::new(value, var.sqrt())
}

/// A histogram kept per block, so that each bin's density gets an error.
#[derive(Debug, Clone)]
pub struct BlockedHistogram {
    lo: f64,
    hi: f64,
    bins: usize,
    counts: Vec<f64>,
    totals: Vec<f64>,
    inv_width: f64,
}

/// A finished histogram: bin centres, density and its standard error, plus
/// the fraction of entries that fell outside the range.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Density {
    pub centers: Vec<f64>,
    pub density: Vec<f64>,
    pub stderr: Vec<f64>,
    pub outside_fraction: f64,
}

impl BlockedHistogram {
    pub fn new(lo: f64, hi: f64, bins: usize, n_blocks: usize) -> Self {
        assert!(hi > lo && bins > 0);
        Self {
            lo,
            hi,
            bins,
            counts: vec![0.0; bins * n_blocks],
            totals: vec![0.0; n_blocks],
            inv_width: bins as f64 / (hi - lo),
        }
    }

    pub fn range(&self) -> (f64, f64) {
        (self.lo, self.hi)
    }

    pub fn bins(&self) -> usize {
        self.bins
    }

    /// Add one entry with weight `w` to block `block`. Entries outside
    /// [lo, hi) count towards the normalisation but not to any bin.
    #[inline]
    pub fn add(&mut self, block: usize, x: f64, w: f64) {
        self.totals[block] += w;
        let f = (x - self.lo) * self.inv_width;
        if f >= 0.0 && f < self.bins as f64 {
            self.counts[block * self.bins + f as usize] += w;
        }
    }

    /// Probability density per bin (normalised by all entries, including
    /// those outside the range), mean over blocks and standard error.
    pub fn finish(&self) -> Density {
        let width = (self.hi - self.lo) / self.bins as f64;
        let used: Vec<usize> = (0..self.totals.len())
            .filter(|&b| self.totals[b] > 0.0)
            .collect();
        let mut density = vec![0.0; self.bins];
        let mut stderr = vec![0.0; self.bins];
        for k in 0..self.bins {
            let vals: Vec<f64> = used
                .iter()
                .map(|&b| self.counts[b * self.bins + k] / (self.totals[b] * width))
                .collect();
            let e = Estimate::of_samples(&vals);
            density[k] = e.mean;
            stderr[k] = e.stderr;
        }
        let total: f64 = used.iter().map(|&b| self.totals[b]).sum();
        let inside: f64 = self.counts.iter().sum();
        Density {
            centers: (0..self.bins)
                .map(|k| self.lo + (k as f64 + 0.5) * width)
                .collect(),
            density,
            stderr,
            outside_fraction: if total > 0.0 {
                1.0 - inside / total
            } else {
                f64::NAN
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn block_mean_of_constant_series_has_zero_error() {
        let mut b = BlockAverager::new(2, 4);
        for i in 0..40 {
            b.push(i / 10, &[2.0, i as f64]);
        }
        assert_eq!(b.mean(0), Estimate::new(2.0, 0.0));
        // block means 4.5, 14.5, 24.5, 34.5: mean 19.5, sd 12.91, se 6.455
        let e = b.mean(1);
        assert!((e.mean - 19.5).abs() < 1e-12);
        assert!((e.stderr - (166.666_666_666_666_66f64 / 4.0).sqrt()).abs() < 1e-9);
    }

    #[test]
    fn jackknife_of_linear_function_equals_block_error() {
        let blocks: Vec<Vec<f64>> = (0..10).map(|i| vec![i as f64 * 0.7 + 1.0]).collect();
        let direct = Estimate::of_samples(&blocks.iter().map(|b| b[0]).collect::<Vec<_>>());
        let jk = jackknife(&blocks, |m| m[0]);
        assert!((jk.mean - direct.mean).abs() < 1e-12);
        assert!((jk.stderr - direct.stderr).abs() < 1e-12);
    }

    #[test]
    fn histogram_matches_direct_counts() {
        let mut h = BlockedHistogram::new(0.0, 1.0, 4, 2);
        let xs = [0.1, 0.2, 0.3, 0.6, 0.9, 1.5, -0.1, 0.55];
        for (i, &x) in xs.iter().enumerate() {
            h.add(i % 2, x, 1.0);
        }
        let d = h.finish();
        // block 0: 0.1, 0.3, 0.9, -0.1 ; block 1: 0.2, 0.6, 1.5, 0.55
        // densities (count / (4 entries * 0.25 width)): block0 [1,1,0,1], block1 [1,0,2,0]
        assert_eq!(d.density, vec![1.0, 0.5, 1.0, 0.5]);
        assert!((d.outside_fraction - 0.25).abs() < 1e-12);
        assert_eq!(d.centers, vec![0.125, 0.375, 0.625, 0.875]);
    }
}
