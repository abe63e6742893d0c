//! Read-only observers plugged into the run loop.
//!
//! The engine changes the state; an [`Observer`] only reads it: after every
//! production bath step it gets `&State` (positions, velocities) and a
//! [`StepInfo`] (the step's collisions and time integrals). When the run is
//! over, [`Observer::report`] turns what it accumulated into a [`Report`]:
//! scalars with standard errors and tables with standard errors, typed by
//! [`crate::results::Observable`] and [`crate::results::TableKind`] (declare
//! a new one there).

use crate::bath::Bath;
pub use crate::engine::Collision;
use crate::params::{ParamError, Params};
use crate::results::Report;
use crate::state::State;
use serde::{Deserialize, Serialize};

pub use crate::run::Layout;

pub mod clusters;
pub mod com_frame;
pub mod correlator;
pub mod msd;
pub mod pair_correlation;
pub mod pdf;
pub mod scattering;
pub mod structure;
pub mod thermo;
pub mod trajectory;
pub use clusters::Clusters;
pub mod vacf;
pub use com_frame::ComFrame;
pub use msd::Msd;
pub use pair_correlation::{PairCorrelation, PairCorrelationSettings};
pub use pdf::{CollisionTimePdf, SpacingPdf, VelocityPdf};
pub use scattering::Scattering;
pub use structure::{DensityModes, StructureFactor, VelocityStructure};
pub use thermo::Thermo;
pub use trajectory::Trajectory;
pub use vacf::Vacf;

/// Which observers a run carries, and their settings. The thermodynamic
/// scalars ([`Thermo`]) are always on. TOML/JSON keys are the field names;
/// missing keys take the defaults below, unknown keys are an error.
///
/// Ranges and sampling intervals default from the state point, in units of
/// the thermal speed sqrt(T_b/m), the mean free path lambda = F/N (L/N for
/// free rods) and the mean free time tau_c = lambda sqrt(m/T_b) (T_b is an
/// upper bound on T_g, so tau_c(T_b) is a lower bound on the real one; T = 1
/// stands in for T_b = 0). See [`ObserverConfig::validate`] for the rules.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ObserverConfig {
    /// Velocity histogram P(v) and moments <v^n>, n = 1..4 ([`VelocityPdf`]).
    pub velocity_pdf: bool,
    /// Centre-to-centre spacing histogram P(dx) ([`SpacingPdf`]).
    pub spacing_pdf: bool,
    /// Histogram of the times between successive collisions of one rod
    /// ([`CollisionTimePdf`]; runs with collisions and N >= 2 only).
    pub collision_time_pdf: bool,
    /// Static structure factor S(k), k = 2 pi n/L ([`StructureFactor`]).
    pub structure_factor: bool,
    /// Velocity structure function S_v(k) over labels ([`VelocityStructure`]).
    pub velocity_structure: bool,
    /// Mean-square displacement R(t), multiple-tau ([`Msd`]).
    pub msd: bool,
    /// Pair correlation g(x) ([`PairCorrelation`]; N >= 2).
    pub pair_correlation: bool,
    /// Clusters of rods joined by small gaps ([`Clusters`]).
    pub clusters: bool,
    /// Velocity autocorrelation C(t), multiple-tau ([`Vacf`]; lags,
    /// sampling and origins as the MSD's).
    pub vacf: bool,
    /// Intermediate scattering function F(k,t) at the smallest
    /// wavevectors and the collective diffusion D(k) ([`Scattering`]).
    pub intermediate_scattering: bool,
    /// Centre-of-mass frame T_g, kurtosis, pressure and P(v) ([`ComFrame`]).
    pub com_frame: bool,
    /// Velocity histogram covers [-a, a), a = `velocity_pdf_range` sqrt(T_b/m). Default 6.
    pub velocity_pdf_range: f64,
    /// Bins of the velocity histogram. Default 120.
    pub velocity_pdf_bins: usize,
    /// Spacing histogram covers [sigma, sigma + `spacing_pdf_range` lambda)
    /// ([0, range L/N) for free rods). Default 12.
    pub spacing_pdf_range: f64,
    /// Bins of the spacing histogram. Default 150.
    pub spacing_pdf_bins: usize,
    /// Collision-time histogram covers [0, `collision_time_pdf_range` tau_c). Default 15.
    pub collision_time_pdf_range: f64,
    /// Bins of the collision-time histogram. Default 150.
    pub collision_time_pdf_bins: usize,
    /// Bath steps between the snapshots of `velocity_pdf`, `spacing_pdf` and
    /// `velocity_structure`. Default (None): tau_c/4, at least 1.
    pub snapshot_every: Option<u64>,
    /// Bath steps between S(k) samples. Default (None): the larger of
    /// 2 tau_c and a cost floor that keeps the transform under about 5% of
    /// the engine's cost (see [`StructureFactor::default_every`]).
    pub structure_factor_every: Option<u64>,
    /// Largest mode n_max of S(k) (k = 2 pi n/L, n = 1..n_max). Default
    /// (None): ceil(2 L/sigma) so that k_max sigma >= 4 pi, at least 2N,
    /// capped at `structure_factor_max_modes`.
    pub structure_factor_modes: Option<usize>,
    /// Cap on the automatic n_max. Default 65536.
    pub structure_factor_max_modes: usize,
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
    /// and the bath's time 1/gamma or 1/nu ([`Scales::velocity_time`]; 13
    /// bath steps at the paper point, where t_v = tau_c = 0.8): origins
    /// much closer than the velocity correlation time add nothing (at the
    /// paper point every error bar is the same within 0.5% as with every
    /// sample an origin), and the finest levels, pairing every sample with
    /// m - 1 stored ones, would otherwise be most of the observers' cost.
    pub msd_origin_every: Option<u64>,
    /// g(x) covers [sigma, `pair_correlation_range` L) ([0, ...) for free
    /// rods), in (0, 1/2]. Default 1/4.
    pub pair_correlation_range: f64,
    /// Bin width of g(x) in units of lambda (L/N for free rods); at most
    /// 10^6 bins (wider bins beyond). Default 0.1.
    pub pair_correlation_bin_width: f64,
    /// Bath steps between g(x) samples. Default (None): the larger of
    /// 2 tau_c and a cost floor that keeps g(x) under about 5% of the
    /// engine's cost ([`PairCorrelation::default_every`]).
    pub pair_correlation_every: Option<u64>,
    /// Window of the power-law fit g(x) = A x^-eta
    /// (`pair_correlation_exponent`): from `pair_correlation_fit_from`
    /// lambda (past the contact structure) to `pair_correlation_fit_to` L
    /// (well inside the ring, whose finite size bends g back to 1).
    /// Defaults 5 and 1/20.
    pub pair_correlation_fit_from: f64,
    pub pair_correlation_fit_to: f64,
    /// Gap below which neighbours are joined in a cluster, in units of
    /// lambda (L/N for free rods); sampled with the snapshots. Default 0.1.
    pub cluster_threshold: f64,
    /// Trajectory window ([`Trajectory`]): frames recorded from the start
    /// of production, 0 for none (at most 10^6). Default 0.
    pub trajectory_frames: usize,
    /// Bath steps between trajectory frames. Default (None): tau_c/2.
    pub trajectory_every: Option<u64>,
    /// Rods recorded: labels 0..`trajectory_rods` (a stretch of the ring).
    /// Default (None): all.
    pub trajectory_rods: Option<usize>,
    /// Modes n = 1..`intermediate_scattering_modes` of F(k,t), k = 2 pi n/L. Default 16.
    pub intermediate_scattering_modes: usize,
    /// Bath steps between F(k,t) samples. Default (None): tau_c/4, at least 1.
    pub intermediate_scattering_every: Option<u64>,
}

impl Default for ObserverConfig {
    /// Everything on (a single run); sweeps use [`ObserverConfig::scalars_only`].
    fn default() -> Self {
        Self::all()
    }
}

impl ObserverConfig {
    /// Every observer on, default settings.
    pub fn all() -> Self {
        Self {
            velocity_pdf: true,
            spacing_pdf: true,
            collision_time_pdf: true,
            structure_factor: true,
            velocity_structure: true,
            msd: true,
            vacf: true,
            intermediate_scattering: true,
            com_frame: true,
            velocity_pdf_range: 6.0,
            velocity_pdf_bins: 120,
            spacing_pdf_range: 12.0,
            spacing_pdf_bins: 150,
            collision_time_pdf_range: 15.0,
            collision_time_pdf_bins: 150,
            snapshot_every: None,
            structure_factor_every: None,
            structure_factor_modes: None,
            structure_factor_max_modes: 65536,
            msd_base: 8,
            msd_every: 1,
            msd_origin_every: None,
            pair_correlation: true,
            clusters: true,
            pair_correlation_range: 0.25,
            pair_correlation_bin_width: 0.1,
            pair_correlation_every: None,
            pair_correlation_fit_from: 5.0,
            pair_correlation_fit_to: 0.05,
            cluster_threshold: 0.1,
            trajectory_frames: 0,
            trajectory_every: None,
            trajectory_rods: None,
            intermediate_scattering_modes: 16,
            intermediate_scattering_every: None,
        }
    }

    /// Only [`Thermo`], default settings for the rest.
    pub fn scalars_only() -> Self {
        Self {
            velocity_pdf: false,
            spacing_pdf: false,
            collision_time_pdf: false,
            structure_factor: false,
            velocity_structure: false,
            msd: false,
            pair_correlation: false,
            clusters: false,
            vacf: false,
            intermediate_scattering: false,
            com_frame: false,
            ..Self::all()
        }
    }

    /// Check the settings; the first broken rule is returned. [`build`]
    /// panics on a configuration that fails this check.
    pub fn validate(&self) -> Result<(), ParamError> {
        let ranges = [
            ("velocity_pdf_range", self.velocity_pdf_range),
            ("spacing_pdf_range", self.spacing_pdf_range),
            ("collision_time_pdf_range", self.collision_time_pdf_range),
            (
                "pair_correlation_bin_width",
                self.pair_correlation_bin_width,
            ),
            ("pair_correlation_fit_from", self.pair_correlation_fit_from),
            ("cluster_threshold", self.cluster_threshold),
        ];
        for (name, x) in ranges {
            if !(x.is_finite() && x > 0.0) {
                return Err(ParamError::new(
                    name,
                    format!("must be a finite number > 0, got {x}"),
                ));
            }
        }
        let counts = [
            ("velocity_pdf_bins", self.velocity_pdf_bins),
            ("spacing_pdf_bins", self.spacing_pdf_bins),
            ("collision_time_pdf_bins", self.collision_time_pdf_bins),
            (
                "structure_factor_max_modes",
                self.structure_factor_max_modes,
            ),
            (
                "intermediate_scattering_modes",
                self.intermediate_scattering_modes,
            ),
        ];
        for (name, x) in counts {
            if x == 0 {
                return Err(ParamError::new(name, "must be >= 1, got 0"));
            }
        }
        if self.structure_factor_modes == Some(0) {
            return Err(ParamError::new(
                "structure_factor_modes",
                "must be >= 1, got 0",
            ));
        }
        for (name, x) in [
            ("snapshot_every", self.snapshot_every),
            ("structure_factor_every", self.structure_factor_every),
            ("msd_every", Some(self.msd_every)),
            ("msd_origin_every", self.msd_origin_every),
            ("pair_correlation_every", self.pair_correlation_every),
            ("trajectory_every", self.trajectory_every),
            (
                "intermediate_scattering_every",
                self.intermediate_scattering_every,
            ),
        ] {
            if x == Some(0) {
                return Err(ParamError::new(name, "must be >= 1 (bath steps), got 0"));
            }
        }
        if self.msd_base < 2 {
            return Err(ParamError::new(
                "msd_base",
                format!("must be >= 2, got {}", self.msd_base),
            ));
        }
        for (name, x) in [
            ("pair_correlation_range", self.pair_correlation_range),
            ("pair_correlation_fit_to", self.pair_correlation_fit_to),
        ] {
            if !(x > 0.0 && x <= 0.5) {
                return Err(ParamError::new(
                    name,
                    format!("must lie in (0, 0.5] (a fraction of L), got {x}"),
                ));
            }
        }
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

impl ObserverConfig {
    /// The names of the observer switches (the boolean fields), as
    /// `--observers` and the Python `observers=` take them.
    pub fn switch_names() -> Vec<String> {
        let v = serde_json::to_value(Self::all()).expect("ObserverConfig serialises");
        v.as_object()
            .map(|o| {
                o.iter()
                    .filter(|(_, v)| v.is_boolean())
                    .map(|(k, _)| k.clone())
                    .collect()
            })
            .unwrap_or_default()
    }

    /// This configuration with exactly the observers of `list` switched on:
    /// `all`, `none` (or empty) or a comma list of [`Self::switch_names`];
    /// the settings (bins, ranges, sampling) are kept.
    pub fn with_observers(&self, list: &str) -> Result<Self, ParamError> {
        let names = Self::switch_names();
        let list = list.trim();
        let on: Vec<&str> = match list {
            "all" => names.iter().map(String::as_str).collect(),
            "none" | "" => vec![],
            _ => list
                .split(',')
                .map(str::trim)
                .filter(|s| !s.is_empty())
                .collect(),
        };
        if let Some(name) = on.iter().find(|n| !names.iter().any(|m| m == *n)) {
            return Err(ParamError::new(
                "observers",
                format!(
                    "has no observer `{name}` (expected all, none or a comma list of: {})",
                    names.join(", ")
                ),
            ));
        }
        let mut v = serde_json::to_value(self).expect("ObserverConfig serialises");
        let obj = v.as_object_mut().expect("ObserverConfig is a struct");
        for name in &names {
            obj.insert(
                name.clone(),
                serde_json::Value::Bool(on.contains(&name.as_str())),
            );
        }
        serde_json::from_value(v).map_err(|e| ParamError::new("observers", e.to_string()))
    }
}

impl ObserverConfig {
    /// Bath steps between the snapshots of the pdfs and of S_v(k):
    /// `snapshot_every`, or by default the step count closest to tau_c/4
    /// ([`Scales::mean_free_time`]), at least 1.
    pub fn resolved_snapshot_every(&self, p: &Params, dt: f64) -> u64 {
        self.snapshot_every
            .unwrap_or_else(|| steps_for(0.25 * Scales::of(p).mean_free_time, dt))
    }
}

/// Natural scales of a state point, used for the default ranges and
/// sampling intervals of the observers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scales {
    /// Reference temperature T_b (1 when T_b = 0) \[energy\].
    pub temperature: f64,
    /// Thermal speed sqrt(T/m) [length/time].
    pub thermal_speed: f64,
    /// Mean free path lambda = F/N (L/N for free rods) \[length\].
    pub mean_free_path: f64,
    /// Mean free time tau_c = lambda sqrt(m/T) \[time\].
    pub mean_free_time: f64,
    /// Time over which a rod's velocity decorrelates at most: the smaller
    /// of tau_c and the bath's own time, 1/gamma (Kramers, gamma > 0) or
    /// 1/nu (Andersen, nu > 0); tau_c for the kicks bath (no friction) \[time\].
    pub velocity_time: f64,
}

impl Scales {
    pub fn of(p: &Params) -> Self {
        let temperature = if p.bath_temperature > 0.0 {
            p.bath_temperature
        } else {
            1.0
        };
        let mean_free_path = if p.collisions {
            p.mean_free_path()
        } else {
            p.length / p.n as f64
        };
        let thermal_speed = (temperature / p.mass).sqrt();
        let mean_free_time = mean_free_path / thermal_speed;
        let bath_rate = Bath::of(p).relaxation_rate().unwrap_or(0.0);
        let velocity_time = if bath_rate > 0.0 {
            mean_free_time.min(1.0 / bath_rate)
        } else {
            mean_free_time
        };
        Self {
            temperature,
            thermal_speed,
            mean_free_path,
            mean_free_time,
            velocity_time,
        }
    }
}

/// Largest trajectory window, in frames.
pub const MAX_TRAJECTORY_FRAMES: usize = 1_000_000;
/// Most bins of g(x).
const MAX_PAIR_BINS: f64 = 1e6;

/// Default spacing of the MSD's time origins in units of
/// [`Scales::velocity_time`].
const MSD_ORIGIN_SPACING: f64 = 0.05;

/// Bath steps closest to a time interval, at least 1.
fn steps_for(time: f64, dt: f64) -> u64 {
    ((time / dt).round() as u64).max(1)
}

/// The observers of a run, [`Thermo`] first, then the enabled ones in the
/// order of the fields of [`ObserverConfig`]. The caller owns them and passes
/// `&mut` references to [`crate::run::run`].
///
/// Free rods (`collisions == false`) pass each other: `spacing_pdf` then
/// uses the sorted ring positions (x mod L) and the range [0, range L/N);
/// `structure_factor` uses x mod L as always; `velocity_structure` stays
/// over labels (flat, the rods being independent); `collision_time_pdf` is
/// left out (there are no collisions), as it is for a single rod.
///
/// # Panics
/// If `cfg` fails [`ObserverConfig::validate`].
pub fn build(p: &Params, layout: &Layout, cfg: &ObserverConfig) -> Vec<Box<dyn Observer + Send>> {
    if let Err(e) = cfg.validate() {
        panic!("invalid observer configuration: {e}");
    }
    let sc = Scales::of(p);
    let snapshot_every = cfg.resolved_snapshot_every(p, layout.dt);
    let mut v: Vec<Box<dyn Observer + Send>> = vec![Box::new(Thermo::new(layout))];
    if cfg.velocity_pdf {
        let a = cfg.velocity_pdf_range * sc.thermal_speed;
        v.push(Box::new(VelocityPdf::new(
            layout,
            a,
            cfg.velocity_pdf_bins,
            snapshot_every,
        )));
    }
    if cfg.spacing_pdf {
        let (lo, hi) = if p.collisions {
            (p.sigma, p.sigma + cfg.spacing_pdf_range * sc.mean_free_path)
        } else {
            (0.0, cfg.spacing_pdf_range * sc.mean_free_path)
        };
        v.push(Box::new(SpacingPdf::new(
            layout,
            lo,
            hi,
            cfg.spacing_pdf_bins,
            snapshot_every,
            !p.collisions,
        )));
    }
    if cfg.collision_time_pdf && p.collisions && p.n >= 2 {
        v.push(Box::new(CollisionTimePdf::new(
            layout,
            p.n,
            cfg.collision_time_pdf_range * sc.mean_free_time,
            cfg.collision_time_pdf_bins,
        )));
    }
    if cfg.structure_factor {
        let modes = cfg
            .structure_factor_modes
            .unwrap_or_else(|| StructureFactor::default_modes(p, cfg.structure_factor_max_modes));
        let every = cfg.structure_factor_every.unwrap_or_else(|| {
            steps_for(2.0 * sc.mean_free_time, layout.dt)
                .max(StructureFactor::default_every(p.n, modes))
        });
        v.push(Box::new(StructureFactor::new(
            layout, p.n, p.length, modes, every,
        )));
    }
    if cfg.velocity_structure {
        v.push(Box::new(VelocityStructure::new(
            layout,
            p.n,
            snapshot_every,
        )));
    }
    let origin_every = cfg
        .msd_origin_every
        .unwrap_or_else(|| steps_for(MSD_ORIGIN_SPACING * sc.velocity_time, layout.dt))
        .div_ceil(cfg.msd_every);
    if cfg.msd {
        v.push(Box::new(Msd::with_origin_spacing(
            layout,
            p.n,
            cfg.msd_base,
            cfg.msd_every,
            origin_every,
        )));
    }
    if cfg.vacf {
        v.push(Box::new(Vacf::new(
            layout,
            p.n,
            cfg.msd_base,
            cfg.msd_every,
            origin_every,
        )));
    }
    if cfg.intermediate_scattering {
        let every = cfg
            .intermediate_scattering_every
            .unwrap_or_else(|| steps_for(0.25 * sc.mean_free_time, layout.dt));
        v.push(Box::new(Scattering::new(
            layout,
            p.n,
            p.length,
            cfg.intermediate_scattering_modes,
            SCATTERING_BASE,
            every,
            Scattering::default_fit_start(p, sc.mean_free_time),
        )));
    }
    if cfg.com_frame {
        // P(c) scaled by the expected granular temperature (Eq. (Tg), or the
        // Williams–MacKintosh form for kicks), T_b when it has none.
        let t_g = crate::theory::granular_temperature(p);
        let t = if t_g.is_finite() && t_g > 0.0 {
            t_g
        } else {
            sc.temperature
        };
        v.push(Box::new(ComFrame::new(
            layout,
            cfg.velocity_pdf_range * (t / p.mass).sqrt(),
            cfg.velocity_pdf_bins,
            snapshot_every,
        )));
    }
    let lo = if p.collisions { p.sigma } else { 0.0 };
    let hi = cfg.pair_correlation_range * p.length;
    if cfg.pair_correlation && p.n >= 2 && hi > lo {
        let width = cfg.pair_correlation_bin_width * sc.mean_free_path;
        let bins = ((hi - lo) / width).round().clamp(1.0, MAX_PAIR_BINS) as usize;
        let every = cfg.pair_correlation_every.unwrap_or_else(|| {
            steps_for(2.0 * sc.mean_free_time, layout.dt)
                .max(PairCorrelation::default_every(p.n, p.length, hi))
        });
        let contact_window = if p.collisions {
            p.sigma.min(sc.mean_free_path)
        } else {
            sc.mean_free_path
        };
        v.push(Box::new(PairCorrelation::new(
            layout,
            p.length,
            PairCorrelationSettings {
                lo,
                hi,
                bins,
                every,
                sort: !p.collisions,
                contact_window,
                fit_window: [
                    cfg.pair_correlation_fit_from * sc.mean_free_path,
                    cfg.pair_correlation_fit_to * p.length,
                ],
            },
        )));
    }
    if cfg.clusters && p.n >= 1 {
        v.push(Box::new(Clusters::new(
            layout,
            cfg.cluster_threshold * sc.mean_free_path,
            snapshot_every,
            !p.collisions,
        )));
    }
    if cfg.trajectory_frames > 0 {
        let every = cfg
            .trajectory_every
            .unwrap_or_else(|| steps_for(0.5 * sc.mean_free_time, layout.dt));
        v.push(Box::new(Trajectory::of_rods(
            layout,
            0..cfg.trajectory_rods.unwrap_or(p.n),
            every,
            cfg.trajectory_frames,
        )));
    }
    v
}

/// Level base of the F(k,t) correlator: 15 lags per factor 16 of lag,
/// enough points for the fit of D(k) over its window.
const SCATTERING_BASE: usize = 16;

/// What happened during one bath step.
#[derive(Debug, Clone, Copy)]
pub struct StepInfo<'a> {
    /// Index of the step within production (0-based).
    pub step: u64,
    /// Block the step belongs to.
    pub block: usize,
    /// Bath step tau \[time\].
    pub dt: f64,
    /// Collisions of the step in time order (empty unless some observer
    /// asked for them through [`Observer::wants_collisions`]).
    pub collisions: &'a [Collision],
    /// Number of collisions in the step.
    pub n_collisions: u64,
    /// Collisions faster than the reporting threshold (see `Counters`).
    pub n_fast_collisions: u64,
    /// Sum of collision impulses in the step [mass length/time].
    pub impulse_sum: f64,
    /// Exact time integral over the step of sum_i m v_i(t)^2 [energy time]
    /// along the simulated trajectory (friction flights and collisions).
    pub kinetic_integral: f64,
}

/// A read-only measurement.
pub trait Observer {
    /// Short name, used in messages.
    fn name(&self) -> &str;
    /// Whether the engine should record every collision for this observer.
    fn wants_collisions(&self) -> bool {
        false
    }
    /// Called after every production bath step (after the kicks).
    fn observe(&mut self, state: &State, step: &StepInfo);
    /// The finished measurement.
    fn report(&self, params: &Params, layout: &Layout) -> Report;
    /// What the observer has accumulated so far, for a checkpoint: every
    /// field that [`Observer::observe`] changes (not its settings nor its
    /// scratch), in a compact binary form ([`save_state`]). Write both this
    /// and [`Observer::restore`] with one line, [`crate::accumulators!`].
    fn save(&self) -> Vec<u8>;
    /// Take back what [`Observer::save`] wrote, into an observer built by
    /// the same constructor with the same arguments; `observe` then goes on
    /// exactly as it would have in the observer that was saved.
    fn restore(&mut self, bytes: &[u8]) -> Result<(), RestoreError>;
}

/// Bytes that [`Observer::restore`] cannot take back.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct RestoreError(pub String);

/// An observer's accumulators as bytes (postcard: f64 bit for bit).
pub fn save_state<T: Serialize + ?Sized>(x: &T) -> Vec<u8> {
    postcard::to_stdvec(x).expect("observer accumulators serialise")
}

/// The accumulators [`save_state`] wrote; every byte must be used.
pub fn restore_state<T: serde::de::DeserializeOwned>(bytes: &[u8]) -> Result<T, RestoreError> {
    match postcard::take_from_bytes(bytes) {
        Ok((x, [])) => Ok(x),
        Ok((_, rest)) => Err(RestoreError(format!(
            "{} bytes left over: saved by another kind of observer",
            rest.len()
        ))),
        Err(e) => Err(RestoreError(e.to_string())),
    }
}

/// [`Observer::save`] and [`Observer::restore`] over the named fields of
/// the observer (each `Serialize + Deserialize`), inside its
/// `impl Observer`: `rodgas::accumulators!(blocks, hist);`.
#[macro_export]
macro_rules! accumulators {
    ($($field:ident),+ $(,)?) => {
        fn save(&self) -> Vec<u8> {
            $crate::observe::save_state(&($(&self.$field,)+))
        }
        fn restore(&mut self, bytes: &[u8]) -> Result<(), $crate::observe::RestoreError> {
            ($(self.$field,)+) = $crate::observe::restore_state(bytes)?;
            Ok(())
        }
    };
}
