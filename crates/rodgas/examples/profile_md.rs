//! Profiling driver: `cargo run --release --example profile_md -- POINT STEPS`
//! with POINT one of md, paper, dense, big.
use rodgas::{Controls, Engine, Params};
fn main() {
    let a: Vec<String> = std::env::args().collect();
    let paper = Params {
        n: 1000,
        length: 1000.0,
        restitution: 0.6,
        ..Params::default()
    };
    let p = match a.get(1).map(|s| s.as_str()).unwrap_or("md") {
        "md" => Params {
            n: 4096,
            length: 4096.0 * 0.4,
            restitution: 1.0,
            gamma: 0.0,
            bath_temperature: 0.0,
            ..Params::default()
        },
        "dense" => Params {
            n: 160,
            length: 40.0,
            ..paper
        },
        "big" => Params {
            n: 1_000_000,
            length: 1e6,
            ..paper
        },
        _ => paper,
    };
    let steps: u64 = a.get(2).map(|s| s.parse().unwrap()).unwrap_or(1000);
    let dt = a.get(3).map(|s| s.parse().unwrap());
    let c = Controls {
        dt,
        warmup: 0.0,
        time: 1e9,
        ..Controls::default()
    };
    let (el, k, dt) = if std::env::var("QUEUE").as_deref() == Ok("heap") {
        time(
            Engine::with_queue(&p, &c, rodgas::queue::HeapQueue::default()).unwrap(),
            steps,
        )
    } else {
        time(Engine::new(&p, &c).unwrap(), steps)
    };
    println!(
        "dt {:.3e}: {:.3e} rod-steps/s, {:.3e} collisions/s, {k:?} elapsed {el:.3}",
        dt,
        (steps * p.n as u64) as f64 / el,
        k.collisions as f64 / el
    );
}

fn time<Q: rodgas::queue::EventQueue + Default + Send>(
    mut e: Engine<Q>,
    steps: u64,
) -> (f64, rodgas::Counters, f64) {
    let t0 = std::time::Instant::now();
    for _ in 0..steps {
        e.step().unwrap();
    }
    (t0.elapsed().as_secs_f64(), e.counters(), e.dt())
}
