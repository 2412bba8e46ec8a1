//! The files `plan route` writes for a route (GeoJSON, GPX, RTZ, MCAP, PNG, a ROS 2 bag), and their
//! numbered names when one run writes several routes (`bay.geojson` → `bay-1.geojson`, …).
//! Every file of a run goes into one [`AtomicFiles`] group: all are in place or none is.

use std::path::{Path, PathBuf};

use encroute::export::formats::{self, RouteFormat};
use encroute::export::ros2::{add_bag, Ros2Bag, Ros2Options};
use encroute::export::RouteMeta;
use encroute::facade::Environment;
use encroute::inputs::Inputs;
use encroute::output::AtomicFiles;
use encroute::planner::Route;

use crate::common::Context;
use crate::failure::{Exit, Failure, OrExit};
use crate::route::RouteArgs;

/// The files written for one route, as one group (all or none).
#[derive(Debug, Clone, Default)]
pub struct Outputs {
    /// GeoJSON.
    pub geojson: Option<PathBuf>,
    /// GPX 1.1.
    pub gpx: Option<PathBuf>,
    /// RTZ 1.0.
    pub rtz: Option<PathBuf>,
    /// MCAP.
    pub mcap: Option<PathBuf>,
    /// PNG.
    pub png: Option<PathBuf>,
    /// A rosbag2 bag (a directory) and how it is framed.
    pub ros2: Option<(PathBuf, Ros2Options)>,
}

impl Outputs {
    /// The files `plan route` was asked for.
    pub fn of(args: &RouteArgs) -> Self {
        Self {
            geojson: args.out.clone(),
            gpx: args.gpx.clone(),
            rtz: args.rtz.clone(),
            mcap: args.mcap.clone(),
            png: args.png.clone(),
            ros2: args.ros2.bag(),
        }
    }

    /// The files of route `n` (from 1) of a run with several routes: each name with `-n`
    /// before its extension.
    pub fn numbered(&self, n: usize) -> Self {
        let number = |p: &Option<PathBuf>| p.as_deref().map(|p| numbered_path(p, n));
        Self {
            geojson: number(&self.geojson),
            gpx: number(&self.gpx),
            rtz: number(&self.rtz),
            mcap: number(&self.mcap),
            png: number(&self.png),
            ros2: self
                .ros2
                .as_ref()
                .map(|(dir, o)| (numbered_path(dir, n), o.clone())),
        }
    }

    /// Writes every file asked for, none onto one of `inputs`, then renames them into place
    /// together.
    pub fn write(
        &self,
        inputs: &Inputs,
        env: &Environment,
        route: &Route,
        meta: &RouteMeta,
        ctx: &Context,
    ) -> Result<Vec<PathBuf>, Failure> {
        let mut files = AtomicFiles::protecting(inputs);
        self.add_to(&mut files, env, route, meta, ctx)?;
        files.commit().or_exit(Exit::Output)
    }

    /// Writes every file asked for into `files` (renamed into place when the group is
    /// committed): the route files from the route, MCAP and PNG with `env`'s grid and chart,
    /// each as [`formats::write_drawn`] writes it.
    pub fn add_to(
        &self,
        files: &mut AtomicFiles,
        env: &Environment,
        route: &Route,
        meta: &RouteMeta,
        ctx: &Context,
    ) -> Result<(), Failure> {
        for (format, path) in self.paths() {
            let _spinner = format
                .is_drawn()
                .then(|| ctx.spinner(format!("writing {}", format.name().to_uppercase())));
            let rtz_name = rtz_name(path, meta);
            files
                .write(path, |w| {
                    formats::write_drawn(w, format, env, route, meta, &rtz_name)
                })
                .or_exit(Exit::Output)?;
        }
        if let Some((dir, options)) = &self.ros2 {
            let _spinner = ctx.spinner("writing the ROS 2 bag");
            let bag = Ros2Bag {
                route: Some(route),
                grid: Some(env.grid()),
                options,
            };
            add_bag(files, dir, &bag).or_exit(Exit::Output)?;
        }
        Ok(())
    }

    /// Writes the files made from the route alone (GeoJSON, GPX, RTZ with `clearance` as
    /// each leg's cross-track distance) into `files`; MCAP and PNG are left to [`add_to`]
    /// (Self::add_to).
    pub fn add_route_files(
        &self,
        files: &mut AtomicFiles,
        route: &Route,
        meta: &RouteMeta,
        clearance: f64,
    ) -> Result<(), Failure> {
        for (format, path) in self.paths().filter(|(f, _)| !f.is_drawn()) {
            let rtz_name = rtz_name(path, meta);
            files
                .write(path, |w| {
                    formats::write_plain(w, format, route, meta, &rtz_name, clearance)
                })
                .or_exit(Exit::Output)?;
        }
        Ok(())
    }

    /// The files asked for, each with its format, in the order of [`RouteFormat::ALL`].
    fn paths(&self) -> impl Iterator<Item = (RouteFormat, &PathBuf)> {
        [
            (RouteFormat::GeoJson, &self.geojson),
            (RouteFormat::Gpx, &self.gpx),
            (RouteFormat::Rtz, &self.rtz),
            (RouteFormat::Mcap, &self.mcap),
            (RouteFormat::Png, &self.png),
        ]
        .into_iter()
        .filter_map(|(f, p)| p.as_ref().map(|p| (f, p)))
    }

    /// Whether any file is drawn on a grid (MCAP, PNG, the ROS 2 bag).
    pub fn needs_grid(&self) -> bool {
        self.mcap.is_some() || self.png.is_some() || self.ros2.is_some()
    }

    /// Only the files drawn on a grid (MCAP, PNG, the ROS 2 bag).
    pub fn drawn(&self) -> Self {
        Self {
            mcap: self.mcap.clone(),
            png: self.png.clone(),
            ros2: self.ros2.clone(),
            ..Self::default()
        }
    }
}

/// The RTZ route's name: IEC 61174 names a route after its file (`bay.rtz`: `bay`); the
/// route's name when the path names no file.
fn rtz_name(path: &Path, meta: &RouteMeta) -> String {
    path.file_stem()
        .map_or_else(|| meta.name.clone(), |s| s.to_string_lossy().into_owned())
}

/// `path` with `-n` before its extension: `bay.geojson` → `bay-2.geojson`, `out/bay` →
/// `out/bay-2`. A path that names no file (`..`, `/`) is kept as it is, for writing it to
/// fail with its name.
pub fn numbered_path(path: &Path, n: usize) -> PathBuf {
    let Some(stem) = path.file_stem() else {
        return path.to_path_buf();
    };
    let mut name = stem.to_os_string();
    name.push(format!("-{n}"));
    if let Some(ext) = path.extension() {
        name.push(".");
        name.push(ext);
    }
    path.with_file_name(name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_go_before_the_extension() {
        let n = |p: &str, k| numbered_path(Path::new(p), k);
        assert_eq!(n("bay.geojson", 1), Path::new("bay-1.geojson"));
        assert_eq!(
            n("out/Bay_South.rtz", 12),
            Path::new("out/Bay_South-12.rtz")
        );
        assert_eq!(n("/tmp/route", 2), Path::new("/tmp/route-2"));
        assert_eq!(n("a.b.png", 3), Path::new("a.b-3.png"));
        assert_eq!(n(".hidden", 1), Path::new(".hidden-1"));
        assert_eq!(n("..", 1), Path::new(".."));
    }

    #[test]
    fn numbered_and_drawn_keep_the_files_asked_for() {
        let o = Outputs {
            geojson: Some("r.geojson".into()),
            png: Some("r.png".into()),
            ..Outputs::default()
        };
        let two = o.numbered(2);
        assert_eq!(two.geojson.as_deref(), Some(Path::new("r-2.geojson")));
        assert_eq!(two.png.as_deref(), Some(Path::new("r-2.png")));
        assert!(two.gpx.is_none() && two.rtz.is_none() && two.mcap.is_none());
        let bag = Outputs {
            ros2: Some(("out/bay".into(), Ros2Options::default())),
            ..Outputs::default()
        };
        assert!(bag.needs_grid() && !Outputs::default().needs_grid());
        let bag = bag.numbered(3).drawn().ros2.unwrap().0;
        assert_eq!(bag, Path::new("out/bay-3"));
        let drawn = o.drawn();
        assert!(drawn.geojson.is_none() && drawn.png.is_some());
    }
}
