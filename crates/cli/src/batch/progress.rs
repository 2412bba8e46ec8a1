//! What `plan batch` says on stderr while it runs: a progress bar over the rows (on a
//! terminal), status lines, and the tally at the end.

use std::collections::BTreeMap;
use std::time::{Duration, Instant};

use encroute::fault::Fault;
use indicatif::{ProgressBar, ProgressStyle};

use crate::common::Context;

/// The progress bar (or nothing when progress is off) and the tally of answers.
pub struct Progress {
    ctx: Context,
    bar: Option<ProgressBar>,
    started: Instant,
    routes: usize,
    failed: BTreeMap<&'static str, usize>,
}

impl Progress {
    /// Progress over `rows` rows.
    pub fn new(ctx: &Context, rows: usize) -> Self {
        let bar = ctx.progress.then(|| {
            let bar = ProgressBar::new(rows as u64);
            if let Ok(style) = ProgressStyle::with_template(
                "{bar:32} {pos}/{len} pairs ({per_sec}, {eta} left) {msg}",
            ) {
                bar.set_style(style);
            }
            bar.enable_steady_tick(Duration::from_millis(200));
            bar
        });
        Self {
            ctx: *ctx,
            bar,
            started: Instant::now(),
            routes: 0,
            failed: BTreeMap::new(),
        }
    }

    /// Prints a status line above the bar (nothing when quiet).
    pub fn note(&self, message: impl std::fmt::Display) {
        match &self.bar {
            Some(bar) => bar.println(message.to_string()),
            None => self.ctx.note(message),
        }
    }

    /// Shows what is being done beside the bar.
    pub fn doing(&self, message: impl Into<String>) {
        if let Some(bar) = &self.bar {
            bar.set_message(message.into());
        }
    }

    /// A function that moves the bar on by one row, for the planning threads.
    pub fn ticker(&self) -> impl Fn() + Sync + '_ {
        move || {
            if let Some(bar) = &self.bar {
                bar.inc(1);
            }
        }
    }

    /// Counts a row answered with a route.
    pub fn route(&mut self) {
        self.routes += 1;
    }

    /// Counts a row answered with an error of kind `fault`; `planned` is false for a row that
    /// never reached the planner (the bar has not counted it yet).
    pub fn failed(&mut self, fault: Fault, planned: bool) {
        *self.failed.entry(fault.name()).or_default() += 1;
        if let (false, Some(bar)) = (planned, &self.bar) {
            bar.inc(1);
        }
    }

    /// Clears the bar and prints the tally: `200 pairs in 12.3 s: 180 routes (14.6 per
    /// second on 2 threads), 20 without (15 endpoint, 5 option)`.
    pub fn finish(self, threads: usize) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
        let secs = self.started.elapsed().as_secs_f64();
        let failed: usize = self.failed.values().sum();
        let mut s = format!(
            "{} pairs in {secs:.1} s: {} routes ({:.1} per second on {threads} thread{})",
            self.routes + failed,
            self.routes,
            self.routes as f64 / secs.max(1e-9),
            if threads == 1 { "" } else { "s" }
        );
        if failed > 0 {
            let kinds: Vec<String> = self
                .failed
                .iter()
                .map(|(kind, n)| format!("{n} {kind}"))
                .collect();
            s.push_str(&format!(", {failed} without ({})", kinds.join(", ")));
        }
        self.ctx.note(s);
    }
}
