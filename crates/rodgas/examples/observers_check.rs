//! Observers at the paper's state point (N = 1000, L = 1000, sigma = 0.2,
//! gamma = 0.2, T_b = 1): every observer's headline numbers against the
//! closed forms, and the cost of the observers against the bare engine.
//!
//! cargo run --release -p rodgas --example observers_check -- [r] [time] [warmup] [bare|all|both] [csv-dir]
//!
//! Defaults: r = 0.6, time = 5000, warmup = 500, both. The run starts from
//! the engine's lattice, where S(k) = 0 at small k: at N = L = 1000 the
//! slowest density modes need a warm-up of several 1/(D k_1^2) ~ 3200
//! (D = D0/S(0)) before S(k) at the smallest k and R(t) at long lags are
//! stationary; use warmup = 10000 for those numbers. "both" runs the same state point
//! and seed twice, with Thermo only and with every observer at its defaults,
//! and prints the CPU-time ratio (Linux: this thread's CPU time from
//! /proc/thread-self/schedstat, so other jobs on the machine matter less).

use rodgas::observe::{Observer, ObserverConfig, Thermo};
use rodgas::results::{table_csv, Observable, TableKind};
use rodgas::theory::percus_structure_factor;
use rodgas::{run, Controls, Params};
use std::f64::consts::PI;

fn cpu_seconds() -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse::<f64>().ok())
        .map(|ns| ns * 1e-9)
        .unwrap_or_else(|| {
            std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .unwrap()
                .as_secs_f64()
        })
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let r: f64 = args.first().map_or(0.6, |a| a.parse().unwrap());
    let time: f64 = args.get(1).map_or(5000.0, |a| a.parse().unwrap());
    let warmup: f64 = args.get(2).map_or(500.0, |a| a.parse().unwrap());
    let mode = args.get(3).map_or("both", |s| s.as_str());
    let csv = args.get(4);
    let p = Params {
        n: 1000,
        length: 1000.0,
        restitution: r,
        ..Params::default()
    };
    let c = Controls {
        time,
        warmup,
        seed: 7,
        ..Controls::default()
    };
    let layout = run::layout(&p, &c).unwrap();
    println!(
        "N = {}, L = {}, r = {r}, dt = {}, t_obs = {}",
        p.n,
        p.length,
        layout.dt,
        layout.production_time()
    );
    let mut bare_cpu = f64::NAN;
    if mode == "bare" || mode == "both" {
        let mut thermo = Thermo::new(&layout);
        let t0 = cpu_seconds();
        run::run(&p, &c, &mut [&mut thermo as &mut dyn Observer], |_| true).unwrap();
        bare_cpu = cpu_seconds() - t0;
        println!("bare engine (Thermo only): {bare_cpu:.2} s CPU");
    }
    if mode == "bare" {
        return;
    }
    let t0 = cpu_seconds();
    let out = run::run_configured(&p, &c, &ObserverConfig::all(), |_| true).unwrap();
    let all_cpu = cpu_seconds() - t0;
    println!(
        "all observers: {all_cpu:.2} s CPU; ratio {:.3}",
        all_cpu / bare_cpu
    );
    if let Some(dir) = csv {
        std::fs::create_dir_all(dir).unwrap();
        for t in out.reports.iter().flat_map(|r| &r.tables) {
            std::fs::write(format!("{dir}/{}", t.kind.csv_file()), table_csv(t)).unwrap();
        }
    }
    let table = |kind: TableKind| out.table(kind).unwrap();
    let pe = |o: Observable| {
        let e = out.get(o).unwrap();
        println!("{:36} {:.5} ± {:.5}", o.name(), e.mean, e.stderr);
        e
    };
    let tg = pe(Observable::Temperature);
    let m2 = pe(Observable::VelocityMoment2);
    pe(Observable::VelocityMoment4);
    pe(Observable::Kurtosis);
    pe(Observable::VelocityPdfOutsideFraction);
    pe(Observable::SpacingPdfOutsideFraction);
    pe(Observable::MeanCollisionInterval);
    pe(Observable::CollisionTimePdfOutsideFraction);
    pe(Observable::CollisionRate);
    let _ = m2;
    let rho = p.density();
    let lambda = p.mean_free_path();
    let sk = table(TableKind::StructureFactor);
    println!("S(k), smallest k (elastic Percus value alongside):");
    for i in 0..5 {
        let k = sk.column("k").unwrap()[i];
        println!(
            "  k = {k:.5}: S = {:.4} ± {:.4}   Percus {:.4}",
            sk.column("s").unwrap()[i],
            sk.column("stderr").unwrap()[i],
            percus_structure_factor(k, rho, p.sigma)
        );
    }
    let sv = table(TableKind::VelocityStructure);
    println!(
        "S_v(k), smallest k (elastic: T_b/m = {}; measured <v^2> = {:.4}):",
        p.bath_temperature, tg.mean
    );
    for i in [0, 1, 2, 4, 9, 49, 99, 499] {
        println!(
            "  k = {:.5}: S_v = {:.4} ± {:.4}",
            sv.column("k").unwrap()[i],
            sv.column("s_v").unwrap()[i],
            sv.column("stderr").unwrap()[i]
        );
    }
    let sp = table(TableKind::SpacingPdf);
    println!("spacing pdf vs exponential exp(-(dx - sigma)/lambda)/lambda (bin averages), lambda = {lambda}:");
    let (dx, pdf, err) = (
        sp.column("dx").unwrap(),
        sp.column("pdf").unwrap(),
        sp.column("stderr").unwrap(),
    );
    let w = dx[1] - dx[0];
    for i in [0usize, 1, 2, 5, 12, 25, 50, 75, 100, 125, 149] {
        let (a, b) = (dx[i] - 0.5 * w - p.sigma, dx[i] + 0.5 * w - p.sigma);
        let expo = ((-a / lambda).exp() - (-b / lambda).exp()) / w;
        println!(
            "  (dx - sigma)/lambda = {:.2}: P = {:.5e} ± {:.1e}   exp {:.5e}   ratio {:.3}",
            (dx[i] - p.sigma) / lambda,
            pdf[i],
            err[i],
            expo,
            pdf[i] / expo
        );
    }
    let ct = table(TableKind::CollisionTimePdf);
    println!("collision-time pdf (first bins, and at t = 5, 10 tau_c):");
    for i in [0usize, 1, 2, 50, 100] {
        println!(
            "  t = {:.3}: P = {:.4e} ± {:.1e}",
            ct.column("t").unwrap()[i],
            ct.column("pdf").unwrap()[i],
            ct.column("stderr").unwrap()[i]
        );
    }
    let msd = table(TableKind::Msd);
    let d0 = p.bath_temperature / (p.mass * p.gamma);
    // Elastic single file with the free OU ghost MSD W(t) (see
    // tests/observers_physics.rs): 2 lambda sqrt(W/(2 pi)) -> Harris.
    let ghost = |t: f64| {
        let w = 2.0 * d0 * (t + (-p.gamma * t).exp_m1() / p.gamma);
        2.0 * lambda * (w / (2.0 * PI)).sqrt()
    };
    println!("R(t) vs elastic single file 2 lambda sqrt(W(t)/(2 pi)), W = free OU MSD:");
    let (t, m, e, g) = (
        msd.column("t").unwrap(),
        msd.column("msd").unwrap(),
        msd.column("stderr").unwrap(),
        msd.column("error_groups").unwrap(),
    );
    for i in 0..t.len() {
        if t[i] >= 1.0 && (i % 3 == 0 || i + 1 == t.len()) {
            println!(
                "  t = {:10.3}: R = {:.5e} ± {:.1e} ({} groups)   elastic {:.5e}   ratio {:.3}",
                t[i],
                m[i],
                e[i],
                g[i],
                ghost(t[i]),
                m[i] / ghost(t[i])
            );
        }
    }
    println!("counters: {:?}", out.counters);
}
