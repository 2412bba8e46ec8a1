//! A rosbag2 bag: a directory with `metadata.yaml` and one MCAP file, as `ros2 bag record`
//! writes with the `mcap` storage plugin.
//!
//! The MCAP file has the profile `ros2`; each topic is a channel with message encoding `cdr`
//! and a schema named by its type (`nav_msgs/msg/Path`) with encoding `ros2msg` holding the
//! complete definition ([`super::definitions::full_text`]); the channel's metadata holds
//! `offered_qos_profiles`, as rosbag2 puts it there. `metadata.yaml` is rosbag2's version 5
//! layout (what Humble writes, and what later releases read), with the storage identifier
//! `mcap`, serialization format `cdr`, each topic's type, QoS and message count, and the
//! file's name, time and count.
//!
//! Every topic is offered as a latched topic (reliable, transient local, keep last 1), as a
//! map server publishes a map and as `/tf_static` must be: a node that subscribes after the
//! player started still gets the one message.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::Path;

use ::mcap::records::MessageHeader;
use ::mcap::write::WriteOptions;
use ::mcap::{Compression, McapError};

use super::definitions::full_text;

/// The QoS profile of every topic, in rosbag2's `offered_qos_profiles` YAML (version 5
/// enums: history 1 keep last, reliability 1 reliable, durability 1 transient local,
/// liveliness 1 automatic; durations infinite).
pub const LATCHED_QOS: &str = "- history: 1\n  depth: 1\n  reliability: 1\n  durability: 1\n  deadline:\n    sec: 9223372036\n    nsec: 854775807\n  lifespan:\n    sec: 9223372036\n    nsec: 854775807\n  liveliness: 1\n  liveliness_lease_duration:\n    sec: 9223372036\n    nsec: 854775807\n  avoid_ros_namespace_conventions: false";

/// One topic of the bag and its messages (CDR, encapsulation header included).
#[derive(Debug, Clone, PartialEq)]
pub struct Topic {
    /// The topic's name, `/route`.
    pub name: String,
    /// Its type, `nav_msgs/msg/Path`.
    pub type_name: &'static str,
    /// The serialised messages.
    pub messages: Vec<Vec<u8>>,
}

/// The MCAP file's name in a bag named `bag`: `bag_0.mcap`, any character other than a
/// letter, digit, `-`, `_` or `.` replaced by `_`.
pub fn mcap_name(bag: &str) -> String {
    let clean: String = bag
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "-_.".contains(c) {
                c
            } else {
                '_'
            }
        })
        .collect();
    format!("{}_0.mcap", clean.trim_start_matches('.'))
}

fn mcap_error(e: McapError) -> io::Error {
    match e {
        McapError::Io(e) => e,
        other => io::Error::other(other),
    }
}

/// Writes `topics` into `dir` (which exists): the MCAP file named for `bag` and
/// `metadata.yaml`, every message logged at `time_ns` (nanoseconds since the epoch).
///
/// # Errors
/// [`io::ErrorKind::InvalidInput`] for a type without a definition of ours or more than
/// 65 535 topics; any I/O error.
pub fn write_bag(dir: &Path, bag: &str, topics: &[Topic], time_ns: u64) -> io::Result<()> {
    let file_name = mcap_name(bag);
    let file = File::create(dir.join(&file_name))?;
    let mut w = WriteOptions::new()
        .compression(Some(Compression::Zstd))
        .profile("ros2")
        .library(concat!("encroute ", env!("CARGO_PKG_VERSION")))
        .create(BufWriter::new(&file))
        .map_err(mcap_error)?;
    let qos = BTreeMap::from([("offered_qos_profiles".to_string(), LATCHED_QOS.to_string())]);
    for topic in topics {
        let definition = full_text(topic.type_name).ok_or_else(|| {
            super::super::invalid(format!("no message definition for {}", topic.type_name))
        })?;
        let schema = w
            .add_schema(topic.type_name, "ros2msg", definition.as_bytes())
            .map_err(mcap_error)?;
        let channel = w
            .add_channel(schema, &topic.name, "cdr", &qos)
            .map_err(mcap_error)?;
        for (i, msg) in topic.messages.iter().enumerate() {
            let header = MessageHeader {
                channel_id: channel,
                sequence: u32::try_from(i).unwrap_or(u32::MAX),
                log_time: time_ns,
                publish_time: time_ns,
            };
            w.write_to_known_channel(&header, msg).map_err(mcap_error)?;
        }
    }
    w.finish().map_err(mcap_error)?;
    drop(w);
    file.sync_all()?;
    let mut yaml = BufWriter::new(File::create(dir.join("metadata.yaml"))?);
    yaml.write_all(metadata_yaml(&file_name, topics, time_ns).as_bytes())?;
    yaml.flush()?;
    yaml.get_ref().sync_all()
}

/// A YAML double-quoted string.
fn quoted(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            c if c.is_control() => out.push_str(&format!("\\u{:04x}", u32::from(c))),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// rosbag2's `metadata.yaml` (version 5) for a bag of one file (see the [module docs](self)).
pub fn metadata_yaml(file_name: &str, topics: &[Topic], time_ns: u64) -> String {
    let count: usize = topics.iter().map(|t| t.messages.len()).sum();
    let mut y =
        String::from("rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: mcap\n");
    y.push_str("  duration:\n    nanoseconds: 0\n");
    y.push_str(&format!(
        "  starting_time:\n    nanoseconds_since_epoch: {time_ns}\n"
    ));
    y.push_str(&format!(
        "  message_count: {count}\n  topics_with_message_count:\n"
    ));
    for t in topics {
        y.push_str(&format!(
            "    - topic_metadata:\n        name: {}\n        type: {}\n        serialization_format: cdr\n        offered_qos_profiles: {}\n      message_count: {}\n",
            quoted(&t.name),
            t.type_name,
            quoted(LATCHED_QOS),
            t.messages.len()
        ));
    }
    y.push_str("  compression_format: \"\"\n  compression_mode: \"\"\n");
    y.push_str(&format!(
        "  relative_file_paths:\n    - {}\n",
        quoted(file_name)
    ));
    y.push_str(&format!(
        "  files:\n    - path: {}\n      starting_time:\n        nanoseconds_since_epoch: {time_ns}\n      duration:\n        nanoseconds: 0\n      message_count: {count}\n",
        quoted(file_name)
    ));
    y
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_names_follow_the_bag() {
        assert_eq!(mcap_name("bay"), "bay_0.mcap");
        assert_eq!(mcap_name("my bag:1"), "my_bag_1_0.mcap");
        assert_eq!(mcap_name(".bay.x"), "bay.x_0.mcap");
    }

    #[test]
    fn metadata_counts_messages_per_topic() {
        let topics = [
            Topic {
                name: "/route".into(),
                type_name: "nav_msgs/msg/Path",
                messages: vec![vec![0, 1, 0, 0]],
            },
            Topic {
                name: "/tf_static".into(),
                type_name: "tf2_msgs/msg/TFMessage",
                messages: vec![vec![0, 1, 0, 0]; 2],
            },
        ];
        let y = metadata_yaml("bay_0.mcap", &topics, 42);
        assert!(y.contains("  message_count: 3\n"), "{y}");
        assert!(
            y.contains("name: \"/tf_static\"\n        type: tf2_msgs/msg/TFMessage\n"),
            "{y}"
        );
        assert!(y.contains("durability: 1\\n"), "{y}");
        assert!(y.contains("nanoseconds_since_epoch: 42\n"), "{y}");
        assert_eq!(quoted("a\"b\\"), "\"a\\\"b\\\\\"");
    }

    #[test]
    fn an_unknown_type_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let topics = [Topic {
            name: "/fix".into(),
            type_name: "sensor_msgs/msg/NavSatFix",
            messages: vec![],
        }];
        let e = write_bag(dir.path(), "b", &topics, 0).unwrap_err();
        assert!(e.to_string().contains("sensor_msgs/msg/NavSatFix"), "{e}");
    }
}
