//! The checked error bars at the CLI (rodgas::stats::blocking): a short
//! single-rod run flags its T_g (summary.json `reliable`, `error_blocks`,
//! `correlation_time`, `error_dof`) and prints one warning line naming the
//! flagged observables; a long one flags nothing and prints no warning.

use assert_cmd::Command;
use serde_json::Value;

fn run(args: &str, dir: &std::path::Path) -> (String, Value) {
    let out = Command::cargo_bin("rodgas")
        .unwrap()
        .args(args.split_whitespace())
        .arg("--out")
        .arg(dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let summary =
        serde_json::from_slice(&std::fs::read(dir.join("summary.json")).unwrap()).unwrap();
    (String::from_utf8(out.stdout).unwrap(), summary)
}

/// T_g of `run --n 1 --length 10 --time 50 --seed 2` from an engine
/// stepped through the same run (the library's defaults are the CLI's):
/// the mean, and the plain standard error of its 32 block means.
fn plain_block_temperature() -> rodgas::Estimate {
    let p = rodgas::Params {
        n: 1,
        length: 10.0,
        ..rodgas::Params::default()
    };
    let c = rodgas::Controls {
        time: 50.0,
        seed: 2,
        ..rodgas::Controls::default()
    };
    let layout = rodgas::run::layout(&p, &c).unwrap();
    let mut e = rodgas::Engine::new(&p, &c).unwrap();
    for _ in 0..layout.warmup_steps {
        e.step().unwrap();
    }
    let means: Vec<f64> = (0..layout.blocks)
        .map(|_| {
            let mut sum = 0.0;
            for _ in 0..layout.steps_per_block {
                e.step().unwrap();
                sum += p.mass * e.state().v[0].powi(2);
            }
            sum / layout.steps_per_block as f64
        })
        .collect();
    rodgas::Estimate::of_samples(&means)
}

#[test]
fn a_short_single_rod_run_flags_its_temperature_and_warns_once() {
    let tmp = tempfile::tempdir().unwrap();
    let (stdout, s) = run("run --n 1 --length 10 --time 50 --seed 2", tmp.path());
    let t = &s["observables"]["temperature"];
    assert_eq!(t["reliable"], Value::Bool(false), "{t}");
    // 50 time units: not even the 16-block level is 20 correlation times
    // long, so the error comes from the fit (no error_blocks).
    assert!(t.get("error_blocks").is_none(), "{t}");
    let tau = t["correlation_time"].as_f64().unwrap();
    assert!(tau > 50.0 / 32.0 / 20.0 && tau <= 50.0, "{t}");
    // The fit's degrees of freedom: T/(2 tau) - 1 effective samples less one.
    let dof = t["error_dof"].as_f64().unwrap();
    let t_obs = s["run"]["production_time"].as_f64().unwrap();
    assert!(
        (dof - (t_obs / (2.0 * tau) - 1.0).max(1.0)).abs() < 1e-9,
        "{t}"
    );
    // Its error is larger than the plain 32-block one, computed here from
    // the same run stepped by the library (the same mean to rounding).
    let plain = plain_block_temperature();
    let (mean, checked) = (t["mean"].as_f64().unwrap(), t["stderr"].as_f64().unwrap());
    assert!((mean - plain.mean).abs() < 1e-12 * mean, "{t} vs {plain:?}");
    assert!(
        checked > plain.stderr,
        "checked {checked} vs 32 blocks {plain:?}"
    );
    let warnings: Vec<&str> = stdout
        .lines()
        .filter(|l| l.starts_with("warning:"))
        .collect();
    assert_eq!(warnings.len(), 1, "{stdout}");
    let w = warnings[0];
    assert!(
        w.contains("temperature,") && w.contains("run longer (--time"),
        "{w}"
    );
    // Every observable it names is flagged in summary.json, and every
    // flagged one is named; their table rows carry the mark.
    let obs = s["observables"].as_object().unwrap();
    for (name, o) in obs {
        let flagged = o.get("reliable") == Some(&Value::Bool(false));
        let named = w
            .split("marked *: ")
            .nth(1)
            .unwrap()
            .split("; ")
            .next()
            .unwrap()
            .split(", ")
            .any(|n| n == name);
        assert_eq!(flagged, named, "{name}: {o} / {w}");
        let row = stdout
            .lines()
            .find(|l| l.split_whitespace().next() == Some(name))
            .unwrap();
        assert_eq!(row.ends_with(" *"), flagged, "{row}");
    }
}

#[test]
fn a_long_single_rod_run_is_reliable_and_does_not_warn() {
    let tmp = tempfile::tempdir().unwrap();
    // Blocks of 250 time units = 100 correlation times.
    let (stdout, s) = run(
        "run --n 1 --length 10 --time 8000 --seed 3 --observers none",
        tmp.path(),
    );
    let t = &s["observables"]["temperature"];
    assert_eq!(t["reliable"], Value::Bool(true), "{t}");
    assert_eq!(t["error_blocks"].as_u64(), Some(32), "{t}");
    assert_eq!(t["error_dof"].as_f64(), Some(31.0), "{t}");
    // tau = 1/(2 gamma) = 2.5; the finest sub-blocks are 7.8 = 3 tau long,
    // so the fit pins tau only to within a factor of about 2 here.
    let tau = t["correlation_time"].as_f64().unwrap();
    assert!((1.25..5.0).contains(&tau), "{t}");
    assert!(!stdout.contains("warning:"), "{stdout}");
}
