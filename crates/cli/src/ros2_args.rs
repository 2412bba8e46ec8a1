//! `--ros2-bag DIR` and its options, shared by `plan route` and `plan grid`: a rosbag2 bag
//! for ROS 2 stacks ([`encroute::export::ros2`]).

use std::path::PathBuf;
use std::time::SystemTime;

use clap::Args;
use encroute::coords::position_arg;
use encroute::export::ros2::stamp::parse_stamp;
use encroute::export::ros2::Ros2Options;
use encroute::s57::LonLat;

/// The bag's directory, frame and stamp.
#[derive(Debug, Clone, Args)]
pub struct Ros2Args {
    /// Write a rosbag2 bag (MCAP storage, CDR) to this directory, which must not exist or be
    /// empty: /route (nav_msgs/msg/Path, local ENU frame), /route/geo
    /// (geographic_msgs/msg/GeoPath) and /grid (nav_msgs/msg/OccupancyGrid); replay it with
    /// `ros2 bag play DIR`. Needs cells in metres (not --cell-deg).
    #[arg(long, value_name = "DIR", conflicts_with = "cell_deg")]
    pub ros2_bag: Option<PathBuf>,
    /// The frame_id of the bag's ENU frame.
    #[arg(long, value_name = "ID", default_value = "map", requires = "ros2_bag")]
    pub ros2_frame: String,
    /// The ENU frame's origin, LAT,LON (default: the route's start; for `plan grid`, the
    /// centre of the grid's projection). Give robot_localization's navsat_transform this
    /// datum.
    #[arg(long, value_name = "LAT,LON", value_parser = position_arg,
          allow_hyphen_values = true, requires = "ros2_bag")]
    pub ros2_origin: Option<LonLat>,
    /// Also publish /tf_static: the identity transform from this frame (e.g. `earth`) to the
    /// ENU frame, saying the two coincide.
    #[arg(long, value_name = "FRAME", requires = "ros2_bag")]
    pub ros2_tf: Option<String>,
    /// The messages' header stamp: RFC 3339 (2026-12-20T21:00:00Z) or seconds since 1970
    /// (default: now).
    #[arg(long, value_name = "TIME", value_parser = parse_stamp, requires = "ros2_bag")]
    pub stamp: Option<SystemTime>,
}

impl Ros2Args {
    /// The bag's directory and options, when one was asked for.
    pub fn bag(&self) -> Option<(PathBuf, Ros2Options)> {
        let dir = self.ros2_bag.clone()?;
        let options = Ros2Options {
            frame_id: self.ros2_frame.clone(),
            origin: self.ros2_origin,
            stamp: self.stamp.unwrap_or_else(SystemTime::now),
            tf_parent: self.ros2_tf.clone(),
        };
        Some((dir, options))
    }
}
