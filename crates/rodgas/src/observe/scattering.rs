//! Intermediate scattering function F(k,t) = <rho_k(t) rho_{-k}(0)>/N,
//! rho_k = sum_j e^{i k x_j}, at the smallest wavevectors k = 2 pi n/L,
//! n = 1..n_modes (paper §V.B), and the collective diffusion coefficient
//! D(k) from its decay.
//!
//! F(k,0) is the static structure factor S(k). At small k the density
//! relaxes diffusively: F(k,t) ~ A e^{-D k^2 t} once the fast modes (rate
//! ~ gamma, and the collisional transient ~ tau_c) are gone, with
//! D -> D0/S(0) as k -> 0 (paper Appendix A, and the damped-sound
//! hydrodynamics of [`crate::theory::transport::density_relaxation_rate`]).
//!
//! D(k) is the least-squares slope of ln(F(k,t)/F(k,0)) against t,
//! divided by -k^2, over a window of the measured lags: from `fit_start`
//! (default [`FIT_START`] times the larger of 1/gamma and tau_c, see
//! [`Scattering::default_fit_start`]) to the last lag before
//! F(k,t)/F(k,0) falls below e^{-[`FIT_END_DECAY`]} (means over the
//! whole run), lags with at least [`super::correlator::MIN_ERROR_GROUPS`] error
//! groups only, and at least [`MIN_FIT_LAGS`] lags (NaN otherwise). The free
//! intercept absorbs the weight 1 - A of the fast modes. Its error is the
//! delete-one-group jackknife of the whole fit, groups at least as long as
//! the window's longest lag (see [`super::correlator`]).
//!
//! Modes come from [`DensityModes`] (direct sums, O(N n_modes) per
//! sample) and are correlated by the exact multiple-tau scheme of
//! [`super::correlator`].

use super::correlator::{Lag, MultipleTau};
use super::structure::{DensityModes, ModesMethod};
use super::{
    correlator_levels, positive_count, positive_steps, Context, Describe, MemoryTerm, Options,
};
use super::{Layout, Observer, RestoreError, StepInfo};
use crate::observables::TableKind;
use crate::params::Params;
use crate::report::{Report, Table};
use crate::rules::ParamError;
use crate::state::State;
use rustfft::num_complex::Complex64;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// The fit window starts at FIT_START max(1/gamma, tau_c) by default.
pub const FIT_START: f64 = 3.0;
/// The fit window ends where F(k,t)/F(k,0) falls below e^{-FIT_END_DECAY}.
pub const FIT_END_DECAY: f64 = 1.5;
/// Fewest lags in a fit window.
pub const MIN_FIT_LAGS: usize = 3;

/// F(k,t) at k = 2 pi n/L, n = 1..n_modes, and D(k).
///
/// Tables `intermediate_scattering` (one row per mode and lag: `n`, `k`
/// \[1/length\], `t` \[time\], `f` (F(k,t) \[1\]), `stderr`, `f_normalized`
/// (F(k,t)/F(k,0)), `f_normalized_stderr`, `n_origins`, `error_groups`) and
/// `collective_diffusion` (one row per mode: `n`, `k`, `structure_factor`
/// (F(k,0) = S(k)), `structure_factor_stderr`, `diffusion` (D(k)
/// [length^2/time]), `stderr`, `fit_start`, `fit_end` \[time\], `fit_lags`).
pub struct Scattering {
    modes: DensityModes,
    n_modes: usize,
    length: f64,
    fit_start: f64,
    out: Vec<Complex64>,
    sample: Vec<f64>,
    corr: MultipleTau,
}

impl Scattering {
    /// For `n` rods on a ring of length `length`, modes 1..=`n_modes`,
    /// level base `base` (>= 2), a sample every `every` bath steps (every
    /// sample a time origin), D(k) fitted from lag `fit_start` \[time\] on.
    pub fn new(
        layout: &Layout,
        n: usize,
        length: f64,
        n_modes: usize,
        base: usize,
        every: u64,
        fit_start: f64,
    ) -> Self {
        assert!(n_modes > 0 && length > 0.0 && fit_start >= 0.0);
        Self {
            modes: DensityModes::new(length, n_modes, n, ModesMethod::Direct),
            n_modes,
            length,
            fit_start,
            out: vec![Complex64::new(0.0, 0.0); n_modes],
            sample: vec![0.0; 2 * n_modes],
            corr: MultipleTau::new(layout, 2 * n_modes, n_modes, base, every, 1),
        }
    }

    /// FIT_START times the larger of the bath's velocity relaxation time
    /// (1/gamma, 1/nu; none for kicks) and the mean free time
    /// `mean_free_time`.
    pub fn default_fit_start(p: &Params, mean_free_time: f64) -> f64 {
        let bath = crate::theory::velocity_relaxation_rate(p)
            .filter(|&r| r > 0.0)
            .map_or(0.0, |r| 1.0 / r);
        FIT_START * bath.max(mean_free_time)
    }

    /// Wavevector of mode n (1-based) \[1/length\].
    pub fn wavevector(&self, n: usize) -> f64 {
        2.0 * PI * n as f64 / self.length
    }

    /// The fit window of mode `q` (0-based): lags from `fit_start` until
    /// F/F(0) first falls below e^{-FIT_END_DECAY} or a lag has too few
    /// error groups.
    fn window(&self, lags: &[Lag], q: usize) -> Vec<Lag> {
        let f0 = self.corr.mean(lags[0], q);
        let mut w = Vec::new();
        for &lag in &lags[1..] {
            if self.corr.time(lag) < self.fit_start {
                continue;
            }
            let (_, groups) = self
                .corr
                .grouped(&[lag], &[q], self.corr.group_size(lag.samples));
            let ratio = self.corr.mean(lag, q) / f0;
            if groups < super::correlator::MIN_ERROR_GROUPS
                || ratio.is_nan()
                || ratio < (-FIT_END_DECAY).exp()
            {
                break;
            }
            w.push(lag);
        }
        w
    }
}

/// Least-squares slope of y against t.
pub fn slope(t: &[f64], y: &[f64]) -> f64 {
    let n = t.len() as f64;
    let (mt, my) = (t.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let (mut sty, mut stt) = (0.0, 0.0);
    for (a, b) in t.iter().zip(y) {
        sty += (a - mt) * (b - my);
        stt += (a - mt) * (a - mt);
    }
    sty / stt
}

impl Observer for Scattering {
    fn save(&self) -> Vec<u8> {
        self.corr.save()
    }

    fn restore(&mut self, bytes: &[u8]) -> Result<(), RestoreError> {
        self.corr.restore(bytes)
    }

    fn name(&self) -> &str {
        "intermediate_scattering"
    }

    fn observe(&mut self, state: &State, step: &StepInfo) {
        if !self.corr.samples_at(step.step) {
            return;
        }
        self.modes.compute(&state.x, &mut self.out);
        for (s, z) in self.sample.chunks_exact_mut(2).zip(&self.out) {
            s[0] = z.re;
            s[1] = z.im;
        }
        let inv_n = 1.0 / state.n() as f64;
        self.corr.push(&self.sample, step.block, |a, b, out| {
            for (o, (x, y)) in out.iter_mut().zip(a.chunks_exact(2).zip(b.chunks_exact(2))) {
                *o = (x[0] * y[0] + x[1] * y[1]) * inv_n;
            }
        });
    }

    fn report(&self, _p: &Params, _layout: &Layout) -> Report {
        let lags = self.corr.lags();
        let mut f: [Vec<f64>; 9] = Default::default();
        let mut d: [Vec<f64>; 9] = Default::default();
        if !lags.is_empty() {
            let zero = lags[0];
            for q in 0..self.n_modes {
                let k = self.wavevector(q + 1);
                for &lag in &lags {
                    let (raw, groups) = self.corr.estimate(&[lag], &[q], |m| m[0]);
                    let (norm, _) = self.corr.estimate(&[lag, zero], &[q], |m| m[0] / m[1]);
                    let row = [
                        (q + 1) as f64,
                        k,
                        self.corr.time(lag),
                        raw.mean,
                        raw.stderr,
                        norm.mean,
                        norm.stderr,
                        self.corr.pairs(lag) as f64,
                        groups as f64,
                    ];
                    for (col, x) in f.iter_mut().zip(row) {
                        col.push(x);
                    }
                }
                let (s, _) = self.corr.estimate(&[zero], &[q], |m| m[0]);
                let window = self.window(&lags, q);
                let times: Vec<f64> = window.iter().map(|&l| self.corr.time(l)).collect();
                let diffusion = if window.len() >= MIN_FIT_LAGS {
                    let mut fit_lags = window.clone();
                    fit_lags.push(zero);
                    self.corr
                        .estimate(&fit_lags, &[q], |m| {
                            let f0 = m[m.len() - 1];
                            let y: Vec<f64> =
                                m[..m.len() - 1].iter().map(|x| (x / f0).ln()).collect();
                            -slope(&times, &y) / (k * k)
                        })
                        .0
                } else {
                    crate::stats::Estimate::new(f64::NAN, f64::NAN)
                };
                let row = [
                    (q + 1) as f64,
                    k,
                    s.mean,
                    s.stderr,
                    diffusion.mean,
                    diffusion.stderr,
                    times.first().copied().unwrap_or(f64::NAN),
                    times.last().copied().unwrap_or(f64::NAN),
                    window.len() as f64,
                ];
                for (col, x) in d.iter_mut().zip(row) {
                    col.push(x);
                }
            }
        }
        let mut r = Report::default();
        r.push_table(Table::new(TableKind::IntermediateScattering, f.into()));
        r.push_table(Table::new(TableKind::CollectiveDiffusion, d.into()));
        r
    }
}

/// Level base of the F(k,t) correlator: 15 lags per factor 16 of lag,
/// enough points for the fit of D(k) over its window.
pub const SCATTERING_BASE: usize = 16;

/// The options of F(k,t).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ScatteringOptions {
    /// Modes n = 1..`intermediate_scattering_modes` of F(k,t), k = 2 pi n/L. Default 16.
    pub intermediate_scattering_modes: usize,
    /// Bath steps between F(k,t) samples. Default (None): tau_c/4, at least 1.
    pub intermediate_scattering_every: Option<u64>,
}

impl Default for ScatteringOptions {
    fn default() -> Self {
        Self {
            intermediate_scattering_modes: 16,
            intermediate_scattering_every: None,
        }
    }
}

impl Options for ScatteringOptions {
    fn validate(&self) -> Result<(), ParamError> {
        positive_count(
            "intermediate_scattering_modes",
            self.intermediate_scattering_modes,
        )?;
        positive_steps(
            "intermediate_scattering_every",
            self.intermediate_scattering_every,
        )
    }
}

impl ScatteringOptions {
    /// Bath steps between samples: the option, or tau_c/4.
    fn every(&self, cx: &Context) -> u64 {
        self.intermediate_scattering_every
            .unwrap_or_else(|| cx.steps_for(0.25 * cx.scales.mean_free_time))
    }
}

impl Describe for Scattering {
    const NAME: &'static str = "intermediate_scattering";
    type Options = ScatteringOptions;
    fn memory(o: &ScatteringOptions, cx: &Context, out: &mut Vec<MemoryTerm>) {
        let modes = o.intermediate_scattering_modes as f64;
        let base = SCATTERING_BASE as f64;
        let production = cx.layout.production_steps() as f64;
        let every = o.every(cx) as f64;
        let levels = correlator_levels((production / every).max(1.0), base);
        let rows = 1.0 + levels * (base - 1.0);
        let blocks = cx.layout.blocks as f64;
        out.push(MemoryTerm::new(
            "observers.intermediate_scattering_modes",
            Self::NAME,
            8.0 * modes * rows * (2.0 + blocks) + 64.0 * modes,
        ));
    }
    fn build(o: &ScatteringOptions, cx: &Context) -> Option<Box<dyn Observer + Send>> {
        let p = cx.params;
        Some(Box::new(Scattering::new(
            cx.layout,
            p.n,
            p.length,
            o.intermediate_scattering_modes,
            SCATTERING_BASE,
            o.every(cx),
            Scattering::default_fit_start(p, cx.scales.mean_free_time),
        )))
    }
}
