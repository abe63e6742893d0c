//! The in-step event queue. The engine uses [`BucketQueue`], a calendar
//! queue with lazy invalidation, behind the [`EventQueue`] trait; the
//! reference queues the tests and benchmarks compare it against (a sorted
//! Vec, a binary heap, a tournament tree) live in [`reference`](mod@reference).
//!
//! An [`Event`] is 16 bytes of plain integers ordered lexicographically:
//! the bits of its (non-negative) time key, which order like the keys
//! themselves, then a tag (pair or rod, with the top bit marking Andersen
//! events), then the pair's schedule counter. Every queue therefore pops the
//! same sequence, ties included, and comparisons are integer compares. The
//! engine keys events by flight factor phi(t), which orders like t (see
//! `engine`); the queues only need a non-negative, finite key.

pub mod reference;

use std::cmp::Reverse;
use std::collections::BinaryHeap;

const ANDERSEN_BIT: u32 = 1 << 31;

/// What an event does.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EventKind {
    /// Contact of pair `pair` = (pair-1, pair); valid while the pair's
    /// schedule counter still equals the one recorded here.
    Collision { pair: u32, version: u32 },
    /// Andersen redraw of rod `rod` (never invalidated).
    Andersen { rod: u32 },
}

/// One scheduled event; its time key is measured from the start of the
/// bath step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Event {
    time_bits: u64,
    tag: u32,
    version: u32,
}

#[inline(always)]
fn time_bits(t: f64) -> u64 {
    debug_assert!(t >= 0.0 && t.is_finite(), "event time {t}");
    // +0.0 for -0.0; non-negative IEEE doubles order like their bit patterns.
    (t + 0.0).to_bits()
}

impl Event {
    /// Contact of pair (pair-1, pair) at `time` (>= 0); pair < 2^31.
    #[inline(always)]
    pub fn collision(time: f64, pair: u32, version: u32) -> Self {
        debug_assert!(pair < ANDERSEN_BIT);
        Self {
            time_bits: time_bits(time),
            tag: pair,
            version,
        }
    }

    /// Andersen redraw of `rod` at `time` (>= 0); rod < 2^31.
    #[inline(always)]
    pub fn andersen(time: f64, rod: u32) -> Self {
        debug_assert!(rod < ANDERSEN_BIT);
        Self {
            time_bits: time_bits(time),
            tag: rod | ANDERSEN_BIT,
            version: 0,
        }
    }

    /// The event as one 128-bit integer that orders like the event.
    #[inline(always)]
    pub fn key(&self) -> u128 {
        (self.time_bits as u128) << 64 | (self.tag as u128) << 32 | self.version as u128
    }

    /// Inverse of [`Event::key`].
    #[inline(always)]
    pub fn from_key(key: u128) -> Self {
        Self {
            time_bits: (key >> 64) as u64,
            tag: (key >> 32) as u32,
            version: key as u32,
        }
    }

    #[inline(always)]
    pub fn time(&self) -> f64 {
        f64::from_bits(self.time_bits)
    }

    #[inline(always)]
    pub fn kind(&self) -> EventKind {
        if self.tag & ANDERSEN_BIT != 0 {
            EventKind::Andersen {
                rod: self.tag & !ANDERSEN_BIT,
            }
        } else {
            EventKind::Collision {
                pair: self.tag,
                version: self.version,
            }
        }
    }
}

/// What an event loop tells its queue when it starts: the range of keys,
/// how many pushes to expect, and which pairs and rods events can name.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopPlan {
    /// Every event key of the loop lies in [0, horizon).
    pub horizon: f64,
    /// How many events will probably be pushed (a hint).
    pub expected: usize,
    /// Collision events name pairs `first_pair`, `first_pair + 1`, ...,
    /// `first_pair + pairs - 1`, counted modulo `n`.
    pub first_pair: usize,
    pub pairs: usize,
    /// Number of rods (and pairs) on the ring.
    pub n: usize,
    /// Andersen events name rods 0..`rods` (0: there are none).
    pub rods: usize,
}

impl LoopPlan {
    /// A plan for events on pairs 0..n and rods 0..n of a ring.
    #[cfg(test)]
    fn ring(horizon: f64, expected: usize, n: usize) -> Self {
        Self {
            horizon,
            expected,
            first_pair: 0,
            pairs: n,
            n,
            rods: n,
        }
    }
}

/// A priority queue of events, earliest first.
///
/// The engine never has two valid events of one pair queued: whenever a
/// pair's rods change it calls [`EventQueue::reschedule`] for the pair, and
/// every earlier event of the pair is stale from then on. Lazy queues keep
/// the stale ones and the engine discards them when they are popped (their
/// counter no longer matches); a queue with one slot per pair replaces them
/// and says so, and the engine counts those as stale instead. Either way
/// every queue pops the same sequence of valid events, and the counts of
/// stale events agree.
pub trait EventQueue {
    /// Empty the queue for a new event loop.
    fn begin_step(&mut self, plan: &LoopPlan) {
        let _ = plan;
        self.clear();
    }
    fn push(&mut self, e: Event);
    /// Replace pair `pair`'s pending collision by `e` (`None`: by nothing).
    /// Returns whether a pending event was removed; lazy queues (the
    /// default) leave it queued and return false.
    #[inline(always)]
    fn reschedule(&mut self, pair: u32, e: Option<Event>) -> bool {
        let _ = pair;
        if let Some(e) = e {
            self.push(e);
        }
        false
    }
    fn pop(&mut self) -> Option<Event>;
    fn clear(&mut self);
    fn len(&self) -> usize;
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// A bucket ("calendar") queue over the bath step: [0, horizon) is cut
/// into equal-width buckets, about four per expected event; push appends to
/// its bucket in O(1), pop takes the minimum of the current bucket (a few
/// entries) and moves on when it is empty. Events are never earlier than
/// the last popped one, so the current bucket only moves forward (cf. the
/// bounded priority queue of event-driven MD, Marin, Risso & Cordero,
/// J. Comput. Phys. 109, 306 (1993)).
///
/// Details that matter for speed: a bitmap of non-empty buckets, so pop
/// finds the next one with a `trailing_zeros` instead of a loop over empty
/// buckets whose length the branch predictor cannot guess; events and
/// their bucket links in one array (one capacity check per push); events
/// compared as one 128-bit key. A crowded bucket whose events a finer grid
/// would not spread (a cluster of touching rods, an inelastic collapse:
/// many events at one time, most of them stale) moves into a binary heap,
/// so pops stay O(log n) instead of a scan of the whole bucket.
#[derive(Debug, Clone, Default)]
pub struct BucketQueue {
    /// Queued events, each with the index of the next one in its bucket;
    /// popped slots are chained into a free list and reused, so the array
    /// stays as small as the queue (and in cache) however long the step.
    slots: Vec<Slot>,
    /// First free slot, or NONE.
    free: u32,
    /// First slot of each bucket, or NONE.
    heads: Vec<u32>,
    /// Bit b % 64 of word b / 64 is set iff bucket b is non-empty.
    occupied: Vec<u64>,
    inv_width: f64,
    horizon: f64,
    /// Index of the last bucket, as a double.
    last_bucket: f64,
    current: usize,
    len: usize,
    /// The bucket whose events live in `hot_heap` instead of its list
    /// (always the current one while it is not empty).
    hot: Option<usize>,
    hot_heap: BinaryHeap<Reverse<u128>>,
}

#[derive(Debug, Clone, Copy)]
struct Slot {
    key: u128,
    next: u32,
}

const NONE: u32 = u32::MAX;

impl BucketQueue {
    fn begin(&mut self, horizon: f64, expected: usize) {
        self.horizon = horizon;
        self.reset((4 * expected).clamp(8, 1 << 22));
    }

    /// Empty the queue with about `buckets` buckets over the horizon (one
    /// bitmap word per 64; small queues, as for the tiny segments of a
    /// dilute gas, use a few bits of one word).
    fn reset(&mut self, buckets: usize) {
        let nb = if buckets <= 64 {
            buckets.next_power_of_two()
        } else {
            buckets.next_multiple_of(64)
        };
        self.heads.clear();
        self.heads.resize(nb, NONE);
        self.occupied.clear();
        self.occupied.resize(nb.div_ceil(64), 0);
        self.slots.clear();
        self.free = NONE;
        self.current = 0;
        self.len = 0;
        self.hot = None;
        self.hot_heap.clear();
        self.inv_width = if self.horizon > 0.0 && self.horizon.is_finite() {
            nb as f64 / self.horizon
        } else {
            0.0
        };
        self.last_bucket = (nb - 1) as f64;
    }

    /// Bucket of key time `t`: round(t / width), clamped to [current, last].
    /// Rounding by adding 2^52 and keeping the mantissa bits (exact for
    /// 0 <= y < 2^52) is monotone like the floor, and cheaper than the
    /// saturating `as usize` conversion.
    #[inline(always)]
    fn bucket(&self, t: f64) -> usize {
        let y = (t * self.inv_width).min(self.last_bucket);
        let b = ((y + TWO_52).to_bits() & ((1 << 52) - 1)) as usize;
        b.max(self.current)
    }

    /// Whether bucket b's events would spread over several buckets of a
    /// four times finer grid. Events at one and the same time (a cluster
    /// of touching rods) would not: growing cannot help them.
    #[cold]
    fn splittable(&self, b: usize) -> bool {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        let mut k = self.heads[b];
        while k != NONE {
            let t = Event::from_key(self.slots[k as usize].key).time();
            (lo, hi) = (lo.min(t), hi.max(t));
            k = self.slots[k as usize].next;
        }
        (hi - lo) * self.inv_width > 0.25
    }

    /// Move bucket b's list into the heap: from now on its events are
    /// pushed to and popped from the heap until it is empty.
    #[cold]
    fn make_hot(&mut self, b: usize) {
        let mut k = self.heads[b];
        while k != NONE {
            let Slot { key, next } = self.slots[k as usize];
            self.hot_heap.push(Reverse(key));
            self.slots[k as usize].next = self.free;
            self.free = k;
            k = next;
        }
        self.heads[b] = NONE;
        self.hot = Some(b);
    }

    /// Four times as many buckets, when a pop had to scan a crowded bucket:
    /// the expected count was far too low, or the events crowd near the
    /// present (a step much longer than the time between collisions). Keeps
    /// pops O(1) on average.
    #[cold]
    fn grow(&mut self) {
        let mut live = Vec::with_capacity(self.len);
        live.extend(self.hot_heap.drain().map(|Reverse(key)| key));
        for b in self.current..self.heads.len() {
            let mut k = self.heads[b];
            while k != NONE {
                live.push(self.slots[k as usize].key);
                k = self.slots[k as usize].next;
            }
        }
        let nb = (4 * self.heads.len()).min(MAX_BUCKETS);
        self.reset(nb);
        for key in live {
            self.push(Event::from_key(key));
        }
        self.current = self.occupied.iter().position(|&w| w != 0).unwrap_or(0) * 64;
    }
}

/// A pop that scans more events than this in one bucket grows the queue.
const CROWDED: usize = 16;
/// At most this many buckets (4 bytes each, plus a bit).
const MAX_BUCKETS: usize = 1 << 23;

/// 2^52: doubles in [2^52, 2^53) have unit spacing.
const TWO_52: f64 = 4503599627370496.0;

impl EventQueue for BucketQueue {
    fn begin_step(&mut self, plan: &LoopPlan) {
        self.begin(plan.horizon, plan.expected);
    }
    #[inline(always)]
    fn push(&mut self, e: Event) {
        if self.heads.is_empty() {
            self.begin(0.0, 0);
        }
        let b = self.bucket(e.time());
        if self.hot == Some(b) {
            self.hot_heap.push(Reverse(e.key()));
            self.len += 1;
            return;
        }
        let slot = Slot {
            key: e.key(),
            next: self.heads[b],
        };
        let idx = if self.free != NONE {
            let idx = self.free;
            self.free = self.slots[idx as usize].next;
            self.slots[idx as usize] = slot;
            idx
        } else {
            self.slots.push(slot);
            (self.slots.len() - 1) as u32
        };
        self.heads[b] = idx;
        self.occupied[b / 64] |= 1 << (b % 64);
        self.len += 1;
    }
    #[inline(always)]
    fn pop(&mut self) -> Option<Event> {
        if self.len == 0 {
            return None;
        }
        // The first non-empty bucket at or after the current one.
        let mut word = self.current / 64;
        let mut bits = self.occupied[word] & (u64::MAX << (self.current % 64));
        while bits == 0 {
            word += 1;
            bits = self.occupied[word];
        }
        let b = word * 64 + bits.trailing_zeros() as usize;
        self.current = b;
        if self.hot == Some(b) {
            let Reverse(key) = self.hot_heap.pop().expect("the hot bucket is not empty");
            if self.hot_heap.is_empty() {
                self.hot = None;
                self.occupied[word] &= !(1 << (b % 64));
            }
            self.len -= 1;
            return Some(Event::from_key(key));
        }
        // The minimum of the bucket's list, and the link that points to it.
        let head = self.heads[b];
        let (mut best, mut best_prev) = (head, NONE);
        let (mut prev, mut k) = (head, self.slots[head as usize].next);
        let mut scanned = 0;
        while k != NONE {
            if self.slots[k as usize].key < self.slots[best as usize].key {
                best = k;
                best_prev = prev;
            }
            prev = k;
            k = self.slots[k as usize].next;
            scanned += 1;
        }
        let Slot { key, next: after } = self.slots[best as usize];
        if best_prev == NONE {
            self.heads[b] = after;
            if after == NONE {
                self.occupied[word] &= !(1 << (b % 64));
            }
        } else {
            self.slots[best_prev as usize].next = after;
        }
        self.slots[best as usize].next = self.free;
        self.free = best;
        self.len -= 1;
        if scanned > CROWDED {
            if self.heads.len() < MAX_BUCKETS && self.splittable(b) {
                self.grow();
            } else {
                self.make_hot(b);
            }
        }
        Some(Event::from_key(key))
    }
    fn clear(&mut self) {
        self.heads.iter_mut().for_each(|h| *h = NONE);
        self.occupied.iter_mut().for_each(|w| *w = 0);
        self.slots.clear();
        self.free = NONE;
        self.current = 0;
        self.len = 0;
        self.hot = None;
        self.hot_heap.clear();
    }
    fn len(&self) -> usize {
        self.len
    }
}

#[cfg(test)]
mod tests {
    use super::reference::{HeapQueue, PairTree, SortedVecQueue};
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn bits_order_like_times() {
        let ts = [0.0, 1e-300, 1e-10, 0.5, 0.5000000000000001, 1.0, 7.0];
        for w in ts.windows(2) {
            assert!(Event::collision(w[0], 9, 0) < Event::collision(w[1], 0, 0));
        }
        assert_eq!(Event::collision(-0.0, 1, 0), Event::collision(0.0, 1, 0));
        for e in [Event::collision(0.5, 3, 9), Event::andersen(0.25, 7)] {
            assert_eq!(Event::from_key(e.key()), e);
        }
        let (a, b) = (Event::collision(0.5, 3, 9), Event::collision(0.5, 4, 0));
        assert!(a < b && a.key() < b.key());
        let a = Event::andersen(0.25, 7);
        assert_eq!(a.kind(), EventKind::Andersen { rod: 7 });
        assert_eq!(a.time(), 0.25);
    }

    /// Thousands of events at one time (a cluster of touching rods), with
    /// pushes between pops: the crowded bucket cannot be split, moves into
    /// the heap, and pops in the reference order; the queue then goes on
    /// with its buckets.
    #[test]
    fn crowded_bucket_moves_into_the_heap() {
        let mut b = BucketQueue::default();
        let mut s = SortedVecQueue::default();
        b.begin_step(&LoopPlan::ring(1.0, 4, 50));
        fn both(b: &mut BucketQueue, s: &mut SortedVecQueue, e: Event) {
            b.push(e);
            s.push(e);
        }
        for k in 0..2000u32 {
            both(&mut b, &mut s, Event::collision(0.25, k % 50, k));
        }
        both(&mut b, &mut s, Event::collision(0.75, 3, 0));
        let mut popped = 0;
        while let Some(e) = s.pop() {
            assert_eq!(b.pop(), Some(e));
            popped += 1;
            if popped == 20 {
                assert!(b.hot.is_some());
            }
            if popped % 3 == 0 && e.time() < 0.5 {
                both(&mut b, &mut s, Event::collision(0.25, 7, 5000 + popped));
                both(&mut b, &mut s, Event::collision(0.5, 8, popped));
            }
            assert_eq!(b.len(), s.len());
        }
        assert!(b.is_empty() && b.hot.is_none());
    }

    proptest! {
        #[test]
        fn queues_pop_like_sorted_vec(ops in prop::collection::vec((0.0f64..1.0, 0u32..50, any::<bool>(), any::<bool>()), 1..300),
                                      expected in 0usize..100) {
            let mut h = HeapQueue::default();
            let mut b = BucketQueue::default();
            let mut s = SortedVecQueue::default();
            b.begin_step(&LoopPlan::ring(1.0, expected, 50));
            let mut now = 0.0f64;
            for (t, id, pop, andersen) in ops {
                if pop {
                    let e = s.pop();
                    prop_assert_eq!(h.pop(), e);
                    prop_assert_eq!(b.pop(), e);
                    if let Some(e) = e { now = e.time(); }
                } else {
                    // Coarse times make ties frequent; as in a step, never
                    // earlier than the last popped event.
                    let t = now + ((t * 8.0).floor() / 8.0) * (1.0 - now);
                    let e = if andersen { Event::andersen(t, id) } else { Event::collision(t, id, id / 3) };
                    h.push(e);
                    b.push(e);
                    s.push(e);
                }
                prop_assert_eq!(h.len(), s.len());
                prop_assert_eq!(b.len(), s.len());
            }
            let mut last: Option<Event> = None;
            while let Some(e) = s.pop() {
                prop_assert_eq!(h.pop(), Some(e));
                prop_assert_eq!(b.pop(), Some(e));
                if let Some(l) = last { prop_assert!(l.time() <= e.time()); }
                last = Some(e);
            }
            prop_assert!(h.is_empty());
        }

        /// The engine's protocol (reschedule a pair whenever its rods
        /// change; at most one Andersen event per rod) on every queue: the
        /// lazy ones, whose stale events are filtered out by their counter
        /// when popped, and the pair tree, which replaces them, pop the same
        /// valid events, and the numbers of stale events agree.
        #[test]
        fn every_queue_pops_the_same_valid_events(
            ops in prop::collection::vec((0.0f64..1.0, 0u32..40, 0u8..4, any::<bool>()), 1..400),
            expected in 0usize..100, first in 0usize..60, wrap in any::<bool>())
        {
            let n = 60;
            // Pairs first, ..., first + 39 (mod n); across the seam or not.
            let first = if wrap { first.max(30) } else { first.min(20) };
            let plan = LoopPlan { horizon: 1.0, expected, first_pair: first, pairs: 40, n, rods: 40 };
            let mut queues: Vec<Box<dyn EventQueue>> = vec![
                Box::new(SortedVecQueue::default()),
                Box::new(HeapQueue::default()),
                Box::new(BucketQueue::default()),
                Box::new(PairTree::default()),
            ];
            for q in queues.iter_mut() { q.begin_step(&plan); }
            let mut versions = vec![0u32; n];
            let mut andersen_pending = [false; 40];
            let mut stale = vec![0u64; queues.len()];
            let mut now = 0.0f64;
            let pop_all = |queues: &mut Vec<Box<dyn EventQueue>>, stale: &mut Vec<u64>, versions: &[u32]| {
                let mut out = Vec::new();
                for (k, q) in queues.iter_mut().enumerate() {
                    let valid = loop {
                        match q.pop() {
                            None => break None,
                            Some(e) => match e.kind() {
                                EventKind::Collision { pair, version } if versions[pair as usize] != version => stale[k] += 1,
                                _ => break Some(e),
                            },
                        }
                    };
                    out.push(valid);
                }
                out
            };
            for (t, id, op, some) in ops {
                let t = now + ((t * 8.0).floor() / 8.0) * (1.0 - now);
                match op {
                    0 => {
                        let popped = pop_all(&mut queues, &mut stale, &versions);
                        for e in &popped { prop_assert_eq!(*e, popped[0]); }
                        if let Some(e) = popped[0] {
                            now = e.time();
                            if let EventKind::Andersen { rod } = e.kind() { andersen_pending[rod as usize] = false; }
                        }
                    }
                    1 if !andersen_pending[id as usize] => {
                        andersen_pending[id as usize] = true;
                        for q in queues.iter_mut() { q.push(Event::andersen(t, id)); }
                    }
                    _ => {
                        let pair = ((first + id as usize) % n) as u32;
                        versions[pair as usize] += 1;
                        let e = some.then(|| Event::collision(t, pair, versions[pair as usize]));
                        for (k, q) in queues.iter_mut().enumerate() {
                            stale[k] += q.reschedule(pair, e) as u64;
                        }
                    }
                }
            }
            loop {
                let popped = pop_all(&mut queues, &mut stale, &versions);
                for e in &popped { prop_assert_eq!(*e, popped[0]); }
                if popped[0].is_none() { break; }
            }
            for s in &stale { prop_assert_eq!(*s, stale[0]); }
            for q in &queues { prop_assert!(q.is_empty()); }
        }
    }
}
