//! The in-step event queue: a binary heap with lazy invalidation, and a
//! plain sorted-Vec reference implementation that tests run against it.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// What an event does.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EventKind {
    /// Contact of pair `id` = (id-1, id); valid while both rods' change
    /// counters still equal the ones recorded here.
    Collision {
        version_left: u32,
        version_right: u32,
    },
    /// Andersen redraw of rod `id` (never invalidated).
    Andersen,
}

/// One scheduled event. `time` is measured from the start of the bath step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Event {
    pub time: f64,
    pub id: u32,
    pub kind: EventKind,
}

impl Event {
    /// Total order: earliest first; ties broken by id then kind, so that every
    /// queue implementation pops the same sequence.
    #[inline]
    fn key_cmp(&self, other: &Self) -> Ordering {
        self.time
            .total_cmp(&other.time)
            .then(self.id.cmp(&other.id))
            .then(kind_rank(self.kind).cmp(&kind_rank(other.kind)))
    }
}

fn kind_rank(k: EventKind) -> (u8, u32, u32) {
    match k {
        EventKind::Andersen => (0, 0, 0),
        EventKind::Collision {
            version_left,
            version_right,
        } => (1, version_left, version_right),
    }
}

/// A priority queue of events, earliest first.
pub trait EventQueue {
    fn push(&mut self, e: Event);
    fn pop(&mut self) -> Option<Event>;
    fn clear(&mut self);
    fn len(&self) -> usize;
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct MinFirst(Event);
impl Eq for MinFirst {}
impl PartialOrd for MinFirst {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for MinFirst {
    fn cmp(&self, other: &Self) -> Ordering {
        other.0.key_cmp(&self.0)
    }
}

/// Binary heap (std's `BinaryHeap`), O(log n) push and pop.
#[derive(Debug, Clone, Default)]
pub struct HeapQueue {
    heap: BinaryHeap<MinFirst>,
}

impl EventQueue for HeapQueue {
    #[inline]
    fn push(&mut self, e: Event) {
        self.heap.push(MinFirst(e));
    }
    #[inline]
    fn pop(&mut self) -> Option<Event> {
        self.heap.pop().map(|m| m.0)
    }
    fn clear(&mut self) {
        self.heap.clear();
    }
    fn len(&self) -> usize {
        self.heap.len()
    }
}

/// Reference: a Vec kept sorted latest-first, O(n) push. For tests.
#[derive(Debug, Clone, Default)]
pub struct SortedVecQueue {
    events: Vec<Event>,
}

impl EventQueue for SortedVecQueue {
    fn push(&mut self, e: Event) {
        let pos = self
            .events
            .partition_point(|x| x.key_cmp(&e) == Ordering::Greater);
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

    proptest! {
        #[test]
        fn heap_pops_like_sorted_vec(ops in prop::collection::vec((0.0f64..1.0, 0u32..50, any::<bool>()), 1..200)) {
            let mut h = HeapQueue::default();
            let mut s = SortedVecQueue::default();
            for (t, id, pop) in ops {
                if pop {
                    prop_assert_eq!(h.pop(), s.pop());
                } else {
                    let e = Event { time: t, id, kind: EventKind::Collision { version_left: id, version_right: 0 } };
                    h.push(e);
                    s.push(e);
                }
                prop_assert_eq!(h.len(), s.len());
            }
            while let Some(e) = s.pop() {
                prop_assert_eq!(h.pop(), Some(e));
            }
            prop_assert!(h.is_empty());
        }
    }
}
