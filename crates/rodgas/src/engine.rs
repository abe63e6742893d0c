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
//! 1. *segments* (no transcendental): each pair (i-1, i) is a *candidate*
//!    if it closes within the step (g < u phi(tau)), and a *cut* if it cannot
//!    close whatever collisions happen: collisions mix velocities convexly,
//!    so velocities stay within [v_min, v_max] of the step start and a gap
//!    g >= (v_max - v_min) phi(tau) never closes. Cuts split the ring into
//!    segments that evolve independently during the step. The candidates
//!    were found by the previous step's finish pass; cuts are looked for
//!    only next to them (in a dilute gas nearly every gap is a cut).
//! 2. *events*: every segment holding a candidate runs its own event loop —
//!    events keyed by flight factor phi(t) (no logarithm to schedule, no
//!    exponential to collide), a calendar queue with lazy invalidation by
//!    per-pair counters (O(1) per event), the TC collapse guard. Segments
//!    are independent, so they run in parallel (rayon) and the result does
//!    not depend on how they are spread over threads (nor on whether the
//!    ring is split at all: [`Engine::set_segments`]). Without any cut the
//!    whole ring is one loop. Elastic rods (r = 1) need no event loop:
//!    each segment, or the whole ring, is ordered by its free "ghost"
//!    trajectories (Jepsen's construction, `order_ghosts`), one swap per
//!    collision ([`Engine::set_ghosts`]).
//! 3. *finish* (O(N)): end the flights, add the bath kick drawn from the
//!    counter-based noise keyed by (seed, step, rod) (`StepKey::kick_wyrand`),
//!    and test every pair for the next step's candidates.
//!
//! **Speed.** The finish pass is the floor of the cost per rod-step (one
//! Gaussian per rod); the event loop the cost per collision. Both are
//! written so that the compiler keeps their state in registers and does
//! not branch on random outcomes where it can be avoided; each trick is
//! explained where it is used, and BENCHMARKS.md has the figures.
//!
//! Every reduction (sums of impulses, counts) runs in a fixed order (segment
//! order, tile order), so a run is bit-identical for any number of threads.

use crate::kinematics::{collide as collide_velocities, flight_distance_factor};
use crate::noise::{Noise, Purpose, StepKey};
use crate::observe::Collision;
use crate::params::{BathKind, Controls, ParamError, Params};
use crate::queue::{BucketQueue, Event, EventKind, EventQueue, LoopPlan};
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
    /// Collisions the TC guard made elastic. At r = 1 the guard changes
    /// nothing and the ghost ordering (see [`Engine::set_ghosts`]) does not
    /// evaluate it, so elastic runs count 0 here unless collisions are
    /// recorded or the ghosts are off.
    pub guard_triggers: u64,
    /// Andersen redraws.
    pub andersen_events: u64,
    /// Queued events made obsolete before their time (a rod of the pair
    /// changed velocity first): discarded when popped by lazy queues,
    /// replaced in place by the pair tree; the count is the same.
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
    /// Kept for compatibility: contact times are now finite by
    /// construction (a quotient g/u taken only when 0 < g < u phi(tau) or
    /// g <= 0 < u), so the engine no longer returns this.
    #[error("non-finite contact time for pair ending at rod {rod} in step {step}")]
    NonFinite { step: u64, rod: usize },
}

/// Rods per tile of the O(N) passes. Fixed (not derived from the thread
/// count) because partial sums are added tile by tile.
pub const TILE: usize = 8192;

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
    /// Its candidate pairs (global indices): a range of `Engine::order`.
    candidates: std::ops::Range<usize>,
}

impl Segment {
    fn wraps(&self, n: usize) -> bool {
        self.ring || self.first + self.len > n
    }
}

/// One event loop over the rods of a segment, or of the whole ring, on
/// slices that hold just its rods: local rod k is global rod first + k,
/// and local pair j joins local rods j - 1 and j. A segment's internal
/// pairs are 1..len - 1 (pairs 0 and len are its end cuts); a ring
/// (first = 0, len = N) also has pair 0, across the seam, joining rods
/// N - 1 and 0. A segment across the seam runs as a ring (see
/// `Engine::run_segments`). Events carry global pair indices (ties between
/// equal times go by global index, as in every queue).
///
/// **Event times are flight factors.** A pair's gap closes as
/// g(t) = G - U phi(t) (virtual G, U), so it touches at phi(t*) = G/U, and
/// since phi is increasing, ordering events by s = phi(t) orders them in
/// time. The loop therefore keys its queue by s: scheduling costs one
/// division and no logarithm, and a collision needs e^{-gamma t} = 1 - gamma s
/// and phi_2(t) = s - gamma s^2/2 without an exponential. Only the
/// absolute time for the TC guard (and for recorded collisions) takes one
/// `ln_1p` per collision, and none when gamma = 0, where s = t.
///
/// **Invalidation per pair.** Every call of `schedule(j)` (made whenever
/// one of j's rods changes velocity) bumps pair j's counter, and an event
/// carries the counter it was pushed with: an event is valid iff its pair
/// has not been rescheduled since, which is the same test as comparing
/// both rods' counters, with one counter instead of two.
struct EventLoop<'a, Q: EventQueue> {
    c: &'a Consts,
    /// Global index of local rod 0.
    first: usize,
    /// Number of rods (N for a ring).
    len: usize,
    ring: bool,
    x: &'a mut [f64],
    v: &'a mut [f64],
    last: &'a mut [f64],
    /// Per-pair schedule counters (pair j at index j).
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

/// What an event loop needs at hand, copied into one local value so the
/// compiler keeps it in registers (fields reached through `self` would be
/// reloaded from memory after every store to the rods' arrays).
#[derive(Clone, Copy)]
struct Frame {
    /// Global index of local rod 0; rods and pairs of the ring.
    first: usize,
    n: usize,
    /// Rods in the loop.
    len: usize,
    ring: bool,
    length: f64,
    sigma: f64,
    phi_dt: f64,
    gamma: f64,
    tc: f64,
    restitution: f64,
    mass: f64,
    fast_speed: f64,
    record: bool,
    collisions: bool,
    /// Absolute time at the step start.
    t0: f64,
}

impl Frame {
    /// Global index of local rod or pair j.
    #[inline(always)]
    fn global(&self, j: usize) -> usize {
        let g = self.first + j;
        if g >= self.n {
            g - self.n
        } else {
            g
        }
    }

    /// Local index of global pair p.
    #[inline(always)]
    fn local(&self, p: usize) -> usize {
        let d = p + self.n - self.first;
        if d >= self.n {
            d - self.n
        } else {
            d
        }
    }
}

/// The rods of one loop: equal-length slices (checked once, so that the
/// compiler can drop the bounds checks of the accesses it proves in range).
struct Rods<'a> {
    x: &'a mut [f64],
    v: &'a mut [f64],
    last: &'a mut [f64],
    /// Per-pair schedule counters (pair j at index j).
    version: &'a mut [u32],
}

/// Queue pair j (0..=len; len and 0 both mean the seam pair of a ring,
/// and nothing for a segment) if it closes before the end of the step,
/// checked from flight factor `now` (earlier events of j go stale).
#[inline(always)]
fn schedule<Q: EventQueue>(
    f: &Frame,
    r: &mut Rods,
    queue: &mut Q,
    tot: &mut Totals,
    j: usize,
    now: f64,
) {
    if !f.collisions {
        return;
    }
    let (j, l, wrap) = if j.wrapping_sub(1) < f.len - 1 {
        (j, j - 1, 0.0)
    } else if f.ring {
        // Across the seam: positions are unwrapped, so the right rod is a
        // ring length further on.
        (0, f.len - 1, f.length)
    } else {
        return;
    };
    let g = r.x[j] + wrap - r.x[l] - f.sigma;
    let u = r.v[l] - r.v[j];
    let version = r.version[j].wrapping_add(1);
    r.version[j] = version;
    // With g < u phi(tau) and u > 0 the quotient is finite, and below
    // phi(tau) up to rounding; g <= 0 (touching) gives s = now.
    let p = f.global(j) as u32;
    let event = closes(g, u, f.phi_dt).then(|| {
        let s = g / u;
        Event::collision(if s > now { s } else { now }, p, version)
    });
    tot.stale += queue.reschedule(p, event) as u64;
}

/// Give rod k velocity `w` at flight factor `s` (1/e^{-gamma t} =
/// `inv_decay`, phi_2(t) = `phi2`), at position `x_at`: new virtual state
/// and kinetic correction.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn set_velocity(
    r: &mut Rods,
    tot: &mut Totals,
    k: usize,
    s: f64,
    inv_decay: f64,
    phi2: f64,
    x_at: f64,
    w: f64,
) {
    let v0_new = w * inv_decay;
    let v0_old = r.v[k];
    tot.kinetic_correction += (v0_old * v0_old - v0_new * v0_new) * phi2;
    r.v[k] = v0_new;
    r.x[k] = x_at - v0_new * s;
}

/// Contact of local pair j at flight factor s.
#[inline(always)]
fn collide<const FRICTION: bool, Q: EventQueue>(
    f: &Frame,
    r: &mut Rods,
    queue: &mut Q,
    tot: &mut Totals,
    collisions: &mut Vec<Collision>,
    j: usize,
    s: f64,
) {
    let (l, rr) = (if j == 0 { f.len - 1 } else { j - 1 }, j);
    // e^{-gamma t}, its inverse, phi_2(t) and t itself from s = phi(t).
    let (decay, inv_decay, phi2, t) = if !FRICTION {
        (1.0, 1.0, s, s)
    } else {
        let decay = 1.0 - f.gamma * s;
        (
            decay,
            1.0 / decay,
            s - 0.5 * f.gamma * s * s,
            -(-f.gamma * s).ln_1p() / f.gamma,
        )
    };
    let (vl, vr) = (r.v[l], r.v[rr]);
    let (xl, xr) = (r.x[l] + vl * s, r.x[rr] + vr * s);
    let (wl, wr) = (vl * decay, vr * decay);
    let u = wl - wr;
    let abs_t = f.t0 + t;
    let guarded = (abs_t - r.last[l] < f.tc) | (abs_t - r.last[rr] < f.tc);
    let rest = if guarded { 1.0 } else { f.restitution };
    let (wl2, wr2) = collide_velocities(wl, wr, rest);
    set_velocity(r, tot, l, s, inv_decay, phi2, xl, wl2);
    set_velocity(r, tot, rr, s, inv_decay, phi2, xr, wr2);
    r.last[l] = abs_t;
    r.last[rr] = abs_t;
    let impulse = f.mass * 0.5 * (1.0 + rest) * u;
    tot.impulse += impulse;
    tot.collisions += 1;
    tot.fast += (u > f.fast_speed) as u64;
    tot.guard += guarded as u64;
    if f.record {
        collisions.push(Collision {
            time: abs_t,
            left: f.global(l) as u32,
            right: f.global(rr) as u32,
            approach_speed: u,
            impulse,
            guarded,
        });
    }
    schedule(f, r, queue, tot, l, s);
    schedule(f, r, queue, tot, j + 1, s);
}

impl<Q: EventQueue> EventLoop<'_, Q> {
    fn frame(&self) -> Frame {
        let c = self.c;
        Frame {
            first: self.first,
            n: c.n,
            len: self.len,
            ring: self.ring,
            length: c.length,
            sigma: c.sigma,
            phi_dt: c.phi_dt,
            gamma: c.gamma,
            tc: c.tc,
            restitution: c.restitution,
            mass: c.mass,
            fast_speed: c.fast_speed,
            record: c.record,
            collisions: c.collisions,
            t0: self.t0,
        }
    }

    /// Schedule the loop's candidate pairs (global indices), then process
    /// every event of the step in time order. The loop is compiled twice,
    /// with and without friction (gamma = 0: s = t, no division and no
    /// logarithm per collision). The totals live in a local while it runs
    /// (so in registers, not behind `self`).
    fn run(&mut self, candidates: &[u32]) -> Result<(), EngineError> {
        let f = self.frame();
        let mut tot = self.totals;
        let len = self.len;
        assert!(
            self.x.len() == len
                && self.v.len() == len
                && self.last.len() == len
                && self.version.len() == len
        );
        let mut rods = Rods {
            x: &mut *self.x,
            v: &mut *self.v,
            last: &mut *self.last,
            version: &mut *self.version,
        };
        for &p in candidates {
            schedule(
                &f,
                &mut rods,
                &mut *self.queue,
                &mut tot,
                f.local(p as usize),
                0.0,
            );
        }
        if let Some(a) = self.andersen.as_deref() {
            let t_end = f.t0 + self.c.dt;
            for (i, &t) in a.next.iter().enumerate() {
                if t < t_end {
                    self.queue
                        .push(Event::andersen((t - f.t0).max(0.0), i as u32));
                }
            }
        }
        let max_events = self.c.max_events;
        let result = if f.gamma == 0.0 {
            self.run_events::<false>(&f, &mut tot, max_events)
        } else {
            self.run_events::<true>(&f, &mut tot, max_events)
        };
        self.totals = tot;
        result
    }

    #[inline(always)]
    fn run_events<const FRICTION: bool>(
        &mut self,
        f: &Frame,
        tot: &mut Totals,
        max_events: u64,
    ) -> Result<(), EngineError> {
        let f = *f;
        let mut t = *tot;
        let EventLoop {
            x,
            v,
            last,
            version,
            andersen,
            noise,
            queue,
            collisions,
            c,
            step,
            ..
        } = self;
        let len = f.len;
        let mut rods = Rods {
            x: &mut x[..len],
            v: &mut v[..len],
            last: &mut last[..len],
            version: &mut version[..len],
        };
        let result = loop {
            let Some(ev) = queue.pop() else {
                break Ok(());
            };
            match ev.kind() {
                EventKind::Andersen { rod } => {
                    let a = andersen
                        .as_deref_mut()
                        .expect("Andersen event without Andersen bath");
                    redraw(
                        &f,
                        c.dt,
                        a,
                        noise,
                        &mut rods,
                        &mut **queue,
                        &mut t,
                        rod as usize,
                        ev.time(),
                    );
                }
                EventKind::Collision { pair, version } => {
                    let j = f.local(pair as usize);
                    if rods.version[j] != version {
                        t.stale += 1;
                        continue;
                    }
                    collide::<FRICTION, Q>(
                        &f,
                        &mut rods,
                        &mut **queue,
                        &mut t,
                        collisions,
                        j,
                        ev.time(),
                    );
                }
            }
            t.events += 1;
            if t.events > max_events {
                break Err(EngineError::Collapse {
                    step: *step,
                    time: f.t0,
                    limit: max_events,
                });
            }
        };
        *tot = t;
        result
    }
}

/// Andersen redraw of rod k at time t (rings only; Andersen flights have no
/// friction, so s = t).
#[allow(clippy::too_many_arguments)]
fn redraw<Q: EventQueue>(
    f: &Frame,
    dt: f64,
    a: &mut Andersen,
    noise: &Noise,
    r: &mut Rods,
    queue: &mut Q,
    tot: &mut Totals,
    k: usize,
    t: f64,
) {
    let count = a.count[k];
    let mut st = noise.stream(count, k as u64, Purpose::Andersen);
    let w = a.sd * st.gaussian();
    a.count[k] = count + 1;
    a.next[k] += st.exponential() / a.rate;
    let again = a.next[k] < f.t0 + dt;
    let next_t = a.next[k] - f.t0;
    let x_at = r.x[k] + r.v[k] * t;
    set_velocity(r, tot, k, t, 1.0, t, x_at, w);
    tot.andersen += 1;
    schedule(f, r, queue, tot, k, t);
    schedule(f, r, queue, tot, k + 1, t);
    if again {
        queue.push(Event::andersen(next_t.max(t), k as u32));
    }
}

/// Looking for cuts along the ring from a pair: how many pairs in a row
/// are not cuts. The loops run over plain slices (the pair across the seam
/// is handled apart), so they cost a few instructions per pair.
struct Walk<'a> {
    x: &'a [f64],
    length: f64,
    sigma: f64,
    /// A pair is a cut if its gap is at least this [length].
    cut_gap: f64,
}

impl Walk<'_> {
    fn is_cut(&self, p: usize) -> bool {
        let x = self.x;
        let g = if p == 0 {
            x[0] + self.length - x[x.len() - 1] - self.sigma
        } else {
            x[p] - x[p - 1] - self.sigma
        };
        g >= self.cut_gap
    }

    /// The number d <= max of pairs p, p + 1, ..., p + d - 1 (mod N) that
    /// are not cuts before pair p + d, the first cut (d = max: none found).
    fn cuts_ahead(&self, p: usize, max: usize) -> usize {
        let n = self.x.len();
        let (mut d, mut q) = (0, p);
        while d < max {
            if q == 0 {
                if self.is_cut(0) {
                    return d;
                }
                (d, q) = (d + 1, 1);
                continue;
            }
            let end = n.min(q + (max - d));
            let (sigma, cut) = (self.sigma, self.cut_gap);
            match self.x[q - 1..end]
                .windows(2)
                .position(|w| w[1] - w[0] - sigma >= cut)
            {
                Some(k) => return d + k,
                None => (d, q) = (d + end - q, if end == n { 0 } else { end }),
            }
        }
        max
    }

    /// As [`Walk::cuts_ahead`] backwards: pairs p, p - 1, ..., p - d + 1
    /// are not cuts, pair p - d (mod N) is.
    fn cuts_back(&self, p: usize, max: usize) -> usize {
        let n = self.x.len();
        let (mut d, mut q) = (0, p);
        while d < max {
            if q == 0 {
                if self.is_cut(0) {
                    return d;
                }
                (d, q) = (d + 1, n - 1);
                continue;
            }
            // Pairs q, q - 1, ..., start (start >= 1).
            let start = 1.max((q + 1).saturating_sub(max - d));
            let (sigma, cut) = (self.sigma, self.cut_gap);
            match self.x[start - 1..=q]
                .windows(2)
                .rposition(|w| w[1] - w[0] - sigma >= cut)
            {
                Some(k) => return d + (q - (start + k)),
                None => (d, q) = (d + q + 1 - start, start - 1),
            }
        }
        max
    }
}

/// The event-driven engine for one system.
#[derive(Debug, Clone)]
pub struct Engine<Q: EventQueue = BucketQueue> {
    params: Params,
    c: Consts,
    noise: Noise,
    state: State,
    step: u64,
    /// Per-pair schedule counters (lazy invalidation of queued events).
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
    /// Split the ring at cuts (see [`Engine::set_segments`]).
    segmented: bool,
    /// Elastic segments by ghost ordering (see [`Engine::set_ghosts`]).
    ghosts: bool,
    /// Scratch for the ghosts of a segment (this thread's).
    ghost_buf: Vec<Ghost>,
    ghost_tmp: Vec<Ghost>,
    /// Candidate pairs of the current state, in pair order (found by the
    /// finish pass of the previous step, or by [`Engine::find_candidates`]).
    candidates: Vec<u32>,
    /// Whether `candidates` describes the current state (false after an error).
    candidates_valid: bool,
    /// Per-tile candidate lists of the finish pass (the first pair of each
    /// tile, whose rods lie in two tiles, is tested after the pass).
    tile_candidates: Vec<Vec<u32>>,
    /// The candidates in segment order (each segment holds a range of it).
    order: Vec<u32>,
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

/// Whether pair (gap g, approach speed u) closes within the step:
/// [`crate::kinematics::collides_within`] with the tests the other way
/// round. The sign of u is random at every pair, so testing it first made
/// the old scan (and every schedule) pay a misprediction every other
/// pair; g < u phi(tau) alone already implies u > 0 for g >= 0, so the
/// second test is almost always true when it is reached.
#[inline(always)]
fn closes(g: f64, u: f64, phi_dt: f64) -> bool {
    g < u * phi_dt && u > 0.0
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
        let mut engine = Self {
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
            segmented: true,
            ghosts: true,
            ghost_buf: Vec::new(),
            ghost_tmp: Vec::new(),
            candidates: Vec::new(),
            candidates_valid: false,
            tile_candidates: Vec::new(),
            order: Vec::new(),
            segments: Vec::new(),
        };
        engine.find_candidates();
        Ok(engine)
    }

    pub fn state(&self) -> &State {
        &self.state
    }
    pub fn params(&self) -> &Params {
        &self.params
    }
    /// Bath step tau in use \[time\].
    pub fn dt(&self) -> f64 {
        self.c.dt
    }
    /// TC guard contact time in use \[time\].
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
    /// Split the ring into independent segments at the cuts (default) or
    /// run every step as one loop over the whole ring. The state evolves
    /// bit for bit the same either way (only the order in which the step's
    /// sums of impulses are added can differ in the last bits); for tests.
    pub fn set_segments(&mut self, on: bool) {
        self.segmented = on;
    }
    /// For elastic rods (r = 1, any Kramers or kick bath, or none), run
    /// every segment bounded by cuts by ordering its free ghost trajectories
    /// (Jepsen's construction, see `order_ghosts`; default) or through the
    /// event loop like any other restitution. Both give the same state up
    /// to rounding and the same collision counts; the ghost ordering is
    /// several times faster per collision. A whole ring without a cut is
    /// ordered too as long as no two rods can move apart by half the
    /// reduced ring length L - N sigma in one step. The event loop still
    /// runs with the Andersen bath and while collisions are recorded (the
    /// ordering does not know their order in time).
    pub fn set_ghosts(&mut self, on: bool) {
        self.ghosts = on;
    }

    /// Advance the system by one bath step.
    pub fn step(&mut self) -> Result<StepTotals, EngineError> {
        self.collisions.clear();
        if !self.candidates_valid {
            self.find_candidates();
        }
        let mut totals = Totals::default();
        if self.c.collisions {
            self.build_segments();
        } else {
            self.segments.clear();
            if self.andersen.is_some() {
                // Free rods with Andersen redraws: one loop without pairs.
                self.order.clear();
                self.segments.push(Segment {
                    first: 0,
                    len: self.c.n,
                    ring: true,
                    candidates: 0..0,
                });
            }
        }
        let n_segments = self.segments.len();
        if n_segments > 0 {
            // The state is mid-step if a loop fails: find the candidates
            // afresh should anyone step again.
            self.candidates_valid = false;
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

    /// Phase 1 without a previous finish pass (first step, or after an
    /// error): the candidate pairs of the current state, in pair order.
    fn find_candidates(&mut self) {
        self.candidates.clear();
        self.candidates_valid = true;
        if !self.c.collisions {
            return;
        }
        let (x, v) = (&self.state.x, &self.state.v);
        let c = &self.c;
        let wrap = x[0] + c.length - x[c.n - 1] - c.sigma;
        if closes(wrap, v[c.n - 1] - v[0], c.phi_dt) {
            self.candidates.push(0);
        }
        for i in 1..c.n {
            if closes(x[i] - x[i - 1] - c.sigma, v[i - 1] - v[i], c.phi_dt) {
                self.candidates.push(i as u32);
            }
        }
    }

    /// Phase 1: group the candidates into segments between cuts.
    ///
    /// Cuts are only looked for next to candidates: from each group of
    /// candidates, walk left and right to the nearest cut. In a dilute gas
    /// nearly every gap is a cut, so this costs O(candidates) instead of a
    /// pass over all pairs. To make the ring a line, the walk starts from
    /// an `origin` cut (the nearest one left of the first candidate) and
    /// positions are measured from it (`pos` = (pair - origin) mod N, the
    /// origin being both 0 and N). Segments come out in ring order from
    /// the origin; the one across the seam, if any, is the first or the last.
    fn build_segments(&mut self) {
        let c = self.c;
        let n = c.n;
        self.segments.clear();
        self.order.clear();
        if self.candidates.is_empty() {
            if self.andersen.is_some() {
                self.segments.push(Segment {
                    first: 0,
                    len: n,
                    ring: true,
                    candidates: 0..0,
                });
            }
            return;
        }
        // Andersen redraws leave the velocity range: no cuts, one ring.
        let cut_gap = if self.andersen.is_some() || !self.segmented {
            f64::INFINITY
        } else {
            // Rounding margin: relative on the bound, absolute on positions.
            (self.v_range.1 - self.v_range.0) * c.phi_dt * (1.0 + 1e-9) + 1e-12 * c.length
        };
        let walk = Walk {
            x: &self.state.x,
            length: c.length,
            sigma: c.sigma,
            cut_gap,
        };
        let c0 = self.candidates[0] as usize;
        // The nearest cut left of c0 (pairs c0 - 1, ..., 0, N - 1, ..., c0).
        let back = walk.cuts_back(if c0 == 0 { n - 1 } else { c0 - 1 }, n);
        let origin = (back < n).then(|| (c0 + 2 * n - 1 - back) % n);
        let Some(origin) = origin else {
            self.order.extend_from_slice(&self.candidates);
            self.segments.push(Segment {
                first: 0,
                len: n,
                ring: true,
                candidates: 0..self.order.len(),
            });
            return;
        };
        // Candidates in ring order from the origin.
        let split = self.candidates.partition_point(|&p| (p as usize) < origin);
        self.order.extend_from_slice(&self.candidates[split..]);
        self.order.extend_from_slice(&self.candidates[..split]);
        let wrap = |pos: usize| {
            if pos + origin >= n {
                pos + origin - n
            } else {
                pos + origin
            }
        };
        // Position of the current segment's right cut (0: none yet).
        let mut right = 0;
        for j in 0..self.order.len() {
            let p = self.order[j] as usize;
            let pos = if p >= origin {
                p - origin
            } else {
                p + n - origin
            };
            if pos < right {
                continue; // inside the current segment
            }
            if let Some(last) = self.segments.last_mut() {
                last.candidates.end = j;
            }
            // Nearest cuts on both sides; the previous segment's right cut
            // (or the origin) and the origin again bound the walks.
            let left = pos - 1 - walk.cuts_back(wrap(pos - 1), pos - 1 - right);
            right = pos + 1 + walk.cuts_ahead(wrap(pos + 1), n - pos - 1);
            self.segments.push(Segment {
                first: wrap(left),
                len: right - left,
                ring: false,
                candidates: j..self.order.len(),
            });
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
        let order = &self.order[..];
        // Elastic rods of equal mass: segments by ghost ordering.
        let ghosts = self.ghosts && c.restitution == 1.0 && !c.record && self.andersen.is_none();
        // Segments across the seam (and rings) run on the whole arrays; the
        // others run on disjoint slices, in parallel when worth it. Totals
        // are added segment by segment in this order (inner segments by
        // position, then the wrapping one), whatever the thread count.
        let n_work: usize = segments.iter().filter(|s| !s.wraps(n)).map(|s| s.len).sum();
        let inner = || segments.iter().filter(|s| !s.wraps(n));
        // Threads pay off with many rods or many events (the many small
        // segments of a large dilute gas).
        let n_candidates: usize = inner().map(|s| s.candidates.len()).sum();
        let threads = self.parallel
            && rayon::current_num_threads() > 1
            && (n_work >= 2 * TILE || n_candidates >= 256)
            && inner().nth(1).is_some();
        {
            let mut x = &mut self.state.x[..];
            let mut v = &mut self.state.v[..];
            let mut last = &mut self.last_collision[..];
            let mut version = &mut self.version[..];
            let mut offset = 0;
            // Slices [seg.first, seg.first + seg.len) of every array, in order.
            let mut slices = inner().map(|seg| {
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
                (seg, sx, sv, sl, sver)
            });
            let work = |queue: &mut Q,
                        collisions: &mut Vec<Collision>,
                        ghost_buf: &mut Vec<Ghost>,
                        (seg, x, v, last, version): (
                &Segment,
                &mut [f64],
                &mut [f64],
                &mut [f64],
                &mut [u32],
            )| {
                if ghosts {
                    ghost_buf.clear();
                    load_ghosts(ghost_buf, &c, x, v, 0, 0.0);
                    let t = order_ghosts(ghost_buf, &c);
                    store_ghosts(ghost_buf, &c, x, v, 0, 0.0);
                    return Ok(t);
                }
                let candidates = &order[seg.candidates.clone()];
                queue.begin_step(&LoopPlan {
                    horizon: c.phi_dt,
                    expected: candidates.len(),
                    first_pair: seg.first,
                    pairs: seg.len,
                    n,
                    rods: 0,
                });
                let mut lp = EventLoop {
                    c: &c,
                    first: seg.first,
                    len: seg.len,
                    ring: false,
                    x,
                    v,
                    last,
                    version,
                    andersen: None,
                    noise,
                    queue,
                    collisions,
                    t0,
                    step,
                    totals: Totals::default(),
                };
                lp.run(candidates).map(|_| lp.totals)
            };
            if threads {
                let jobs: Vec<_> = slices.collect();
                let out: Vec<Result<(Totals, Vec<Collision>), EngineError>> = jobs
                    .into_par_iter()
                    .map_init(
                        || (Q::default(), Vec::new()),
                        |(q, g), job| {
                            let mut coll = Vec::new();
                            work(q, &mut coll, g, job).map(|t| (t, coll))
                        },
                    )
                    .collect();
                for r in out {
                    let (t, coll) = r?;
                    totals.add(&t);
                    self.collisions.extend_from_slice(&coll);
                }
            } else {
                // In order on this thread: collisions go straight to the list.
                for job in &mut slices {
                    let t = work(
                        &mut self.queue,
                        &mut self.collisions,
                        &mut self.ghost_buf,
                        job,
                    )?;
                    totals.add(&t);
                }
            }
        }
        for seg in segments.iter().filter(|s| s.wraps(n)) {
            let lp = c.length - n as f64 * c.sigma;
            if ghosts && seg.ring && (self.v_range.1 - self.v_range.0) * c.phi_dt < 0.5 * lp {
                let (buf, tmp) = (&mut self.ghost_buf, &mut self.ghost_tmp);
                buf.clear();
                load_ghosts(buf, &c, &self.state.x, &self.state.v, 0, 0.0);
                totals.add(&order_ring_ghosts(buf, tmp, &c));
                store_ghosts(buf, &c, &mut self.state.x, &mut self.state.v, 0, 0.0);
                continue;
            }
            if ghosts && !seg.ring {
                // Rods first..N-1, then 0.. past the seam (a ring length on).
                let (head, tail) = (n - seg.first, seg.first + seg.len - n);
                let buf = &mut self.ghost_buf;
                buf.clear();
                let (x, v) = (&mut self.state.x, &mut self.state.v);
                load_ghosts(buf, &c, &x[seg.first..], &v[seg.first..], 0, 0.0);
                load_ghosts(buf, &c, &x[..tail], &v[..tail], head, c.length);
                totals.add(&order_ghosts(buf, &c));
                store_ghosts(
                    &buf[..head],
                    &c,
                    &mut x[seg.first..],
                    &mut v[seg.first..],
                    0,
                    0.0,
                );
                store_ghosts(
                    &buf[head..],
                    &c,
                    &mut x[..tail],
                    &mut v[..tail],
                    head,
                    c.length,
                );
                continue;
            }
            let candidates = &order[seg.candidates.clone()];
            let expected = if seg.ring {
                self.expected_events.max(candidates.len())
            } else {
                candidates.len()
            };
            self.queue.begin_step(&LoopPlan {
                horizon: c.phi_dt,
                expected,
                first_pair: 0,
                pairs: n,
                n,
                rods: if seg.ring && self.andersen.is_some() {
                    n
                } else {
                    0
                },
            });
            // A segment across the seam runs like a ring, on the whole
            // arrays: besides its own pairs it only ever tests its two end
            // pairs, which are cuts and so never enter the queue, so it
            // reads but never changes the rods of other segments.
            let mut lp = EventLoop {
                c: &c,
                first: 0,
                len: n,
                ring: true,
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
                collisions: &mut self.collisions,
                t0,
                step,
                totals: Totals::default(),
            };
            let result = lp.run(candidates);
            let seg_totals = lp.totals;
            result?;
            if seg.ring {
                let pushed = seg_totals.events + seg_totals.stale;
                self.expected_events = (self.expected_events + pushed as usize).div_ceil(2);
            }
            totals.add(&seg_totals);
        }
        Ok(())
    }

    /// Phase 3: end the flights and kick; returns sum_i v0_i^2 (virtual
    /// velocities, for the kinetic integral), updates the velocity range and
    /// finds the next step's candidates on the way (the pair (k-1, k) is
    /// tested as soon as rod k is done, while both are in registers).
    fn finish(&mut self) -> f64 {
        let c = self.c;
        let n = c.n;
        let key = self.noise.step_key(self.step, Purpose::Kick);
        let detect = c.collisions;
        let tiles = n.div_ceil(TILE);
        self.tile_candidates.resize_with(tiles, Default::default);
        let kicked = c.kick_sd != 0.0;
        let tile = |t: usize, x: &mut [f64], v: &mut [f64], found: &mut Vec<u32>| {
            let base = t * TILE;
            match (kicked, detect) {
                (true, true) => finish_tile::<true, true>(&c, key, base, x, v, found),
                (true, false) => finish_tile::<true, false>(&c, key, base, x, v, found),
                (false, true) => finish_tile::<false, true>(&c, key, base, x, v, found),
                (false, false) => finish_tile::<false, false>(&c, key, base, x, v, found),
            }
        };
        let threads = self.use_threads(n);
        let x = &mut self.state.x;
        let v = &mut self.state.v;
        let found = &mut self.tile_candidates;
        let mut kin = 0.0;
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        let mut add = |(k, l, h): (f64, f64, f64)| {
            kin += k;
            lo = if l < lo { l } else { lo };
            hi = if h > hi { h } else { hi };
        };
        if tiles == 1 {
            add(tile(0, x, v, &mut found[0]));
        } else if threads {
            let parts: Vec<(f64, f64, f64)> = x
                .par_chunks_mut(TILE)
                .zip(v.par_chunks_mut(TILE))
                .zip(found.par_iter_mut())
                .enumerate()
                .map(|(t, ((x, v), f))| tile(t, x, v, f))
                .collect();
            parts.into_iter().for_each(add);
        } else {
            x.chunks_mut(TILE)
                .zip(v.chunks_mut(TILE))
                .zip(found.iter_mut())
                .enumerate()
                .for_each(|(t, ((x, v), f))| add(tile(t, x, v, f)));
        }
        self.v_range = (lo, hi);
        // Merge: pair 0 (across the seam), then each tile's first pair (its
        // rods lie in two tiles) followed by the tile's own candidates.
        self.candidates.clear();
        if detect {
            let (x, v) = (&self.state.x, &self.state.v);
            let pair = |p: usize| {
                let l = if p == 0 { n - 1 } else { p - 1 };
                let wrap = if p == 0 { c.length } else { 0.0 };
                closes(x[p] + wrap - x[l] - c.sigma, v[l] - v[p], c.phi_dt)
            };
            for (t, f) in self.tile_candidates.iter().enumerate() {
                if pair(t * TILE) {
                    self.candidates.push((t * TILE) as u32);
                }
                self.candidates.extend_from_slice(f);
            }
        }
        self.candidates_valid = true;
        kin
    }
}

/// The finish pass over one tile of rods (global index of the first:
/// `base`), specialised on whether there is a kick and whether candidates
/// are wanted. Returns (sum of v0^2, min w, max w) over the tile.
///
/// The rods go in chunks of 64: first the velocities (the kick, the sum of
/// v0^2, the range), then the positions and the test of each pair (k-1, k)
/// for the next step. Two short loops instead of one long one: the
/// compiler keeps each loop's constants in registers. The test result is a
/// bit of a 64-bit mask, turned into pair indices after the chunk: no
/// branch on the (random) outcome of each pair, and no work per pair
/// beyond the test itself when candidates are rare.
#[inline(always)]
fn finish_tile<const KICK: bool, const DETECT: bool>(
    c: &Consts,
    key: StepKey,
    base: usize,
    x: &mut [f64],
    v: &mut [f64],
    found: &mut Vec<u32>,
) -> (f64, f64, f64) {
    // Locals, not loads through `c`: the stores to x and v could alias it
    // as far as the compiler knows.
    let (phi_dt, decay_dt, kick_sd, sigma) = (c.phi_dt, c.decay_dt, c.kick_sd, c.sigma);
    // Without friction or kick (event-driven MD) velocities stay as they are.
    let friction = decay_dt != 1.0;
    found.clear();
    let (mut kin, mut lo, mut hi) = (0.0, f64::INFINITY, f64::NEG_INFINITY);
    let (mut x_prev, mut w_prev) = (f64::NAN, f64::NAN);
    const CHUNK: usize = 64;
    for (j, (xc, vc)) in x.chunks_mut(CHUNK).zip(v.chunks_mut(CHUNK)).enumerate() {
        let first = base + j * CHUNK;
        let m = xc.len();
        let vc = &mut vc[..m];
        // Flights, kicks, sums, range. The floating-point work here overlaps
        // the integer work of the hashes.
        for i in 0..m {
            let v0 = vc[i];
            kin += v0 * v0;
            xc[i] += v0 * phi_dt;
            let mut w = v0;
            if KICK || friction {
                w = v0 * decay_dt;
            }
            if KICK {
                // wyrand bits into the ziggurat: one multiply per rod
                // (see `StepKey::kick_wyrand`).
                w += kick_sd * key.kick_wyrand((first + i) as u64);
            }
            if KICK || friction {
                vc[i] = w;
            }
            lo = if w < lo { w } else { lo };
            hi = if w > hi { w } else { hi };
        }
        // The pair tests for the next step.
        if DETECT {
            let mut mask = 0u64;
            for i in 0..m {
                let (x_end, w) = (xc[i], vc[i]);
                // Pair (k-1, k) closes within the next step. Without the
                // u > 0 part of `closes`: for g >= 0 it is implied, and a
                // pair let through by rounding (g < 0, u <= 0) is only a
                // wasted schedule, which tests it exactly. (NaN at k = 0.)
                let closing = x_end - x_prev - sigma < (w_prev - w) * phi_dt;
                mask |= (closing as u64) << i;
                (x_prev, w_prev) = (x_end, w);
            }
            while mask != 0 {
                found.push(first as u32 + mask.trailing_zeros());
                mask &= mask - 1;
            }
        }
    }
    (kin, lo, hi)
}

/// One free "ghost" trajectory of an elastic segment: virtual start
/// position in reduced coordinates (y = x - k sigma for local rod k), virtual
/// velocity, and end position y + v phi(tau).
#[derive(Debug, Clone, Copy)]
struct Ghost {
    end: f64,
    y: f64,
    v: f64,
}

/// Load the rods of a segment (in order, unwrapped: `shift` is added to
/// every position, L for the rods past the seam) as ghosts, local rod k
/// being `offset + k`.
#[inline(always)]
fn load_ghosts(
    ghosts: &mut Vec<Ghost>,
    c: &Consts,
    x: &[f64],
    v: &[f64],
    offset: usize,
    shift: f64,
) {
    let (sigma, phi_dt) = (c.sigma, c.phi_dt);
    ghosts.extend(x.iter().zip(v).enumerate().map(|(k, (&x, &v))| {
        let y = x + shift - (offset + k) as f64 * sigma;
        Ghost {
            end: y + v * phi_dt,
            y,
            v,
        }
    }));
}

/// Store ghosts back as rods (the inverse of [`load_ghosts`]).
#[inline(always)]
fn store_ghosts(
    ghosts: &[Ghost],
    c: &Consts,
    x: &mut [f64],
    v: &mut [f64],
    offset: usize,
    shift: f64,
) {
    let sigma = c.sigma;
    for (k, ((x, v), g)) in x.iter_mut().zip(v.iter_mut()).zip(ghosts).enumerate() {
        *x = g.y + (offset + k) as f64 * sigma - shift;
        *v = g.v;
    }
}

/// The step of one segment of elastic rods of equal mass (r = 1), without
/// an event loop: the ghost construction of Jepsen (J. Math. Phys. 6, 405
/// (1965)).
///
/// In reduced coordinates y_k = x_k - k sigma hard rods become points, and
/// an elastic collision of equal masses exchanges the two velocities, which
/// is the same as letting the two points pass through each other and
/// swapping their labels. So the points ("ghosts") fly freely, all with the
/// same flight factor phi(t) (the friction is common to all), and rod k at
/// the step end is the k-th ghost in order of end positions: sorting the
/// ghosts by end position gives the state the event loop would reach.
/// Every collision is the crossing of two ghost lines, which cross at most
/// once, so the collisions of the step are exactly the inversions of the
/// sort: the insertion sort below does one swap per collision (O(len +
/// collisions), no queue, no division). Ghost b (left) and a (right) meet
/// at s* = (y_a - y_b)/(v_b - v_a), with approach speed
/// u = (v_b - v_a) e^{-gamma t*} = (v_b - v_a)(1 - gamma s*)
/// = (v_b - v_a) - gamma (y_a - y_b), and impulse m u.
///
/// Within rounding this is the event loop's state (tested in
/// `tests/engine.rs`); the sum of v0^2 is unchanged, so the kinetic
/// correction is zero. The TC guard does nothing at r = 1 and is not
/// evaluated (no guard triggers are counted; `last_collision` stays).
fn order_ghosts(ghosts: &mut [Ghost], c: &Consts) -> Totals {
    let mut crossings = Crossings::new(c);
    for i in 1..ghosts.len() {
        let a = ghosts[i];
        let mut j = i;
        while j > 0 && ghosts[j - 1].end > a.end {
            let b = ghosts[j - 1];
            crossings.add(&b, a.v, a.y);
            ghosts[j] = b;
            j -= 1;
        }
        ghosts[j] = a;
    }
    crossings.totals(c)
}

/// The collisions of a step counted as ghost crossings: how many, how many
/// fast, and the sum of approach speeds.
struct Crossings {
    gamma: f64,
    fast_speed: f64,
    count: u64,
    fast: u64,
    speed_sum: f64,
}

impl Crossings {
    fn new(c: &Consts) -> Self {
        Self {
            gamma: c.gamma,
            fast_speed: c.fast_speed,
            count: 0,
            fast: 0,
            speed_sum: 0.0,
        }
    }

    /// Ghost `left` meets the ghost of virtual velocity `v` that started at
    /// `y` to its right: approach speed (v_left - v) - gamma (y - y_left)
    /// (see [`order_ghosts`]).
    #[inline(always)]
    fn add(&mut self, left: &Ghost, v: f64, y: f64) {
        let u = (left.v - v) - self.gamma * (y - left.y);
        self.count += 1;
        self.fast += (u > self.fast_speed) as u64;
        self.speed_sum += u;
    }

    /// As engine totals: impulse m u per collision (r = 1).
    fn totals(&self, c: &Consts) -> Totals {
        Totals {
            collisions: self.count,
            fast: self.fast,
            events: self.count,
            impulse: c.mass * self.speed_sum,
            ..Totals::default()
        }
    }
}

/// [`order_ghosts`] for the whole ring (no cut), of reduced length
/// L' = L - N sigma: `ghosts` holds rods 0..N-1 on entry and rod order on
/// return. Valid when no two ghosts move apart by L' or more in the step
/// ((v_max - v_min) phi(tau) < L'): then each pair crosses at most once,
/// either directly or through the seam (one ghost passing the other's
/// image a ring length on).
///
/// After the plain sort (the direct crossings), the seam crossings are the
/// pairs whose end positions differ by more than L': ghost a at the top
/// passes the image b + L' of each bottom ghost b with b + L' < a. The
/// rods are then N consecutive ghosts of the periodic sequence; which N
/// follows from momentum: the rods' reduced positions sum to the ghosts'
/// sum of end positions (collisions only exchange velocities). With the K
/// top ghosts moved down by L' and merged into the others (`tmp`), the
/// sum is short by K L', so rod k is element k + K of that sequence:
/// elements K..N-1, then 0..K-1 a ring length on.
fn order_ring_ghosts(ghosts: &mut Vec<Ghost>, tmp: &mut Vec<Ghost>, c: &Consts) -> Totals {
    let mut t = order_ghosts(ghosts, c);
    let n = ghosts.len();
    let lp = c.length - n as f64 * c.sigma;
    let bound = ghosts[0].end + lp;
    let k = ghosts.iter().rev().take_while(|g| g.end > bound).count();
    if k == 0 {
        return t;
    }
    let mut seam = Crossings::new(c);
    for a in &ghosts[n - k..] {
        for b in ghosts.iter().take_while(|b| b.end + lp < a.end) {
            seam.add(a, b.v, b.y + lp);
        }
    }
    t.add(&seam.totals(c));
    let shift = |g: &Ghost, d: f64| Ghost {
        end: g.end + d,
        y: g.y + d,
        v: g.v,
    };
    // Merge the K top ghosts, moved down by L', into the others.
    tmp.clear();
    let (low, high) = ghosts.split_at(n - k);
    let mut high = high.iter().map(|g| shift(g, -lp)).peekable();
    for g in low {
        while let Some(h) = high.next_if(|h| h.end < g.end) {
            tmp.push(h);
        }
        tmp.push(*g);
    }
    tmp.extend(high);
    ghosts.clear();
    ghosts.extend_from_slice(&tmp[k..]);
    ghosts.extend(tmp[..k].iter().map(|g| shift(g, lp)));
    t
}

fn velocity_range(v: &[f64]) -> (f64, f64) {
    v.iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &w| {
            (lo.min(w), hi.max(w))
        })
}
