//! Blocking analysis: are the blocks of a block-averaged error long enough,
//! and what is the error where they are not?
//!
//! **Levels** (Flyvbjerg & Petersen, J. Chem. Phys. 91, 461 (1989)). Each
//! of the B blocks of a run is cut into S sub-blocks (S a power of two, at
//! most [`MAX_SUB_BLOCKS`], never more than the block's steps; [`Grid`]).
//! Level 0 is the B S sub-block means; level k + 1 merges neighbouring
//! pairs of level k (an odd last one joins the pair before it), so level
//! log2 S holds exactly the B blocks and the coarser levels B/2, B/4, ...
//! down to two blocks. At each level the estimate goes through the same
//! delete-one-block jackknife as the reported value ([`super::jackknife`]),
//! giving s_l, itself known to a relative error 1/sqrt(2 (n_l - 1))
//! (FP Eq. 28) with n_l blocks.
//!
//! **Why not a plateau search.** For blocks of length b and a run of
//! length T, s_l^2 has the expectation (V(b) - V(T))/(n_l - 1), with V(b)
//! the variance of a mean over time b (exact for a stationary series:
//! sum_i (m_i - m)^2 has the expectation n (V(b) - V(T))). While b is
//! shorter than the correlation time, s_l grows by sqrt 2 per level without
//! end; at 8-16 blocks that growth (41% per level) is within two of s_l's
//! own errors (25-35%), so a rule that looks for levels agreeing within
//! their errors, e.g. Jonsson's (Phys. Rev. E 98, 043304 (2018)) lag-1
//! chi-square test, finds a false plateau in a series much shorter than
//! its correlation time.
//!
//! **The rule: a correlation time from all levels at once.** We fit the
//! levels with n_l >= [`MIN_FIT_BLOCKS`] by the expectation above for an
//! exponentially decaying autocorrelation, C(t) = C(0) e^{-t/tau}:
//! V(b) = (c/b) (1 - (tau/b)(1 - e^{-b/tau})) (e.g. Sokal, "Monte Carlo
//! methods in statistical mechanics" (1997), Eq. 2.19-2.21; tau is then the
//! integrated autocorrelation time and V(T) -> c/T = 2 C(0) tau/T for
//! T >> tau). The two parameters are fitted by least squares in
//! s_l^2 / E[s_l^2] - 1 with weights (n_l - 1)/2 (the inverse relative
//! variance of s_l^2): c in closed form for each tau, tau on a logarithmic
//! grid from a hundredth of a sub-block to the run length T. Every level
//! counts by its degrees of freedom, so the many fine levels pin tau even
//! when the coarse ones are few and noisy; no level is trusted because it
//! happens to agree with its neighbours.
//!
//! - The default blocks are **reliable** when they are at least
//!   [`LONG_ENOUGH`] = 20 correlation times long, taking for tau the upper
//!   end of its one-sigma range (the largest tau whose chi2 is within 1 of
//!   the best): then the reported error is the plain B-block one
//!   (unchanged, bit for bit), its variance low by about tau/b <= 5%.
//! - Otherwise (`reliable: false`) the error comes from the first coarser
//!   level that is as long and still has [`MIN_ERROR_BLOCKS`] blocks
//!   (`error_blocks` its number of blocks, n - 1 degrees of freedom), or,
//!   where none is, from the fit itself: sqrt V(T) (`error_blocks` absent),
//!   with T/(2 tau) - 1 degrees of freedom (the effective samples less
//!   one). With few degrees of freedom z = (mean - truth)/error follows
//!   Student's t rather than the normal law (P(|t_9| > 2) = 7.7%), so
//!   this error is multiplied by t_nu/2 ([`student_factor`]; t_nu the
//!   value with P(|t_nu| > t_nu) = P(|Z| > 2)): +-2 errors stay a 95.4%
//!   interval. The degrees of freedom are written as `error_dof`. The
//!   error reported is never below the default blocks' one
//!   ([`super::BlockAverager::mean_checked`]): blocks too short make that
//!   one low, and a fit that comes out lower is noise.
//! - With tau fitted at the top of its range (a series not longer than its
//!   correlation time) there is no plateau and the error is a rough lower
//!   bound (1 degree of freedom).
//!
//! Measured (`tests/coverage.rs`: fraction of |z| > 2 against the exact
//! mean over seeds, 1000 seeds of 4992 samples, dt = 0.01, tau = 2.5):
//! for a Gaussian series of 50 time units (ten effective samples) 33% with
//! the 32-block error, 16% with a fixed 8-block error, with overlapping
//! batch means or with Sokal's windowed tau, 7.8% with the fit without the
//! Student factor, 5.8% with it; over 200 time units 11.5% and 4.4%. The
//! single rod's T_g = m <v^2> is a chi-square of one degree of freedom per
//! sample, skewed, with an error that scales with its mean: at 50 time
//! units no error estimated from the run reaches 5% there (10% even with
//! the exact relative error; 40% for the 32-block error, 17% for this
//! rule), and the rule flags every such run unreliable. A run whose blocks
//! are just long enough is flagged reliable more often when its noise
//! happens to be small, so among those flagged reliable at that length the
//! fraction is higher than overall.
//!
//! Tables (S(k), histogram bins, correlation functions) and the scalars
//! computed from them keep their plain block or group errors; only the
//! block-averaged scalars of thermo, com_frame, velocity_pdf, spacing_pdf
//! and clusters are checked.

use serde::{Deserialize, Serialize};

/// Most sub-blocks per block.
pub const MAX_SUB_BLOCKS: usize = 32;
/// Blocks this many correlation times long count as independent.
pub const LONG_ENOUGH: f64 = 20.0;
/// Fewest blocks of a level whose error is reported instead of the
/// default blocks' one.
pub const MIN_ERROR_BLOCKS: usize = 16;
/// Fewest blocks of a level that enters the fit.
pub const MIN_FIT_BLOCKS: usize = 4;

/// Sub-blocks per block for blocks of `steps_per_block` samples: the
/// largest power of two at most [`MAX_SUB_BLOCKS`] and at most the steps.
pub fn sub_blocks(steps_per_block: u64) -> usize {
    let cap = steps_per_block.clamp(1, MAX_SUB_BLOCKS as u64);
    1 << (63 - cap.leading_zeros())
}

/// How production is cut into blocks and sub-blocks.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Grid {
    pub blocks: usize,
    pub steps_per_block: u64,
    /// Sub-blocks per block ([`sub_blocks`]).
    pub sub_blocks: usize,
    /// Length of one sub-block \[time\].
    pub sub_block_time: f64,
}

impl Grid {
    /// `blocks` blocks of `steps_per_block` bath steps of `dt`.
    pub fn new(blocks: usize, steps_per_block: u64, dt: f64) -> Self {
        let s = sub_blocks(steps_per_block);
        Self {
            blocks,
            steps_per_block,
            sub_blocks: s,
            sub_block_time: steps_per_block as f64 * dt / s as f64,
        }
    }

    /// Number of sub-blocks.
    pub fn fine_blocks(&self) -> usize {
        self.blocks * self.sub_blocks
    }

    /// Sub-block of production step `step` in block `block`.
    #[inline]
    pub fn fine_of(&self, block: usize, step: u64) -> usize {
        let within = step.saturating_sub(block as u64 * self.steps_per_block);
        let j = (within * self.sub_blocks as u64 / self.steps_per_block.max(1)) as usize;
        block * self.sub_blocks + j.min(self.sub_blocks - 1)
    }

    /// Index of the level that holds the B blocks.
    pub fn block_level(&self) -> usize {
        self.sub_blocks.trailing_zeros() as usize
    }
}

/// One level of the blocking analysis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Level {
    /// Number of blocks.
    pub blocks: usize,
    /// Mean length of a block \[time\].
    pub length: f64,
    /// Jackknife standard error over these blocks.
    pub stderr: f64,
}

/// Rows of block means (equal-width rows) with their sample counts, merged
/// pairwise; the level's jackknife error of `f`. Empty rows (count 0) are
/// left out of each level's jackknife but keep their place in the merging.
pub fn levels(
    rows: &[Vec<f64>],
    counts: &[u64],
    row_time: f64,
    f: &impl Fn(&[f64]) -> f64,
) -> Vec<Level> {
    let mut rows: Vec<(Vec<f64>, u64)> = rows.iter().cloned().zip(counts.iter().copied()).collect();
    let mut time = row_time;
    let mut out = Vec::new();
    loop {
        let used: Vec<Vec<f64>> = rows
            .iter()
            .filter(|(_, c)| *c > 0)
            .map(|(m, _)| m.clone())
            .collect();
        if used.len() < 2 {
            break;
        }
        // Blocks with samples share the time of all (sparse samples leave
        // some empty).
        out.push(Level {
            blocks: used.len(),
            length: time * rows.len() as f64 / used.len() as f64,
            stderr: super::jackknife(&used, f).stderr,
        });
        rows = merge_pairs(&rows);
        time *= 2.0;
    }
    out
}

/// Neighbouring pairs merged (count-weighted means); an odd last row joins
/// the pair before it.
fn merge_pairs(rows: &[(Vec<f64>, u64)]) -> Vec<(Vec<f64>, u64)> {
    let groups = (rows.len() / 2).max(1);
    (0..groups)
        .map(|g| {
            let end = if g + 1 == groups {
                rows.len()
            } else {
                2 * g + 2
            };
            let part = &rows[2 * g..end];
            let count: u64 = part.iter().map(|r| r.1).sum();
            let width = part[0].0.len();
            let mean = (0..width)
                .map(|j| {
                    if count == 0 {
                        0.0
                    } else {
                        part.iter().map(|r| r.0[j] * r.1 as f64).sum::<f64>() / count as f64
                    }
                })
                .collect();
            (mean, count)
        })
        .collect()
}

/// V(b)/c for an exponential autocorrelation of time `tau` (module doc).
fn v_over_c(b: f64, tau: f64) -> f64 {
    if tau <= 0.0 {
        return 1.0 / b;
    }
    let x = b / tau;
    // 1 - (1 - e^{-x})/x without cancellation for small x.
    let bracket = if x < 1e-4 {
        x / 2.0 - x * x / 6.0
    } else {
        1.0 + (-x).exp_m1() / x
    };
    bracket / b
}

/// The fitted model of the levels: V(b) = (c/b)(1 - (tau/b)(1 - e^{-b/tau})).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fit {
    /// Integrated autocorrelation time \[time\].
    pub tau: f64,
    /// c = 2 C(0) tau [value^2 time].
    pub c: f64,
    /// Weighted sum of squared relative residuals.
    pub chi2: f64,
    /// Whether tau is at the top of its range (the series is not longer
    /// than its correlation time).
    pub at_bound: bool,
    /// The largest tau whose chi2 is within 1 of the best (a one-sigma
    /// upper end) \[time\].
    pub tau_high: f64,
}

impl Fit {
    /// The model's variance of a mean over `t`.
    pub fn variance(&self, t: f64) -> f64 {
        self.c * v_over_c(t, self.tau)
    }
}

/// Fit the levels with at least [`MIN_FIT_BLOCKS`] blocks of a run of
/// length `total` (module doc); `None` with fewer than three such levels
/// or a non-finite error.
pub fn fit(levels: &[Level], total: f64) -> Option<Fit> {
    // A level with as many blocks as the one before it holds the same
    // blocks (sparse samples: the merged neighbours were empty).
    let used: Vec<&Level> = levels
        .iter()
        .enumerate()
        .filter(|&(k, l)| {
            l.blocks >= MIN_FIT_BLOCKS && (k == 0 || levels[k - 1].blocks != l.blocks)
        })
        .map(|(_, l)| l)
        .collect();
    if used.len() < 3 || used.iter().any(|l| !l.stderr.is_finite()) || total <= 0.0 {
        return None;
    }
    if used.iter().all(|l| l.stderr == 0.0) {
        return Some(Fit {
            tau: 0.0,
            c: 0.0,
            chi2: 0.0,
            at_bound: false,
            tau_high: 0.0,
        });
    }
    let finest = used[0].length;
    let (lo, hi) = (0.01 * finest, total);
    let steps = ((hi / lo).ln() / 0.02).ceil().max(1.0) as usize;
    let mut best: Option<Fit> = None;
    let mut curve = Vec::with_capacity(steps + 1);
    for i in 0..=steps {
        let tau = lo * (hi / lo).powf(i as f64 / steps as f64);
        let vt = v_over_c(total, tau);
        // r_l = s_l^2 / h_l with E[s_l^2] = c h_l; minimise
        // sum w (r u - 1)^2 over u = 1/c.
        let (mut swr, mut swr2) = (0.0, 0.0);
        let terms: Vec<(f64, f64)> = used
            .iter()
            .map(|l| {
                let h = (v_over_c(l.length, tau) - vt) / (l.blocks as f64 - 1.0);
                let w = (l.blocks as f64 - 1.0) / 2.0;
                let r = if h > 0.0 {
                    l.stderr * l.stderr / h
                } else {
                    f64::INFINITY
                };
                (w, r)
            })
            .collect();
        if terms.iter().any(|(_, r)| !r.is_finite()) {
            continue;
        }
        for &(w, r) in &terms {
            swr += w * r;
            swr2 += w * r * r;
        }
        let u = swr / swr2;
        let chi2: f64 = terms.iter().map(|&(w, r)| w * (r * u - 1.0).powi(2)).sum();
        curve.push((tau, chi2));
        if best.is_none_or(|b| chi2 < b.chi2) {
            best = Some(Fit {
                tau,
                c: 1.0 / u,
                chi2,
                at_bound: i == steps,
                tau_high: tau,
            });
        }
    }
    let mut best = best?;
    best.tau_high = curve
        .iter()
        .filter(|&&(t, c)| t >= best.tau && c <= best.chi2 + 1.0)
        .map(|&(t, _)| t)
        .fold(best.tau, f64::max);
    Some(best)
}

/// The verdict on one estimate's error.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ErrorBarCheck {
    /// The default blocks are long enough (at least [`LONG_ENOUGH`]
    /// correlation times).
    pub reliable: bool,
    /// The error to report \[units of the estimate\].
    pub stderr: f64,
    /// Number of blocks `stderr` comes from (`None`: from the fit).
    pub error_blocks: Option<usize>,
    /// Fitted integrated autocorrelation time \[time\] (at its upper bound,
    /// the run length, when the series is shorter than its correlation).
    pub correlation_time: f64,
    /// Degrees of freedom of `stderr`: blocks - 1, or from the fit
    /// T/(2 tau) - 1 (the effective samples less one), at least 1.
    pub dof: f64,
    /// Index of the first level at least [`LONG_ENOUGH`] fitted
    /// correlation times long (`None` when tau is at its bound). Decisions
    /// use the one-sigma upper end of tau, so the level the error comes
    /// from may be coarser.
    pub plateau: Option<usize>,
}

/// P(|Z| > 2) for a standard normal Z.
const TWO_SIGMA_TAIL: f64 = 0.045_500_263_896_358_41;

/// The factor t/2 with P(|T_dof| > t) = P(|Z| > 2): an error of `dof`
/// degrees of freedom times it keeps +-2 errors a 95.4% interval.
pub fn student_factor(dof: f64) -> f64 {
    let d = dof.floor().clamp(1.0, 1e6) as u32;
    super::student_t_critical(TWO_SIGMA_TAIL, d) / 2.0
}

/// Check the errors of `levels` (finest first; `block_level` the index of
/// the default blocks) of a run of length `total` \[time\]; `None` when the
/// levels cannot be fitted (then the default error stands unchecked).
pub fn check(levels: &[Level], block_level: usize, total: f64) -> Option<ErrorBarCheck> {
    let fit = fit(levels, total)?;
    let long = |l: &Level| !fit.at_bound && l.length >= LONG_ENOUGH * fit.tau_high;
    let plateau = levels
        .iter()
        .position(|l| !fit.at_bound && l.length >= LONG_ENOUGH * fit.tau);
    let default = levels.get(block_level)?;
    if long(default) {
        return Some(ErrorBarCheck {
            reliable: true,
            stderr: default.stderr,
            error_blocks: Some(default.blocks),
            correlation_time: fit.tau,
            dof: default.blocks as f64 - 1.0,
            plateau,
        });
    }
    let coarser = levels[block_level..]
        .iter()
        .find(|l| long(l) && l.blocks >= MIN_ERROR_BLOCKS);
    let (plain, dof) = match coarser {
        Some(l) => (l.stderr, l.blocks as f64 - 1.0),
        None => {
            let most = levels.first().map_or(1.0, |l| l.blocks as f64 - 1.0);
            let dof = if fit.tau > 0.0 {
                total / (2.0 * fit.tau) - 1.0
            } else {
                most
            };
            (fit.variance(total).sqrt(), dof.clamp(1.0, most.max(1.0)))
        }
    };
    Some(ErrorBarCheck {
        reliable: false,
        stderr: plain * student_factor(dof),
        error_blocks: coarser.map(|l| l.blocks),
        correlation_time: fit.tau,
        dof,
        plateau,
    })
}
