//! `plan serve`: the charts in a web browser, to plan on them by clicking
//! ([`encroute_serve`]).

use std::io::Write;
use std::net::{IpAddr, Ipv4Addr, SocketAddr};

use clap::Args;
use encroute_serve::{serve, ServeConfig, ServeError};

use crate::common::{ChartArgs, Context};
use crate::failure::{Exit, Failure};

/// Options of `plan serve`.
#[derive(Debug, Args)]
#[command(after_help = "\
Decodes the charts once (the cells in force, as plan info lists them: no cancelled cell, one
copy of each cell), then serves a page on which to plan: the chart as a zoomable map
(depth shaded by the vessel's safety depth, dangers, coverage), a vessel form, click or type
the start and goal (drag them to move), the route with its waypoints and legs, the route's
report, Table 1 on request, and downloads in every format. The API under the page is in the
README. Grids are cached per vessel and cell size, so moving an endpoint replans at once.

The address is printed once the server accepts requests; Ctrl-C stops it. Nothing is fetched
from the network: every file of the page is in the binary.

Examples:
  plan serve tests/data/noaa/US4MD81M/US4MD81M.000
  plan serve tests/data/noaa --port 8090 --open")]
pub struct ServeArgs {
    #[command(flatten)]
    pub charts: ChartArgs,
    /// The port to listen on (0: any free port, printed).
    #[arg(long, default_value_t = 8080)]
    pub port: u16,
    /// The address to listen on. The default serves this machine only; give 0.0.0.0 to serve
    /// the network (the page has no login).
    #[arg(long, default_value_t = IpAddr::V4(Ipv4Addr::LOCALHOST))]
    pub host: IpAddr,
    /// Open the page in the default web browser once the server is up.
    #[arg(long)]
    pub open: bool,
    /// The most memory one grid may need while it is built, MiB (16 to 1048576); a larger
    /// grid is refused with its estimate.
    #[arg(long, value_name = "MIB", default_value_t = 1024,
          value_parser = clap::value_parser!(u64).range(16..=1 << 20))]
    pub grid_memory: u64,
    /// Also answer requests for this host name (repeatable): by default only requests for
    /// localhost or an IP address are, so that a page of another site cannot reach the server
    /// by pointing its own name at this machine (DNS rebinding).
    #[arg(long, value_name = "NAME")]
    pub allow_host: Vec<String>,
    /// Also let pages of this origin (`https://ops.example:8443`, repeatable) plan and export:
    /// by default a request that changes anything from a page of another origin is refused.
    #[arg(long, value_name = "ORIGIN")]
    pub allow_origin: Vec<String>,
    /// Close a connection that takes longer than this to send a request's head, or waits
    /// longer than this between requests, seconds (1 to 3600).
    #[arg(long, value_name = "SECS", default_value_t = 10,
          value_parser = clap::value_parser!(u64).range(1..=3600))]
    pub idle_timeout: u64,
    /// Connections open at once (1 to 65535); one more is closed as soon as it is taken.
    #[arg(long, value_name = "N", default_value_t = 512,
          value_parser = clap::value_parser!(u16).range(1..))]
    pub connections: u16,
    /// Grids kept in memory (one per vessel and cell size), 1 to 256.
    #[arg(long, value_name = "N", default_value_t = 4,
          value_parser = clap::value_parser!(u16).range(1..=256))]
    pub grids: u16,
}

/// Runs `plan serve` until Ctrl-C.
pub fn run(args: &ServeArgs, ctx: &Context) -> Result<(), Failure> {
    let mut config = ServeConfig::new(args.charts.charts.clone());
    config.grid_memory_limit = args.grid_memory.saturating_mul(1 << 20);
    config.grids_cached = usize::from(args.grids);
    config.idle_timeout = std::time::Duration::from_secs(args.idle_timeout);
    config.max_connections = usize::from(args.connections);
    config.allowed = encroute_serve::Allowed {
        hosts: args.allow_host.clone(),
        origins: args.allow_origin.clone(),
    };
    let addr = SocketAddr::new(args.host, args.port);
    let open = args.open;
    let quiet = ctx.quiet;
    serve(&config, addr, |bound, state| {
        let url = format!("http://{bound}/");
        let cells = state.chart.cells.len();
        // stdout: the address, for scripts that start the server and read where it is.
        println!("{url}");
        let _ = std::io::stdout().flush();
        if !quiet {
            let left_out = match state.left_out.len() {
                0 => String::new(),
                n => format!("{n} cancelled or superseded left out, as /api/info lists; "),
            };
            eprintln!("serving {cells} chart cell(s) on {url} ({left_out}Ctrl-C stops)");
        }
        if open {
            open_browser(&url);
        }
    })
    .map_err(|e| match e {
        ServeError::Chart(message) => Failure::msg(Exit::Chart, message),
        ServeError::Bind { .. } => {
            Failure::msg(Exit::Usage, format!("{e}; choose another --port or --host"))
        }
        ServeError::Io(_) => Failure::new(Exit::Internal, e),
    })
}

/// Opens `url` in the desktop's browser; says so when it cannot.
fn open_browser(url: &str) {
    let opener = if cfg!(target_os = "macos") {
        "open"
    } else if cfg!(windows) {
        "explorer"
    } else {
        "xdg-open"
    };
    if std::process::Command::new(opener).arg(url).spawn().is_err() {
        eprintln!("cannot open a browser ({opener}); open {url} yourself");
    }
}
