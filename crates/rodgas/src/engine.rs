//! One bath step: friction flights, collisions in exact time order, the
//! collapse guard, and the bath kicks.
//!
//! Within a step every rod's trajectory is stored as a *virtual initial
//! condition* (x0, v0) at the step start, such that x(t) = x0 + v0 phi(t),
//! v(t) = v0 e^{-gamma t} (see [`crate::kinematics`]). A collision at t*
//! changes a rod's velocity to w; its new virtual state is
//! v0 = w e^{gamma t*}, x0 = x(t*) - v0 phi(t*). So every pair's gap is
//! g(t) = G - U phi(t) with G, U from virtual values, and all contact times are
//! computed by the same closed form with no per-rod clock.
//!
//! Cost per step: one O(N) pass to find the pairs that can close within the
//! step (g < u phi(tau), no transcendental), O(log) per collision in a binary
//! heap with lazy invalidation by per-rod counters, one O(N) pass to finish
//! the flights and kick.

use crate::kinematics::{collide, collides_within, flight_distance_factor, time_to_contact};
use crate::noise::{Noise, Purpose};
use crate::observe::Collision;
use crate::params::{BathKind, Controls, ParamError, Params};
use crate::queue::{BucketQueue, Event, EventKind, EventQueue};
use crate::state::State;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Approach speed, in units of sqrt(T_b/m), above which a collision counts
/// as "fast" (the guard-independent collision rate of DESIGN §3).
pub const FAST_COLLISION_SPEED: f64 = 1e-3;

/// Counts of what the engine did.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Counters {
    /// Bath steps taken (warm-up included).
    pub steps: u64,
    /// Collisions resolved.
    pub collisions: u64,
    /// Collisions faster than FAST_COLLISION_SPEED sqrt(T_b/m).
    pub fast_collisions: u64,
    /// Collisions the TC guard made elastic.
    pub guard_triggers: u64,
    /// Andersen redraws.
    pub andersen_events: u64,
    /// Stale queue entries discarded.
    pub stale_events: u64,
    /// Largest number of collisions in one step.
    pub max_collisions_in_step: u64,
}

#[derive(Debug, Clone, Error, PartialEq)]
pub enum EngineError {
    #[error("invalid parameter: {0}")]
    Param(#[from] ParamError),
    #[error("inelastic collapse: more than {limit} events in bath step {step} (time {time}); raise guard.tc or lower dt")]
    Collapse { step: u64, time: f64, limit: u64 },
    #[error("non-finite contact time for pair ending at rod {rod} in step {step}")]
    NonFinite { step: u64, rod: usize },
}

/// (e^{-gamma t}, phi(t), phi_2(t)) with phi(t) = (1 - e^{-gamma t})/gamma and
/// phi_2(t) = (1 - e^{-2 gamma t})/(2 gamma), from one `expm1`
/// (1 - e^{-2x} = (1 - e^{-x})(1 + e^{-x})); exact limits for gamma = 0.
#[inline(always)]
fn flight_factors(gamma: f64, t: f64) -> (f64, f64, f64) {
    if gamma == 0.0 {
        return (1.0, t, t);
    }
    let em1 = (-gamma * t).exp_m1();
    (1.0 + em1, -em1 / gamma, -em1 * (2.0 + em1) / (2.0 * gamma))
}

/// The per-step constants of the bath.
#[derive(Debug, Clone, Copy)]
struct StepConsts {
    /// Friction during flights [1/time].
    gamma: f64,
    /// phi(tau) [time].
    phi_dt: f64,
    /// e^{-gamma tau}.
    decay_dt: f64,
    /// (1 - e^{-2 gamma tau})/(2 gamma) [time]: integral of e^{-2 gamma t} over the step.
    phi2_dt: f64,
    /// Standard deviation of the end-of-step kick [length/time] (0: no kick).
    kick_sd: f64,
}

/// The event-driven engine for one system.
#[derive(Debug, Clone)]
pub struct Engine<Q: EventQueue = BucketQueue> {
    params: Params,
    dt: f64,
    tc: f64,
    fast_speed: f64,
    max_events: u64,
    consts: StepConsts,
    noise: Noise,
    state: State,
    step: u64,
    /// Per-rod change counters for lazy invalidation (valid within a step).
    version: Vec<u32>,
    /// Absolute time of each rod's last collision (for the TC guard).
    last_collision: Vec<f64>,
    /// Absolute time of each rod's next Andersen event.
    andersen_next: Vec<f64>,
    /// Andersen events so far per rod (keys its random stream).
    andersen_count: Vec<u64>,
    queue: Q,
    record: bool,
    /// Events pushed in the previous step (sizes the bucket queue).
    expected_events: usize,
    pushed: usize,
    collisions: Vec<Collision>,
    counters: Counters,
    // per-step accumulators
    kinetic_correction: f64,
    step_impulse: f64,
    step_collisions: u64,
    step_fast: u64,
}

/// What one call of [`Engine::step`] reports.
#[derive(Debug, Clone, Copy, Default)]
pub struct StepTotals {
    pub collisions: u64,
    pub fast_collisions: u64,
    /// Sum of collision impulses [mass length/time].
    pub impulse_sum: f64,
    /// Integral over the step of sum_i m v_i^2 [energy time].
    pub kinetic_integral: f64,
}

impl Engine<BucketQueue> {
    /// A new system on a lattice with Maxwellian velocities.
    pub fn new(params: &Params, controls: &Controls) -> Result<Self, EngineError> {
        Self::with_queue(params, controls, BucketQueue::default())
    }
}

impl<Q: EventQueue> Engine<Q> {
    /// As [`Engine::new`] with a chosen event queue (tests compare queues).
    pub fn with_queue(params: &Params, controls: &Controls, queue: Q) -> Result<Self, EngineError> {
        params.validate()?;
        controls.validate(params)?;
        let noise = Noise::new(controls.seed);
        let state = State::lattice(params, &noise);
        Self::from_state(params, controls, state, queue)
    }

    /// Start from a given state (positions must respect the hard cores).
    pub fn from_state(
        params: &Params,
        controls: &Controls,
        state: State,
        queue: Q,
    ) -> Result<Self, EngineError> {
        params.validate()?;
        controls.validate(params)?;
        if state.n() != params.n {
            return Err(ParamError::new(
                "state",
                format!("must hold n = {} rods, got {}", params.n, state.n()),
            )
            .into());
        }
        if params.collisions {
            state
                .check_hard_core(1e-9 * params.length)
                .map_err(|e| ParamError::new("state", format!("must have no overlap: {e}")))?;
        }
        let dt = controls.resolved_dt(params);
        let gamma = params.flight_friction();
        let t_scale = if params.bath_temperature > 0.0 {
            params.bath_temperature
        } else {
            1.0
        };
        let kick_sd = match params.bath {
            BathKind::Kramers => (params.bath_temperature / params.mass
                * -(-2.0 * params.gamma * dt).exp_m1())
            .sqrt(),
            BathKind::Kicks => {
                (2.0 * params.gamma * params.bath_temperature * dt / params.mass).sqrt()
            }
            BathKind::Andersen => 0.0,
        };
        let consts = StepConsts {
            gamma,
            phi_dt: flight_distance_factor(gamma, dt),
            decay_dt: (-gamma * dt).exp(),
            phi2_dt: flight_distance_factor(2.0 * gamma, dt),
            kick_sd,
        };
        let n = params.n;
        let noise = Noise::new(controls.seed);
        let mut andersen_next = Vec::new();
        if params.bath == BathKind::Andersen && params.andersen_rate > 0.0 {
            let key = noise.step_key(u64::MAX, Purpose::Andersen);
            andersen_next = (0..n)
                .map(|i| key.rod(i as u64).exponential() / params.andersen_rate)
                .collect();
        }
        Ok(Self {
            params: params.clone(),
            dt,
            tc: controls.resolved_tc(params),
            fast_speed: FAST_COLLISION_SPEED * (t_scale / params.mass).sqrt(),
            consts,
            noise,
            max_events: controls.guard.max_events_per_step,
            state,
            step: 0,
            version: vec![0; n],
            last_collision: vec![f64::NEG_INFINITY; n],
            andersen_next,
            andersen_count: vec![
                0;
                if params.bath == BathKind::Andersen {
                    n
                } else {
                    0
                }
            ],
            queue,
            record: false,
            expected_events: n / 8 + 8,
            pushed: 0,
            collisions: Vec::new(),
            counters: Counters::default(),
            kinetic_correction: 0.0,
            step_impulse: 0.0,
            step_collisions: 0,
            step_fast: 0,
        })
    }

    pub fn state(&self) -> &State {
        &self.state
    }
    pub fn params(&self) -> &Params {
        &self.params
    }
    /// Bath step tau in use [time].
    pub fn dt(&self) -> f64 {
        self.dt
    }
    /// TC guard contact time in use [time].
    pub fn tc(&self) -> f64 {
        self.tc
    }
    pub fn counters(&self) -> Counters {
        self.counters
    }
    /// Record every collision of each step (for observers that want them).
    pub fn set_record_collisions(&mut self, on: bool) {
        self.record = on;
    }
    /// The collisions of the last step (when recording).
    pub fn last_collisions(&self) -> &[Collision] {
        &self.collisions
    }

    #[inline(always)]
    fn left_of(&self, i: usize) -> usize {
        if i == 0 {
            self.params.n - 1
        } else {
            i - 1
        }
    }

    /// Virtual gap G and approach speed U of pair i = (i-1, i).
    #[inline(always)]
    fn pair_gap(&self, i: usize) -> (f64, f64) {
        let l = self.left_of(i);
        let x = &self.state.x;
        let v = &self.state.v;
        let wrap = if i == 0 { self.state.length } else { 0.0 };
        (x[i] + wrap - x[l] - self.state.sigma, v[l] - v[i])
    }

    /// Queue pair i if it closes before the end of the step; `now` is the
    /// time within the step from which it is checked.
    #[inline]
    fn schedule_pair(&mut self, i: usize, now: f64) -> Result<(), EngineError> {
        let (g, u) = self.pair_gap(i);
        if !collides_within(g, u, self.consts.phi_dt) {
            return Ok(());
        }
        let t = match time_to_contact(self.consts.gamma, g, u) {
            Some(t) => t.max(now),
            None => return Ok(()),
        };
        if !t.is_finite() {
            return Err(EngineError::NonFinite {
                step: self.step,
                rod: i,
            });
        }
        let l = self.left_of(i);
        self.pushed += 1;
        self.queue.push(Event::collision(
            t,
            i as u32,
            self.version[l],
            self.version[i],
        ));
        Ok(())
    }

    /// Change rod `i`'s velocity at time `t` in the step to `w`, keeping
    /// its position; updates the virtual state and the kinetic integral.
    #[inline]
    fn set_velocity(&mut self, i: usize, decay: f64, phi: f64, phi2: f64, x_at: f64, w: f64) {
        let v0_new = w / decay;
        let v0_old = self.state.v[i];
        self.kinetic_correction += (v0_old * v0_old - v0_new * v0_new) * phi2;
        self.state.v[i] = v0_new;
        self.state.x[i] = x_at - v0_new * phi;
        self.version[i] = self.version[i].wrapping_add(1);
    }

    fn resolve_collision(&mut self, r: usize, t: f64) -> Result<(), EngineError> {
        let l = self.left_of(r);
        let (decay, phi, phi2) = flight_factors(self.consts.gamma, t);
        let (xl, xr) = (
            self.state.x[l] + self.state.v[l] * phi,
            self.state.x[r] + self.state.v[r] * phi,
        );
        let (wl, wr) = (self.state.v[l] * decay, self.state.v[r] * decay);
        let u = wl - wr;
        let abs_t = self.state.time + t;
        let guarded =
            abs_t - self.last_collision[l] < self.tc || abs_t - self.last_collision[r] < self.tc;
        let rest = if guarded {
            1.0
        } else {
            self.params.restitution
        };
        let (wl2, wr2) = collide(wl, wr, rest);
        self.set_velocity(l, decay, phi, phi2, xl, wl2);
        self.set_velocity(r, decay, phi, phi2, xr, wr2);
        self.last_collision[l] = abs_t;
        self.last_collision[r] = abs_t;
        let impulse = self.params.mass * 0.5 * (1.0 + rest) * u;
        self.step_impulse += impulse;
        self.step_collisions += 1;
        if u > self.fast_speed {
            self.step_fast += 1;
        }
        if guarded {
            self.counters.guard_triggers += 1;
        }
        if self.record {
            self.collisions.push(Collision {
                time: abs_t,
                left: l as u32,
                right: r as u32,
                approach_speed: u,
                impulse,
                guarded,
            });
        }
        self.schedule_pair(l, t)?;
        let next = if r + 1 == self.params.n { 0 } else { r + 1 };
        self.schedule_pair(next, t)
    }

    fn resolve_andersen(&mut self, i: usize, t: f64) -> Result<(), EngineError> {
        // Andersen runs without friction: phi(t) = t, decay = 1.
        let x_at = self.state.x[i] + self.state.v[i] * t;
        let k = self.andersen_count[i];
        let mut s = self.noise.stream(k, i as u64, Purpose::Andersen);
        let w = (self.params.bath_temperature / self.params.mass).sqrt() * s.gaussian();
        self.set_velocity(i, 1.0, t, t, x_at, w);
        self.andersen_count[i] = k + 1;
        self.andersen_next[i] += s.exponential() / self.params.andersen_rate;
        self.counters.andersen_events += 1;
        if self.params.collisions && self.params.n > 1 {
            self.schedule_pair(i, t)?;
            let next = if i + 1 == self.params.n { 0 } else { i + 1 };
            self.schedule_pair(next, t)?;
        }
        let t_end = self.state.time + self.dt;
        if self.andersen_next[i] < t_end {
            self.push_andersen(i);
        }
        Ok(())
    }

    fn push_andersen(&mut self, i: usize) {
        let t = (self.andersen_next[i] - self.state.time).max(0.0);
        self.queue.push(Event::andersen(t, i as u32));
    }

    /// Advance the system by one bath step.
    pub fn step(&mut self) -> Result<StepTotals, EngineError> {
        let n = self.params.n;
        self.queue.begin_step(self.dt, self.expected_events);
        self.collisions.clear();
        self.kinetic_correction = 0.0;
        self.step_impulse = 0.0;
        self.step_collisions = 0;
        self.step_fast = 0;
        let collisions_on = self.params.collisions && n > 1;
        if collisions_on {
            self.scan_pairs()?;
        }
        if !self.andersen_next.is_empty() {
            let t_end = self.state.time + self.dt;
            for i in 0..n {
                if self.andersen_next[i] < t_end {
                    self.push_andersen(i);
                }
            }
        }
        let limit = self.max_events;
        let mut events: u64 = 0;
        while let Some(ev) = self.queue.pop() {
            match ev.kind() {
                EventKind::Andersen { rod } => self.resolve_andersen(rod as usize, ev.time())?,
                EventKind::Collision {
                    pair,
                    version_left,
                    version_right,
                } => {
                    let r = pair as usize;
                    let l = self.left_of(r);
                    if self.version[l] != version_left || self.version[r] != version_right {
                        self.counters.stale_events += 1;
                        continue;
                    }
                    self.resolve_collision(r, ev.time())?;
                }
            }
            events += 1;
            if events > limit {
                return Err(EngineError::Collapse {
                    step: self.step,
                    time: self.state.time,
                    limit,
                });
            }
        }
        // Smoothed count of events per step sizes next step's bucket queue.
        self.expected_events = (self.expected_events + self.pushed + 1) / 2;
        self.pushed = 0;
        let kin = self.finish_flights();
        self.kick();
        self.state.time += self.dt;
        self.step += 1;
        self.counters.steps += 1;
        self.counters.collisions += self.step_collisions;
        self.counters.fast_collisions += self.step_fast;
        self.counters.max_collisions_in_step = self
            .counters
            .max_collisions_in_step
            .max(self.step_collisions);
        Ok(StepTotals {
            collisions: self.step_collisions,
            fast_collisions: self.step_fast,
            impulse_sum: self.step_impulse,
            kinetic_integral: self.params.mass
                * (kin * self.consts.phi2_dt + self.kinetic_correction),
        })
    }

    /// Queue every pair that can close within the step.
    fn scan_pairs(&mut self) -> Result<(), EngineError> {
        let n = self.params.n;
        let phi = self.consts.phi_dt;
        let sigma = self.state.sigma;
        for i in 1..n {
            let g = self.state.x[i] - self.state.x[i - 1] - sigma;
            let u = self.state.v[i - 1] - self.state.v[i];
            if collides_within(g, u, phi) {
                self.schedule_pair(i, 0.0)?;
            }
        }
        self.schedule_pair(0, 0.0)
    }

    /// Turn virtual states into real ones at the end of the step; returns
    /// sum_i v0_i^2 (for the kinetic integral).
    fn finish_flights(&mut self) -> f64 {
        let (phi, decay) = (self.consts.phi_dt, self.consts.decay_dt);
        let mut kin = 0.0;
        for (x, v) in self.state.x.iter_mut().zip(self.state.v.iter_mut()) {
            kin += *v * *v;
            *x += *v * phi;
            *v *= decay;
        }
        kin
    }

    fn kick(&mut self) {
        let sd = self.consts.kick_sd;
        if sd == 0.0 {
            return;
        }
        let key = self.noise.step_key(self.step, Purpose::Kick);
        for (i, v) in self.state.v.iter_mut().enumerate() {
            *v += sd * key.rod(i as u64).gaussian();
        }
    }
}
