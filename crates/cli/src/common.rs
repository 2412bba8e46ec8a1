//! What several subcommands share: how charts are opened, the vessel and grid options, and
//! progress on stderr.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::{Duration, Instant};

use clap::Args;
use encroute::facade::DEFAULT_CELL_M;
use encroute::grid::{GridSpec, VesselProfile};
use encroute::inputs::Inputs;
use encroute::s57::{self, Chart, OpenOptions};
use indicatif::{ProgressBar, ProgressStyle};

use crate::failure::{Exit, Failure};
use crate::rules::RulesArgs;

/// Options every subcommand has.
#[derive(Debug, Clone, Copy)]
pub struct Context {
    /// `--quiet`: nothing on stderr but errors.
    pub quiet: bool,
    /// Progress spinners are drawn (stderr is a terminal and not quiet).
    pub progress: bool,
}

impl Context {
    /// The context for `--quiet` (progress only when stderr is a terminal).
    pub fn new(quiet: bool) -> Self {
        Self {
            quiet,
            progress: !quiet && std::io::stderr().is_terminal(),
        }
    }

    /// Prints a status line on stderr unless quiet.
    pub fn note(&self, message: impl std::fmt::Display) {
        if !self.quiet {
            eprintln!("{message}");
        }
    }

    /// A spinner with `message` on stderr while work runs, when progress is drawn. Call
    /// `finish` on the result to clear it.
    pub fn spinner(&self, message: impl Into<String>) -> Spinner {
        if !self.progress {
            return Spinner(None);
        }
        let bar = ProgressBar::new_spinner();
        if let Ok(style) = ProgressStyle::with_template("{spinner} {msg} ({elapsed})") {
            bar.set_style(style);
        }
        bar.set_message(message.into());
        bar.enable_steady_tick(Duration::from_millis(100));
        Spinner(Some(bar))
    }
}

/// A running spinner (or nothing when progress is off); cleared when dropped.
pub struct Spinner(Option<ProgressBar>);

impl Spinner {
    /// Shows `message` beside the spinner from now on.
    pub fn say(&self, message: impl Into<String>) {
        if let Some(bar) = &self.0 {
            bar.set_message(message.into());
        }
    }
}

impl Drop for Spinner {
    fn drop(&mut self) {
        if let Some(bar) = self.0.take() {
            bar.finish_and_clear();
        }
    }
}

/// The charts to read: base cells (`.000`, updates beside them are applied), directories of
/// cells or exchange sets (`CATALOG.031`).
#[derive(Debug, Clone, Args)]
pub struct ChartArgs {
    /// Charts: S-57 base cells (.000; their updates .001, .002, … beside them are applied),
    /// directories holding cells, or exchange-set catalogues (CATALOG.031).
    #[arg(value_name = "CHART", required = true)]
    pub charts: Vec<PathBuf>,
    /// Plan and check on charts even when an update beside a cell cannot be applied (a
    /// truncated or damaged file, a gap in the chain): a warning names each. Without it such
    /// a chart is refused, since a route on it would not be on the chart as issued.
    #[arg(long)]
    pub allow_stale_updates: bool,
}

/// A decoded chart and how long decoding took.
pub struct Opened {
    /// The chart (all cells of all paths given).
    pub chart: Chart,
    /// Wall time of decoding.
    pub elapsed: Duration,
}

impl ChartArgs {
    /// The files these charts are read from (cells with their updates, catalogues, the
    /// directories holding them), which no output of the command may replace.
    pub fn inputs(&self) -> Inputs {
        Inputs::of(&self.charts)
    }

    /// Opens every chart given, as one [`Chart`], with a spinner while decoding.
    ///
    /// # Errors
    /// A [`Exit::Chart`] failure naming the path that could not be read and why.
    pub fn open(&self, ctx: &Context) -> Result<Opened, Failure> {
        let what = match self.charts.as_slice() {
            [one] => one.display().to_string(),
            many => format!("{} charts", many.len()),
        };
        let _spinner = ctx.spinner(format!("decoding {what}"));
        let start = Instant::now();
        let in_force = encroute::portfolio::open_in_force(&self.charts, &OpenOptions::new())
            .map_err(chart_failure)?;
        for p in &in_force.left_out {
            ctx.note(format!("warning: {p}"));
        }
        let chart = in_force.chart;
        Ok(Opened {
            chart,
            elapsed: start.elapsed(),
        })
    }
}

impl ChartArgs {
    /// Refuses charts among whose `problems` an update could not be applied
    /// ([`s57::Problem::is_in_an_update`]), unless `--allow-stale-updates`: then each is a
    /// warning.
    ///
    /// # Errors
    /// A [`Exit::Chart`] failure naming the first such update, what went wrong, how many more
    /// there are, and the two ways on.
    pub fn refuse_stale<'a>(
        &self,
        problems: impl IntoIterator<Item = &'a s57::Problem>,
        ctx: &Context,
    ) -> Result<(), Failure> {
        let stale: Vec<&s57::Problem> = problems
            .into_iter()
            .filter(|p| p.is_in_an_update())
            .collect();
        let Some(first) = stale.first() else {
            return Ok(());
        };
        if self.allow_stale_updates {
            for p in &stale {
                ctx.note(format!(
                    "warning: {p}; planning on the cell without it (--allow-stale-updates)"
                ));
            }
            return Ok(());
        }
        let more = match stale.len() - 1 {
            0 => String::new(),
            n => format!(" ({n} more update problem(s) too)"),
        };
        Err(Failure::msg(
            Exit::Chart,
            format!(
                "{first}{more}; the chart would be used without it: restore the update files, or give --allow-stale-updates to use the chart as it is"
            ),
        ))
    }
}

/// What to tell the user when a chart cannot be read: the library's wording
/// ([`encroute::describe_chart_error`]), which the Python package raises too.
fn chart_failure(e: s57::Error) -> Failure {
    Failure::msg(Exit::Chart, encroute::describe_chart_error(&e))
}

/// A length in metres that is finite and not negative.
pub fn metres(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("\"{s}\" is not a number of metres"))?;
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(format!("{v} is not a length: give a number of metres ≥ 0"))
    }
}

/// A positive finite number (cell sizes).
pub fn positive(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("\"{s}\" is not a number"))?;
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(format!("{v} is not a cell size: give a number > 0"))
    }
}

/// The vessel: draft, clearances, air draft, turn radius.
#[derive(Debug, Clone, Args)]
pub struct VesselArgs {
    /// Vessel draft in metres.
    #[arg(long, value_name = "M", value_parser = metres)]
    pub draft: f64,
    /// Under-keel clearance in metres, added to the draft: water shallower than draft + UKC
    /// blocks.
    #[arg(long, value_name = "M", value_parser = metres, default_value_t = 0.0)]
    pub ukc: f64,
    /// Hazard clearance in metres: how far to keep from any danger.
    #[arg(long, value_name = "M", value_parser = metres, default_value_t = 0.0)]
    pub clearance: f64,
    /// Air draft in metres: bridges and overhead cables or pipes with less vertical
    /// clearance block. Without it, overhead obstructions are ignored.
    #[arg(long, value_name = "M", value_parser = metres)]
    pub air_draft: Option<f64>,
    /// Turn radius in metres: each waypoint of a smoothed route gets the wheel-over arc of this
    /// radius tangent to both its legs, kept in free water (waypoints are moved, merged or
    /// dropped for it, and an arc that cannot be fitted is made smaller and said so); `plan
    /// check` checks the arcs of a route file's waypoints that give no radius of their own.
    /// 0, the default: waypoints are corners.
    #[arg(long, value_name = "M", value_parser = metres, default_value_t = 0.0)]
    pub turn_radius: f64,
    /// The area policy, the zone-of-confidence margin and the comfort distance.
    #[command(flatten)]
    pub rules: RulesArgs,
}

impl VesselArgs {
    /// The vessel profile these options describe.
    pub fn profile(&self) -> VesselProfile {
        let v = VesselProfile::new(self.draft)
            .with_ukc(self.ukc)
            .with_clearance(self.clearance)
            .with_turn_radius(self.turn_radius);
        let v = match self.air_draft {
            Some(a) => v.with_air_draft(a),
            None => v,
        };
        self.rules.apply(v)
    }
}

/// The grid: cell size and region.
#[derive(Debug, Clone, Args)]
pub struct GridArgs {
    /// Cell size in metres (square cells in a local transverse Mercator projection); default
    /// 50, except that `plan route` without --cell, --cell-deg and --bbox follows the charts'
    /// own scales (harbour cells fine, overview cells coarse).
    #[arg(long, value_name = "METRES", value_parser = positive, conflicts_with = "cell_deg")]
    pub cell: Option<f64>,
    /// Cell size in degrees of latitude and longitude instead (the paper's mode), e.g. 0.005.
    #[arg(long, value_name = "DEGREES", value_parser = positive)]
    pub cell_deg: Option<f64>,
    /// Grid only this box, south,west,north,east in decimal degrees (default: the charts'
    /// coverage).
    #[arg(long, value_name = "S,W,N,E", value_parser = encroute::coords::parse_bbox,
          allow_hyphen_values = true)]
    pub bbox: Option<s57::BBox>,
}

impl GridArgs {
    /// The grid spec these options describe.
    pub fn spec(&self) -> GridSpec {
        let spec = match self.cell_deg {
            Some(d) => GridSpec::degrees(d),
            None => GridSpec::metres(self.cell.unwrap_or(DEFAULT_CELL_M)),
        };
        match self.bbox {
            Some(b) => spec.with_region(b),
            None => spec,
        }
    }
}

impl GridArgs {
    /// True when no cell size and no box were given: the route chooses its charts and its
    /// resolution from the portfolio.
    pub fn follows_charts(&self) -> bool {
        self.cell.is_none() && self.cell_deg.is_none() && self.bbox.is_none()
    }
}

/// Formats a duration in milliseconds with one decimal below 10 ms.
pub fn millis(d: Duration) -> String {
    let ms = d.as_secs_f64() * 1000.0;
    if ms < 10.0 {
        format!("{ms:.1} ms")
    } else {
        format!("{ms:.0} ms")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lengths_read_and_durations_print() {
        assert_eq!(metres("2.5"), Ok(2.5));
        assert!(metres("-1").is_err());
        assert!(metres("NaN").is_err());
        assert!(metres("x").is_err());
        assert!(positive("0").is_err());
        assert_eq!(millis(Duration::from_micros(2500)), "2.5 ms");
        assert_eq!(millis(Duration::from_millis(250)), "250 ms");
    }
}
