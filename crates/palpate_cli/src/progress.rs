//! Progress of a run on standard error, counted in strategy runs (one per
//! strategy and trial): a bar with the elapsed time and an ETA on a terminal, and a plain
//! line every [`PLAIN_INTERVAL`] otherwise (a CI log, a cluster job's
//! output file), so that a long study shows it is alive wherever it runs.

use std::io::IsTerminal;
use std::sync::Mutex;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressStyle};

/// How often a plain progress line is printed when standard error is not a
/// terminal.
pub const PLAIN_INTERVAL: Duration = Duration::from_secs(15);

/// A progress display for `total` strategy runs.
pub struct Progress {
    bar: Option<ProgressBar>,
    plain: Mutex<PlainState>,
    total: u64,
    label: String,
}

struct PlainState {
    done: u64,
    started: Instant,
    last_line: Instant,
}

fn clock(d: Duration) -> String {
    let s = d.as_secs();
    format!("{}:{:02}:{:02}", s / 3600, (s / 60) % 60, s % 60)
}

impl Progress {
    /// A bar on a terminal, plain lines elsewhere; `label` names the run.
    #[must_use]
    pub fn new(total: u64, label: &str) -> Self {
        let bar = std::io::stderr().is_terminal().then(|| {
            let bar = ProgressBar::new(total);
            bar.set_style(
                ProgressStyle::with_template(
                    "{msg} {pos}/{len} strategy runs [{bar:30}] {elapsed_precise} eta {eta_precise}",
                )
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> "),
            );
            bar.set_message(label.to_owned());
            // The elapsed time must advance while the first (long) runs go.
            bar.enable_steady_tick(Duration::from_secs(1));
            bar
        });
        let now = Instant::now();
        Self {
            bar,
            plain: Mutex::new(PlainState {
                done: 0,
                started: now,
                last_line: now,
            }),
            total,
            label: label.to_owned(),
        }
    }

    /// One strategy run finished.
    pub fn inc(&self) {
        if let Some(bar) = &self.bar {
            bar.inc(1);
            return;
        }
        let mut state = self
            .plain
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        state.done += 1;
        let now = Instant::now();
        if now.duration_since(state.last_line) >= PLAIN_INTERVAL || state.done == self.total {
            state.last_line = now;
            let elapsed = now.duration_since(state.started);
            let eta = if state.done > 0 {
                elapsed
                    .mul_f64((self.total - state.done.min(self.total)) as f64 / state.done as f64)
            } else {
                Duration::ZERO
            };
            eprintln!(
                "{}: {}/{} strategy runs, elapsed {}, eta {}",
                self.label,
                state.done,
                self.total,
                clock(elapsed),
                clock(eta)
            );
        }
    }

    /// Removes the bar.
    pub fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}
