//! The command line's progress display: an indicatif spinner on stderr, shown only when stderr
//! is a terminal, `--quiet` is not given, and the work has taken more than half a second.

use std::io::IsTerminal;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// Delay before anything is drawn: short jobs print nothing.
const DELAY: Duration = Duration::from_millis(500);

/// A progress display that may never appear.
pub struct Progress {
    bar: ProgressBar,
    started: Instant,
    enabled: bool,
    shown: bool,
    phase: String,
}

impl Progress {
    /// A display for one job; `quiet` or a non-terminal stderr keep it hidden.
    #[must_use]
    pub fn new(quiet: bool) -> Self {
        Self::with_terminal(quiet, std::io::stderr().is_terminal())
    }

    /// As [`Progress::new`], saying whether stderr is a terminal.
    #[must_use]
    pub fn with_terminal(quiet: bool, terminal: bool) -> Self {
        let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::hidden());
        bar.set_style(
            ProgressStyle::with_template("{spinner} {elapsed:>4} {msg}")
                .unwrap_or_else(|_| ProgressStyle::default_spinner()),
        );
        Self {
            bar,
            started: Instant::now(),
            enabled: !quiet && terminal,
            shown: false,
            phase: String::new(),
        }
    }

    /// Whether anything has been drawn.
    #[must_use]
    pub fn is_shown(&self) -> bool {
        self.shown
    }

    fn tick(&mut self, msg: String) {
        if self.enabled && !self.shown && self.started.elapsed() >= DELAY {
            self.bar.set_draw_target(ProgressDrawTarget::stderr());
            self.bar.enable_steady_tick(Duration::from_millis(120));
            self.shown = true;
        }
        self.bar.set_message(msg);
    }

    /// A new phase of the work starts.
    pub fn phase(&mut self, name: &str) {
        self.phase = name.to_string();
        self.tick(name.to_string());
    }

    /// Search progress.
    pub fn search(&mut self, expansions: usize, classes: usize) {
        let msg = format!(
            "{}: {expansions} expansions, {classes} classes found",
            self.phase
        );
        self.tick(msg);
    }

    /// Clears the display.
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

/// A progress bar counting items (benchmark problems), shown only on a terminal without
/// `--quiet`, after half a second.
pub struct Counter {
    bar: ProgressBar,
    started: Instant,
    enabled: bool,
    shown: std::cell::Cell<bool>,
}

impl Counter {
    /// A counter of `what`.
    #[must_use]
    pub fn new(quiet: bool, what: &str) -> Self {
        let bar = ProgressBar::with_draw_target(Some(0), ProgressDrawTarget::hidden());
        bar.set_style(
            ProgressStyle::with_template(&format!("{{bar:40}} {{pos}}/{{len}} {what} {{elapsed}}"))
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        Self {
            bar,
            started: Instant::now(),
            enabled: !quiet && std::io::stderr().is_terminal(),
            shown: std::cell::Cell::new(false),
        }
    }

    /// `done` of `total` items are done.
    pub fn set(&self, done: usize, total: usize) {
        if self.enabled && !self.shown.get() && self.started.elapsed() >= DELAY {
            self.bar.set_draw_target(ProgressDrawTarget::stderr());
            self.shown.set(true);
        }
        self.bar.set_length(total as u64);
        self.bar.set_position(done as u64);
    }

    /// Clears the bar.
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}
