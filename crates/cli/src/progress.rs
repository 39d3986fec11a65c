//! A progress bar on stderr for the backends' [`Progress`] reports, hidden when stderr is not a
//! terminal (tests, pipes, logs) or with `--quiet`. With `ILLUM_PROGRESS=lines` in the
//! environment, a hidden bar (not a quiet one) prints one line per stage instead, when the
//! stage starts (`illum: element rows: 0/12000`): for logs, and for tests that must act at a
//! given stage.

use std::io::IsTerminal;
use std::time::Duration;

use illum_scene::Progress;
use indicatif::{ProgressBar, ProgressStyle};

/// An indicatif bar behind the [`Progress`] trait (a newtype: both are foreign to this crate).
pub struct Bar {
    bar: ProgressBar,
    /// Print a line when a stage starts (`ILLUM_PROGRESS=lines`, stderr not a terminal).
    lines: bool,
}

impl Bar {
    /// A bar on stderr, or a hidden one when `quiet` or when stderr is not a terminal.
    #[must_use]
    pub fn new(quiet: bool) -> Bar {
        if quiet {
            return Bar { bar: ProgressBar::hidden(), lines: false };
        }
        if !std::io::stderr().is_terminal() {
            let lines = std::env::var_os("ILLUM_PROGRESS").is_some_and(|v| v == "lines");
            return Bar { bar: ProgressBar::hidden(), lines };
        }
        let bar = ProgressBar::new(0);
        let style = ProgressStyle::with_template("{prefix}{bar:40} {pos}/{len} {msg} ({elapsed}, ETA {eta})")
            .expect("the template is a constant that parses");
        bar.set_style(style);
        // Redraw on a timer (a thread, so only for a visible bar), so that a long stretch without
        // reports still shows time passing.
        bar.enable_steady_tick(Duration::from_millis(200));
        Bar { bar, lines: false }
    }

    /// Sets the text before the bar for the work that starts next (e.g. `"flat "`).
    pub fn set_prefix(&self, prefix: impl Into<String>) {
        self.bar.set_prefix(prefix.into());
    }

    /// Where the bar stands: position and length.
    #[cfg(test)]
    pub fn position_and_length(&self) -> (u64, Option<u64>) {
        (self.bar.position(), self.bar.length())
    }

    /// Removes the bar from the terminal.
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

impl Progress for Bar {
    fn start(&self, total: u64, unit: &str) {
        if self.lines {
            eprintln!("illum: {unit}: 0/{total}");
        }
        self.bar.reset();
        self.bar.set_length(total);
        self.bar.set_message(unit.to_owned());
    }

    fn advance(&self, n: u64) {
        self.bar.inc(n);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_quiet_bar_counts_but_draws_nothing() {
        let bar = Bar::new(true);
        assert!(bar.bar.is_hidden());
        bar.start(10, "rows");
        bar.advance(3);
        bar.advance(4);
        assert_eq!((bar.bar.position(), bar.bar.length()), (7, Some(10)));
        bar.start(5, "rows");
        assert_eq!(bar.bar.position(), 0);
        bar.finish();
    }
}
