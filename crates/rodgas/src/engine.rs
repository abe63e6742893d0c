//! One bath step: friction flights, collisions in exact time order, the
//! collapse guard, and the bath kicks — on one core or on many, with the
//! same numbers.
//!
//! **Virtual states.** Within a step every rod's trajectory is stored as a
//! virtual initial condition (x0, v0) at the step start, such that
//! x(t) = x0 + v0 phi(t), v(t) = v0 e^{-gamma t} (see [`crate::kinematics`]).
//! A collision at t* changes a rod's velocity to w; its new virtual state is
//! v0 = w e^{gamma t*}, x0 = x(t*) - v0 phi(t*). Every pair's gap is then
//! g(t) = G - U phi(t) with G, U from virtual values, and all contact times
//! come from one closed form with no per-rod clock.
//!
//! **A step** has three phases:
//! 1. *scan* (O(N), no transcendental): each pair (i-1, i) is a *candidate*
//!    if it closes within the step (g < u phi(tau)), and a *cut* if it cannot
//!    close whatever collisions happen: collisions mix velocities convexly,
//!    so velocities stay within [v_min, v_max] of the step start and a gap
//!    g >= (v_max - v_min) phi(tau) never closes. Cuts split the ring into
//!    segments that evolve independently during the step.
//! 2. *events*: every segment holding a candidate runs its own event loop —
//!    a queue with lazy invalidation by per-rod counters, O(log) or O(1) per
//!    event, the TC collapse guard. Segments are independent, so they run in
//!    parallel (rayon) and the result does not depend on how they are spread
//!    over threads. Without any cut the whole ring is one loop.
//! 3. *finish* (O(N)): end the flights, add the bath kick drawn from the
//!    counter-based noise keyed by (seed, step, rod).
//!
//! Every reduction (sums of impulses, counts) runs in a fixed order (segment
//! order, tile order), so a run is bit-identical for any number of threads.

use crate::kinematics::{collide, collides_within, flight_distance_factor, time_to_contact};
use crate::noise::{Noise, Purpose};
use crate::observe::Collision;
use crate::params::{BathKind, Controls, ParamError, Params};
use crate::queue::{BucketQueue, Event, EventKind, EventQueue};
use crate::state::State;
use rayon::prelude::*;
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

/// The scan's running state within a tile: the last cut seen, the last one
/// recorded, and whether candidates follow the last recorded cut.
#[derive(Debug, Clone, Copy)]
struct ScanState {
    last_cut: u32,
    pushed_cut: u32,
    open: bool,
}

impl Default for ScanState {
    fn default() -> Self {
        Self {
            last_cut: u32::MAX,
            pushed_cut: u32::MAX,
            open: false,
        }
    }
}

impl ScanState {
    #[inline(always)]
    fn visit(&mut self, marks: &mut Vec<Mark>, i: u32, g: f64, u: f64, phi_dt: f64, cut_gap: f64) {
        if collides_within(g, u, phi_dt) {
            if !self.open {
                if self.last_cut != u32::MAX && self.pushed_cut != self.last_cut {
                    marks.push(Mark::Cut(self.last_cut));
                    self.pushed_cut = self.last_cut;
                }
                self.open = true;
            }
            marks.push(Mark::Candidate(i));
        } else if g >= cut_gap {
            if self.open || self.pushed_cut == u32::MAX {
                // Closing cut, or the tile's first cut.
                marks.push(Mark::Cut(i));
                self.pushed_cut = i;
                self.open = false;
            }
            self.last_cut = i;
        }
    }

    fn finish(&self, marks: &mut Vec<Mark>) {
        if self.last_cut != u32::MAX && self.pushed_cut != self.last_cut {
            marks.push(Mark::Cut(self.last_cut));
        }
    }
}

/// Rods per tile of the O(N) passes. Fixed (not derived from the thread
/// count) because partial sums are added tile by tile.
pub const TILE: usize = 8192;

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

/// Constants of the dynamics shared by all event loops.
#[derive(Debug, Clone, Copy)]
struct Consts {
    n: usize,
    length: f64,
    sigma: f64,
    mass: f64,
    restitution: f64,
    /// Friction during flights [1/time].
    gamma: f64,
    /// Bath step tau [time].
    dt: f64,
    /// phi(tau) [time].
    phi_dt: f64,
    /// e^{-gamma tau}.
    decay_dt: f64,
    /// phi_2(tau) [time].
    phi2_dt: f64,
    /// Standard deviation of the end-of-step kick [length/time] (0: none).
    kick_sd: f64,
    /// TC guard contact time [time].
    tc: f64,
    /// Approach speed above which a collision is "fast" [length/time].
    fast_speed: f64,
    max_events: u64,
    record: bool,
    /// Hard cores on (false: free rods, only Andersen events).
    collisions: bool,
}

/// Andersen thermostat state (per rod).
#[derive(Debug, Clone)]
struct Andersen {
    /// Absolute time of each rod's next redraw.
    next: Vec<f64>,
    /// Redraws so far per rod (keys its random stream).
    count: Vec<u64>,
    rate: f64,
    /// sqrt(T_b/m).
    sd: f64,
}

/// What the event loops of one step added up.
#[derive(Debug, Clone, Copy, Default)]
struct Totals {
    collisions: u64,
    fast: u64,
    guard: u64,
    stale: u64,
    andersen: u64,
    events: u64,
    impulse: f64,
    kinetic_correction: f64,
}

impl Totals {
    fn add(&mut self, o: &Totals) {
        self.collisions += o.collisions;
        self.fast += o.fast;
        self.guard += o.guard;
        self.stale += o.stale;
        self.andersen += o.andersen;
        self.events += o.events;
        self.impulse += o.impulse;
        self.kinetic_correction += o.kinetic_correction;
    }
}

/// A run of consecutive rods handled by one event loop: rods `first`,
/// `first + 1`, ..., `first + len - 1` (mod N), so pair `first` (joining
/// rod first - 1 and rod first) and pair `first + len` are cuts at its
/// ends. A `ring` (first = 0, len = N) has no ends: every pair is inside.
#[derive(Debug, Clone)]
struct Segment {
    first: usize,
    len: usize,
    ring: bool,
    /// Candidate pairs (global indices).
    candidates: Vec<u32>,
}

impl Segment {
    fn wraps(&self, n: usize) -> bool {
        self.ring || self.first + self.len > n
    }
}

/// One event loop over the rods of a segment, on slices of the global
/// arrays that start at global rod `base` (0 for a ring or a segment across
/// the seam; the segment's first rod otherwise). Rods and pairs carry their
/// global indices; pair p joins rods p-1 and p (pair 0: rods N-1 and 0,
/// across the seam).
struct EventLoop<'a, Q: EventQueue> {
    c: &'a Consts,
    first: usize,
    len: usize,
    ring: bool,
    base: usize,
    x: &'a mut [f64],
    v: &'a mut [f64],
    last: &'a mut [f64],
    version: &'a mut [u32],
    andersen: Option<&'a mut Andersen>,
    noise: &'a Noise,
    queue: &'a mut Q,
    collisions: &'a mut Vec<Collision>,
    /// Absolute time at the step start.
    t0: f64,
    step: u64,
    totals: Totals,
}

impl<Q: EventQueue> EventLoop<'_, Q> {
    #[inline(always)]
    fn left_of(&self, p: usize) -> usize {
        if p == 0 {
            self.c.n - 1
        } else {
            p - 1
        }
    }

    /// Whether pair p joins two rods of this loop (the end pairs are cuts).
    #[inline(always)]
    fn is_internal(&self, p: usize) -> bool {
        if self.ring {
            return true;
        }
        let d = if p >= self.first {
            p - self.first
        } else {
            p + self.c.n - self.first
        };
        d >= 1 && d < self.len
    }

    /// Virtual gap G and approach speed U of pair p.
    #[inline(always)]
    fn pair_gap(&self, p: usize) -> (f64, f64) {
        let (l, r) = (self.left_of(p) - self.base, p - self.base);
        let wrap = if p == 0 { self.c.length } else { 0.0 };
        (
            self.x[r] + wrap - self.x[l] - self.c.sigma,
            self.v[l] - self.v[r],
        )
    }

    /// Queue pair p if it closes before the end of the step, checked from
    /// time `now` within the step.
    #[inline]
    fn schedule(&mut self, p: usize, now: f64) -> Result<(), EngineError> {
        if !self.c.collisions || !self.is_internal(p) {
            return Ok(());
        }
        let (g, u) = self.pair_gap(p);
        if !collides_within(g, u, self.c.phi_dt) {
            return Ok(());
        }
        let t = match time_to_contact(self.c.gamma, g, u) {
            Some(t) => t.max(now),
            None => return Ok(()),
        };
        if !t.is_finite() {
            return Err(EngineError::NonFinite {
                step: self.step,
                rod: p,
            });
        }
        let (l, r) = (self.left_of(p) - self.base, p - self.base);
        self.queue.push(Event::collision(
            t,
            p as u32,
            self.version[l],
            self.version[r],
        ));
        Ok(())
    }

    /// Give rod k (slice index) velocity `w` at a time with the given flight
    /// factors, at position `x_at`: new virtual state and kinetic correction.
    #[inline(always)]
    fn set_velocity(&mut self, k: usize, decay: f64, phi: f64, phi2: f64, x_at: f64, w: f64) {
        let v0_new = w / decay;
        let v0_old = self.v[k];
        self.totals.kinetic_correction += (v0_old * v0_old - v0_new * v0_new) * phi2;
        self.v[k] = v0_new;
        self.x[k] = x_at - v0_new * phi;
        self.version[k] = self.version[k].wrapping_add(1);
    }

    fn collide(&mut self, p: usize, t: f64) -> Result<(), EngineError> {
        let lg = self.left_of(p);
        let (l, r) = (lg - self.base, p - self.base);
        let (decay, phi, phi2) = flight_factors(self.c.gamma, t);
        let (xl, xr) = (self.x[l] + self.v[l] * phi, self.x[r] + self.v[r] * phi);
        let (wl, wr) = (self.v[l] * decay, self.v[r] * decay);
        let u = wl - wr;
        let abs_t = self.t0 + t;
        let guarded = abs_t - self.last[l] < self.c.tc || abs_t - self.last[r] < self.c.tc;
        let rest = if guarded { 1.0 } else { self.c.restitution };
        let (wl2, wr2) = collide(wl, wr, rest);
        self.set_velocity(l, decay, phi, phi2, xl, wl2);
        self.set_velocity(r, decay, phi, phi2, xr, wr2);
        self.last[l] = abs_t;
        self.last[r] = abs_t;
        let impulse = self.c.mass * 0.5 * (1.0 + rest) * u;
        self.totals.impulse += impulse;
        self.totals.collisions += 1;
        self.totals.fast += (u > self.c.fast_speed) as u64;
        self.totals.guard += guarded as u64;
        if self.c.record {
            self.collisions.push(Collision {
                time: abs_t,
                left: lg as u32,
                right: p as u32,
                approach_speed: u,
                impulse,
                guarded,
            });
        }
        self.schedule(lg, t)?;
        let next = if p + 1 == self.c.n { 0 } else { p + 1 };
        self.schedule(next, t)
    }

    /// Andersen redraw of rod k (rings only: base = 0).
    fn redraw(&mut self, k: usize, t: f64) -> Result<(), EngineError> {
        let a = self
            .andersen
            .as_deref_mut()
            .expect("Andersen event without Andersen bath");
        let count = a.count[k];
        let mut s = self.noise.stream(count, k as u64, Purpose::Andersen);
        let w = a.sd * s.gaussian();
        a.count[k] = count + 1;
        a.next[k] += s.exponential() / a.rate;
        let again = a.next[k] < self.t0 + self.c.dt;
        let next_t = a.next[k] - self.t0;
        // Andersen flights have no friction: phi(t) = t, decay = 1.
        let x_at = self.x[k] + self.v[k] * t;
        self.set_velocity(k, 1.0, t, t, x_at, w);
        self.totals.andersen += 1;
        self.schedule(k, t)?;
        let next = if k + 1 == self.c.n { 0 } else { k + 1 };
        self.schedule(next, t)?;
        if again {
            self.queue.push(Event::andersen(next_t.max(t), k as u32));
        }
        Ok(())
    }

    /// Process every event of the step in time order.
    fn run(&mut self) -> Result<(), EngineError> {
        while let Some(ev) = self.queue.pop() {
            match ev.kind() {
                EventKind::Andersen { rod } => self.redraw(rod as usize, ev.time())?,
                EventKind::Collision {
                    pair,
                    version_left,
                    version_right,
                } => {
                    let p = pair as usize;
                    let (l, r) = (self.left_of(p) - self.base, p - self.base);
                    if self.version[l] != version_left || self.version[r] != version_right {
                        self.totals.stale += 1;
                        continue;
                    }
                    self.collide(p, ev.time())?;
                }
            }
            self.totals.events += 1;
            if self.totals.events > self.c.max_events {
                return Err(EngineError::Collapse {
                    step: self.step,
                    time: self.t0,
                    limit: self.c.max_events,
                });
            }
        }
        Ok(())
    }
}

/// What the scan of one tile of pairs found: candidates and the cuts that
/// bound them (the first and last cut of the tile, and every cut just
/// before or after a candidate), in pair order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Mark {
    Cut(u32),
    Candidate(u32),
}

/// The event-driven engine for one system.
#[derive(Debug, Clone)]
pub struct Engine<Q: EventQueue = BucketQueue> {
    params: Params,
    c: Consts,
    noise: Noise,
    state: State,
    step: u64,
    /// Per-rod change counters (valid within a step; ring loops only).
    version: Vec<u32>,
    /// Absolute time of each rod's last collision (for the TC guard).
    last_collision: Vec<f64>,
    andersen: Option<Andersen>,
    /// Smallest and largest velocity (after the last kick).
    v_range: (f64, f64),
    /// Queue of the ring loop.
    queue: Q,
    collisions: Vec<Collision>,
    counters: Counters,
    expected_events: usize,
    parallel: bool,
    marks: Vec<Vec<Mark>>,
    segments: Vec<Segment>,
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
    /// Number of independent event loops (segments) run in the step.
    pub segments: usize,
}

impl Engine<BucketQueue> {
    /// A new system in an equilibrium hard-rod configuration ([`State::equilibrium`]) with Maxwellian velocities.
    pub fn new(params: &Params, controls: &Controls) -> Result<Self, EngineError> {
        Self::with_queue(params, controls, BucketQueue::default())
    }
}

impl<Q: EventQueue + Default + Send> Engine<Q> {
    /// As [`Engine::new`] with a chosen event queue (tests compare queues).
    pub fn with_queue(params: &Params, controls: &Controls, queue: Q) -> Result<Self, EngineError> {
        params.validate()?;
        controls.validate(params)?;
        let noise = Noise::new(controls.seed);
        let state = State::equilibrium(params, &noise);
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
        let n = params.n;
        let c = Consts {
            n,
            length: params.length,
            sigma: params.sigma,
            mass: params.mass,
            restitution: params.restitution,
            gamma,
            dt,
            phi_dt: flight_distance_factor(gamma, dt),
            decay_dt: (-gamma * dt).exp(),
            phi2_dt: flight_distance_factor(2.0 * gamma, dt),
            kick_sd,
            tc: controls.resolved_tc(params),
            fast_speed: FAST_COLLISION_SPEED * (t_scale / params.mass).sqrt(),
            max_events: controls.guard.max_events_per_step,
            record: false,
            collisions: params.collisions && n > 1,
        };
        let noise = Noise::new(controls.seed);
        let andersen =
            (params.bath == BathKind::Andersen && params.andersen_rate > 0.0).then(|| {
                let key = noise.step_key(u64::MAX, Purpose::Andersen);
                Andersen {
                    next: (0..n)
                        .map(|i| key.rod(i as u64).exponential() / params.andersen_rate)
                        .collect(),
                    count: vec![0; n],
                    rate: params.andersen_rate,
                    sd: (params.bath_temperature / params.mass).sqrt(),
                }
            });
        let v_range = velocity_range(&state.v);
        Ok(Self {
            params: params.clone(),
            c,
            noise,
            state,
            step: 0,
            version: vec![0; n],
            last_collision: vec![f64::NEG_INFINITY; n],
            andersen,
            v_range,
            queue,
            collisions: Vec::new(),
            counters: Counters::default(),
            expected_events: n / 8 + 8,
            parallel: true,
            marks: Vec::new(),
            segments: Vec::new(),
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
        self.c.dt
    }
    /// TC guard contact time in use [time].
    pub fn tc(&self) -> f64 {
        self.c.tc
    }
    pub fn counters(&self) -> Counters {
        self.counters
    }
    /// Record every collision of each step (for observers that want them).
    pub fn set_record_collisions(&mut self, on: bool) {
        self.c.record = on;
    }
    /// The collisions of the last step (when recording): grouped by
    /// segment, in time order within each, so in time order for every rod.
    pub fn last_collisions(&self) -> &[Collision] {
        &self.collisions
    }
    /// Use the ambient rayon thread pool (default) or stay on the calling
    /// thread. Results are identical either way.
    pub fn set_parallel(&mut self, on: bool) {
        self.parallel = on;
    }

    /// Advance the system by one bath step.
    pub fn step(&mut self) -> Result<StepTotals, EngineError> {
        self.collisions.clear();
        let mut totals = Totals::default();
        let mut n_segments = 0;
        if self.params.collisions && self.c.n > 1 {
            self.scan();
            n_segments = self.segments.len();
            self.run_segments(&mut totals)?;
        } else if self.andersen.is_some() {
            // Free rods with Andersen redraws: one loop without pairs.
            self.segments.clear();
            self.segments.push(Segment {
                first: 0,
                len: self.c.n,
                ring: true,
                candidates: Vec::new(),
            });
            n_segments = 1;
            self.run_segments(&mut totals)?;
        }
        let kin = self.finish();
        self.state.time += self.c.dt;
        self.step += 1;
        self.counters.steps += 1;
        self.counters.collisions += totals.collisions;
        self.counters.fast_collisions += totals.fast;
        self.counters.guard_triggers += totals.guard;
        self.counters.stale_events += totals.stale;
        self.counters.andersen_events += totals.andersen;
        self.counters.max_collisions_in_step =
            self.counters.max_collisions_in_step.max(totals.collisions);
        Ok(StepTotals {
            collisions: totals.collisions,
            fast_collisions: totals.fast,
            impulse_sum: totals.impulse,
            kinetic_integral: self.c.mass * (kin * self.c.phi2_dt + totals.kinetic_correction),
            segments: n_segments,
        })
    }

    fn use_threads(&self, work: usize) -> bool {
        self.parallel && work >= 2 * TILE && rayon::current_num_threads() > 1
    }

    /// Phase 1: find candidates and cuts, tile by tile, and group the
    /// candidates into segments.
    fn scan(&mut self) {
        let c = self.c;
        let n = c.n;
        // Andersen redraws leave the velocity range: no cuts, one ring.
        let cut_gap = if self.andersen.is_some() {
            f64::INFINITY
        } else {
            // Rounding margin: relative on the bound, absolute on positions.
            (self.v_range.1 - self.v_range.0) * c.phi_dt * (1.0 + 1e-9) + 1e-12 * c.length
        };
        let tiles = n.div_ceil(TILE);
        self.marks.resize_with(tiles, Vec::new);
        let x = &self.state.x;
        let v = &self.state.v;
        let scan_tile = |t: usize, marks: &mut Vec<Mark>| {
            marks.clear();
            let lo = t * TILE;
            let hi = ((t + 1) * TILE).min(n);
            let mut st = ScanState::default();
            let mut visit =
                |i: usize, g: f64, u: f64| st.visit(marks, i as u32, g, u, c.phi_dt, cut_gap);
            if lo == 0 {
                visit(0, x[0] + c.length - x[n - 1] - c.sigma, v[n - 1] - v[0]);
            }
            let start = lo.max(1);
            if start < hi {
                let pairs = x[start - 1..hi].windows(2).zip(v[start - 1..hi].windows(2));
                for (j, (xw, vw)) in pairs.enumerate() {
                    visit(start + j, xw[1] - xw[0] - c.sigma, vw[0] - vw[1]);
                }
            }
            st.finish(marks);
        };
        if self.use_threads(n) {
            self.marks
                .par_iter_mut()
                .enumerate()
                .for_each(|(t, m)| scan_tile(t, m));
        } else {
            self.marks
                .iter_mut()
                .enumerate()
                .for_each(|(t, m)| scan_tile(t, m));
        }
        // Merge the marks of all tiles into segments.
        self.segments.clear();
        let mut start: Option<u32> = None;
        let mut first_cut: Option<u32> = None;
        let mut pending: Vec<u32> = Vec::new();
        let mut leading: Vec<u32> = Vec::new();
        for m in self.marks.iter().flatten() {
            match *m {
                Mark::Candidate(p) => pending.push(p),
                Mark::Cut(cut) => {
                    if first_cut.is_none() {
                        first_cut = Some(cut);
                    }
                    if !pending.is_empty() {
                        match start {
                            Some(s) => self.segments.push(Segment {
                                first: s as usize,
                                len: (cut - s) as usize,
                                ring: false,
                                candidates: std::mem::take(&mut pending),
                            }),
                            None => leading = std::mem::take(&mut pending),
                        }
                    }
                    start = Some(cut);
                }
            }
        }
        match (start, first_cut) {
            (Some(s), Some(f)) => {
                pending.extend_from_slice(&leading);
                if !pending.is_empty() {
                    // The segment across the seam, from the last cut to the first.
                    self.segments.push(Segment {
                        first: s as usize,
                        len: f as usize + n - s as usize,
                        ring: false,
                        candidates: pending,
                    });
                }
            }
            _ => {
                if !pending.is_empty() || self.andersen.is_some() {
                    self.segments.push(Segment {
                        first: 0,
                        len: n,
                        ring: true,
                        candidates: pending,
                    });
                }
            }
        }
    }

    /// Phase 2: run the event loop of every segment.
    fn run_segments(&mut self, totals: &mut Totals) -> Result<(), EngineError> {
        let segments = std::mem::take(&mut self.segments);
        let result = self.run_segments_inner(&segments, totals);
        self.segments = segments;
        result
    }

    fn run_segments_inner(
        &mut self,
        segments: &[Segment],
        totals: &mut Totals,
    ) -> Result<(), EngineError> {
        let t0 = self.state.time;
        let step = self.step;
        let c = self.c;
        let n = c.n;
        let noise = &self.noise;
        // Segments across the seam (and rings) run on the whole arrays; the
        // others run on disjoint slices, in parallel when worth it.
        let (wrapping, inner): (Vec<&Segment>, Vec<&Segment>) =
            segments.iter().partition(|s| s.wraps(n));
        let mut results: Vec<(Totals, Vec<Collision>)> = Vec::with_capacity(segments.len());
        let n_work: usize = inner.iter().map(|s| s.len).sum();
        let threads = self.use_threads(n_work) && inner.len() > 1;
        {
            let mut x = &mut self.state.x[..];
            let mut v = &mut self.state.v[..];
            let mut last = &mut self.last_collision[..];
            let mut version = &mut self.version[..];
            let mut offset = 0;
            let mut jobs = Vec::with_capacity(inner.len());
            for seg in &inner {
                // Slices [seg.first, seg.first + seg.len) of every array.
                let skip = seg.first - offset;
                let (_, rest) = std::mem::take(&mut x).split_at_mut(skip);
                let (sx, rest) = rest.split_at_mut(seg.len);
                x = rest;
                let (_, rest) = std::mem::take(&mut v).split_at_mut(skip);
                let (sv, rest) = rest.split_at_mut(seg.len);
                v = rest;
                let (_, rest) = std::mem::take(&mut last).split_at_mut(skip);
                let (sl, rest) = rest.split_at_mut(seg.len);
                last = rest;
                let (_, rest) = std::mem::take(&mut version).split_at_mut(skip);
                let (sver, rest) = rest.split_at_mut(seg.len);
                version = rest;
                offset = seg.first + seg.len;
                jobs.push((*seg, sx, sv, sl, sver));
            }
            let work = |queue: &mut Q,
                        (seg, x, v, last, version): (
                &Segment,
                &mut [f64],
                &mut [f64],
                &mut [f64],
                &mut [u32],
            )| {
                let mut collisions = Vec::new();
                queue.begin_step(c.dt, seg.candidates.len());
                let mut lp = EventLoop {
                    c: &c,
                    first: seg.first,
                    len: seg.len,
                    ring: false,
                    base: seg.first,
                    x,
                    v,
                    last,
                    version,
                    andersen: None,
                    noise,
                    queue,
                    collisions: &mut collisions,
                    t0,
                    step,
                    totals: Totals::default(),
                };
                let r = seg
                    .candidates
                    .iter()
                    .try_for_each(|&p| lp.schedule(p as usize, 0.0))
                    .and_then(|_| lp.run());
                r.map(|_| (lp.totals, collisions))
            };
            let out: Vec<Result<(Totals, Vec<Collision>), EngineError>> = if threads {
                jobs.into_par_iter().map_init(Q::default, work).collect()
            } else {
                jobs.into_iter().map(|j| work(&mut self.queue, j)).collect()
            };
            for r in out {
                results.push(r?);
            }
        }
        for seg in wrapping {
            let expected = if seg.ring {
                self.expected_events.max(seg.candidates.len())
            } else {
                seg.candidates.len()
            };
            self.queue.begin_step(c.dt, expected);
            let mut collisions = Vec::new();
            let mut lp = EventLoop {
                c: &c,
                first: seg.first,
                len: seg.len,
                ring: seg.ring,
                base: 0,
                x: &mut self.state.x,
                v: &mut self.state.v,
                last: &mut self.last_collision,
                version: &mut self.version,
                andersen: if seg.ring {
                    self.andersen.as_mut()
                } else {
                    None
                },
                noise,
                queue: &mut self.queue,
                collisions: &mut collisions,
                t0,
                step,
                totals: Totals::default(),
            };
            for &p in &seg.candidates {
                lp.schedule(p as usize, 0.0)?;
            }
            if let Some(a) = lp.andersen.as_deref() {
                let t_end = t0 + c.dt;
                let due: Vec<(usize, f64)> = a
                    .next
                    .iter()
                    .enumerate()
                    .filter(|(_, &t)| t < t_end)
                    .map(|(i, &t)| (i, (t - t0).max(0.0)))
                    .collect();
                for (i, t) in due {
                    lp.queue.push(Event::andersen(t, i as u32));
                }
            }
            lp.run()?;
            if seg.ring {
                let pushed = lp.totals.events + lp.totals.stale;
                self.expected_events = (self.expected_events + pushed as usize).div_ceil(2);
            }
            results.push((lp.totals, collisions));
        }
        for (t, coll) in results {
            totals.add(&t);
            self.collisions.extend_from_slice(&coll);
        }
        Ok(())
    }

    /// Phase 3: end the flights and kick; returns sum_i v0_i^2 (virtual
    /// velocities, for the kinetic integral) and updates the velocity range.
    fn finish(&mut self) -> f64 {
        let c = self.c;
        let key = self.noise.step_key(self.step, Purpose::Kick);
        let tile = |t: usize, x: &mut [f64], v: &mut [f64]| -> (f64, f64, f64) {
            let (mut kin, mut lo, mut hi) = (0.0, f64::INFINITY, f64::NEG_INFINITY);
            let base = t * TILE;
            if c.kick_sd != 0.0 {
                for (k, (x, v)) in x.iter_mut().zip(v.iter_mut()).enumerate() {
                    let v0 = *v;
                    kin += v0 * v0;
                    *x += v0 * c.phi_dt;
                    let w = v0 * c.decay_dt + c.kick_sd * key.rod((base + k) as u64).gaussian();
                    *v = w;
                    lo = if w < lo { w } else { lo };
                    hi = if w > hi { w } else { hi };
                }
            } else {
                for (x, v) in x.iter_mut().zip(v.iter_mut()) {
                    let v0 = *v;
                    kin += v0 * v0;
                    *x += v0 * c.phi_dt;
                    let w = v0 * c.decay_dt;
                    *v = w;
                    lo = if w < lo { w } else { lo };
                    hi = if w > hi { w } else { hi };
                }
            }
            (kin, lo, hi)
        };
        let n = c.n;
        let parts: Vec<(f64, f64, f64)> = if self.use_threads(n) {
            self.state
                .x
                .par_chunks_mut(TILE)
                .zip(self.state.v.par_chunks_mut(TILE))
                .enumerate()
                .map(|(t, (x, v))| tile(t, x, v))
                .collect()
        } else {
            self.state
                .x
                .chunks_mut(TILE)
                .zip(self.state.v.chunks_mut(TILE))
                .enumerate()
                .map(|(t, (x, v))| tile(t, x, v))
                .collect()
        };
        let mut kin = 0.0;
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for (k, l, h) in parts {
            kin += k;
            lo = if l < lo { l } else { lo };
            hi = if h > hi { h } else { hi };
        }
        self.v_range = (lo, hi);
        kin
    }
}

fn velocity_range(v: &[f64]) -> (f64, f64) {
    v.iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &w| {
            (lo.min(w), hi.max(w))
        })
}
