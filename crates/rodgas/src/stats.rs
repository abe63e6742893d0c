//! Block averages, jackknife errors and blocked histograms.
//!
//! A production run is cut into B blocks of equal length (B = 32 by
//! default). Every scalar is the mean over blocks with the standard error of
//! the mean of the B block values; ratios and other non-linear functions of
//! means get a delete-one-block jackknife error (Efron & Stein 1981; see
//! Flyvbjerg & Petersen, J. Chem. Phys. 91, 461 (1989) for block averaging).
//! Blocks much longer than the correlation time make the error honest;
//! [`blocking`] checks that from finer sub-blocks and gives the error from
//! longer blocks where they are not ([`BlockAverager::mean_checked`],
//! [`BlockAverager::jackknife_checked`]).

use serde::{Deserialize, Serialize};

pub mod blocking;
pub mod fit;

pub use blocking::{ErrorBarCheck, Grid};

/// An estimate with the blocking analysis of its error: `value.stderr` is
/// the error to report (the default blocks' one where they are reliable).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CheckedEstimate {
    pub value: Estimate,
    /// `None` where the levels could not be fitted (too few blocks).
    pub check: Option<ErrorBarCheck>,
}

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

/// Block means of several time series sampled together, and the same sums
/// over the sub-blocks of [`Grid`] for the blocking analysis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BlockAverager {
    width: usize,
    sums: Vec<f64>,
    count: Vec<u64>,
    grid: Grid,
    fine_sums: Vec<f64>,
    fine_count: Vec<u64>,
}

impl BlockAverager {
    /// `width` series on the blocks of `grid`.
    pub fn new(width: usize, grid: Grid) -> Self {
        let (n, fine) = (grid.blocks, grid.fine_blocks());
        Self {
            width,
            sums: vec![0.0; width * n],
            count: vec![0; n],
            grid,
            fine_sums: vec![0.0; width * fine],
            fine_count: vec![0; fine],
        }
    }

    pub fn n_blocks(&self) -> usize {
        self.count.len()
    }

    /// Add one sample of every series, taken at production step `step`,
    /// to block `block`.
    #[inline]
    pub fn push(&mut self, block: usize, step: u64, values: &[f64]) {
        debug_assert_eq!(values.len(), self.width);
        let w = self.width;
        let row = &mut self.sums[block * w..(block + 1) * w];
        for (s, v) in row.iter_mut().zip(values) {
            *s += v;
        }
        self.count[block] += 1;
        let fine = self.grid.fine_of(block, step);
        let row = &mut self.fine_sums[fine * w..(fine + 1) * w];
        for (s, v) in row.iter_mut().zip(values) {
            *s += v;
        }
        self.fine_count[fine] += 1;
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

    /// The blocking levels of f of the series means, finest first
    /// ([`blocking::levels`]).
    pub fn levels(&self, f: &impl Fn(&[f64]) -> f64) -> Vec<blocking::Level> {
        let w = self.width;
        let rows: Vec<Vec<f64>> = self
            .fine_count
            .iter()
            .enumerate()
            .map(|(k, &c)| {
                self.fine_sums[k * w..(k + 1) * w]
                    .iter()
                    .map(|s| if c > 0 { s / c as f64 } else { 0.0 })
                    .collect()
            })
            .collect();
        blocking::levels(&rows, &self.fine_count, self.grid.sub_block_time, f)
    }

    /// `reported` (f over the default blocks) checked by the blocking
    /// analysis of f.
    fn checked(&self, reported: Estimate, f: impl Fn(&[f64]) -> f64) -> CheckedEstimate {
        let mut levels = self.levels(&f);
        let at = self.grid.block_level();
        // The time covered: every sub-block up to the last with samples.
        let covered = self
            .fine_count
            .iter()
            .rposition(|&c| c > 0)
            .map_or(0, |k| k + 1);
        let total = covered as f64 * self.grid.sub_block_time;
        if let Some(l) = levels.get_mut(at) {
            l.stderr = reported.stderr;
        }
        // Blocks too short make the default error low: the checked error is
        // never below it (a fit that happens to come out lower is noise).
        let check = blocking::check(&levels, at, total).map(|c| ErrorBarCheck {
            stderr: if c.reliable {
                c.stderr
            } else {
                c.stderr.max(reported.stderr)
            },
            ..c
        });
        let stderr = match check {
            Some(c) if !c.reliable => c.stderr,
            _ => reported.stderr,
        };
        CheckedEstimate {
            value: Estimate::new(reported.mean, stderr),
            check,
        }
    }

    /// [`Self::mean`] with its error checked ([`blocking`]).
    pub fn mean_checked(&self, j: usize) -> CheckedEstimate {
        self.checked(self.mean(j), |m| m[j])
    }

    /// [`Self::jackknife`] with its error checked ([`blocking`]).
    pub fn jackknife_checked(&self, f: impl Fn(&[f64]) -> f64) -> CheckedEstimate {
        self.checked(self.jackknife(&f), f)
    }
}

/// Means over blocks of many series (columns) with their standard errors,
/// in memory independent of the number of blocks: the current block's sums
/// and, per column, the running mean and sum of squared deviations of the
/// finished blocks' means (Welford's update). The estimates are those of
/// [`Estimate::of_samples`] over the block means (equal weight per block),
/// up to rounding. For observers with many columns (S(k), S_v(k) at
/// N = 10^6: 5e5 columns) where one row per block would cost
/// blocks x columns doubles. Blocks must arrive in order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StreamingBlockMeans {
    current: Vec<f64>,
    current_samples: u64,
    current_block: usize,
    blocks: u64,
    mean: Vec<f64>,
    m2: Vec<f64>,
}

impl StreamingBlockMeans {
    pub fn new(width: usize) -> Self {
        Self {
            current: vec![0.0; width],
            current_samples: 0,
            current_block: 0,
            blocks: 0,
            mean: vec![0.0; width],
            m2: vec![0.0; width],
        }
    }

    /// Start one more sample in block `block` (>= every earlier block) and
    /// return the row its values are to be added to.
    #[inline]
    pub fn sample(&mut self, block: usize) -> &mut [f64] {
        debug_assert!(block >= self.current_block, "blocks out of order");
        if block != self.current_block {
            self.finish_block();
            self.current_block = block;
        }
        self.current_samples += 1;
        &mut self.current
    }

    fn finish_block(&mut self) {
        if self.current_samples == 0 {
            return;
        }
        self.blocks += 1;
        let (n, inv) = (self.blocks as f64, 1.0 / self.current_samples as f64);
        for ((c, m), q) in self
            .current
            .iter_mut()
            .zip(&mut self.mean)
            .zip(&mut self.m2)
        {
            (*m, *q) = welford(*m, *q, *c * inv, n);
            *c = 0.0;
        }
        self.current_samples = 0;
    }

    /// Per column: mean over blocks with samples (the current one included)
    /// and its standard error (NaN with fewer than two such blocks).
    pub fn estimates(&self) -> (Vec<f64>, Vec<f64>) {
        let open = self.current_samples > 0;
        let blocks = self.blocks + open as u64;
        let (b, inv) = (blocks as f64, 1.0 / self.current_samples.max(1) as f64);
        let (mut mean, mut stderr) = (Vec::new(), Vec::new());
        for ((&c, &m), &q) in self.current.iter().zip(&self.mean).zip(&self.m2) {
            let (m, q) = if open {
                welford(m, q, c * inv, b)
            } else {
                (m, q)
            };
            mean.push(if blocks == 0 { f64::NAN } else { m });
            stderr.push(if blocks < 2 {
                f64::NAN
            } else {
                (q / (b - 1.0) / b).sqrt()
            });
        }
        (mean, stderr)
    }
}

/// Welford's update of (mean, sum of squared deviations) by value `x`, the
/// `n`-th.
#[inline]
fn welford(mean: f64, m2: f64, x: f64, n: f64) -> (f64, f64) {
    let d = x - mean;
    let mean = mean + d / n;
    (mean, m2 + d * (x - mean))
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

/// Two-sided tail P(|T| > t) of Student's t distribution with `dof` >= 1
/// degrees of freedom, from the finite series of Abramowitz & Stegun
/// 26.7.3-4 (exact for integer dof): with theta = atan(t/sqrt(dof)),
/// P(|T| <= t) = (2/pi)(theta + sin theta (cos theta + (2/3) cos^3 theta +
/// ...)) for odd dof and sin theta (1 + (1/2) cos^2 theta + (1 3)/(2 4)
/// cos^4 theta + ...) for even dof, dof - 2 the last power. The tail is
/// 1 minus that sum, so its absolute error is about dof x 1e-16 (a relative
/// 1e-8 for a tail of 1e-6 at dof = 100).
pub fn student_t_two_sided_p(t: f64, dof: u32) -> f64 {
    assert!(dof >= 1, "Student t needs at least one degree of freedom");
    let t = t.abs();
    if t.is_nan() {
        return f64::NAN;
    }
    if t.is_infinite() {
        return 0.0;
    }
    let theta = (t / (dof as f64).sqrt()).atan();
    let (s, c) = theta.sin_cos();
    let c2 = c * c;
    let inside = if dof % 2 == 1 {
        // term_k = (2 4 ... 2k)/(3 5 ... (2k+1)) cos^(2k+1), k = 0..(dof-3)/2
        let mut term = c;
        let mut sum = 0.0;
        if dof > 1 {
            sum = term;
            for k in 1..=(dof as usize - 3) / 2 {
                term *= c2 * (2 * k) as f64 / (2 * k + 1) as f64;
                sum += term;
            }
        }
        2.0 / std::f64::consts::PI * (theta + s * sum)
    } else {
        // term_k = (1 3 ... (2k-1))/(2 4 ... 2k) cos^(2k), k = 0..(dof-2)/2
        let mut term = 1.0;
        let mut sum = 1.0;
        for k in 1..=(dof as usize - 2) / 2 {
            term *= c2 * (2 * k - 1) as f64 / (2 * k) as f64;
            sum += term;
        }
        s * sum
    };
    (1.0 - inside).clamp(0.0, 1.0)
}

/// The critical |t| of Student's t with `dof` degrees of freedom whose
/// two-sided tail is `p` (0 < p < 1), by bisection on
/// [`student_t_two_sided_p`].
pub fn student_t_critical(p: f64, dof: u32) -> f64 {
    assert!(
        p > 0.0 && p < 1.0,
        "tail probability must lie in (0, 1), got {p}"
    );
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    while student_t_two_sided_p(hi, dof) > p {
        hi *= 2.0;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if student_t_two_sided_p(mid, dof) > p {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo <= 1e-12 * hi {
            break;
        }
    }
    0.5 * (lo + hi)
}

/// Outcome of [`max_z_bonferroni`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MaxZ {
    /// Number of z-scores tested (K).
    pub count: usize,
    /// Family-wise false-alarm probability alpha.
    pub alpha: f64,
    /// Index (into the input) of the worst z: the one with the smallest
    /// two-sided tail probability.
    pub worst: usize,
    /// That z-score and its degrees of freedom.
    pub z: f64,
    pub dof: u32,
    /// The critical |z| at that row: two-sided tail alpha/K for Student's t
    /// with its degrees of freedom.
    pub threshold: f64,
    /// Largest |z| over all rows (equal to |z| when all dofs are equal).
    pub max_abs_z: f64,
    /// Every |z_i| is within the critical value of its own dof.
    pub pass: bool,
}

/// Simultaneous test of many z-scores that may be correlated (e.g. the
/// estimates of one curve at many lags, all from the same trajectory): each
/// z_i = (value_i - expected_i)/stderr_i, its error estimated with `dof_i`
/// degrees of freedom, so that z_i follows Student's t with dof_i under the
/// hypothesis. It passes when every |z_i| is below the critical value of
/// tail alpha/K (Bonferroni). By the union bound the probability that a
/// correct curve fails is at most alpha whatever the correlation between
/// the z_i (unlike mean z^2, whose spread grows with the correlation: for K
/// fully correlated rows it is that of a single z^2). Rows with a
/// non-finite z are not allowed (filter them out first). `None` when empty.
pub fn max_z_bonferroni(z: &[(f64, u32)], alpha: f64) -> Option<MaxZ> {
    assert!(
        alpha > 0.0 && alpha < 1.0,
        "alpha must lie in (0, 1), got {alpha}"
    );
    if z.is_empty() {
        return None;
    }
    assert!(
        z.iter().all(|(x, d)| x.is_finite() && *d >= 1),
        "every z must be finite with dof >= 1"
    );
    let per_row = alpha / z.len() as f64;
    let worst = (0..z.len())
        .min_by(|&i, &j| {
            let (pi, pj) = (
                student_t_two_sided_p(z[i].0, z[i].1),
                student_t_two_sided_p(z[j].0, z[j].1),
            );
            // Equal tails (e.g. both 0): the larger |z| is the worse.
            pi.total_cmp(&pj)
                .then(z[j].0.abs().total_cmp(&z[i].0.abs()))
        })
        .unwrap();
    let threshold = student_t_critical(per_row, z[worst].1);
    Some(MaxZ {
        count: z.len(),
        alpha,
        worst,
        z: z[worst].0,
        dof: z[worst].1,
        threshold,
        max_abs_z: z.iter().fold(0.0f64, |m, x| m.max(x.0.abs())),
        pass: z[worst].0.abs() <= threshold,
    })
}

/// A histogram kept per block, so that each bin's density gets an error.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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
    /// The streaming block means against the block means kept in full
    /// (`Estimate::of_samples` over each column's block means), with blocks
    /// of unequal length, an empty block skipped, and a last block still open.
    #[test]
    fn streaming_block_means_match_stored_ones() {
        let width = 5;
        let mut st = super::StreamingBlockMeans::new(width);
        let mut rows: Vec<Vec<Vec<f64>>> = vec![Vec::new(); 6];
        let mut state = 12345u64;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for (block, len) in [(0usize, 3usize), (1, 7), (3, 1), (4, 4), (5, 2)] {
            for _ in 0..len {
                let v: Vec<f64> = (0..width).map(|k| 1e3 + k as f64 + next()).collect();
                for (s, x) in st.sample(block).iter_mut().zip(&v) {
                    *s += x;
                }
                rows[block].push(v);
            }
        }
        let (mean, err) = st.estimates();
        for k in 0..width {
            let means: Vec<f64> = rows
                .iter()
                .filter(|r| !r.is_empty())
                .map(|r| r.iter().map(|v| v[k]).sum::<f64>() / r.len() as f64)
                .collect();
            let e = super::Estimate::of_samples(&means);
            assert!((mean[k] - e.mean).abs() < 1e-12 * e.mean.abs(), "{k}");
            assert!(
                (err[k] - e.stderr).abs() < 1e-9 * e.stderr,
                "{k}: {} vs {}",
                err[k],
                e.stderr
            );
        }
        // Estimating does not close the open block.
        st.sample(5)[0] += 1e3;
        assert_ne!(st.estimates().0[0], mean[0]);
    }

    use super::*;

    #[test]
    fn block_mean_of_constant_series_has_zero_error() {
        let mut b = BlockAverager::new(2, Grid::new(4, 10, 1.0));
        for i in 0..40 {
            b.push(i / 10, i as u64, &[2.0, i as f64]);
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
    fn student_t_tails_match_closed_forms_and_tables() {
        // dof = 1 (Cauchy): P(|T| > t) = 1 - (2/pi) atan t; dof = 2:
        // 1 - t/sqrt(2 + t^2).
        for t in [0.0, 0.3, 1.0, 4.0, 50.0] {
            let cauchy = 1.0 - 2.0 / std::f64::consts::PI * f64::atan(t);
            assert!((student_t_two_sided_p(t, 1) - cauchy).abs() < 1e-14);
            let two = 1.0 - t / (2.0 + t * t).sqrt();
            assert!((student_t_two_sided_p(t, 2) - two).abs() < 1e-14);
        }
        // Tabulated quantiles (Abramowitz & Stegun table 26.10; R's qt):
        // t(0.975; 10) = 2.228139, t(0.995; 30) = 2.749996,
        // t(0.9995; 15) = 4.072765, t(0.975; 63) = 1.998341.
        for (p, dof, want) in [
            (0.05, 10, 2.228_139),
            (0.01, 30, 2.749_996),
            (0.001, 15, 4.072_765),
            (0.05, 63, 1.998_341),
        ] {
            let t = student_t_critical(p, dof);
            assert!((t - want).abs() < 2e-6, "t({p}, {dof}) = {t}, want {want}");
            assert!((student_t_two_sided_p(want, dof) / p - 1.0).abs() < 1e-5);
        }
        // Large dof tends to the normal, 2 (1 - Phi(4)) = 6.334248e-5, with
        // a relative excess O(1/dof) (3.6e-3 at dof = 2e4, 3.6e-5 at 2e6).
        let normal = 6.334_248e-5;
        assert!((student_t_two_sided_p(4.0, 2_000_001) / normal - 1.0).abs() < 1e-4);
        assert!(student_t_two_sided_p(4.0, 20_001) / normal - 1.0 > 1e-3);
    }

    #[test]
    fn max_z_takes_the_worst_row_against_the_bonferroni_level() {
        // Ten rows with 20 dof: critical |t| at 0.01/10 two-sided.
        let c = student_t_critical(1e-3, 20);
        let mut z: Vec<(f64, u32)> = (0..10).map(|i| (0.1 * i as f64 - 0.4, 20)).collect();
        let ok = max_z_bonferroni(&z, 0.01).unwrap();
        assert!(ok.pass && ok.count == 10 && ok.worst == 9 && ok.threshold == c);
        assert!((ok.max_abs_z - 0.5).abs() < 1e-12);
        z[3] = (-(c + 1e-3), 20);
        let bad = max_z_bonferroni(&z, 0.01).unwrap();
        assert!(!bad.pass && bad.worst == 3);
        // A row with few dof needs a larger |z| to be the worst: z = 5 with
        // 3 dof (tail 0.015) is less extreme than z = 4 with 60 dof (1.7e-4).
        let mixed = [(5.0, 3), (4.0, 60)];
        let m = max_z_bonferroni(&mixed, 0.01).unwrap();
        assert_eq!(m.worst, 1);
        assert_eq!(m.max_abs_z, 5.0);
        assert!(!m.pass, "4 > t(0.005; 60) = 2.915");
        assert!(max_z_bonferroni(&[], 0.01).is_none());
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
