//! A progress bar for long sweeps (`indicatif`), drawn only on a terminal and only after 2 s.
use std::time::{Duration, Instant};

/// A progress bar on the terminal for work that runs longer than about two seconds: hidden at
/// first, drawn (to stderr) from the first update after 2 s, and never drawn when stderr is not
/// a terminal (indicatif's own test).
pub struct Progress {
    bar: indicatif::ProgressBar,
    start: Instant,
    shown: bool,
}

impl Progress {
    /// A bar over `len` steps labelled `label` (hidden until 2 s have passed).
    pub fn new(len: u64, label: &str) -> Self {
        let bar = indicatif::ProgressBar::hidden();
        bar.set_length(len);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{prefix} [{elapsed_precise}] {wide_bar} {pos}/{len} {msg}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        bar.set_prefix(label.to_string());
        Self {
            bar,
            start: Instant::now(),
            shown: false,
        }
    }

    fn reveal(&mut self) {
        if !self.shown && self.start.elapsed() > Duration::from_secs(2) {
            self.bar
                .set_draw_target(indicatif::ProgressDrawTarget::stderr());
            self.shown = true;
        }
    }

    /// Show `msg` beside the bar.
    pub fn message(&mut self, msg: String) {
        self.reveal();
        self.bar.set_message(msg);
    }

    /// One step done.
    pub fn step(&mut self) {
        self.reveal();
        self.bar.inc(1);
    }

    /// Run `f` with the bar cleared (to print lines under it).
    pub fn suspend<R>(&self, f: impl FnOnce() -> R) -> R {
        self.bar.suspend(f)
    }

    /// Remove the bar.
    pub fn finish(self) {
        self.bar.finish_and_clear();
    }
}
