//! Reference event queues: the implementations that the tests
//! (`tests/queues.rs`, `tests/engine.rs`, `tests/edges.rs`, the unit tests
//! of [`super`]) and the profiler (`examples/profile_md.rs`) compare the
//! engine's [`BucketQueue`](super::BucketQueue) against. None of them is
//! used by a run.
//!
//! - [`SortedVecQueue`]: a Vec kept sorted, O(n) push; the plain reference
//!   every queue is tested against.
//! - [`HeapQueue`]: std's binary heap, O(log n) push and pop.
//! - [`PairTree`]: a tournament tree with one leaf per pair, which replaces
//!   a pair's stale event instead of queueing it (the other protocol of
//!   [`EventQueue::reschedule`]).

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use super::{Event, EventQueue, LoopPlan, ANDERSEN_BIT};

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

/// A tournament tree with one leaf per pair of the loop (and one per rod
/// for Andersen events): each internal node holds the least key of its
/// subtree, the root the next event. A new event of a pair overwrites the
/// pair's leaf, so the tree never holds a stale event and the engine needs
/// no branch on whether a pair was rescheduled (nothing is an overwrite by
/// an empty key). Push and pop cost one walk from a leaf to the root,
/// O(log pairs) with a fixed trip count, over a compact array (16 bytes a
/// node) whose upper levels stay in cache. After a collision the loop
/// changes three neighbouring leaves (the popped pair and its two
/// neighbours); the walks are deferred to the next pop and done together,
/// sharing the path above the point where they meet.
///
/// Keys pack (time bits, tag, slot) into a `u128`: they order like the
/// events (time, then tag), and the slot says whose event it is.
///
/// About 2x slower than the bucket queue at elastic MD points
/// (BENCHMARKS.md).
#[derive(Debug, Clone, Default)]
pub struct PairTree {
    /// nodes[1] is the root, node k has children 2k and 2k + 1, the leaves
    /// are nodes[size..size + slots].
    nodes: Vec<u128>,
    /// The schedule counter of each slot's event.
    versions: Vec<u32>,
    size: usize,
    plan: Option<LoopPlan>,
    /// Leaves changed since the last walk (tree indices).
    dirty: [usize; 4],
    n_dirty: usize,
    /// Whether the inner nodes have been built since `begin_step`: until
    /// the first pop, pushes only write leaves, and the first pop builds
    /// the tree bottom-up in O(size) instead of one walk per push.
    built: bool,
    len: usize,
}

const EMPTY: u128 = u128::MAX;

impl PairTree {
    /// Leaf index (in `nodes`) of an event's slot.
    #[inline(always)]
    fn leaf(&self, tag: u32) -> usize {
        let plan = self.plan.as_ref().expect("PairTree used before begin_step");
        let slot = if tag & ANDERSEN_BIT != 0 {
            plan.pairs + (tag & !ANDERSEN_BIT) as usize
        } else {
            let d = tag as usize + plan.n - plan.first_pair;
            if d >= plan.n {
                d - plan.n
            } else {
                d
            }
        };
        debug_assert!(slot < plan.pairs + plan.rods, "tag {tag} outside the loop");
        self.size + slot
    }

    /// Write a leaf; returns the key it held.
    #[inline(always)]
    fn set(&mut self, leaf: usize, key: u128, version: u32) -> u128 {
        let old = std::mem::replace(&mut self.nodes[leaf], key);
        self.versions[leaf - self.size] = version;
        self.len = self.len + (key != EMPTY) as usize - (old != EMPTY) as usize;
        if !self.built {
            return old;
        }
        if self.n_dirty == self.dirty.len() {
            self.flush();
        }
        self.dirty[self.n_dirty] = leaf;
        self.n_dirty += 1;
        old
    }

    #[inline(always)]
    fn key(e: &Event, leaf: usize, size: usize) -> u128 {
        e.key() & !(u32::MAX as u128) | (leaf - size) as u128
    }

    /// Recompute the nodes above leaf i.
    #[inline(always)]
    fn walk(nodes: &mut [u128], mut i: usize) {
        let mut cur = nodes[i];
        while i > 1 {
            cur = cur.min(nodes[i ^ 1]);
            i >>= 1;
            nodes[i] = cur;
        }
    }

    /// Recompute the nodes above leaves a < b: two walks until they meet,
    /// then one.
    #[inline(always)]
    fn walk2(nodes: &mut [u128], mut a: usize, mut b: usize) {
        let (mut ca, mut cb) = (nodes[a], nodes[b]);
        while a ^ 1 != b {
            ca = ca.min(nodes[a ^ 1]);
            a >>= 1;
            nodes[a] = ca;
            cb = cb.min(nodes[b ^ 1]);
            b >>= 1;
            nodes[b] = cb;
        }
        a >>= 1;
        nodes[a] = ca.min(cb);
        Self::walk(nodes, a);
    }

    /// Compute every inner node from the leaves.
    #[cold]
    fn build(&mut self) {
        for k in (1..self.size).rev() {
            self.nodes[k] = self.nodes[2 * k].min(self.nodes[2 * k + 1]);
        }
        self.built = true;
        self.n_dirty = 0;
    }

    /// Bring the inner nodes up to date with the leaves.
    #[inline(always)]
    fn flush(&mut self) {
        let d = &mut self.dirty[..self.n_dirty];
        d.sort_unstable();
        // A leaf whose sibling is also dirty is covered by the sibling's walk.
        let mut keep = [0; 4];
        let mut k = 0;
        for (j, &leaf) in d.iter().enumerate() {
            let covered = j + 1 < d.len() && (d[j + 1] == leaf || d[j + 1] == leaf ^ 1);
            if !covered {
                keep[k] = leaf;
                k += 1;
            }
        }
        self.n_dirty = 0;
        match k {
            0 => {}
            1 => Self::walk(&mut self.nodes, keep[0]),
            2 => Self::walk2(&mut self.nodes, keep[0], keep[1]),
            _ => keep[..k]
                .iter()
                .for_each(|&i| Self::walk(&mut self.nodes, i)),
        }
    }
}

impl EventQueue for PairTree {
    fn begin_step(&mut self, plan: &LoopPlan) {
        let slots = plan.pairs + plan.rods;
        self.size = slots.max(2).next_power_of_two();
        // Only the leaves need clearing: the first pop builds the rest.
        self.nodes.resize(2 * self.size, EMPTY);
        self.nodes[self.size..].fill(EMPTY);
        self.versions.clear();
        self.versions.resize(self.size, 0);
        self.plan = Some(*plan);
        self.n_dirty = 0;
        self.built = false;
        self.len = 0;
    }
    #[inline(always)]
    fn push(&mut self, e: Event) {
        let leaf = self.leaf(e.tag);
        let key = Self::key(&e, leaf, self.size);
        self.set(leaf, key, e.version);
    }
    #[inline(always)]
    fn reschedule(&mut self, pair: u32, e: Option<Event>) -> bool {
        let leaf = self.leaf(pair);
        let (key, version) = match e {
            Some(e) => (Self::key(&e, leaf, self.size), e.version),
            None => (EMPTY, 0),
        };
        self.set(leaf, key, version) != EMPTY
    }
    #[inline(always)]
    fn pop(&mut self) -> Option<Event> {
        if !self.built {
            self.build();
        } else if self.n_dirty > 0 {
            self.flush();
        }
        let root = *self.nodes.get(1)?;
        if root == EMPTY {
            return None;
        }
        let leaf = self.size + (root as u32) as usize;
        let version = self.versions[leaf - self.size];
        self.set(leaf, EMPTY, 0);
        Some(Event {
            time_bits: (root >> 64) as u64,
            tag: (root >> 32) as u32,
            version,
        })
    }
    fn clear(&mut self) {
        self.nodes.iter_mut().for_each(|k| *k = EMPTY);
        self.n_dirty = 0;
        self.built = false;
        self.len = 0;
    }
    fn len(&self) -> usize {
        self.len
    }
}

/// A Vec kept sorted latest-first, O(n) push: the plain reference.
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
