use rodgas::{
    observe::{Observer, Thermo},
    run, Controls, Params,
};
fn main() {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse().unwrap())
        .collect();
    let p = Params {
        n: args[0] as usize,
        length: args[1],
        restitution: args[2],
        ..Params::default()
    };
    let c = Controls {
        warmup: 100.0,
        time: args[3],
        dt: if args[4] > 0.0 { Some(args[4]) } else { None },
        seed: std::env::var("SEED")
            .map(|s| s.parse().unwrap())
            .unwrap_or(1),
        ..Controls::default()
    };
    let layout = run::layout(&p, &c).unwrap();
    let mut thermo = Thermo::new(&layout);
    let t0 = std::time::Instant::now();
    let out = run::run(&p, &c, &mut [&mut thermo as &mut dyn Observer], |_| true).unwrap();
    let el = t0.elapsed().as_secs_f64();
    for s in &out.reports[0].scalars {
        println!("{:24} {:.6} ± {:.6}", s.name, s.value.mean, s.value.stderr);
    }
    println!("{:?}\n{:?}", out.run, out.counters);
    let steps = out.counters.steps as f64;
    println!(
        "wall {el:.2}s  rod-steps/s {:.3e} coll/s {:.3e}",
        steps * p.n as f64 / el,
        out.counters.collisions as f64 / el
    );
    let pe = 1.0 * (1.0 / p.length + (p.n as f64 - 1.0) / (p.length - p.n as f64 * p.sigma));
    println!("elastic exact P = {pe:.6}");
}
