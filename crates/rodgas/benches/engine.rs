//! Engine throughput: rod-steps per second and collisions per second at the
//! state points of issue 2. Run: `cargo bench -p rodgas --bench engine`.
//!
//! Each measurement clones a warmed-up engine and advances it a fixed number
//! of bath steps; since the trajectory is deterministic, the number of
//! collisions in those steps is known in advance and criterion reports it as
//! a throughput beside the rod-steps.

use criterion::{criterion_group, criterion_main, BatchSize, Criterion, Throughput};
use rodgas::{Controls, Engine, Params};
use std::time::Duration;

struct Point {
    name: &'static str,
    params: Params,
    warmup_steps: u64,
    steps: u64,
}

fn points() -> Vec<Point> {
    let paper = Params {
        n: 1000,
        length: 1000.0,
        restitution: 0.6,
        ..Params::default()
    };
    vec![
        Point {
            name: "paper_dilute_N1000_r0.6",
            params: paper.clone(),
            warmup_steps: 20_000,
            steps: 2_000,
        },
        Point {
            name: "dense_N160_L40_r0.6",
            params: Params {
                n: 160,
                length: 40.0,
                restitution: 0.6,
                ..Params::default()
            },
            warmup_steps: 50_000,
            steps: 10_000,
        },
        Point {
            // Pure event-driven MD: no friction, no noise, rho sigma = 0.5.
            name: "elastic_md_N4096_no_bath",
            params: Params {
                n: 4096,
                length: 4096.0 * 0.2 / 0.5,
                restitution: 1.0,
                gamma: 0.0,
                bath_temperature: 0.0,
                ..Params::default()
            },
            warmup_steps: 20,
            steps: 20,
        },
        Point {
            name: "paper_N1e6_r0.6",
            params: Params {
                n: 1_000_000,
                length: 1e6,
                ..paper
            },
            warmup_steps: 200,
            steps: 20,
        },
    ]
}

fn bench_engine(c: &mut Criterion) {
    let mut group = c.benchmark_group("engine");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(4))
        .warm_up_time(Duration::from_secs(1));
    for pt in points() {
        let controls = Controls {
            warmup: 0.0,
            time: 1e9,
            seed: 1,
            ..Controls::default()
        };
        let mut engine = Engine::new(&pt.params, &controls).unwrap();
        for _ in 0..pt.warmup_steps {
            engine.step().unwrap();
        }
        let mut probe = engine.clone();
        let before = probe.counters().collisions;
        for _ in 0..pt.steps {
            probe.step().unwrap();
        }
        let collisions = probe.counters().collisions - before;
        eprintln!(
            "{}: dt = {:.3e}, {} steps, {} collisions per measured batch",
            pt.name,
            engine.dt(),
            pt.steps,
            collisions
        );
        let run = |e: Engine| {
            let mut e = e;
            for _ in 0..pt.steps {
                e.step().unwrap();
            }
            e
        };
        group.throughput(Throughput::Elements(pt.params.n as u64 * pt.steps));
        group.bench_function(format!("{}/rod_steps", pt.name), |b| {
            b.iter_batched(|| engine.clone(), run, BatchSize::LargeInput)
        });
        if collisions > 0 {
            group.throughput(Throughput::Elements(collisions));
            group.bench_function(format!("{}/collisions", pt.name), |b| {
                b.iter_batched(|| engine.clone(), run, BatchSize::LargeInput)
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench_engine);
criterion_main!(benches);
