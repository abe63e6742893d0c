//! The in-step event queue: a binary heap with lazy invalidation, and a
//! plain sorted-Vec reference implementation that tests run against it.
//!
//! An [`Event`] is 20 bytes of plain integers ordered lexicographically:
//! the bits of its (non-negative) time, which order like the times
//! themselves, then a tag (pair or rod, with the top bit marking Andersen
//! events), then the two change counters. Every queue therefore pops the same
//! sequence, ties included, and comparisons are integer compares.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

const ANDERSEN_BIT: u32 = 1 << 31;

/// What an event does.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EventKind {
    /// Contact of pair `pair` = (pair-1, pair); valid while both rods' change
    /// counters still equal the ones recorded here.
    Collision {
        pair: u32,
        version_left: u32,
        version_right: u32,
    },
    /// Andersen redraw of rod `rod` (never invalidated).
    Andersen { rod: u32 },
}

/// One scheduled event; its time is measured from the start of the bath step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Event {
    time_bits: u64,
    tag: u32,
    version_left: u32,
    version_right: u32,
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
    pub fn collision(time: f64, pair: u32, version_left: u32, version_right: u32) -> Self {
        debug_assert!(pair < ANDERSEN_BIT);
        Self {
            time_bits: time_bits(time),
            tag: pair,
            version_left,
            version_right,
        }
    }

    /// Andersen redraw of `rod` at `time` (>= 0); rod < 2^31.
    #[inline(always)]
    pub fn andersen(time: f64, rod: u32) -> Self {
        debug_assert!(rod < ANDERSEN_BIT);
        Self {
            time_bits: time_bits(time),
            tag: rod | ANDERSEN_BIT,
            version_left: 0,
            version_right: 0,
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
                version_left: self.version_left,
                version_right: self.version_right,
            }
        }
    }
}

/// A priority queue of events, earliest first.
pub trait EventQueue {
    /// Empty the queue for a new bath step whose events all lie in
    /// [0, horizon); `expected` is a hint of how many will be pushed.
    fn begin_step(&mut self, horizon: f64, expected: usize) {
        let _ = (horizon, expected);
        self.clear();
    }
    fn push(&mut self, e: Event);
    fn pop(&mut self) -> Option<Event>;
    fn clear(&mut self);
    fn len(&self) -> usize;
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// Binary heap (std's `BinaryHeap`), O(log n) push and pop.
#[derive(Debug, Clone, Default)]
pub struct HeapQueue {
    heap: BinaryHeap<Reverse<Event>>,
}

impl EventQueue for HeapQueue {
    #[inline]
    fn push(&mut self, e: Event) {
        self.heap.push(Reverse(e));
    }
    #[inline]
    fn pop(&mut self) -> Option<Event> {
        self.heap.pop().map(|r| r.0)
    }
    #[inline]
    fn clear(&mut self) {
        self.heap.clear();
    }
    #[inline]
    fn len(&self) -> usize {
        self.heap.len()
    }
}

/// A bucket ("calendar") queue over the bath step: [0, horizon) is cut
/// into equal-width buckets, about two per expected event; push appends to
/// its bucket in O(1), pop takes the minimum of the current bucket (a few
/// entries) and moves on when it is empty. Events are never earlier than
/// the last popped one, so the current bucket only moves forward (cf. the
/// bounded priority queue of event-driven MD, Marin, Risso & Cordero,
/// J. Comput. Phys. 109, 306 (1993)).
#[derive(Debug, Clone, Default)]
pub struct BucketQueue {
    /// Every event pushed this step (append-only; popped ones stay).
    events: Vec<Event>,
    /// Next event in the same bucket (index into `events`), or NONE.
    next: Vec<u32>,
    /// First event of each bucket, or NONE.
    heads: Vec<u32>,
    inv_width: f64,
    current: usize,
    len: usize,
}

const NONE: u32 = u32::MAX;

impl EventQueue for BucketQueue {
    fn begin_step(&mut self, horizon: f64, expected: usize) {
        let want = (2 * expected).clamp(8, 1 << 22);
        self.heads.clear();
        self.heads.resize(want, NONE);
        self.events.clear();
        self.next.clear();
        self.current = 0;
        self.len = 0;
        self.inv_width = if horizon > 0.0 && horizon.is_finite() {
            want as f64 / horizon
        } else {
            0.0
        };
    }
    #[inline]
    fn push(&mut self, e: Event) {
        if self.heads.is_empty() {
            self.begin_step(0.0, 0);
        }
        let b = ((e.time() * self.inv_width) as usize).clamp(self.current, self.heads.len() - 1);
        let idx = self.events.len() as u32;
        self.events.push(e);
        self.next.push(self.heads[b]);
        self.heads[b] = idx;
        self.len += 1;
    }
    #[inline]
    fn pop(&mut self) -> Option<Event> {
        if self.len == 0 {
            return None;
        }
        while self.heads[self.current] == NONE {
            self.current += 1;
        }
        // Find the minimum of the bucket's list and unlink it.
        let (mut prev, mut best_prev) = (NONE, NONE);
        let mut best = self.heads[self.current];
        let mut k = self.next[best as usize];
        prev = if k == NONE { prev } else { best };
        while k != NONE {
            if self.events[k as usize] < self.events[best as usize] {
                best = k;
                best_prev = prev;
            }
            prev = k;
            k = self.next[k as usize];
        }
        let after = self.next[best as usize];
        if best_prev == NONE {
            self.heads[self.current] = after;
        } else {
            self.next[best_prev as usize] = after;
        }
        self.len -= 1;
        Some(self.events[best as usize])
    }
    fn clear(&mut self) {
        self.heads.iter_mut().for_each(|h| *h = NONE);
        self.events.clear();
        self.next.clear();
        self.current = 0;
        self.len = 0;
    }
    fn len(&self) -> usize {
        self.len
    }
}

/// Reference: a Vec kept sorted latest-first, O(n) push. For tests.
#[derive(Debug, Clone, Default)]
pub struct SortedVecQueue {
    events: Vec<Event>,
}

impl EventQueue for SortedVecQueue {
    fn push(&mut self, e: Event) {
        let pos = self.events.partition_point(|x| *x > e);
        self.events.insert(pos, e);
    }
    fn pop(&mut self) -> Option<Event> {
        self.events.pop()
    }
    fn clear(&mut self) {
        self.events.clear();
    }
    fn len(&self) -> usize {
        self.events.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn bits_order_like_times() {
        let ts = [0.0, 1e-300, 1e-10, 0.5, 0.5000000000000001, 1.0, 7.0];
        for w in ts.windows(2) {
            assert!(Event::collision(w[0], 9, 0, 0) < Event::collision(w[1], 0, 0, 0));
        }
        assert_eq!(
            Event::collision(-0.0, 1, 0, 0),
            Event::collision(0.0, 1, 0, 0)
        );
        let a = Event::andersen(0.25, 7);
        assert_eq!(a.kind(), EventKind::Andersen { rod: 7 });
        assert_eq!(a.time(), 0.25);
    }

    proptest! {
        #[test]
        fn queues_pop_like_sorted_vec(ops in prop::collection::vec((0.0f64..1.0, 0u32..50, any::<bool>(), any::<bool>()), 1..300),
                                      expected in 0usize..100) {
            let mut h = HeapQueue::default();
            let mut b = BucketQueue::default();
            let mut s = SortedVecQueue::default();
            b.begin_step(1.0, expected);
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
                    let e = if andersen { Event::andersen(t, id) } else { Event::collision(t, id, id / 3, 1) };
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
    }
}
