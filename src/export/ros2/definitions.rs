//! The message definitions the bag's schemas carry: the `.msg` files of the ROS 2 interfaces
//! (Jazzy: `common_interfaces` for std_msgs, geometry_msgs and nav_msgs, `rcl_interfaces` for
//! builtin_interfaces, `geometry2` for tf2_msgs, `geographic_info` for geographic_msgs), kept
//! verbatim in `msg/`, and their concatenation in the `ros2msg` encoding rosbag2 writes.
//!
//! A schema holds the top-level `.msg` text, then for each dependency not yet written, in
//! sorted order and depth first: a newline, a line of 80 `=`, a line `MSG: pkg/Name` (the
//! type as the field names it; a type without a package is of the package whose message
//! names it), and that type's own text with its dependencies after it.

use std::collections::BTreeSet;

/// The `.msg` texts, by `pkg/Name`.
const DEFINITIONS: [(&str, &str); 17] = [
    (
        "builtin_interfaces/Time",
        include_str!("msg/builtin_interfaces_msg_Time.msg"),
    ),
    (
        "std_msgs/Header",
        include_str!("msg/std_msgs_msg_Header.msg"),
    ),
    (
        "geometry_msgs/Point",
        include_str!("msg/geometry_msgs_msg_Point.msg"),
    ),
    (
        "geometry_msgs/Quaternion",
        include_str!("msg/geometry_msgs_msg_Quaternion.msg"),
    ),
    (
        "geometry_msgs/Pose",
        include_str!("msg/geometry_msgs_msg_Pose.msg"),
    ),
    (
        "geometry_msgs/PoseStamped",
        include_str!("msg/geometry_msgs_msg_PoseStamped.msg"),
    ),
    (
        "geometry_msgs/Vector3",
        include_str!("msg/geometry_msgs_msg_Vector3.msg"),
    ),
    (
        "geometry_msgs/Transform",
        include_str!("msg/geometry_msgs_msg_Transform.msg"),
    ),
    (
        "geometry_msgs/TransformStamped",
        include_str!("msg/geometry_msgs_msg_TransformStamped.msg"),
    ),
    ("nav_msgs/Path", include_str!("msg/nav_msgs_msg_Path.msg")),
    (
        "nav_msgs/MapMetaData",
        include_str!("msg/nav_msgs_msg_MapMetaData.msg"),
    ),
    (
        "nav_msgs/OccupancyGrid",
        include_str!("msg/nav_msgs_msg_OccupancyGrid.msg"),
    ),
    (
        "geographic_msgs/GeoPoint",
        include_str!("msg/geographic_msgs_msg_GeoPoint.msg"),
    ),
    (
        "geographic_msgs/GeoPose",
        include_str!("msg/geographic_msgs_msg_GeoPose.msg"),
    ),
    (
        "geographic_msgs/GeoPoseStamped",
        include_str!("msg/geographic_msgs_msg_GeoPoseStamped.msg"),
    ),
    (
        "geographic_msgs/GeoPath",
        include_str!("msg/geographic_msgs_msg_GeoPath.msg"),
    ),
    (
        "tf2_msgs/TFMessage",
        include_str!("msg/tf2_msgs_msg_TFMessage.msg"),
    ),
];

const PRIMITIVES: [&str; 14] = [
    "bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16", "int32",
    "uint32", "int64", "uint64", "string",
];

/// The `.msg` text of `pkg/Name` (or `pkg/msg/Name`), if it is one of ours.
pub fn msg_text(name: &str) -> Option<&'static str> {
    let short = name.replacen("/msg/", "/", 1);
    DEFINITIONS
        .iter()
        .find(|(n, _)| *n == short)
        .map(|(_, text)| *text)
}

/// The types the fields of `text` name, qualified with `package` where they name none.
fn dependencies(text: &str, package: &str) -> BTreeSet<String> {
    let mut deps = BTreeSet::new();
    for line in text.lines() {
        let Some(first) = line.split_whitespace().next() else {
            continue;
        };
        if first.starts_with('#') {
            continue;
        }
        let ty = first.split('[').next().unwrap_or(first);
        let is_type = ty
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '/');
        if ty.is_empty() || !is_type || PRIMITIVES.contains(&ty) || ty.starts_with("string<") {
            continue;
        }
        if ty.contains('/') {
            deps.insert(ty.to_string());
        } else {
            deps.insert(format!("{package}/{ty}"));
        }
    }
    deps
}

/// The complete `ros2msg` definition of `name` (`nav_msgs/msg/Path`), as rosbag2 stores it
/// in a schema (see the [module docs](self)); `None` for a type that is not ours.
pub fn full_text(name: &str) -> Option<String> {
    let mut seen = BTreeSet::new();
    append(name, &mut seen)
}

fn append(name: &str, seen: &mut BTreeSet<String>) -> Option<String> {
    let text = msg_text(name)?;
    let package = name.split('/').next().unwrap_or_default();
    let mut out = text.to_string();
    for dep in dependencies(text, package) {
        if seen.insert(dep.clone()) {
            out.push('\n');
            out.push_str(&"=".repeat(80));
            out.push_str("\nMSG: ");
            out.push_str(&dep);
            out.push('\n');
            out.push_str(&append(&dep, seen)?);
        }
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_dependency_is_defined() {
        for (name, text) in DEFINITIONS {
            let package = name.split('/').next().unwrap();
            for dep in dependencies(text, package) {
                assert!(msg_text(&dep).is_some(), "{name} needs {dep}");
            }
        }
    }

    #[test]
    fn path_carries_its_dependencies_once_in_rosbag2_order() {
        let text = full_text("nav_msgs/msg/Path").unwrap();
        let heads: Vec<&str> = text
            .lines()
            .filter_map(|l| l.strip_prefix("MSG: "))
            .collect();
        assert_eq!(
            heads,
            [
                "geometry_msgs/PoseStamped",
                "geometry_msgs/Pose",
                "geometry_msgs/Point",
                "geometry_msgs/Quaternion",
                "std_msgs/Header",
                "builtin_interfaces/Time",
            ]
        );
        assert!(text.starts_with("# An array of poses"));
        let sep = format!("\n\n{}\nMSG: geometry_msgs/PoseStamped\n", "=".repeat(80));
        assert!(text.contains(&sep), "{text}");
    }

    #[test]
    fn a_type_without_a_package_is_of_its_own_package() {
        let deps = dependencies(
            msg_text("geographic_msgs/GeoPose").unwrap(),
            "geographic_msgs",
        );
        let deps: Vec<&str> = deps.iter().map(String::as_str).collect();
        assert_eq!(
            deps,
            ["geographic_msgs/GeoPoint", "geometry_msgs/Quaternion"]
        );
        assert!(full_text("sensor_msgs/msg/NavSatFix").is_none());
    }
}
