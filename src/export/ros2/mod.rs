//! Routes and grids for ROS 2 stacks: a rosbag2 bag (MCAP storage, CDR messages) with standard
//! messages, which `ros2 bag play DIR` replays.
//!
//! | topic | type | message |
//! |---|---|---|
//! | `/route` | `nav_msgs/msg/Path` | the waypoints as poses in the ENU frame, each facing along its leg |
//! | `/route/geo` | `geographic_msgs/msg/GeoPath` | the same waypoints in latitude and longitude (altitude 0), each facing along its leg in its own ENU frame |
//! | `/grid` | `nav_msgs/msg/OccupancyGrid` | the vessel's grid in the ENU frame ([`occupancy`] has the values, order and placement) |
//! | `/tf_static` | `tf2_msgs/msg/TFMessage` | with [`Ros2Options::tf_parent`]: the identity transform from that frame to the ENU frame |
//!
//! **The ENU frame** ([`enu`]) is the plane tangent to WGS-84 at the bag's origin, x east, y
//! north, in metres; its `frame_id` is [`Ros2Options::frame_id`] (`map` by default). The
//! origin is [`Ros2Options::origin`], by default the route's start (for a grid alone, the
//! centre of its projection). A vessel localised with robot_localization's
//! `navsat_transform` lines up with the bag when the node's datum is the bag's origin:
//! its world frame is then an ENU frame at the same point. `/tf_static`, when asked for, says
//! that the ENU frame coincides with the parent frame named (`earth`, `map`, …): a
//! transform of zero translation and rotation, so a stack whose world frame has another name
//! sees the bag in it.
//!
//! Every header has the stamp [`Ros2Options::stamp`] and the ENU frame's id; every message is
//! logged at that time. Messages are serialised by our own small encoder ([`cdr`]: XCDR1,
//! little-endian, the 4-byte encapsulation header `00 01 00 00`, alignment from the end of the
//! header) from the `.msg` definitions of the ROS 2 interfaces ([`definitions`]), which the
//! schemas carry as rosbag2 writes them ([`bag`]).
//!
//! A bag is a directory: [`add_bag`] writes it whole into a temporary directory beside it and
//! joins it to a group of outputs ([`AtomicFiles`]), renamed into place with the rest; an
//! existing directory that is not empty is refused.
//!
//! ```
//! use encroute::export::ros2::{write_bag, Ros2Bag, Ros2Options};
//! use encroute::grid::{Frame, LocalProjection, NavGrid};
//! use encroute::planner::{plan, PlanOptions};
//! use encroute::s57::LonLat;
//!
//! let frame = Frame::Metric { projection: LocalProjection::new(-76.39, 38.895),
//!                             x0: -500.0, y0: 250.0, size: 50.0 };
//! let grid = NavGrid::from_mask(frame, 20, 10, &[false; 200]).unwrap();
//! let route = plan(&grid, LonLat::new(-76.395, 38.897), LonLat::new(-76.385, 38.893),
//!                  &PlanOptions::default()).unwrap();
//! let dir = tempfile::tempdir().unwrap();
//! let bag = dir.path().join("bay");
//! let options = Ros2Options::default();
//! let written = write_bag(&bag, &Ros2Bag { route: Some(&route), grid: Some(&grid), options: &options }).unwrap();
//! assert_eq!(written.topics.len(), 3);
//! assert!(bag.join("metadata.yaml").is_file() && bag.join("bay_0.mcap").is_file());
//! ```

use std::io;
use std::path::Path;
use std::time::SystemTime;

use encroute_grid::{Frame, NavGrid};
use encroute_planner::Route;
use encroute_s57::LonLat;

use crate::output::{AtomicFiles, OutputError};

pub mod bag;
pub mod cdr;
pub mod definitions;
pub mod enu;
pub mod messages;
pub mod occupancy;
pub mod poses;
pub mod stamp;

use bag::Topic;
use enu::Enu;
use messages::{Header, MapMetaData, Pose, TransformStamped};
use occupancy::Placement;

/// How the bag is framed and stamped.
#[derive(Debug, Clone, PartialEq)]
pub struct Ros2Options {
    /// The ENU frame's `frame_id` (default `map`).
    pub frame_id: String,
    /// The ENU frame's origin; `None`: the route's start, or for a grid alone the centre of
    /// its projection.
    pub origin: Option<LonLat>,
    /// The header stamp and log time of every message (default: now).
    pub stamp: SystemTime,
    /// With a frame name: `/tf_static` from that frame to the ENU frame (identity).
    pub tf_parent: Option<String>,
}

impl Default for Ros2Options {
    fn default() -> Self {
        Self {
            frame_id: "map".to_string(),
            origin: None,
            stamp: SystemTime::now(),
            tf_parent: None,
        }
    }
}

/// What goes into a bag: a route, a grid, or both.
#[derive(Debug, Clone, Copy)]
pub struct Ros2Bag<'a> {
    /// The route (`/route`, `/route/geo`).
    pub route: Option<&'a Route>,
    /// The grid (`/grid`).
    pub grid: Option<&'a NavGrid>,
    /// Frame and stamp.
    pub options: &'a Ros2Options,
}

/// What a bag holds: its origin, topics and where its grid lies.
#[derive(Debug, Clone, PartialEq)]
pub struct BagSummary {
    /// The ENU frame's origin.
    pub origin: LonLat,
    /// `(topic, type, messages)` of each topic.
    pub topics: Vec<(String, &'static str, usize)>,
    /// The grid's placement in the ENU frame, when the bag has one.
    pub grid: Option<Placement>,
}

impl Ros2Bag<'_> {
    /// The ENU frame's origin (see [`Ros2Options::origin`]).
    ///
    /// # Errors
    /// [`io::ErrorKind::InvalidInput`] when there is neither a route nor a metric grid to
    /// take it from, or the origin is not a WGS-84 position.
    pub fn origin(&self) -> io::Result<LonLat> {
        let from_data = || match (self.route, self.grid.map(NavGrid::frame)) {
            (Some(r), _) => r.waypoints.first().copied(),
            (None, Some(Frame::Metric { projection, .. })) => {
                let (lon, lat) = projection.origin();
                Some(LonLat::new(lon, lat))
            }
            _ => None,
        };
        let o = self.options.origin.or_else(from_data).ok_or_else(|| {
            super::invalid("a ROS 2 bag needs an origin: give one, or a route or a grid in metres")
        })?;
        let valid = o.lat.is_finite() && o.lon.is_finite() && (-90.0..=90.0).contains(&o.lat);
        if !valid {
            return Err(super::invalid(format!(
                "the origin ({}, {}) is not a WGS-84 position",
                o.lat, o.lon
            )));
        }
        Ok(o)
    }

    fn header(&self) -> Header {
        Header {
            stamp: stamp::ros_time(self.options.stamp),
            frame_id: self.options.frame_id.clone(),
        }
    }

    fn grid_topic(&self, grid: &NavGrid, enu: &Enu) -> io::Result<(Topic, Placement)> {
        let placement = occupancy::place(grid, enu)?;
        let info = MapMetaData {
            map_load_time: stamp::ros_time(self.options.stamp),
            resolution: placement.resolution as f32,
            width: grid.width(),
            height: grid.height(),
            origin: placement.origin,
        };
        let msg = messages::occupancy_grid(&self.header(), &info, &occupancy::cells(grid))?;
        Ok((topic("/grid", messages::OCCUPANCY_GRID, msg), placement))
    }

    fn tf_topic(&self, parent: &str) -> io::Result<Topic> {
        let t = TransformStamped {
            header: Header {
                stamp: stamp::ros_time(self.options.stamp),
                frame_id: parent.to_string(),
            },
            child_frame_id: self.options.frame_id.clone(),
            transform: Pose {
                position: [0.0; 3],
                orientation: [0.0, 0.0, 0.0, 1.0],
            },
        };
        Ok(topic(
            "/tf_static",
            messages::TF_MESSAGE,
            messages::tf_message(&[t])?,
        ))
    }

    /// The bag's topics and what they hold.
    ///
    /// # Errors
    /// [`io::ErrorKind::InvalidInput`] for a bad origin, a frame name that is empty or the
    /// same as the parent's, a route that is not a WGS-84 line, or a grid in degrees.
    pub fn topics(&self) -> io::Result<(Vec<Topic>, BagSummary)> {
        if let Some(grid) = self.grid {
            occupancy::metric_cell(grid)?;
        }
        let origin = self.origin()?;
        self.check_frames()?;
        let enu = Enu::new(origin);
        let mut topics = Vec::new();
        if let Some(route) = self.route {
            let h = self.header();
            let path = messages::path(&h, &poses::enu_poses(route, &enu)?)?;
            topics.push(topic("/route", messages::PATH, path));
            let geo = messages::geo_path(&h, &poses::geo_poses(route)?)?;
            topics.push(topic("/route/geo", messages::GEO_PATH, geo));
        }
        let mut placement = None;
        if let Some(grid) = self.grid {
            let (t, p) = self.grid_topic(grid, &enu)?;
            topics.push(t);
            placement = Some(p);
        }
        if let Some(parent) = &self.options.tf_parent {
            topics.push(self.tf_topic(parent)?);
        }
        let summary = BagSummary {
            origin,
            topics: topics
                .iter()
                .map(|t| (t.name.clone(), t.type_name, t.messages.len()))
                .collect(),
            grid: placement,
        };
        Ok((topics, summary))
    }

    fn check_frames(&self) -> io::Result<()> {
        let frame = &self.options.frame_id;
        if frame.trim().is_empty() || frame.contains('\0') {
            return Err(super::invalid(
                "the ENU frame's id must be a non-empty name",
            ));
        }
        match &self.options.tf_parent {
            Some(p) if p == frame || p.trim().is_empty() || p.contains('\0') => {
                Err(super::invalid(format!(
                    "the /tf_static parent frame '{p}' must be a non-empty name other than the ENU frame's ('{frame}')"
                )))
            }
            _ => Ok(()),
        }
    }
}

fn topic(name: &str, type_name: &'static str, msg: Vec<u8>) -> Topic {
    Topic {
        name: name.to_string(),
        type_name,
        messages: vec![msg],
    }
}

/// Adds the bag `path` (a directory) to `files`: written now into a temporary directory
/// beside it, renamed into place when the group is committed.
///
/// # Errors
/// [`OutputError`] naming `path` when it is a file or a directory that is not empty, its
/// parent is missing or not writable, or the bag cannot be made (see [`Ros2Bag::topics`]).
pub fn add_bag(
    files: &mut AtomicFiles,
    path: &Path,
    bag: &Ros2Bag<'_>,
) -> Result<BagSummary, OutputError> {
    let (topics, summary) = bag.topics().map_err(|source| OutputError {
        path: path.to_path_buf(),
        source,
    })?;
    let name = path
        .file_name()
        .map_or_else(|| "bag".to_string(), |n| n.to_string_lossy().into_owned());
    let time_ns = u64::try_from(super::unix_time(bag.options.stamp).as_nanos()).unwrap_or(u64::MAX);
    files.write_dir(path, |dir| bag::write_bag(dir, &name, &topics, time_ns))?;
    Ok(summary)
}

/// Writes the bag `path` whole or not at all (see [`add_bag`]).
///
/// # Errors
/// As [`add_bag`] and [`AtomicFiles::commit`].
pub fn write_bag(path: &Path, bag: &Ros2Bag<'_>) -> Result<BagSummary, OutputError> {
    let mut files = AtomicFiles::new();
    let summary = add_bag(&mut files, path, bag)?;
    files.commit()?;
    Ok(summary)
}
