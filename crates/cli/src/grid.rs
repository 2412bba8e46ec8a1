//! `plan grid`: the navigability grid of one vessel — its size, how much is blocked, how long
//! it took — and optionally a picture (`--png`) and NumPy arrays (`--npy`).

use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

use clap::Args;
use encroute::export::grid_npy::write_npy;
use encroute::export::grid_png::{auto_scale, write_grid_png};
use encroute::export::ros2::{add_bag, Ros2Bag};
use encroute::fault::Classify;
use encroute::grid::{Frame, GridError, NavGrid};
use encroute::output::AtomicFiles;
use serde_json::{json, Value};

use crate::common::{millis, ChartArgs, Context, GridArgs, VesselArgs};
use crate::failure::{Exit, Failure, OrExit};
use crate::ros2_args::Ros2Args;
use crate::zone_args::{zones_json, zones_text, ZoneArgs};
use encroute::numbers::thousands;

/// Options of `plan grid`.
#[derive(Debug, Args)]
#[command(after_help = "\
--npy PREFIX writes PREFIX.blocked.npy (bool, true = blocked), PREFIX.weights.npy (float32,
the paper's safety weight, inf where blocked), both shaped (rows, columns) with row 0 at the
north edge, and PREFIX.json with the geo-transform (frame, corners, cell size, projection).

--ros2-bag DIR writes a rosbag2 bag with /grid (nav_msgs/msg/OccupancyGrid in a local ENU
frame at --ros2-origin, default the centre of the grid's projection): 0 free, 100 blocked, -1
outside the charts' coverage, a free cell of safety weight w > 1 round(99 ln w / ln 65).

Examples:
  plan grid tests/data/noaa/US4MD81M/US4MD81M.000 --draft 2.5 --png bay.png
  plan grid tests/data/noaa/US4MD81M/US4MD81M.000 --draft 2.5 --ukc 0.5 --clearance 30 --cell 25 --npy bay
  plan grid tests/data/noaa/US5AK5SI/US5AK5SI.000 tests/data/noaa/US5AK5SJ/US5AK5SJ.000 --draft 3 --cell-deg 0.001
  plan grid tests/data/noaa/US4MD81M/US4MD81M.000 --draft 2 --bbox 38.9,-76.5,39.0,-76.35
  plan grid tests/data/noaa/US4MD81M/US4MD81M.000 --draft 2.5 --ukc 0.5 --cell 50 --ros2-bag bay_grid")]
pub struct GridCmdArgs {
    #[command(flatten)]
    charts: ChartArgs,
    #[command(flatten)]
    vessel: VesselArgs,
    #[command(flatten)]
    zones: ZoneArgs,
    #[command(flatten)]
    grid: GridArgs,
    /// Draw the grid to this PNG: blocked cells buff, cells next to blocked ones amber (darker
    /// with more blocked neighbours), free water pale blue.
    #[arg(long, value_name = "FILE")]
    png: Option<PathBuf>,
    /// Pixels per cell in the PNG (default: enough for about 1000 pixels, at most 8).
    #[arg(long, value_name = "N", requires = "png",
          value_parser = clap::value_parser!(u32).range(1..=64))]
    png_scale: Option<u32>,
    /// Write PREFIX.blocked.npy, PREFIX.weights.npy and PREFIX.json (see below).
    #[arg(long, value_name = "PREFIX")]
    npy: Option<PathBuf>,
    #[command(flatten)]
    ros2: Ros2Args,
    /// Print the summary as one JSON object.
    #[arg(long)]
    json: bool,
}

/// Free cells with at least one blocked neighbour (the paper's n > 0).
fn risky_count(grid: &NavGrid) -> usize {
    (0..grid.len())
        .filter(|&i| !grid.is_blocked(i) && grid.blocked_neighbours(i) > 0)
        .count()
}

fn grid_exit(e: &GridError) -> Exit {
    e.fault().into()
}

fn frame_text(grid: &NavGrid) -> String {
    match *grid.frame() {
        Frame::Degrees { dlon, dlat, .. } => {
            let (w, h) = grid.cell_size_m();
            format!("cells of {dlon}° × {dlat}° (about {w:.0} m × {h:.0} m)")
        }
        Frame::Metric {
            size, projection, ..
        } => {
            let (lon0, lat0) = projection.origin();
            format!("cells of {size} m (transverse Mercator centred on {lat0:.4}, {lon0:.4})")
        }
    }
}

/// Runs `plan grid`.
pub fn run(args: &GridCmdArgs, ctx: &Context) -> Result<(), Failure> {
    let vessel = args.zones.apply(args.vessel.profile())?;
    let opened = args.charts.open(ctx)?;
    args.charts.refuse_stale(&opened.chart.problems, ctx)?;
    let spec = args.grid.spec();
    let start = Instant::now();
    let grid = {
        let _spinner = ctx.spinner("building the grid");
        encroute::grid::build(&opened.chart, &vessel, &spec).map_err(|e| {
            let exit = grid_exit(&e);
            Failure::new(exit, anyhow::Error::new(e).context("cannot build the grid"))
        })?
    };
    let build_time = start.elapsed();
    let blocked = grid.blocked_count();
    let risky = risky_count(&grid);
    let cells = grid.len().max(1) as f64;

    let mut inputs = args.charts.inputs();
    args.zones.add_inputs(&mut inputs);
    let mut files = AtomicFiles::protecting(&inputs);
    if let Some(path) = &args.png {
        let scale = args.png_scale.unwrap_or_else(|| auto_scale(&grid, 1000));
        files
            .write(path, |w| write_grid_png(w, &grid, scale))
            .or_exit(Exit::Output)?;
    }
    if let Some(prefix) = &args.npy {
        write_npy(&mut files, prefix, &grid).or_exit(Exit::Output)?;
    }
    if let Some((dir, options)) = args.ros2.bag() {
        let bag = Ros2Bag {
            route: None,
            grid: Some(&grid),
            options: &options,
        };
        add_bag(&mut files, &dir, &bag).or_exit(Exit::Output)?;
    }
    let written = files.commit().or_exit(Exit::Output)?;

    let mut out = crate::stdout::stdout();
    if args.json {
        let mut doc = json!({
            "width": grid.width(),
            "height": grid.height(),
            "cells": grid.len(),
            "cell_size_m": [grid.cell_size_m().0, grid.cell_size_m().1],
            "blocked_cells": blocked,
            "blocked_share": blocked as f64 / cells,
            "risky_cells": risky,
            "risky_share": risky as f64 / cells,
            "safety_depth_m": vessel.safety_depth(),
            "decode_ms": opened.elapsed.as_secs_f64() * 1000.0,
            "build_ms": build_time.as_secs_f64() * 1000.0,
            "files": written.iter().map(|p| p.display().to_string()).collect::<Vec<_>>(),
        });
        if let (false, Value::Object(m)) = (vessel.zones.is_empty(), &mut doc) {
            m.insert("zones".into(), zones_json(&vessel.zones, Some(&grid)));
        }
        writeln!(out, "{doc}").or_exit(Exit::Output)?;
    } else {
        let text = format!(
            "grid {} × {} = {} cells, {}\n\
             blocked {} ({:.1} %), next to blocked {} ({:.1} %), free {:.1} %\n\
             safety depth {} m (draft {} m + UKC {} m), hazard clearance {} m\n\
             decoded in {}, grid built in {}\n",
            grid.width(),
            grid.height(),
            thousands(grid.len()),
            frame_text(&grid),
            thousands(blocked),
            100.0 * blocked as f64 / cells,
            thousands(risky),
            100.0 * risky as f64 / cells,
            100.0 * (grid.len() - blocked - risky) as f64 / cells,
            vessel.safety_depth(),
            vessel.draft,
            vessel.ukc,
            vessel.clearance,
            millis(opened.elapsed),
            millis(build_time),
        );
        out.write_all(text.as_bytes()).or_exit(Exit::Output)?;
        out.write_all(zones_text(&vessel.zones, Some(&grid)).as_bytes())
            .or_exit(Exit::Output)?;
        for p in &written {
            ctx.note(format!("wrote {}", p.display()));
        }
    }
    Ok(())
}
