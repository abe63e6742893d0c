//! The state point (physics) and the run controls, with validation.
//!
//! Units: lengths in the units of `length`, masses in units of `mass`
//! (m = 1 by default), temperatures in energy units (k_B = 1), times in the
//! unit implied by those (sqrt(m L^2 / T)). Every public field says its meaning.
//!
//! [`PARAMETERS`] lists every settable field once (key, flag, kind, unit,
//! help, default); the command line and config files are built from it.

mod table;

pub use table::{
    param, sweepable_keys, Field, ParamKind, ParamSpec, ParamValue, Section, PARAMETERS,
};

pub use crate::model::BathKind;
pub use crate::rules::ParamError;

use crate::model::{Bath, Boundary, CollisionLaw, Model, Restitution, Rods};
use crate::rules::{finite, non_negative, positive};
use serde::{Deserialize, Serialize};
use std::sync::atomic::{AtomicU64, Ordering};

/// How many times [`Params::validate`] has run in this process (a test
/// counts that a run validates its parameters once: [`crate::plan::Plan`]).
static VALIDATIONS: AtomicU64 = AtomicU64::new(0);

/// The count of [`Params::validate`] calls so far in this process.
#[doc(hidden)]
pub fn validation_count() -> u64 {
    VALIDATIONS.load(Ordering::Relaxed)
}

/// The physical state point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// Number of rods N (>= 1).
    pub n: usize,
    /// Ring circumference L \[length\].
    pub length: f64,
    /// Rod length sigma \[length\] (>= 0, N sigma < L).
    pub sigma: f64,
    /// Rod mass m \[mass\] (> 0).
    pub mass: f64,
    /// Coefficient of normal restitution r in [0, 1].
    pub restitution: f64,
    /// Bath friction gamma [1/time] (>= 0). For `kicks` only gamma T_b matters.
    pub gamma: f64,
    /// Bath temperature T_b \[energy\] (>= 0).
    pub bath_temperature: f64,
    /// Which bath heats the rods.
    pub bath: BathKind,
    /// Andersen collision rate nu per rod [1/time] (used by `andersen` only).
    pub andersen_rate: f64,
    /// Hard-core collisions on (false = free rods that pass through each other).
    pub collisions: bool,
    /// Momentum-conserving kicks (kramers and kicks baths): the start's
    /// total momentum and the mean of every step's kicks are removed, so
    /// the centre of mass stays at rest, as in Williams–MacKintosh-type
    /// simulations; the internal motion then receives (N - 1)/N of the
    /// bath's power. Off by default.
    #[serde(default)]
    pub momentum_conserving: bool,
}

impl Default for Params {
    /// The paper's common parameters (sigma = gamma = 0.2, T_b = m = 1) at
    /// N = 40, L = 40, r = 0.6.
    fn default() -> Self {
        Self {
            n: 40,
            length: 40.0,
            sigma: 0.2,
            mass: 1.0,
            restitution: 0.6,
            gamma: 0.2,
            bath_temperature: 1.0,
            bath: BathKind::Kramers,
            andersen_rate: 1.0,
            collisions: true,
            momentum_conserving: false,
        }
    }
}

impl Params {
    /// Check every rule; the first broken one is returned.
    pub fn validate(&self) -> Result<(), ParamError> {
        VALIDATIONS.fetch_add(1, Ordering::Relaxed);
        if self.n == 0 {
            return Err(ParamError::new("n", "must be >= 1, got 0"));
        }
        if self.n > u32::MAX as usize / 2 {
            return Err(ParamError::new(
                "n",
                format!("must be <= {}, got {}", u32::MAX / 2, self.n),
            ));
        }
        positive("length", self.length)?;
        non_negative("sigma", self.sigma)?;
        positive("mass", self.mass)?;
        finite("restitution", self.restitution)?;
        if !(0.0..=1.0).contains(&self.restitution) {
            return Err(ParamError::new(
                "restitution",
                format!("must lie in [0, 1], got {}", self.restitution),
            ));
        }
        non_negative("gamma", self.gamma)?;
        non_negative("bath_temperature", self.bath_temperature)?;
        Bath::of(self).validate()?;
        if self.collisions && self.n as f64 * self.sigma >= self.length {
            return Err(ParamError::new(
                "sigma",
                format!(
                    "must satisfy n*sigma < length (free length > 0), got n*sigma = {} >= length = {}",
                    self.n as f64 * self.sigma,
                    self.length
                ),
            ));
        }
        Ok(())
    }

    /// Number density rho = N/L [1/length].
    pub fn density(&self) -> f64 {
        self.n as f64 / self.length
    }

    /// Free length F = L - N sigma \[length\].
    pub fn free_length(&self) -> f64 {
        self.length - self.n as f64 * self.sigma
    }

    /// Mean free path lambda = (1 - rho sigma)/rho = F/N \[length\] (paper Eq. tauc).
    pub fn mean_free_path(&self) -> f64 {
        self.free_length() / self.n as f64
    }

    /// The model of this state point: its rods, collision law, boundary,
    /// field and bath ([`Model::of`]).
    pub fn model(&self) -> Model {
        Model::of(self)
    }

    /// The bath of this state point ([`Bath::of`]).
    pub fn bath(&self) -> Bath {
        Bath::of(self)
    }
}

impl Model {
    /// The model of state point `p`, assembled in this one place: N rods of
    /// mass m and length sigma, the constant restitution r (with the TC
    /// guard's default contact time; a run's [`Controls`] may set another,
    /// [`Controls::resolved_tc`]), a ring of circumference L, no field, and
    /// the bath of [`Bath::of`].
    pub fn of(p: &Params) -> Self {
        let mut m = Self {
            rods: Rods::one_kind(p.n, p.mass, p.sigma),
            law: CollisionLaw::new(Restitution::Constant(p.restitution)),
            boundary: Boundary::Ring { length: p.length },
            field: crate::model::Field::None,
            bath: Bath::of(p),
            collisions: p.collisions,
        };
        m.law = m.law.with_guard(default_tc(&m));
        m
    }
}

impl Bath {
    /// The bath of state point `p`.
    pub fn of(p: &Params) -> Self {
        Bath::new(
            p.bath,
            p.gamma,
            p.andersen_rate,
            p.bath_temperature,
            p.mass,
            p.momentum_conserving,
        )
    }
}

/// The guard's default contact time: [`TC_OVER_TAU_C`] times the mean free
/// time lambda sqrt(m/T) at the bath's temperature scale \[time\].
fn default_tc(m: &Model) -> f64 {
    // lambda of hard rods, even for free rods (on which the guard never
    // acts; only its value in the summary depends on it).
    let lambda = (m.boundary.length() - m.rods.total_length()) / m.rods.count() as f64;
    TC_OVER_TAU_C * lambda * (m.rods.mass(0) / m.bath.temperature_scale()).sqrt()
}

/// The inelastic-collapse guard: the TC model of Luding & McNamara
/// (Granular Matter 1, 113 (1998)). A collision that happens within `tc` of
/// either rod's previous collision is made elastic (r = 1). Triggers are
/// counted and reported; `max_events_per_step` is a last-resort cap that turns a
/// runaway cascade into an error instead of a hang.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Guard {
    /// Contact duration t_c \[time\]. `None`: `TC_OVER_TAU_C` times the
    /// estimated mean free time lambda sqrt(m/T_b).
    pub tc: Option<f64>,
    /// Hard cap on events in one bath step (error when exceeded).
    pub max_events_per_step: u64,
}

/// Default t_c in units of the mean free time lambda sqrt(m/T_b).
pub const TC_OVER_TAU_C: f64 = 1e-6;

impl Default for Guard {
    fn default() -> Self {
        Self {
            tc: None,
            max_events_per_step: 50_000_000,
        }
    }
}

/// Run controls: the bath step, the durations, the seed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Controls {
    /// Bath step tau \[time\]; `None` chooses it from the state point
    /// (see [`Controls::default_dt`]).
    pub dt: Option<f64>,
    /// Warm-up time before measuring \[time\].
    pub warmup: f64,
    /// Production (measurement) time \[time\].
    pub time: f64,
    /// Master seed: the run is a pure function of (params, controls).
    pub seed: u64,
    /// Number of blocks for block-averaged standard errors (4 to
    /// [`MAX_BLOCKS`]).
    pub blocks: usize,
    /// Collapse guard.
    pub guard: Guard,
    /// Most bath steps (warm-up + production) a run may take: a run that
    /// needs more is refused before it starts ([`crate::run::layout`]).
    #[serde(default = "default_max_steps")]
    pub max_steps: u64,
}

/// Default of [`Controls::max_steps`]: 1e10 bath steps, 100 times the
/// longest run of the reproduce presets (1.0e8: N = 160 on L = 40 in the
/// paper preset) and 3 times the longest in the test suite (the Ctrl-C test,
/// 3.1e9 steps of which it runs a second), and hours to days of work
/// (about 8e6 bath steps per second for a single rod, 1.7e8/N for N rods,
/// on one core of the benchmark machine).
pub const DEFAULT_MAX_STEPS: u64 = 10_000_000_000;

fn default_max_steps() -> u64 {
    DEFAULT_MAX_STEPS
}

/// Most blocks of the block-averaged errors (every observer keeps its
/// accumulators per block).
pub const MAX_BLOCKS: usize = 100_000;

/// Most bath steps of a warm-up or a production run whatever `max_steps`
/// (step counts stay exact in f64 below it).
pub const MAX_STEPS_CAP: f64 = 1e15;

impl Default for Controls {
    fn default() -> Self {
        Self {
            dt: None,
            warmup: 500.0,
            time: 5000.0,
            seed: 1,
            blocks: 32,
            guard: Guard::default(),
            max_steps: DEFAULT_MAX_STEPS,
        }
    }
}

/// Default bath step in units of the mean free time: tau = DT_OVER_TAU_C * tau_c.
pub const DT_OVER_TAU_C: f64 = 0.004;
/// Default bath step in units of 1/gamma: tau <= DT_GAMMA / gamma.
pub const DT_GAMMA: f64 = 0.002;

impl Controls {
    pub fn validate(&self, params: &Params) -> Result<(), ParamError> {
        if let Some(dt) = self.dt {
            positive("dt", dt)?;
        }
        non_negative("warmup", self.warmup)?;
        positive("time", self.time)?;
        if self.blocks < 4 {
            return Err(ParamError::new(
                "blocks",
                format!("must be >= 4, got {}", self.blocks),
            ));
        }
        if self.blocks > MAX_BLOCKS {
            return Err(ParamError::new(
                "blocks",
                format!("must be <= {MAX_BLOCKS}, got {}", self.blocks),
            ));
        }
        if let Some(tc) = self.guard.tc {
            non_negative("guard.tc", tc)?;
        }
        if self.guard.max_events_per_step == 0 {
            return Err(ParamError::new(
                "guard.max_events_per_step",
                "must be >= 1, got 0",
            ));
        }
        if self.max_steps == 0 {
            return Err(ParamError::new("max_steps", "must be >= 1, got 0"));
        }
        let dt = self.resolved_dt(params);
        if !(dt.is_finite() && dt > 0.0) {
            return Err(ParamError::new(
                "dt",
                format!("(automatic) must be a finite number > 0, got {dt} at this state point: give --dt"),
            ));
        }
        // NaN and infinite ratios are refused too.
        let warmup_steps = self.warmup / dt;
        if warmup_steps.is_nan() || warmup_steps > MAX_STEPS_CAP {
            return Err(ParamError::new(
                "warmup",
                format!("must be at most {MAX_STEPS_CAP:e} bath steps, got warmup/dt = {warmup_steps:.3e}"),
            ));
        }
        let steps = self.time / dt;
        if steps.is_nan() || steps > MAX_STEPS_CAP {
            return Err(ParamError::new(
                "time",
                format!("must be at most {MAX_STEPS_CAP:e} bath steps, got time/dt = {steps:.3e}"),
            ));
        }
        if self.blocks as f64 > steps.floor() {
            return Err(ParamError::new(
                "time",
                format!(
                    "must cover at least one bath step per block ({} blocks), got time/dt = {}",
                    self.blocks, steps
                ),
            ));
        }
        Ok(())
    }

    /// The bath step actually used \[time\].
    pub fn resolved_dt(&self, params: &Params) -> f64 {
        self.dt.unwrap_or_else(|| Self::default_dt(params))
    }

    /// The automatic bath step.
    ///
    /// tau = min(DT_OVER_TAU_C * tau_c, DT_GAMMA / gamma), with
    /// tau_c = lambda sqrt(m/T_b) the mean free time at the bath temperature
    /// (a lower bound on the true one, since T_g <= T_b). Without any bath
    /// (pure event-driven MD) the step is only a scheduling horizon: tau = tau_c.
    /// Free rods use lambda = L/N.
    pub fn default_dt(p: &Params) -> f64 {
        let lambda = if p.collisions {
            p.mean_free_path()
        } else {
            p.length / p.n as f64
        };
        let bath = Bath::of(p);
        let tau_c = lambda * (p.mass / bath.temperature_scale()).sqrt();
        if !bath.is_active() {
            return tau_c;
        }
        let mut dt = DT_OVER_TAU_C * tau_c;
        let rate = bath.forcing_rate();
        if rate > 0.0 {
            dt = dt.min(DT_GAMMA / rate);
        }
        dt
    }

    /// The guard's contact time t_c \[time\] actually used.
    pub fn resolved_tc(&self, p: &Params) -> f64 {
        self.guard.tc.unwrap_or_else(|| Model::of(p).law.guard_tc())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_params_are_valid() {
        Params::default().validate().unwrap();
        Controls::default().validate(&Params::default()).unwrap();
    }

    #[test]
    fn bad_values_name_parameter_and_rule() {
        let cases: Vec<(Params, &str)> = vec![
            (
                Params {
                    n: 0,
                    ..Params::default()
                },
                "n must be >= 1",
            ),
            (
                Params {
                    length: -1.0,
                    ..Params::default()
                },
                "length must be > 0",
            ),
            (
                Params {
                    sigma: f64::NAN,
                    ..Params::default()
                },
                "sigma must be a finite number",
            ),
            (
                Params {
                    mass: 0.0,
                    ..Params::default()
                },
                "mass must be > 0",
            ),
            (
                Params {
                    restitution: 1.5,
                    ..Params::default()
                },
                "restitution must lie in [0, 1]",
            ),
            (
                Params {
                    gamma: -0.1,
                    ..Params::default()
                },
                "gamma must be >= 0",
            ),
            (
                Params {
                    bath_temperature: f64::INFINITY,
                    ..Params::default()
                },
                "bath_temperature must be a finite",
            ),
            (
                Params {
                    n: 200,
                    ..Params::default()
                },
                "sigma must satisfy n*sigma < length",
            ),
        ];
        for (p, msg) in cases {
            let e = p.validate().unwrap_err().to_string();
            assert!(e.starts_with(msg), "{e:?} should start with {msg:?}");
        }
    }
}
