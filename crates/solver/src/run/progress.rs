//! Progress of a run: an indicatif bar on a terminal, a plain line every few seconds
//! elsewhere, and a line in the run log every [`PROGRESS_EVERY`].

use super::ProgressMode;
use crate::console::RunLog;
use indicatif::{ProgressBar, ProgressStyle};
use std::time::{Duration, Instant};

pub(super) struct Progress<'a> {
    mode: ProgressMode,
    bar: Option<ProgressBar>,
    last: Instant,
    tmax: f64,
    /// Simulated time this run started from (0, or the checkpoint's).
    t_start: f64,
    tick: u32,
    log: &'a RunLog,
}

/// How often a progress line goes to the log (and to stderr without a terminal bar).
const PROGRESS_EVERY: Duration = Duration::from_secs(10);

impl<'a> Progress<'a> {
    pub(super) fn new(mode: ProgressMode, tmax: f64, t_start: f64, log: &'a RunLog) -> Self {
        let bar = (mode == ProgressMode::Bar).then(|| {
            let b = ProgressBar::new((tmax * 1000.0).ceil() as u64);
            b.set_style(
                ProgressStyle::with_template("{elapsed_precise} [{bar:30}] {msg} ETA {eta}")
                    .unwrap_or_else(|_| ProgressStyle::default_bar())
                    .progress_chars("=> "),
            );
            b
        });
        Self {
            mode,
            bar,
            last: Instant::now(),
            tmax,
            t_start,
            tick: 0,
            log,
        }
    }

    /// `wall` is this run's wall time so far.
    pub(super) fn update(
        &mut self,
        t: f64,
        steps: u64,
        dt: f64,
        particles: usize,
        removed: usize,
        wall: Duration,
    ) {
        if let (ProgressMode::Bar, Some(b)) = (self.mode, &self.bar) {
            self.tick += 1;
            if self.tick >= 20 {
                self.tick = 0;
                b.set_position((t * 1000.0) as u64);
                b.set_message(format!(
                    "t {t:.3}/{} s, step {steps}, {particles} particles, {removed} removed",
                    self.tmax
                ));
            }
        }
        let every = match self.mode {
            ProgressMode::Plain(every) => every,
            _ => PROGRESS_EVERY,
        };
        if self.last.elapsed() < every {
            return;
        }
        self.last = Instant::now();
        let w = wall.as_secs_f64();
        let done = t - self.t_start;
        let eta = if done > 0.0 {
            crate::console::human_duration(w / done * (self.tmax - t).max(0.0))
        } else {
            "unknown".into()
        };
        let line = format!(
            "t = {t:.4} / {} s ({:.0} %), step {steps}, dt {dt:.3e} s, {particles} particles, {removed} removed, wall {}, ETA {eta}",
            self.tmax,
            100.0 * t / self.tmax,
            crate::console::human_duration(w)
        );
        match self.mode {
            ProgressMode::Plain(_) => self.log.info(&line),
            _ => self.log.record(&line),
        }
    }

    pub(super) fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}
