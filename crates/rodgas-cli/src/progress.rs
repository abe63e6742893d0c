//! A progress bar on stderr with ETA, drawn only when stderr is a terminal
//! and only once the work has taken more than [`SHOW_AFTER`] (short runs stay
//! quiet). Shareable between threads.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// The bar appears after this much wall time.
pub const SHOW_AFTER: Duration = Duration::from_secs(2);

pub struct Bar {
    pb: ProgressBar,
    start: Instant,
    shown: AtomicBool,
    enabled: bool,
}

impl Bar {
    /// A bar over `total` units (bath steps). `enabled = false` never draws.
    pub fn new(total: u64, enabled: bool) -> Self {
        let pb = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::hidden());
        pb.set_style(
            ProgressStyle::with_template(
                "{elapsed_precise} [{wide_bar}] {percent:>3}%  ETA {eta_precise}  {msg}",
            )
            .expect("valid template")
            .progress_chars("=> "),
        );
        Self {
            pb,
            start: Instant::now(),
            shown: AtomicBool::new(false),
            enabled: enabled && std::io::stderr().is_terminal(),
        }
    }

    fn maybe_show(&self) {
        if self.enabled
            && !self.shown.load(Ordering::Relaxed)
            && self.start.elapsed() > SHOW_AFTER
            && !self.shown.swap(true, Ordering::Relaxed)
        {
            self.pb.set_draw_target(ProgressDrawTarget::stderr());
        }
    }

    pub fn set_position(&self, pos: u64) {
        self.pb.set_position(pos);
        self.maybe_show();
    }

    pub fn inc(&self, delta: u64) {
        self.pb.inc(delta);
        self.maybe_show();
    }

    pub fn set_message(&self, msg: impl Into<String>) {
        self.pb.set_message(msg.into());
    }

    /// A line on stderr that does not break the bar.
    pub fn println(&self, msg: &str) {
        if self.shown.load(Ordering::Relaxed) {
            self.pb.println(msg);
        } else {
            eprintln!("{msg}");
        }
    }

    pub fn finish(&self) {
        self.pb.finish_and_clear();
    }
}
