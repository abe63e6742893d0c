//! Structure factors (docs/physics.md §3): the static structure factor
//! S(k) = <|sum_j e^{i k x_j}|^2>/N at k = 2 pi n/L, and the velocity
//! structure function S_v(k) = <|v~(k)|^2> over rod labels,
//! v~(k) = N^{-1/2} sum_j v_j e^{-i k j}, k = 2 pi n/N.
//!
//! The density modes rho_k = sum_j e^{i k x_j} at off-grid positions are a
//! type-1 non-uniform DFT. [`DensityModes`] computes them either by the
//! direct sum (O(N n_max)) or by Gaussian gridding (Dutt & Rokhlin 1993;
//! Greengard & Lee, SIAM Rev. 46, 443 (2004), "Accelerating the nonuniform
//! fast Fourier transform", with their fast-gridding factorisation):
//! spread every rod onto a twice-oversampled periodic grid with a Gaussian
//! of 2 * 12 grid points, FFT, and divide by the Gaussian's Fourier
//! transform. With oversampling 2 and half-width 12 the kernel truncation is
//! e^{-12 * 3 pi/4} ~ 5e-13 and the aliasing e^{-2 pi 12/3} ~ 1e-11, both
//! relative to sum_j |1| = N; tests/observers_estimators.rs checks
//! |S_nufft - S_direct| < 1e-8 max(S, 1) on random configurations.

use super::{positive_count, positive_steps, Context, Describe, MemoryTerm, NoOptions, Options};
use super::{Layout, Observer, StepInfo};
use crate::observables::{Observable, TableKind};
use crate::params::Params;
use crate::report::{Report, Table};
use crate::rules::ParamError;
use crate::state::State;
use crate::stats::fit::{ornstein_zernike_fit_windowed, OzWindow};
use crate::stats::{Estimate, StreamingBlockMeans};
use crate::theory;
use rustfft::num_complex::Complex64;
use rustfft::{Fft, FftPlanner};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use std::sync::Arc;

/// How [`DensityModes`] evaluates the sums.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModesMethod {
    /// Direct when N n_max is small, Gaussian-gridding NUFFT otherwise.
    Auto,
    /// sum_j e^{i k x_j} term by term (phasor recurrence, reseeded every 128 modes).
    Direct,
    /// Gaussian-gridding NUFFT.
    Nufft,
}

/// Half-width of the spreading kernel in grid points (Greengard & Lee's M_sp).
const SPREAD: usize = 12;
/// Cost model of one evaluation [ns], measured at N = 1000, n_max = 10^4
/// (one shared core): direct sums ~3 per (rod, mode); NUFFT ~40 per rod
/// (spreading) plus ~30 per mode (grid, FFT, deconvolution).
const DIRECT_NS_PER_TERM: f64 = 3.0;
const NUFFT_NS_PER_ROD: f64 = 40.0;
const NUFFT_NS_PER_MODE: f64 = 30.0;
/// Cost of one engine bath step per rod [ns] (N = L = 1000, r = 0.6).
const ENGINE_NS_PER_ROD_STEP: f64 = 13.0;

/// Estimated cost of one evaluation of the modes [ns].
fn modes_cost(n: usize, n_max: usize) -> f64 {
    let direct = DIRECT_NS_PER_TERM * n as f64 * n_max as f64;
    let nufft = NUFFT_NS_PER_ROD * n as f64 + NUFFT_NS_PER_MODE * n_max as f64;
    direct.min(nufft)
}

/// Density modes rho_n = sum_j e^{i 2 pi n x_j / L}, n = 1..n_max, of
/// positions x_j on a ring of length L (any real x: only x mod L matters).
pub struct DensityModes {
    length: f64,
    n_max: usize,
    nufft: Option<Nufft>,
}

struct Nufft {
    /// Oversampled grid size Mr = 2 H (even).
    grid: usize,
    /// Gaussian variance parameter tau of the kernel e^{-theta^2/(4 tau)}.
    tau: f64,
    /// e^{-(l h)^2/(4 tau)}, l = 0..=SPREAD.
    e3: Vec<f64>,
    /// Deconvolution sqrt(pi/tau) e^{tau n^2} / Mr, n = 1..n_max.
    deconv: Vec<f64>,
    /// e^{-2 pi i n/Mr}, n = 1..n_max (real-FFT untangling).
    twiddle: Vec<Complex64>,
    fft: Arc<dyn Fft<f64>>,
    f: Vec<f64>,
    z: Vec<Complex64>,
    scratch: Vec<Complex64>,
}

impl std::fmt::Debug for DensityModes {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("DensityModes")
            .field("length", &self.length)
            .field("n_max", &self.n_max)
            .field("nufft_grid", &self.nufft.as_ref().map(|u| u.grid))
            .finish()
    }
}

/// Smallest 2^a 3^b 5^c >= n.
fn smooth_size(n: usize) -> usize {
    let mut m = n.max(1);
    loop {
        let mut k = m;
        for p in [2, 3, 5] {
            while k.is_multiple_of(p) {
                k /= p;
            }
        }
        if k == 1 {
            return m;
        }
        m += 1;
    }
}

impl Nufft {
    fn new(n_max: usize) -> Self {
        // H complex points carry the real grid of Mr = 2H values; the
        // modes -M/2..M/2 with M = 2 n_max + 2 need Mr >= 2 M.
        let half = smooth_size(2 * n_max + 2);
        let grid = 2 * half;
        let m_eff = half as f64; // M = Mr / R with R = 2
        let tau = PI * SPREAD as f64 / (m_eff * m_eff * 2.0 * 1.5);
        let h = 2.0 * PI / grid as f64;
        let e3 = (0..=SPREAD)
            .map(|l| (-(l as f64 * h).powi(2) / (4.0 * tau)).exp())
            .collect();
        let deconv = (1..=n_max)
            .map(|n| (PI / tau).sqrt() * (tau * (n * n) as f64).exp() / grid as f64)
            .collect();
        let twiddle = (1..=n_max)
            .map(|n| Complex64::from_polar(1.0, -2.0 * PI * n as f64 / grid as f64))
            .collect();
        let fft = FftPlanner::new().plan_fft_forward(half);
        let scratch = vec![Complex64::default(); fft.get_inplace_scratch_len()];
        Self {
            grid,
            tau,
            e3,
            deconv,
            twiddle,
            fft,
            f: vec![0.0; grid + 2 * SPREAD + 1],
            z: vec![Complex64::default(); half],
            scratch,
        }
    }

    fn compute(&mut self, x: &[f64], length: f64, out: &mut [Complex64]) {
        let grid = self.grid;
        let h = 2.0 * PI / grid as f64;
        let inv4tau = 1.0 / (4.0 * self.tau);
        // Padded grid: index p holds grid point p - SPREAD (mod Mr), so
        // every kernel is a contiguous run; the pads are folded back below.
        let f = &mut self.f;
        f.iter_mut().for_each(|v| *v = 0.0);
        let e3 = &self.e3;
        for &xj in x {
            // Grid coordinate in [0, Mr).
            let u = (xj / length).rem_euclid(1.0) * grid as f64;
            let m0 = (u.floor() as usize).min(grid - 1);
            let delta = (u - m0 as f64) * h;
            let e1 = (-delta * delta * inv4tau).exp();
            let e2 = (delta * h * 2.0 * inv4tau).exp();
            let e2inv = 1.0 / e2;
            // Kernel at grid point m0 + l (l = 1-SPREAD..=SPREAD): e1 e2^l e3[|l|].
            let centre = m0 + SPREAD;
            let right = &mut f[centre..=centre + SPREAD];
            let mut up = e1;
            for (fi, &e) in right.iter_mut().zip(e3.iter()) {
                *fi += up * e;
                up *= e2;
            }
            let left = &mut f[centre + 1 - SPREAD..centre];
            let mut down = e1 * e2inv;
            for (fi, &e) in left.iter_mut().rev().zip(e3[1..].iter()) {
                *fi += down * e;
                down *= e2inv;
            }
        }
        for p in 0..SPREAD {
            let low = f[p];
            f[p + grid] += low;
        }
        for p in grid + SPREAD..grid + 2 * SPREAD + 1 {
            let high = f[p];
            f[p - grid] += high;
        }
        let f = &f[SPREAD..SPREAD + grid];
        // Real FFT of f through a half-size complex FFT.
        for (k, z) in self.z.iter_mut().enumerate() {
            *z = Complex64::new(f[2 * k], f[2 * k + 1]);
        }
        self.fft
            .process_with_scratch(&mut self.z, &mut self.scratch);
        let half = self.z.len();
        for (n, o) in (1..=out.len()).zip(out.iter_mut()) {
            let a = self.z[n];
            let b = self.z[half - n].conj();
            let even = (a + b) * 0.5;
            let odd = (a - b) * Complex64::new(0.0, -0.5);
            // F[n] = sum_m f_m e^{-2 pi i n m/Mr} ~ Mr g^(n) sum_j e^{-i n theta_j};
            // rho_n = sum_j e^{+i n theta_j} is its conjugate.
            let big = even + self.twiddle[n - 1] * odd;
            *o = big.conj() * self.deconv[n - 1];
        }
    }
}

impl DensityModes {
    /// Modes n = 1..n_max on a ring of length `length`, for about `n_points`
    /// positions per call (used by [`ModesMethod::Auto`]).
    pub fn new(length: f64, n_max: usize, n_points: usize, method: ModesMethod) -> Self {
        assert!(length > 0.0 && n_max > 0);
        let use_nufft = match method {
            ModesMethod::Direct => false,
            ModesMethod::Nufft => true,
            ModesMethod::Auto => {
                DIRECT_NS_PER_TERM * n_points as f64 * (n_max as f64)
                    > NUFFT_NS_PER_ROD * n_points as f64 + NUFFT_NS_PER_MODE * n_max as f64
            }
        };
        Self {
            length,
            n_max,
            nufft: use_nufft.then(|| Nufft::new(n_max)),
        }
    }

    pub fn n_max(&self) -> usize {
        self.n_max
    }

    /// Whether the NUFFT is in use (else direct sums).
    pub fn uses_nufft(&self) -> bool {
        self.nufft.is_some()
    }

    /// `out[n-1]` = sum_j e^{i 2 pi n x_j / L}, n = 1..n_max.
    pub fn compute(&mut self, x: &[f64], out: &mut [Complex64]) {
        assert_eq!(out.len(), self.n_max);
        match &mut self.nufft {
            Some(u) => u.compute(x, self.length, out),
            None => direct_modes(x, self.length, out),
        }
    }
}

/// Direct sums by phasor recurrence, reseeded from cos/sin every 128 modes
/// (rounding error ~ 128 eps per term).
fn direct_modes(x: &[f64], length: f64, out: &mut [Complex64]) {
    out.iter_mut().for_each(|o| *o = Complex64::default());
    for &xj in x {
        let theta = 2.0 * PI * (xj / length).rem_euclid(1.0);
        let z = Complex64::from_polar(1.0, theta);
        let mut w = z;
        for (k, o) in out.iter_mut().enumerate() {
            if k % 128 == 127 {
                w = Complex64::from_polar(1.0, theta * (k + 1) as f64);
            }
            *o += w;
            w *= z;
        }
    }
}

/// Static structure factor S(k) = <|sum_j e^{i k x_j}|^2>/N at
/// k = 2 pi n/L, n = 1..n_max, sampled every `every` bath steps; each
/// block's mean, then mean and standard error over blocks.
///
/// Table `structure_factor`: `k` [1/length], `s`, `stderr`.
///
/// The block errors assume blocks longer than the relaxation time of each
/// mode. Density modes relax diffusively in ~ 1/(D k^2), D = D0/S(0) with
/// D0 = T/(m gamma): at N = L = 1000 the smallest k takes ~ 3200 time
/// units, so its error bar is underestimated unless each block is much
/// longer than that, and a run that starts from the lattice (S = 0 at small
/// k) needs a warm-up of that order before those modes are populated.
#[derive(Debug)]
pub struct StructureFactor {
    modes: DensityModes,
    length: f64,
    every: u64,
    out: Vec<Complex64>,
    /// Per mode: block means of |rho_k|^2/N.
    blocks: StreamingBlockMeans,
}

impl StructureFactor {
    /// For `n` rods on a ring of length `length`, modes 1..=n_max.
    pub fn new(layout: &Layout, n: usize, length: f64, n_max: usize, every: u64) -> Self {
        Self::with_method(layout, n, length, n_max, every, ModesMethod::Auto)
    }

    pub fn with_method(
        _layout: &Layout,
        n: usize,
        length: f64,
        n_max: usize,
        every: u64,
        method: ModesMethod,
    ) -> Self {
        assert!(every > 0);
        Self {
            modes: DensityModes::new(length, n_max, n, method),
            length,
            every,
            out: vec![Complex64::default(); n_max],
            blocks: StreamingBlockMeans::new(n_max),
        }
    }

    /// n_max = ceil(2 L/sigma) (k_max sigma >= 4 pi), at least 2N (k_max
    /// >= 4 pi rho), at most `cap`.
    pub fn default_modes(p: &Params, cap: usize) -> usize {
        let by_sigma = if p.sigma > 0.0 {
            (2.0 * p.length / p.sigma)
                .ceil()
                .min(usize::MAX as f64 / 4.0) as usize
        } else {
            0
        };
        by_sigma.max(2 * p.n).min(cap).max(1)
    }

    /// Cost floor on the sampling interval [bath steps]: 20 times the cost
    /// of one transform over the cost of one engine step (both estimated
    /// from timings at N = L = 1000: transform ~ 40 ns per rod + 30 ns per
    /// mode, engine ~ 13 ns per rod and step), so that S(k) adds about 5%.
    pub fn default_every(n: usize, n_max: usize) -> u64 {
        let step = ENGINE_NS_PER_ROD_STEP * n.max(1) as f64;
        ((20.0 * modes_cost(n, n_max) / step).ceil() as u64).max(1)
    }

    /// Sampling interval in bath steps.
    pub fn every(&self) -> u64 {
        self.every
    }

    pub fn n_max(&self) -> usize {
        self.modes.n_max()
    }
}

impl Observer for StructureFactor {
    crate::accumulators!(blocks);

    fn name(&self) -> &str {
        "structure_factor"
    }

    fn observe(&mut self, state: &State, step: &StepInfo) {
        if !step.step.is_multiple_of(self.every) {
            return;
        }
        self.modes.compute(&state.x, &mut self.out);
        let inv_n = 1.0 / state.n() as f64;
        let row = self.blocks.sample(step.block);
        for (s, r) in row.iter_mut().zip(&self.out) {
            *s += r.norm_sqr() * inv_n;
        }
    }

    /// The table `structure_factor`, and the scalars `structure_factor_zero`
    /// and `oz_c2` of the Ornstein–Zernike fit over [`oz_window`] (left out
    /// when the window holds too few modes with errors, or, for S(0), when
    /// the fitted 1/S(0) is not positive).
    fn report(&self, p: &Params, layout: &Layout) -> Report {
        let w = self.out.len();
        let (s, e) = self.blocks.estimates();
        let k: Vec<f64> = (1..=w).map(|n| 2.0 * PI * n as f64 / self.length).collect();
        let block_time = layout.steps_per_block as f64 * layout.dt;
        let mut r = Report::default();
        if let Ok(f) = ornstein_zernike_fit_windowed(&k, &s, &e, oz_window(p, block_time)) {
            let finite = |x: &Estimate| x.mean.is_finite() && x.stderr.is_finite();
            if finite(&f.structure_factor_zero) {
                r.push(Observable::StructureFactorZero, f.structure_factor_zero);
            }
            if finite(&f.c2) {
                r.push(Observable::OzC2, f.c2);
            }
        }
        r.push_table(Table::new(TableKind::StructureFactor, vec![k, s, e]));
        r
    }
}

/// Density modes relaxing fewer times than this per block are too slow
/// for their error bars ([`slow_mode_limit`]).
pub const RELAXATIONS_PER_BLOCK: f64 = 10.0;

/// Wave number [1/length] below which density modes relax fewer than
/// [`RELAXATIONS_PER_BLOCK`] times per block of `block_time`, so that their
/// block errors are underestimated: the mode k relaxes in about
/// S(0)/(D0 k^2) (collective diffusion D0/S(0), paper Appendix A), so
/// k_slow = sqrt(10 S(0)/(D0 t_block)), with Percus' S(0) = (1 - rho sigma)^2
/// and the bath's D0 = T_b/(m gamma) ([`theory::diffusion_coefficient_free`]);
/// 0 without friction (D0 infinite).
pub fn slow_mode_limit(p: &Params, block_time: f64) -> f64 {
    let s0 = theory::percus_structure_factor_k0(p.density(), p.sigma);
    (RELAXATIONS_PER_BLOCK * s0 / (theory::diffusion_coefficient_free(p) * block_time)).sqrt()
}

/// The k window rule of the Ornstein–Zernike fit of S(k) reported by
/// [`StructureFactor`]: [`OzWindow::for_rods`] from the larger of
/// [`slow_mode_limit`] and the third mode 6 pi/L.
pub fn oz_window(p: &Params, block_time: f64) -> OzWindow {
    let k_min = slow_mode_limit(p, block_time).max(6.0 * PI / p.length);
    OzWindow::for_rods(p.sigma, p.density(), k_min)
}

/// Velocity structure function S_v(k) = <|v~(k)|^2> [(length/time)^2],
/// v~(k) = N^{-1/2} sum_j v_j e^{-i k j} over rod labels j, k = 2 pi n/N,
/// n = 1..floor(N/2), by FFT, sampled every `every` bath steps. For
/// uncorrelated velocities (elastic rods) S_v(k) = <v^2> = T/m at all k.
///
/// Table `velocity_structure`: `k` [1/label], `s_v`, `stderr`.
pub struct VelocityStructure {
    fft: Arc<dyn Fft<f64>>,
    buf: Vec<Complex64>,
    scratch: Vec<Complex64>,
    every: u64,
    width: usize,
    /// Per mode: block means of |v~(k)|^2.
    blocks: StreamingBlockMeans,
}

impl std::fmt::Debug for VelocityStructure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("VelocityStructure")
            .field("n", &self.buf.len())
            .field("every", &self.every)
            .finish()
    }
}

impl VelocityStructure {
    pub fn new(_layout: &Layout, n: usize, every: u64) -> Self {
        assert!(n > 0 && every > 0);
        let fft = FftPlanner::new().plan_fft_forward(n);
        let scratch = vec![Complex64::default(); fft.get_inplace_scratch_len()];
        let width = n / 2;
        Self {
            fft,
            buf: vec![Complex64::default(); n],
            scratch,
            every,
            width,
            blocks: StreamingBlockMeans::new(width),
        }
    }
}

impl Observer for VelocityStructure {
    crate::accumulators!(blocks);

    fn name(&self) -> &str {
        "velocity_structure"
    }

    fn observe(&mut self, state: &State, step: &StepInfo) {
        if !step.step.is_multiple_of(self.every) {
            return;
        }
        for (b, &v) in self.buf.iter_mut().zip(&state.v) {
            *b = Complex64::new(v, 0.0);
        }
        self.fft
            .process_with_scratch(&mut self.buf, &mut self.scratch);
        let inv_n = 1.0 / state.n() as f64;
        let w = self.width;
        let row = self.blocks.sample(step.block);
        for (s, c) in row.iter_mut().zip(&self.buf[1..=w]) {
            *s += c.norm_sqr() * inv_n;
        }
    }

    fn report(&self, _p: &Params, _layout: &Layout) -> Report {
        let w = self.width;
        let n = self.buf.len() as f64;
        let (s, e) = self.blocks.estimates();
        let k = (1..=w).map(|j| 2.0 * PI * j as f64 / n).collect();
        let mut r = Report::default();
        r.push_table(Table::new(TableKind::VelocityStructure, vec![k, s, e]));
        r
    }
}

/// The options of S(k).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StructureFactorOptions {
    /// Bath steps between S(k) samples. Default (None): the larger of
    /// 2 tau_c and a cost floor that keeps the transform under about 5% of
    /// the engine's cost ([`StructureFactor::default_every`]).
    pub structure_factor_every: Option<u64>,
    /// Largest mode n_max of S(k) (k = 2 pi n/L, n = 1..n_max). Default
    /// (None): ceil(2 L/sigma) so that k_max sigma >= 4 pi, at least 2N,
    /// capped at `structure_factor_max_modes`.
    pub structure_factor_modes: Option<usize>,
    /// Cap on the automatic n_max. Default 65536.
    pub structure_factor_max_modes: usize,
}

impl Default for StructureFactorOptions {
    fn default() -> Self {
        Self {
            structure_factor_every: None,
            structure_factor_modes: None,
            structure_factor_max_modes: 65536,
        }
    }
}

impl Options for StructureFactorOptions {
    fn validate(&self) -> Result<(), ParamError> {
        positive_count(
            "structure_factor_max_modes",
            self.structure_factor_max_modes,
        )?;
        if self.structure_factor_modes == Some(0) {
            return Err(ParamError::new(
                "structure_factor_modes",
                "must be >= 1, got 0",
            ));
        }
        positive_steps("structure_factor_every", self.structure_factor_every)
    }
}

impl StructureFactorOptions {
    /// n_max: `structure_factor_modes`, or [`StructureFactor::default_modes`].
    pub fn modes(&self, p: &Params) -> usize {
        self.structure_factor_modes
            .unwrap_or_else(|| StructureFactor::default_modes(p, self.structure_factor_max_modes))
    }
}

impl Describe for StructureFactor {
    const NAME: &'static str = "structure_factor";
    type Options = StructureFactorOptions;
    fn memory(o: &StructureFactorOptions, cx: &Context, out: &mut Vec<MemoryTerm>) {
        // Three rows of streamed block means, the NUFFT grid and its output.
        let name = if o.structure_factor_modes.is_some() {
            "observers.structure_factor_modes"
        } else {
            "observers.structure_factor_max_modes"
        };
        out.push(MemoryTerm::new(
            name,
            Self::NAME,
            128.0 * o.modes(cx.params) as f64,
        ));
    }
    fn build(o: &StructureFactorOptions, cx: &Context) -> Option<Box<dyn Observer + Send>> {
        let p = cx.params;
        let modes = o.modes(p);
        let every = o.structure_factor_every.unwrap_or_else(|| {
            cx.steps_for(2.0 * cx.scales.mean_free_time)
                .max(StructureFactor::default_every(p.n, modes))
        });
        Some(Box::new(StructureFactor::new(
            cx.layout, p.n, p.length, modes, every,
        )))
    }
}

/// S_v(k) has no options of its own (it samples with the snapshots).
impl Describe for VelocityStructure {
    const NAME: &'static str = "velocity_structure";
    type Options = NoOptions;
    fn memory(_: &NoOptions, cx: &Context, out: &mut Vec<MemoryTerm>) {
        out.push(MemoryTerm::new("n", Self::NAME, 64.0 * cx.params.n as f64));
    }
    fn build(_: &NoOptions, cx: &Context) -> Option<Box<dyn Observer + Send>> {
        Some(Box::new(VelocityStructure::new(
            cx.layout,
            cx.params.n,
            cx.snapshot_every(),
        )))
    }
}
