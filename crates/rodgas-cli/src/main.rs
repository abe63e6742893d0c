//! `rodgas`: see `rodgas --help`. Exit status 0 on success, 2 on any error
//! (one line `error: ...` on stderr), 130 when interrupted by Ctrl-C (the
//! finished work is written, marked `"complete": false`).

use clap::Parser;
use rodgas_cli::commands::{self, Cli, Command, Outcome, EXIT_ERROR, EXIT_INTERRUPTED};
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};

/// Set by the first Ctrl-C: runs stop at the next progress check and write
/// what they have. A second Ctrl-C exits at once.
static STOP: AtomicBool = AtomicBool::new(false);

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => e.exit(), // usage errors: exit 2; --help/--version: 0
    };
    let _ = ctrlc::set_handler(|| {
        if STOP.swap(true, Ordering::SeqCst) {
            std::process::exit(EXIT_INTERRUPTED as i32);
        }
        eprintln!("\ninterrupt: stopping and writing the results so far (Ctrl-C again to abort)");
    });
    let result = match &cli.command {
        Command::Run(a) => commands::run(a, &STOP),
        Command::Sweep(a) => commands::sweep(a, &STOP),
        Command::Theory(a) => commands::theory(a),
        Command::Reproduce(a) => rodgas_cli::reproduce::reproduce(a, &STOP),
    };
    match result {
        Ok(Outcome::Done) => ExitCode::SUCCESS,
        Ok(Outcome::Interrupted) => ExitCode::from(EXIT_INTERRUPTED),
        Err(e) => {
            eprintln!("error: {}", format!("{e:#}").replace('\n', " "));
            ExitCode::from(EXIT_ERROR)
        }
    }
}
