//! One `rodgas run` checks its parameters once: the command resolves its
//! flags into a plan (`rodgas::Plan`, where every rule is checked) and
//! everything after it — the cost and warnings printed first, the engine,
//! the observers, the run folder — takes that plan without checking again.
//!
//! Counted with `rodgas::params::validation_count()`, which
//! `Params::validate` increments, around one in-process `rodgas run` (this
//! file holds one test, so nothing else runs in its process meanwhile).

use clap::Parser;
use rodgas_cli::commands::{self, Cli, Command};
use std::sync::atomic::AtomicBool;

#[test]
fn one_run_validates_its_parameters_once() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let cli = Cli::try_parse_from([
        "rodgas",
        "run",
        "--n",
        "20",
        "--length",
        "20",
        "--warmup",
        "1",
        "--time",
        "20",
        "--seed",
        "3",
        "--out",
        out.to_str().unwrap(),
    ])
    .unwrap();
    let Command::Run(args) = cli.command else {
        panic!("not a run")
    };
    let before = rodgas::params::validation_count();
    commands::run(&args, &AtomicBool::new(false)).unwrap();
    let calls = rodgas::params::validation_count() - before;
    assert_eq!(calls, 1, "Params::validate ran {calls} times for one run");
    assert!(out.join("summary.json").is_file());
}
