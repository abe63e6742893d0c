//! Golden outputs: fixed-seed runs and the `quick` reproduce preset give the
//! same numbers, bit for bit, as the recorded files in `tests/golden/`.
//!
//! The files were written by the code before the architecture redesign
//! (`tests/golden/record.sh`); a refactor must keep them. The comparison is
//! a subset test, so outputs may gain keys, tables or checks (compatible
//! extensions), but every recorded value must come back identical: numbers
//! are compared as f64 bit patterns, strings and booleans exactly.
//!
//! To re-record after an intended change of behaviour (say, a new noise
//! generator), run `bash crates/rodgas-cli/tests/golden/record.sh` and say
//! why in the commit message.

use assert_cmd::Command;
use serde_json::Value;
use std::path::{Path, PathBuf};

/// The recorded cases: a name and the `rodgas run` arguments. Keep this list
/// in step with `record.sh`.
pub const RUNS: &[(&str, &str)] = &[
    // The paper's point, inelastic (event loop, every observer).
    (
        "paper_r06",
        "--n 1000 --length 1000 --restitution 0.6 --warmup 20 --time 60 --seed 7",
    ),
    // The paper's point, elastic, every observer (collisions recorded: event loop).
    (
        "paper_r1",
        "--n 1000 --length 1000 --restitution 1 --warmup 20 --time 60 --seed 8",
    ),
    // Elastic, scalars only: the ghost ordering.
    (
        "paper_r1_ghosts",
        "--n 1000 --length 1000 --restitution 1 --warmup 20 --time 200 --seed 9 --observers none",
    ),
    // Dense and inelastic: many collisions per step, the collapse guard.
    (
        "dense_r06",
        "--n 160 --length 40 --restitution 0.6 --warmup 10 --time 40 --seed 10",
    ),
    // Andersen bath.
    (
        "andersen",
        "--n 100 --length 100 --restitution 0.8 --bath andersen --andersen-rate 0.5 --warmup 20 --time 200 --seed 11",
    ),
    // White-noise kicks without friction.
    (
        "kicks",
        "--n 100 --length 100 --restitution 0.8 --bath kicks --warmup 20 --time 100 --seed 12",
    ),
    // Free rods.
    (
        "free",
        "--n 200 --length 200 --no-collisions --warmup 10 --time 200 --seed 13",
    ),
];

fn golden_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden")
}

fn read_json(p: &Path) -> Value {
    let bytes = std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    serde_json::from_slice(&bytes).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// Every value of `want` is in `got` at the same place; the first mismatch
/// is returned as a path and both values.
fn subset(want: &Value, got: &Value, path: &str) -> Result<(), String> {
    match (want, got) {
        (Value::Object(w), Value::Object(g)) => {
            for (k, wv) in w {
                let gv = g
                    .get(k)
                    .ok_or_else(|| format!("{path}.{k}: missing (recorded {wv})"))?;
                subset(wv, gv, &format!("{path}.{k}"))?;
            }
            Ok(())
        }
        (Value::Array(w), Value::Array(g)) => {
            if w.len() != g.len() {
                return Err(format!("{path}: {} items, recorded {}", g.len(), w.len()));
            }
            for (i, (wv, gv)) in w.iter().zip(g).enumerate() {
                subset(wv, gv, &format!("{path}[{i}]"))?;
            }
            Ok(())
        }
        (Value::Number(w), Value::Number(g)) => {
            let (a, b) = (w.as_f64().unwrap(), g.as_f64().unwrap());
            if a.to_bits() == b.to_bits() {
                Ok(())
            } else {
                Err(format!("{path}: {b:e}, recorded {a:e}"))
            }
        }
        _ if want == got => Ok(()),
        _ => Err(format!("{path}: {got}, recorded {want}")),
    }
}

fn rodgas() -> Command {
    Command::cargo_bin("rodgas").unwrap()
}

#[test]
fn fixed_seed_runs_match_the_recorded_outputs() {
    let tmp = tempfile::tempdir().unwrap();
    let mut failures = Vec::new();
    for (name, args) in RUNS {
        let out = tmp.path().join(name);
        let o = rodgas()
            .arg("run")
            .args(args.split_whitespace())
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let rec = golden_dir().join(name);
        if let Err(e) = subset(
            &read_json(&rec.join("summary.json")),
            &read_json(&out.join("summary.json")),
            "summary",
        ) {
            failures.push(format!("{name}: {e}"));
        }
        // Every recorded table comes back byte for byte.
        for entry in std::fs::read_dir(&rec).unwrap() {
            let p = entry.unwrap().path();
            if p.extension().is_some_and(|e| e == "csv") {
                let file = p.file_name().unwrap();
                let got = std::fs::read(out.join(file)).unwrap_or_default();
                if got != std::fs::read(&p).unwrap() {
                    failures.push(format!("{name}: {} differs", file.to_string_lossy()));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn quick_reproduce_checks_match_the_recorded_checks() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("rep");
    let o = rodgas()
        .args(["reproduce", "--preset", "quick", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let want = read_json(&golden_dir().join("quick_checks.json"));
    let got = read_json(&out.join("checks.json"));
    // Checks are matched by (figure, name), so new checks may be added and
    // the order may change; every recorded field must be identical.
    let key = |c: &Value| format!("{}/{}", c["figure"], c["name"]);
    let got: std::collections::BTreeMap<String, &Value> = got
        .as_array()
        .unwrap()
        .iter()
        .map(|c| (key(c), c))
        .collect();
    let mut failures = Vec::new();
    for w in want.as_array().unwrap() {
        match got.get(&key(w)) {
            None => failures.push(format!("{}: missing", key(w))),
            Some(g) => {
                // The note is prose; the numbers and the verdict are what must hold.
                let mut w = w.clone();
                w.as_object_mut().unwrap().remove("note");
                if let Err(e) = subset(&w, g, &key(&w)) {
                    failures.push(e);
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
