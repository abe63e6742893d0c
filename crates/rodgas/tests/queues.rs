//! Every event queue against the plain sorted-Vec reference, through the
//! whole engine: the same random systems as the invariant tests of
//! `tests/engine.rs`, bit-identical states and identical counters (stale
//! events included) after every step.

mod common;

use common::{controls, system};
use proptest::prelude::*;
use rodgas::queue::reference::{HeapQueue, PairTree, SortedVecQueue};
use rodgas::queue::{BucketQueue, EventQueue};
use rodgas::{BathKind, Controls, Engine, Params, State};

fn same_as_reference<Q: EventQueue + Default + Send>(
    p: &Params,
    s: &State,
    dt: f64,
    seed: u64,
) -> Result<(), TestCaseError> {
    let c = controls(dt, seed);
    let mut a = Engine::from_state(p, &c, s.clone(), Q::default()).unwrap();
    let mut b = Engine::from_state(p, &c, s.clone(), SortedVecQueue::default()).unwrap();
    for _ in 0..40 {
        let ta = a.step().unwrap();
        let tb = b.step().unwrap();
        prop_assert_eq!(a.state(), b.state());
        prop_assert_eq!(a.counters(), b.counters());
        prop_assert_eq!(ta.impulse_sum.to_bits(), tb.impulse_sum.to_bits());
        prop_assert_eq!(ta.kinetic_integral.to_bits(), tb.kinetic_integral.to_bits());
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn bucket_queue_matches_reference((p, s, dt) in system(40), seed in any::<u64>()) {
        same_as_reference::<BucketQueue>(&p, &s, dt, seed)?;
    }

    #[test]
    fn pair_tree_matches_reference((p, s, dt) in system(40), seed in any::<u64>()) {
        same_as_reference::<PairTree>(&p, &s, dt, seed)?;
    }

    #[test]
    fn heap_queue_matches_reference((p, s, dt) in system(40), seed in any::<u64>()) {
        same_as_reference::<HeapQueue>(&p, &s, dt, seed)?;
    }
}

/// A dense elastic ring without bath, long enough that the queues hold
/// thousands of events and the bucket queue grows: still bit-identical.
#[test]
fn large_ring_all_queues_agree() {
    let p = Params {
        n: 2000,
        length: 2000.0 * 0.2 / 0.5,
        restitution: 1.0,
        gamma: 0.0,
        bath_temperature: 0.0,
        ..Params::default()
    };
    let c = controls(3.0, 5);
    fn run<Q: EventQueue + Default + Send>(p: &Params, c: &Controls) -> (State, rodgas::Counters) {
        let mut e = Engine::with_queue(p, c, Q::default()).unwrap();
        // Through the event loop (r = 1 would otherwise take the ghost
        // ordering, which uses no queue).
        e.set_ghosts(false);
        for _ in 0..5 {
            e.step().unwrap();
        }
        (e.state().clone(), e.counters())
    }
    let (h, ch) = run::<HeapQueue>(&p, &c);
    assert!(ch.collisions > 10_000, "{ch:?}");
    assert_eq!(run::<BucketQueue>(&p, &c), (h.clone(), ch));
    assert_eq!(run::<PairTree>(&p, &c), (h, ch));
}

/// Regression test for segments across the seam, whose rods past rod N - 1
/// lie a ring length on (without it, contacts there are missed or
/// invented): splitting the ring into segments changes no number of the
/// state, at a point with many segments and with one, for every bath.
#[test]
fn segments_do_not_change_the_state() {
    for (bath, gamma, tb, dt) in [
        (BathKind::Kramers, 0.0, 0.0, 0.05),
        (BathKind::Kramers, 0.2, 1.0, 0.01),
        (BathKind::Kicks, 0.5, 1.0, 0.02),
    ] {
        let p = Params {
            n: 300,
            length: 300.0 * 0.4,
            restitution: 0.7,
            gamma,
            bath_temperature: tb,
            bath,
            ..Params::default()
        };
        let c = controls(dt, 11);
        let mut a = Engine::new(&p, &c).unwrap();
        let mut b = Engine::new(&p, &c).unwrap();
        b.set_segments(false);
        let mut most = 0;
        for _ in 0..400 {
            most = most.max(a.step().unwrap().segments);
            assert!(b.step().unwrap().segments <= 1);
            assert_eq!(a.state(), b.state(), "{bath:?}");
        }
        assert!(most > 3, "{bath:?}: at most {most} segments");
        assert_eq!(a.counters(), b.counters());
    }
}
