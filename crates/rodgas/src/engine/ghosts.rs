//! Phase 2 for elastic rods of equal mass (r = 1): a segment, or the whole
//! ring, is advanced by ordering its free "ghost" trajectories (Jepsen's
//! construction) instead of an event loop.

use super::{Consts, Totals};

/// Reusable buffers of the ghost ordering (one set per thread).
#[derive(Debug, Clone, Default)]
pub(super) struct GhostScratch {
    ghosts: Vec<Ghost>,
    tmp: Vec<Ghost>,
}

/// Advance the `len` rods from local index `start` of `x`, `v` (the rods
/// past the end of the arrays continue at index 0, a ring length on, as for
/// a segment across the seam) to the end of the step: load them as ghosts,
/// order them ([`order_ghosts`], or [`order_ring_ghosts`] when they are the
/// whole ring), store them back. Returns the step's collision totals.
pub(super) fn order_segment(
    scratch: &mut GhostScratch,
    c: &Consts,
    x: &mut [f64],
    v: &mut [f64],
    start: usize,
    len: usize,
    ring: bool,
) -> Totals {
    let head = len.min(x.len() - start);
    let tail = len - head;
    let buf = &mut scratch.ghosts;
    buf.clear();
    load_ghosts(
        buf,
        c,
        &x[start..start + head],
        &v[start..start + head],
        0,
        0.0,
    );
    load_ghosts(buf, c, &x[..tail], &v[..tail], head, c.length);
    let totals = if ring {
        order_ring_ghosts(buf, &mut scratch.tmp, c)
    } else {
        order_ghosts(buf, c)
    };
    store_ghosts(
        &buf[..head],
        c,
        &mut x[start..start + head],
        &mut v[start..start + head],
        0,
        0.0,
    );
    store_ghosts(
        &buf[head..],
        c,
        &mut x[..tail],
        &mut v[..tail],
        head,
        c.length,
    );
    totals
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
