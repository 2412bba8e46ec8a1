//! `plan`: the encroute command line.
//!
//! One module per subcommand (`info`, `features`, `grid`, `route`, `compare`, `batch`, `check`, `serve`,
//! `demo`; `plan` alone runs the demo), each with its clap `Args` and a `run(&Args, &Context)
//! -> Result<(), Failure>`; `main` only parses, runs and maps the error to one line on stderr
//! and an exit code. To add a subcommand: a module with its `Args` and `run`,
//! a variant in [`Command`], an arm in [`run`].
//!
//! Exit codes:
//!
//! | code | meaning |
//! |---|---|
//! | 0 | success |
//! | 1 | internal error, or anything not listed below |
//! | 2 | usage: unknown option, bad value (e.g. a negative draft, an unknown object class) |
//! | 3 | a chart could not be read: missing file, not S-57, malformed data |
//! | 4 | the grid could not be built: region outside the charts, too many cells for the memory limit, no coverage |
//! | 5 | no route: an endpoint is blocked or outside the grid, or the goal is unreachable |
//! | 6 | an output file could not be written (nothing is left half-written) |

use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod batch;
mod check;
mod common;
mod compare;
mod demo;
mod failure;
mod features;
mod grid;
mod info;
mod multi_route;
mod outputs;
mod portfolio_info;
mod ros2_args;
mod route;
mod rules;
mod search_args;
mod serve;
mod stdout;
mod voyage;
mod zone_args;

use common::Context;
use failure::Failure;

const EXIT_CODES: &str = "\
Exit codes:
  0  success
  1  internal error
  2  usage error (bad option or value)
  3  a chart could not be read (missing, not S-57, malformed)
  4  the grid could not be built (region outside the charts, too large, no coverage)
  5  no route (endpoint blocked or outside the grid, goal unreachable)
  6  an output file could not be written";

/// Safe route planning for unmanned surface vehicles on S-57 electronic navigational charts.
/// Not for navigation.
#[derive(Debug, Parser)]
#[command(name = "plan", version, after_help = EXIT_CODES)]
struct Cli {
    /// Print nothing on stderr but errors (no progress, no status lines).
    #[arg(short, long, global = true)]
    quiet: bool,
    /// Without a subcommand: the demo on the bundled chart (`plan demo`).
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Show what a chart holds: cells, edition and updates, scale, extent, features per class,
    /// and the problems met while decoding.
    Info(info::InfoArgs),
    /// Write the chart's features as GeoJSON, one Feature per S-57 feature.
    Features(features::FeaturesArgs),
    /// Build the navigability grid for a vessel; report it and optionally draw it (PNG) or
    /// export it (NumPy).
    Grid(grid::GridCmdArgs),
    /// Plan a route between two positions for a vessel (or from several starts to one goal);
    /// print it and write it as GeoJSON, GPX, RTZ, MCAP or PNG.
    Route(route::RouteArgs),
    /// The paper's Table 1: every algorithm, without and with smoothing, between two
    /// positions.
    Compare(compare::CompareArgs),
    /// Check a route from a file (GeoJSON, GPX, RTZ) against the charts' vector geometry,
    /// as an ECDIS does: dangers in each leg's corridor, the governing chart, coverage and
    /// the true clearance.
    Check(check::CheckArgs),
    /// Plan the routes of a table of pairs (CSV or JSON lines) over all cores, one grid per
    /// vessel: one JSON line per pair, in order, and each route's GeoJSON on request.
    Batch(batch::BatchArgs),
    /// Serve the charts in a web browser: plan by clicking start and goal, see the route
    /// and its report, download it in every format.
    Serve(serve::ServeArgs),
    /// The demo (what `plan` alone runs): the bundled Chesapeake Bay chart, Table 1 at 0.005°
    /// and 50 m cells, the route in every format in ./encroute-demo/.
    Demo(demo::DemoArgs),
}

/// Runs the subcommand; `Ok` with the exit code of a success (0, or
/// [`check::EXIT_NOT_CLEAN`] for a route check that found a danger).
fn run(cli: &Cli) -> Result<u8, Failure> {
    let ctx = Context::new(cli.quiet);
    if !matches!(cli.command, Some(Command::Serve(_))) {
        remove_temporaries_on_signals();
    }
    match &cli.command {
        None => demo::run(&demo::DemoArgs::defaults(), &ctx),
        Some(Command::Info(args)) => info::run(args, &ctx),
        Some(Command::Features(args)) => features::run(args, &ctx),
        Some(Command::Grid(args)) => grid::run(args, &ctx),
        Some(Command::Route(args)) => route::run(args, &ctx),
        Some(Command::Compare(args)) => compare::run(args, &ctx),
        Some(Command::Batch(args)) => batch::run(args, &ctx),
        Some(Command::Demo(args)) => demo::run(args, &ctx),
        Some(Command::Serve(args)) => serve::run(args, &ctx),
        Some(Command::Check(args)) => {
            let clean = check::run(args, &ctx)?;
            return Ok(if clean { 0 } else { check::EXIT_NOT_CLEAN });
        }
    }
    .map(|()| 0)
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    // A panic is a bug in encroute: the panic hook has printed it; exit with code 1, not 101.
    let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| run(&cli)))
        .unwrap_or_else(|_| {
            Err(Failure::new(
                failure::Exit::Internal,
                anyhow::anyhow!(
                    "internal error (a bug in encroute; please report it with the command line)"
                ),
            ))
        });
    match outcome {
        Ok(code) => ExitCode::from(code),
        // The reader of our stdout went away (`plan features … | head`): not an error.
        Err(f) if f.is_broken_pipe() => ExitCode::SUCCESS,
        Err(f) => {
            eprintln!("plan: error: {f}");
            ExitCode::from(f.exit as u8)
        }
    }
}

/// On SIGINT, SIGTERM or SIGHUP, removes the temporary files and directories of the outputs
/// being written ([`encroute::temporaries`]) and ends with exit code 130, as an interrupted
/// command does; without it an interrupted run left them beside its outputs (up to the size of
/// a whole chart's GeoJSON). `plan serve` ends on its own signals.
fn remove_temporaries_on_signals() {
    // Only fails when a handler is set already; then that one governs.
    let _ = ctrlc::set_handler(|| {
        encroute::temporaries::remove_all();
        std::process::exit(130);
    });
}

#[cfg(test)]
mod tests {
    use clap::CommandFactory;

    use super::*;

    #[test]
    fn the_command_line_is_consistent() {
        Cli::command().debug_assert();
    }

    #[test]
    fn every_subcommand_shows_an_example() {
        let mut cmd = Cli::command();
        for sub in cmd.get_subcommands_mut() {
            let help = sub.render_long_help().to_string();
            assert!(
                help.contains("Examples:\n  plan "),
                "{} has no example",
                sub.get_name()
            );
        }
    }
}
