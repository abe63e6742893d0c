//! Engine throughput (issues 2 and 5). Run: `cargo bench -p rodgas --bench engine`.
//!
//! Criterion groups report rod-steps per second and collisions per second
//! (each measurement clones a warmed-up engine and advances it a fixed
//! number of bath steps; the trajectory is deterministic, so the number of
//! collisions in those steps is known in advance). A final table compares
//! variants measured in the same run: the engine against the heap-per-step
//! baseline, N = 10^6 against N = 10^3, 2 threads against 1, replicas in
//! parallel against replicas in sequence.

#[path = "baseline.rs"]
mod baseline;

use criterion::{BatchSize, Criterion, Throughput};
use rodgas::observe::{Layout, Observer, StepInfo, Thermo};
use rodgas::{Controls, Engine, Params};
use std::time::{Duration, Instant};

fn paper(n: usize) -> Params {
    Params {
        n,
        length: n as f64,
        restitution: 0.6,
        ..Params::default()
    }
}
fn dense() -> Params {
    Params {
        n: 160,
        length: 40.0,
        restitution: 0.6,
        ..Params::default()
    }
}
/// Pure event-driven MD: no friction, no noise, rho sigma = 0.5.
fn elastic_md() -> Params {
    Params {
        n: 4096,
        length: 4096.0 * 0.2 / 0.5,
        restitution: 1.0,
        gamma: 0.0,
        bath_temperature: 0.0,
        ..Params::default()
    }
}

fn warmed(p: &Params, warmup_time: f64) -> Engine {
    let c = Controls {
        warmup: 0.0,
        time: 1e9,
        seed: 1,
        ..Controls::default()
    };
    let mut e = Engine::new(p, &c).unwrap();
    let steps = (warmup_time / e.dt()).ceil() as u64;
    for _ in 0..steps {
        e.step().unwrap();
    }
    e
}

/// Advance `steps` bath steps, with the scalar observer on if `thermo`.
fn advance(mut e: Engine, steps: u64, thermo: bool) -> Engine {
    let mut obs = thermo.then(|| {
        Thermo::new(&Layout {
            dt: e.dt(),
            warmup_steps: 0,
            blocks: 4,
            steps_per_block: steps / 4 + 1,
        })
    });
    for k in 0..steps {
        let t = e.step().unwrap();
        if let Some(o) = obs.as_mut() {
            let info = StepInfo {
                step: k,
                block: 0,
                dt: e.dt(),
                collisions: &[],
                n_collisions: t.collisions,
                n_fast_collisions: t.fast_collisions,
                impulse_sum: t.impulse_sum,
                kinetic_integral: t.kinetic_integral,
            };
            o.observe(e.state(), &info);
        }
    }
    e
}

fn collisions_in(e: &Engine, steps: u64) -> u64 {
    let before = e.counters().collisions;
    advance(e.clone(), steps, false).counters().collisions - before
}

fn bench_points(c: &mut Criterion) {
    let mut g = c.benchmark_group("engine");
    g.sample_size(10)
        .measurement_time(Duration::from_secs(3))
        .warm_up_time(Duration::from_secs(1));
    let points: Vec<(&str, Params, f64, u64, bool)> = vec![
        (
            "paper_dilute_N1000_r0.6_thermo",
            paper(1000),
            50.0,
            2000,
            true,
        ),
        (
            "paper_dilute_N1000_r0.6_bare",
            paper(1000),
            50.0,
            2000,
            false,
        ),
        ("dense_N160_L40_r0.6", dense(), 20.0, 10_000, false),
        ("elastic_md_N4096_no_bath", elastic_md(), 20.0, 20, false),
        ("paper_N1e6_r0.6", paper(1_000_000), 2.0, 10, false),
    ];
    for (name, p, warm, steps, thermo) in points {
        let e = warmed(&p, warm);
        let coll = collisions_in(&e, steps);
        eprintln!(
            "{name}: dt = {:.3e}, {steps} steps and {coll} collisions per measured batch",
            e.dt()
        );
        g.throughput(Throughput::Elements(p.n as u64 * steps));
        g.bench_function(format!("{name}/rod_steps"), |b| {
            b.iter_batched(
                || e.clone(),
                |e| advance(e, steps, thermo),
                BatchSize::LargeInput,
            )
        });
        if coll > 0 {
            g.throughput(Throughput::Elements(coll));
            g.bench_function(format!("{name}/collisions"), |b| {
                b.iter_batched(
                    || e.clone(),
                    |e| advance(e, steps, thermo),
                    BatchSize::LargeInput,
                )
            });
        }
    }
    // The heap-per-step baseline at the dense point, from the same state.
    let e = warmed(&dense(), 20.0);
    let steps = 10_000;
    let base = baseline::Baseline::new(e.state().x.clone(), e.state().v.clone(), &dense(), e.dt());
    let mut probe = base.clone();
    for _ in 0..steps {
        probe.step();
    }
    g.throughput(Throughput::Elements(160 * steps));
    g.bench_function("dense_N160_L40_r0.6_baseline/rod_steps", |b| {
        b.iter_batched(
            || base.clone(),
            |mut s| {
                for _ in 0..steps {
                    s.step();
                }
                s
            },
            BatchSize::LargeInput,
        )
    });
    g.throughput(Throughput::Elements(probe.collisions));
    g.bench_function("dense_N160_L40_r0.6_baseline/collisions", |b| {
        b.iter_batched(
            || base.clone(),
            |mut s| {
                for _ in 0..steps {
                    s.step();
                }
                s
            },
            BatchSize::LargeInput,
        )
    });
    g.finish();
}

/// Best-of-3 seconds of `f`.
fn best<T>(mut f: impl FnMut() -> T) -> f64 {
    (0..3)
        .map(|_| {
            let t = Instant::now();
            std::hint::black_box(f());
            t.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
}

fn comparisons() {
    println!("\n== comparisons measured in this run (best of 3) ==");
    // Engine vs heap-per-step baseline, dense point.
    let e = warmed(&dense(), 20.0);
    let steps = 20_000;
    let base = baseline::Baseline::new(e.state().x.clone(), e.state().v.clone(), &dense(), e.dt());
    let t_engine = best(|| advance(e.clone(), steps, false));
    let t_base = best(|| {
        let mut s = base.clone();
        for _ in 0..steps {
            s.step();
        }
        s
    });
    let coll = collisions_in(&e, steps) as f64;
    println!(
        "dense N=160 L=40 r=0.6: engine {:.2e} collisions/s, {:.2e} rod-steps/s; baseline {:.2e} rod-steps/s; speedup {:.2}x",
        coll / t_engine,
        160.0 * steps as f64 / t_engine,
        160.0 * steps as f64 / t_base,
        t_base / t_engine
    );
    // Cost per rod-step: N = 10^6 vs N = 10^3 (one thread).
    let one = pool(1);
    let small = warmed(&paper(1000), 50.0);
    let big = one.install(|| warmed(&paper(1_000_000), 2.0));
    let t_small = one.install(|| best(|| advance(small.clone(), 4000, true))) / (4000.0 * 1000.0);
    let t_big = one.install(|| best(|| advance(big.clone(), 8, true))) / (8.0 * 1e6);
    println!(
        "paper point, 1 thread, thermo on: N=1e3 {:.2e} rod-steps/s, N=1e6 {:.2e} rod-steps/s, cost ratio {:.2}",
        1.0 / t_small,
        1.0 / t_big,
        t_big / t_small
    );
    // One large system on 2 threads vs 1.
    let two = pool(2);
    let t1 = one.install(|| best(|| advance(big.clone(), 8, false)));
    let t2 = two.install(|| best(|| advance(big.clone(), 8, false)));
    let same = one.install(|| advance(big.clone(), 8, false)).state()
        == two.install(|| advance(big.clone(), 8, false)).state();
    println!("N=1e6 one system: 1 thread {:.2e} rod-steps/s, 2 threads {:.2e} rod-steps/s, speedup {:.2}x, identical states: {same}", 8e6 / t1, 8e6 / t2, t1 / t2);
    // Replicas (independent runs, as in a sweep) on 2 threads vs 1.
    let replicas: Vec<Engine> = (0..4).map(|_| small.clone()).collect();
    let run_all = |par: bool| {
        use rayon::prelude::*;
        if par {
            replicas
                .par_iter()
                .map(|e| advance(e.clone(), 4000, true).counters())
                .collect::<Vec<_>>()
        } else {
            replicas
                .iter()
                .map(|e| advance(e.clone(), 4000, true).counters())
                .collect::<Vec<_>>()
        }
    };
    let r1 = one.install(|| best(|| run_all(false)));
    let r2 = two.install(|| best(|| run_all(true)));
    println!(
        "4 replicas N=1e3: sequential {r1:.3} s, 2 threads {r2:.3} s, speedup {:.2}x",
        r1 / r2
    );
}

fn main() {
    let mut c = Criterion::default().configure_from_args();
    bench_points(&mut c);
    c.final_summary();
    comparisons();
}
