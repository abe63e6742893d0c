//! What a run costs, checked before it starts: the bath-step limit
//! (`--max-steps`), memory, the estimate printed for a long run, and the
//! warning for a bath step far above the mean collision time.

use assert_cmd::Command;
use serde_json::Value;
use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::Stdio;

fn rodgas() -> Command {
    Command::cargo_bin("rodgas").unwrap()
}

/// A tiny state point: N = 20, L = 20 (lambda = 0.8, automatic dt =
/// min(0.004 lambda, 0.002/gamma) = 0.0032), warm-up 25, production 50,
/// 8 blocks: round(25/0.0032) = 7813 warm-up steps and round(50/0.0032) =
/// 15625 production steps, whole blocks 8 x 1953 = 15624: 23437 in all.
const TINY: &[&str] = &[
    "--n", "20", "--length", "20", "--time", "50", "--warmup", "25", "--blocks", "8",
];
const TINY_STEPS: u64 = 23437;

/// stderr of a failed command: exactly one line, `error: ...`, exit 2.
fn one_line_error(out: &std::process::Output) -> String {
    assert_eq!(out.status.code(), Some(2), "{out:?}");
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 1, "one line: {err}");
    assert!(lines[0].starts_with("error: "), "{err}");
    lines[0].to_string()
}

fn read_json(p: &Path) -> Value {
    serde_json::from_slice(&std::fs::read(p).unwrap()).unwrap()
}

/// The example: at T_b = 1e14 the automatic dt shrinks with the
/// thermal speed (tau_c = 9.8 x 1e-7, dt = 0.004 tau_c = 3.92e-9), so the
/// default 500 + 5000 time units are 1.4e12 bath steps.
#[test]
fn absurd_step_count_is_refused_before_anything_is_written() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("run");
    let o = rodgas()
        .args([
            "run",
            "--n",
            "1",
            "--length",
            "10",
            "--bath-temperature",
            "1e14",
        ])
        .arg("--out")
        .arg(&out)
        .timeout(std::time::Duration::from_secs(30))
        .output()
        .unwrap();
    let e = one_line_error(&o);
    assert!(
        e.starts_with("error: max_steps is 1e10, but this run needs 1.4e12 bath steps (warm-up 1.28e11 + production 1.28e12"),
        "{e}"
    );
    assert!(e.contains("--max-steps"), "{e}");
    assert!(!out.exists(), "no output folder");
    assert!(o.stdout.is_empty());
}

/// The limit is the Layout's step count exactly: one below refuses, equal runs.
#[test]
fn max_steps_is_the_layouts_total() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("run");
    let below = (TINY_STEPS - 1).to_string();
    let o = rodgas()
        .arg("run")
        .args(TINY)
        .args(["--observers", "none", "--max-steps", &below, "--out"])
        .arg(&out)
        .output()
        .unwrap();
    let e = one_line_error(&o);
    assert!(
        e.starts_with(&format!(
            "error: max_steps is {below}, but this run needs {TINY_STEPS} bath steps (warm-up 7813 + production 15624"
        )),
        "{e}"
    );
    assert!(!out.exists());
    // the same from a config file
    let cfg = tmp.path().join("c.toml");
    std::fs::write(&cfg, format!("max_steps = {below}\n")).unwrap();
    let o = rodgas()
        .arg("run")
        .args(TINY)
        .args(["--observers", "none", "--config"])
        .arg(&cfg)
        .output()
        .unwrap();
    assert!(one_line_error(&o).contains("needs 23437 bath steps"));
    rodgas()
        .arg("run")
        .args(TINY)
        .args([
            "--observers",
            "none",
            "--max-steps",
            &TINY_STEPS.to_string(),
            "--out",
        ])
        .arg(&out)
        .assert()
        .success();
    let s = read_json(&out.join("summary.json"));
    let run = &s["run"];
    let total = run["warmup_steps"].as_u64().unwrap() + run["production_steps"].as_u64().unwrap();
    assert_eq!(total, TINY_STEPS);
    assert_eq!(s["controls"]["max_steps"], TINY_STEPS);
}

/// Step counts that overflow, NaN and infinite times: one-line errors.
#[test]
fn overflowing_times_are_one_line_errors() {
    let cases: &[(&[&str], &str)] = &[
        (
            &["--time", "1e308"],
            "error: time must be at most 1e15 bath steps, got time/dt = inf",
        ),
        (
            &["--warmup", "1e300"],
            "error: warmup must be at most 1e15 bath steps",
        ),
        (
            &["--time", "inf"],
            "error: time must be a finite number, got inf",
        ),
        (
            &["--warmup", "NaN"],
            "error: warmup must be a finite number, got NaN",
        ),
        (
            &["--dt", "1e-300"],
            "error: warmup must be at most 1e15 bath steps",
        ),
        (
            &["--gamma", "1e300"],
            "error: warmup must be at most 1e15 bath steps",
        ),
        (
            &["--gamma", "1e9"],
            "error: max_steps is 1e10, but this run needs",
        ),
        (
            &["--max-steps", "0"],
            "error: max_steps must be >= 1, got 0",
        ),
        (
            &["--max-steps", "1e30"],
            "error: max_steps must be a whole number >= 0, got 1e30",
        ),
        (
            &["--max-steps", "-1"],
            "error: max_steps must be a whole number >= 0, got -1",
        ),
        (
            &["--blocks", "1000000"],
            "error: blocks must be <= 100000, got 1000000",
        ),
        (
            &["--mass", "1e-300", "--bath-temperature", "1e300"],
            "error: dt (automatic) must be a finite number > 0, got 0",
        ),
    ];
    for (args, msg) in cases {
        let o = rodgas().arg("run").args(TINY).args(*args).output().unwrap();
        let e = one_line_error(&o);
        assert!(e.starts_with(msg), "{args:?}: {e}");
    }
}

/// A sweep checks every point before the first starts: the absurd last
/// point stops it before any folder is made.
#[test]
fn sweep_refuses_an_absurd_point_before_the_first_starts() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("sweep");
    let o = rodgas()
        .args([
            "sweep",
            "--n",
            "1",
            "--length",
            "10",
            "--bath-temperature",
            "1,1e14",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    let e = one_line_error(&o);
    assert!(
        e.starts_with("error: point 1_bath_temperature=100000000000000: max_steps is 1e10, but this run needs 1.4e12 bath steps"),
        "{e}"
    );
    assert!(!out.exists(), "no sweep folder");
}

/// More rods than memory: refused before allocating, naming --n.
#[test]
fn too_many_rods_for_memory_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("run");
    let t0 = std::time::Instant::now();
    let o = rodgas()
        .args(["run", "--n", "2000000000", "--length", "1e10", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    let e = one_line_error(&o);
    assert!(e.starts_with("error: n = 2000000000 needs about "), "{e}");
    assert!(
        e.contains("bytes per rod") && e.contains("lower --n"),
        "{e}"
    );
    assert!(!out.exists());
    // refused at once, not after allocating and touching 2e9 rods
    assert!(t0.elapsed().as_secs_f64() < 10.0);
}

/// Observer sizes a user sets, absurd: one-line errors naming the setting.
#[test]
fn absurd_observer_sizes_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let cases = [
        (
            "velocity_pdf_bins = 1000000000000000",
            "error: observers.velocity_pdf_bins needs about",
        ),
        (
            "structure_factor_modes = 1000000000000000",
            "error: observers.structure_factor_modes needs about",
        ),
        (
            "msd_base = 1000000000000",
            "error: observers.msd_base needs about",
        ),
        (
            "intermediate_scattering_modes = 100000000000",
            "error: observers.intermediate_scattering_modes needs about",
        ),
        ("velocity_pdf_bins = 1e300", "error: observers invalid type: floating point `1e+300`, expected usize for observers.velocity_pdf_bins"),
    ];
    for (line, msg) in cases {
        let cfg = tmp.path().join("c.toml");
        std::fs::write(&cfg, format!("[observers]\n{line}\n")).unwrap();
        let out = tmp.path().join("run");
        let o = rodgas()
            .arg("run")
            .args(TINY)
            .arg("--config")
            .arg(&cfg)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        let e = one_line_error(&o);
        assert!(e.starts_with(msg), "{line}: {e}");
        assert!(!out.exists());
    }
    // a trajectory of 1e6 frames of 1e5 rods: 1.6 TB
    let o = rodgas()
        .args([
            "run",
            "--n",
            "100000",
            "--length",
            "100000",
            "--trajectory",
            "1000000",
        ])
        .output()
        .unwrap();
    let e = one_line_error(&o);
    assert!(
        e.starts_with("error: observers.trajectory_frames needs about 1.6 TB"),
        "{e}"
    );
}

/// A long run prints its step count and estimated duration on stderr
/// before it starts: 1e5 time units at dt = 0.0032 are 31250000 steps, with
/// the warm-up's 156250, 3.14e7 in all, for 1000 rods.
#[test]
fn a_long_run_announces_its_steps_and_duration() {
    let bin = assert_cmd::cargo::cargo_bin("rodgas");
    let mut child = std::process::Command::new(bin)
        .args([
            "run",
            "--n",
            "1000",
            "--length",
            "1000",
            "--time",
            "1e5",
            "--observers",
            "none",
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = String::new();
    BufReader::new(child.stderr.take().unwrap())
        .read_line(&mut first)
        .unwrap();
    let _ = child.kill();
    let _ = child.wait();
    assert!(
        first.starts_with("3.14e7 bath steps x 1000 rods = 3.14e10 rod-steps + "),
        "{first}"
    );
    assert!(
        first.contains("collisions, about ") && first.contains("rough estimate"),
        "{first}"
    );
    // a short run prints nothing of the kind
    let o = rodgas()
        .arg("run")
        .args(TINY)
        .args(["--observers", "none"])
        .output()
        .unwrap();
    assert!(o.status.success());
    assert!(
        o.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
}

/// A bath step far above the mean collision time: a warning on stderr and
/// in summary.json; none at the automatic dt, none without a bath (event-
/// driven MD, where dt only schedules).
#[test]
fn dt_far_above_tau_c_is_warned_and_recorded() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("coarse");
    // N = L = 40: lambda = 0.8; tau_c = lambda sqrt(m/T_g) = 1.217 with
    // T_g = 0.432 of Eq. (Tg) at r = 0.6; dt = 2 is 1.64 tau_c.
    let o = rodgas()
        .args([
            "run",
            "--dt",
            "2",
            "--time",
            "100",
            "--warmup",
            "30",
            "--observers",
            "none",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{o:?}");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.starts_with(
            "warning: dt = 2 is 1.64 times the mean collision time tau_c = 1.22 (paper Eq. (tauc)"
        ),
        "{err}"
    );
    let s = read_json(&out.join("summary.json"));
    let w = s["run"]["warnings"].as_array().unwrap();
    // and the second: gamma dt = 0.4 is not small either
    assert_eq!(w.len(), 2, "{w:?}");
    assert!(w[0].as_str().unwrap().contains("changes the physics"));
    assert!(w[1]
        .as_str()
        .unwrap()
        .starts_with("gamma dt = 0.4 is not small"));
    // automatic dt, and a coarse dt without a bath: no warning
    for extra in [
        &[][..],
        &["--gamma", "0", "--restitution", "1", "--dt", "5"][..],
    ] {
        let out = tmp.path().join(format!("ok{}", extra.len()));
        let o = rodgas()
            .arg("run")
            .args(TINY)
            .args(extra)
            .args(["--observers", "none", "--out"])
            .arg(&out)
            .output()
            .unwrap();
        assert!(o.status.success(), "{o:?}");
        assert!(
            o.stderr.is_empty(),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
        assert!(read_json(&out.join("summary.json"))["run"]
            .get("warnings")
            .is_none());
    }
}
