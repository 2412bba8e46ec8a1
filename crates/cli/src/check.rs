//! `plan check`: a route from a file (GeoJSON, GPX, RTZ) against the charts' vector geometry,
//! as an ECDIS checks it: dangers in each leg's corridor, the governing chart of each part,
//! parts outside coverage, and the true clearance.

use std::io::Write;
use std::path::PathBuf;

use clap::{Args, ValueEnum};
use encroute::check::{check, CheckOptions, Overlap, Severity, DEFAULT_RECONCILE_M};
use encroute::check_report::{check_json, check_text};
use encroute::fault::Classify;
use encroute::import::{read_route_with, ImportOptions};

use crate::common::{metres, ChartArgs, Context, VesselArgs};
use crate::failure::{Exit, Failure, OrExit};
use crate::zone_args::ZoneArgs;

/// Options of `plan check`.
#[derive(Debug, Args)]
#[command(after_help = "\
The corridor of a leg is its own cross-track distances where the route file gives them (RTZ
portsideXTD/starboardXTD), else --corridor, else the hazard clearance. Exit code 0 when no
danger lies in any leg's corridor and every leg is on the charts, 7 when the check found a
danger, a leg outside coverage, a keep-out zone entered (--avoid-area) or the keep-in zones
left (--within), each within the zone's clearance. Warnings (areas with special conditions,
a leg against a traffic lane, overhead structures with no --air-draft to compare, dangers of
smaller-scale charts to review) are printed and do not change the exit code, unless --strict
(every warning) or --rules (a leg against a traffic lane: what the planner never does).

Where charts overlap, the larger-scale cell governs (--overlap best-scale); a danger of a
smaller-scale cell under it, within a leg's corridor, with no danger of its class in the
larger-scale cell within --reconcile-distance, is listed for review.

--json prints one object: clean, severity, overlap, clearance (the nearest danger to the
route), legs ([{leg, from, to, length_m, port_m, starboard_m, dangers, coverage, areas,
overhead, review}]) and findings (one flat record per finding).

Examples:
  plan check bay.gpx tests/data/noaa/US4MD81M/US4MD81M.000 --draft 2.5 --ukc 0.5 --clearance 30
  plan check route.rtz tests/data/noaa/US4MD81M/US4MD81M.000 tests/data/noaa-cells/US5MD1MC/US5MD1MC.000 --draft 2.5 --overlap union --json")]
pub struct CheckArgs {
    /// The route: GeoJSON (.geojson, .json), GPX (.gpx: one rte, or one trk) or RTZ 1.0/1.1
    /// (.rtz).
    #[arg(value_name = "ROUTE")]
    route: PathBuf,
    #[command(flatten)]
    charts: ChartArgs,
    #[command(flatten)]
    vessel: VesselArgs,
    #[command(flatten)]
    zones: ZoneArgs,
    /// Half-width of the corridor on either side of a leg without cross-track distances of
    /// its own, metres (default: the hazard clearance).
    #[arg(long, value_name = "M", value_parser = metres)]
    corridor: Option<f64>,
    /// Where charts overlap: the largest-scale cell governs (as an ECDIS shows it), or every
    /// chart's dangers count everywhere.
    #[arg(long, value_enum, default_value_t = OverlapArg::BestScale)]
    overlap: OverlapArg,
    /// Which route of a file that holds several (GPX rte/trk name, GeoJSON Feature name).
    #[arg(long, value_name = "NAME")]
    route_name: Option<String>,
    /// How near a danger of the same class in the larger-scale cell must be to match a danger
    /// of a smaller-scale cell under its coverage, metres; those unmatched within a leg's
    /// corridor are listed for review.
    #[arg(long, value_name = "M", value_parser = metres, default_value_t = DEFAULT_RECONCILE_M)]
    reconcile_distance: f64,
    /// Exit with 7 on warnings too (areas with special conditions, overhead structures not
    /// compared with an air draft, dangers to review), not only on dangers.
    #[arg(long)]
    strict: bool,
    /// Exit with 7 when the route breaks a rule the planner keeps (a leg against a traffic
    /// lane's direction of flow), not only on dangers: the check a planned route must pass
    /// with the same vessel and rule options.
    #[arg(long)]
    rules: bool,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    json: bool,
}

/// `--overlap`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum OverlapArg {
    /// The largest-scale cell governs where cells overlap.
    BestScale,
    /// Every chart's dangers count everywhere.
    Union,
}

/// The exit code of a check that found a danger or a leg outside coverage (or, with
/// `--strict`, a warning).
pub const EXIT_NOT_CLEAN: u8 = Exit::NotClean as u8;

/// Runs `plan check`; `Ok(false)` when the route is not clean (with `--strict`: when it has
/// a warning).
pub fn run(args: &CheckArgs, ctx: &Context) -> Result<bool, Failure> {
    let mut import = ImportOptions::default();
    import.route_name = args.route_name.clone();
    let route =
        read_route_with(&args.route, &import).map_err(|e| Failure::msg(e.fault().into(), e))?;
    let opened = args.charts.open(ctx)?;
    args.charts.refuse_stale(&opened.chart.problems, ctx)?;
    let vessel = args.zones.apply(args.vessel.profile())?;
    let overlap = match args.overlap {
        OverlapArg::BestScale => Overlap::BestScale,
        OverlapArg::Union => Overlap::Union,
    };
    let mut options = CheckOptions::new(vessel)
        .with_overlap(overlap)
        .with_reconcile(args.reconcile_distance);
    if let Some(corridor) = args.corridor {
        options = options.with_corridor(corridor);
    }
    let report = {
        let _spinner = ctx.spinner("checking the route against the charts");
        check(&[&opened.chart], &route, &options).map_err(|e| Failure::msg(e.fault().into(), e))?
    };
    let mut out = crate::stdout::stdout();
    if args.json {
        writeln!(out, "{}", check_json(&report)).or_exit(Exit::Output)?;
    } else {
        out.write_all(check_text(&report).as_bytes())
            .or_exit(Exit::Output)?;
    }
    out.flush().or_exit(Exit::Output)?;
    let passes = if args.strict {
        report.severity() < Severity::Warning
    } else if args.rules {
        report.obeys_rules()
    } else {
        report.is_clean()
    };
    Ok(passes)
}
