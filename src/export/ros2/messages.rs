//! The ROS 2 messages the bag holds and their CDR encoding, field by field in the order of
//! their `.msg` definitions ([`super::definitions`]).

use std::io;

use super::cdr::CdrWriter;

/// `nav_msgs/msg/Path`.
pub const PATH: &str = "nav_msgs/msg/Path";
/// `geographic_msgs/msg/GeoPath`.
pub const GEO_PATH: &str = "geographic_msgs/msg/GeoPath";
/// `nav_msgs/msg/OccupancyGrid`.
pub const OCCUPANCY_GRID: &str = "nav_msgs/msg/OccupancyGrid";
/// `tf2_msgs/msg/TFMessage`.
pub const TF_MESSAGE: &str = "tf2_msgs/msg/TFMessage";

/// `builtin_interfaces/Time`: seconds and nanoseconds since the Unix epoch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Time {
    /// Whole seconds.
    pub sec: i32,
    /// Nanoseconds, 0 to 999 999 999.
    pub nanosec: u32,
}

/// `std_msgs/Header`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Header {
    /// The stamp.
    pub stamp: Time,
    /// The frame the data are in.
    pub frame_id: String,
}

/// `geometry_msgs/Pose`: a position and an orientation quaternion `[x, y, z, w]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// x, y, z in metres.
    pub position: [f64; 3],
    /// The orientation `[x, y, z, w]`.
    pub orientation: [f64; 4],
}

/// `geographic_msgs/GeoPose`: latitude and longitude in degrees, altitude in metres, and an
/// orientation in the local ENU frame of that position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeoPose {
    /// Degrees north.
    pub latitude: f64,
    /// Degrees east.
    pub longitude: f64,
    /// Metres above the ellipsoid.
    pub altitude: f64,
    /// The orientation `[x, y, z, w]`, ENU.
    pub orientation: [f64; 4],
}

/// `nav_msgs/MapMetaData`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapMetaData {
    /// When the map was made.
    pub map_load_time: Time,
    /// Cell side, metres.
    pub resolution: f32,
    /// Cells along x.
    pub width: u32,
    /// Cells along y.
    pub height: u32,
    /// The pose of the corner of cell (0, 0).
    pub origin: Pose,
}

/// `geometry_msgs/TransformStamped`: `child_frame_id`'s pose in `header.frame_id`.
#[derive(Debug, Clone, PartialEq)]
pub struct TransformStamped {
    /// Stamp and parent frame.
    pub header: Header,
    /// The child frame.
    pub child_frame_id: String,
    /// Translation, metres, and rotation `[x, y, z, w]`.
    pub transform: Pose,
}

fn too_long(what: &str, len: usize) -> io::Error {
    super::super::invalid(format!(
        "{what} has {len} elements, more than a ROS 2 sequence can hold"
    ))
}

fn time(w: &mut CdrWriter, t: Time) {
    w.i32(t.sec);
    w.u32(t.nanosec);
}

fn header(w: &mut CdrWriter, h: &Header) {
    time(w, h.stamp);
    w.string(&h.frame_id);
}

fn pose(w: &mut CdrWriter, p: &Pose) {
    for v in p.position.into_iter().chain(p.orientation) {
        w.f64(v);
    }
}

/// A `nav_msgs/msg/Path`: every pose stamped with `h`.
///
/// # Errors
/// [`io::ErrorKind::InvalidInput`] for more than `u32::MAX` poses.
pub fn path(h: &Header, poses: &[Pose]) -> io::Result<Vec<u8>> {
    stamped(h, poses, pose)
}

/// A `geographic_msgs/msg/GeoPath`: every pose stamped with `h`.
///
/// # Errors
/// [`io::ErrorKind::InvalidInput`] for more than `u32::MAX` poses.
pub fn geo_path(h: &Header, poses: &[GeoPose]) -> io::Result<Vec<u8>> {
    stamped(h, poses, |w, p| {
        for v in [p.latitude, p.longitude, p.altitude]
            .into_iter()
            .chain(p.orientation)
        {
            w.f64(v);
        }
    })
}

/// A message of a header and a sequence of stamped poses (Path, GeoPath): every pose's header
/// is `h`, its body written by `body`.
fn stamped<P>(h: &Header, poses: &[P], body: impl Fn(&mut CdrWriter, &P)) -> io::Result<Vec<u8>> {
    let mut w = CdrWriter::new();
    header(&mut w, h);
    w.sequence_len(poses.len())
        .map_err(|n| too_long("the path", n))?;
    for p in poses {
        header(&mut w, h);
        body(&mut w, p);
    }
    Ok(w.into_bytes())
}

/// A `nav_msgs/msg/OccupancyGrid` of `data` (row-major from cell (0, 0), x fastest).
///
/// # Errors
/// [`io::ErrorKind::InvalidInput`] for more than `u32::MAX` cells.
pub fn occupancy_grid(h: &Header, info: &MapMetaData, data: &[i8]) -> io::Result<Vec<u8>> {
    let mut w = CdrWriter::new();
    header(&mut w, h);
    time(&mut w, info.map_load_time);
    w.f32(info.resolution);
    w.u32(info.width);
    w.u32(info.height);
    pose(&mut w, &info.origin);
    w.i8_sequence(data).map_err(|n| too_long("the grid", n))?;
    Ok(w.into_bytes())
}

/// A `tf2_msgs/msg/TFMessage`.
///
/// # Errors
/// [`io::ErrorKind::InvalidInput`] for more than `u32::MAX` transforms.
pub fn tf_message(transforms: &[TransformStamped]) -> io::Result<Vec<u8>> {
    let mut w = CdrWriter::new();
    w.sequence_len(transforms.len())
        .map_err(|n| too_long("the transforms", n))?;
    for t in transforms {
        header(&mut w, &t.header);
        w.string(&t.child_frame_id);
        pose(&mut w, &t.transform);
    }
    Ok(w.into_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn map_header() -> Header {
        Header {
            stamp: Time { sec: 7, nanosec: 9 },
            frame_id: "map".into(),
        }
    }

    #[test]
    fn a_path_is_header_count_then_stamped_poses() {
        let p = Pose {
            position: [1.0, 2.0, 0.0],
            orientation: [0.0, 0.0, 0.0, 1.0],
        };
        let b = path(&map_header(), &[p]).unwrap();
        // After the 4-byte header: sec, nanosec, "map\0" (4 + 4); the count at 16; the
        // pose's header from 20 to 36, then 7 doubles aligned at 40.
        assert_eq!(b[4..8], 7i32.to_le_bytes());
        assert_eq!(b[12..20], [4, 0, 0, 0, b'm', b'a', b'p', 0]);
        assert_eq!(b[20..24], 1u32.to_le_bytes());
        assert_eq!(b[36..40], [b'm', b'a', b'p', 0]);
        assert_eq!(b[44..52], 1.0f64.to_le_bytes());
        assert_eq!(b.len(), 4 + 40 + 56);
    }

    #[test]
    fn a_grid_ends_with_its_cells() {
        let info = MapMetaData {
            map_load_time: Time::default(),
            resolution: 50.0,
            width: 2,
            height: 1,
            origin: Pose {
                position: [0.0; 3],
                orientation: [0.0, 0.0, 0.0, 1.0],
            },
        };
        let b = occupancy_grid(&map_header(), &info, &[0, -1]).unwrap();
        assert_eq!(b[b.len() - 6..], [2, 0, 0, 0, 0, 0xff]);
        // header 16, time 8, resolution, width, height: 12 -> 36, pose aligned to 40.
        assert_eq!(b[4 + 24..4 + 28], 50.0f32.to_le_bytes());
        assert_eq!(b.len(), 4 + 40 + 56 + 4 + 2);
    }

    #[test]
    fn a_tf_message_names_both_frames() {
        let t = TransformStamped {
            header: map_header(),
            child_frame_id: "enu".into(),
            transform: Pose {
                position: [0.0; 3],
                orientation: [0.0, 0.0, 0.0, 1.0],
            },
        };
        let b = tf_message(&[t]).unwrap();
        assert_eq!(b[4..8], 1u32.to_le_bytes());
        assert_eq!(b[24..32], [4, 0, 0, 0, b'e', b'n', b'u', 0]);
        assert_eq!(b.len(), 4 + 32 + 56);
    }
}
