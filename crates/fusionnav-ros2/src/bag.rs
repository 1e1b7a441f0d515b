//! rosbag2 recording: a bag directory with `metadata.yaml` and one MCAP file, as `ros2 bag
//! record -s mcap` writes it, so that `ros2 bag play`, `ros2 bag info` and Foxglove open it.
//!
//! The MCAP file has the `ros2` profile; each type's schema is its `ros2msg` definition with
//! its dependencies ([`RosMsg::schema`]); each topic a channel with message encoding `cdr` and
//! the channel metadata rosbag2 writes (`offered_qos_profiles`, `topic_type_hash`); each
//! message its CDR bytes (encapsulation header included) with log and publish time = the
//! stamp given (simulated time for a simulated episode). The directory must not exist: a bag
//! is never overwritten.
//!
//! ```
//! use fusionnav_ros2::bag::BagWriter;
//! use fusionnav_ros2::msg::std_msgs::UInt32;
//! use fusionnav_ros2::qos::Topic;
//! let dir = std::env::temp_dir().join(format!("doc-bag-{}", std::process::id()));
//! let mut bag = BagWriter::create(&dir).unwrap();
//! let ch = bag.add_topic::<UInt32>("/count", Topic::Collisions.qos()).unwrap();
//! bag.write(ch, 1_000_000, &UInt32 { data: 7 }).unwrap();
//! let summary = bag.finish().unwrap();
//! assert_eq!(summary.message_count, 1);
//! let meta = std::fs::read_to_string(dir.join("metadata.yaml")).unwrap();
//! assert!(meta.contains("storage_identifier: mcap") && meta.contains("type: std_msgs/msg/UInt32"));
//! assert!(BagWriter::create(&dir).is_err()); // never overwritten
//! # std::fs::remove_dir_all(&dir).unwrap();
//! ```

use crate::msg::RosMsg;
use crate::qos::Qos;
use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

/// Why a bag cannot be written.
#[derive(Debug, thiserror::Error)]
pub enum BagError {
    /// The directory exists already.
    #[error(
        "{0} exists already: a bag is never overwritten (remove it or choose another directory)"
    )]
    Exists(PathBuf),
    /// A file cannot be created or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The MCAP writer failed.
    #[error("{path}: MCAP: {source}")]
    Mcap {
        /// The file.
        path: PathBuf,
        /// Why.
        source: mcap::McapError,
    },
    /// A message does not serialize.
    #[error("topic {topic}: {source}")]
    Cdr {
        /// The topic.
        topic: String,
        /// Why.
        source: crate::msg::CdrError,
    },
    /// A channel id this writer did not give.
    #[error("no topic with channel id {0}")]
    UnknownChannel(u16),
}

/// A topic of the bag: its name, type, QoS and count so far.
#[derive(Clone, Debug, PartialEq)]
pub struct BagTopic {
    /// Topic name.
    pub name: String,
    /// Type, `package/msg/Name`.
    pub type_name: String,
    /// The QoS it was offered with.
    pub qos: Qos,
    /// Messages written.
    pub count: u64,
}

/// What a finished bag holds.
#[derive(Clone, Debug, PartialEq)]
pub struct BagSummary {
    /// Messages written.
    pub message_count: u64,
    /// The topics, in the order added.
    pub topics: Vec<BagTopic>,
    /// The first and last stamps, ns.
    pub start_ns: u64,
    /// The last stamp, ns.
    pub end_ns: u64,
}

/// Writes one rosbag2 directory (see the [module docs](self)).
pub struct BagWriter {
    dir: PathBuf,
    file_name: String,
    mcap: mcap::Writer<BufWriter<File>>,
    schemas: BTreeMap<String, u16>,
    topics: BTreeMap<u16, (BagTopic, u32)>,
    start: Option<u64>,
    end: u64,
}

impl BagWriter {
    /// Creates the directory `dir` (it must not exist) and its MCAP file.
    pub fn create(dir: &Path) -> Result<Self, BagError> {
        if dir.exists() {
            return Err(BagError::Exists(dir.to_path_buf()));
        }
        let io = |path: &Path| {
            let path = path.to_path_buf();
            move |source| BagError::Io { path, source }
        };
        std::fs::create_dir_all(dir).map_err(io(dir))?;
        let stem = dir
            .file_name()
            .map(|s| s.to_string_lossy().into_owned())
            .filter(|s| !s.is_empty())
            .unwrap_or_else(|| "bag".into());
        let file_name = format!("{stem}_0.mcap");
        let path = dir.join(&file_name);
        let file = File::create(&path).map_err(io(&path))?;
        let mcap = mcap::WriteOptions::new()
            .profile("ros2")
            .library(concat!("fusionnav-ros2 ", env!("CARGO_PKG_VERSION")))
            .create(BufWriter::new(file))
            .map_err(|source| BagError::Mcap {
                path: path.clone(),
                source,
            })?;
        Ok(Self {
            dir: dir.to_path_buf(),
            file_name,
            mcap,
            schemas: BTreeMap::new(),
            topics: BTreeMap::new(),
            start: None,
            end: 0,
        })
    }

    fn mcap_err(&self) -> impl FnOnce(mcap::McapError) -> BagError {
        let path = self.dir.join(&self.file_name);
        move |source| BagError::Mcap { path, source }
    }

    /// Adds a topic of type `M` offered with `qos`; returns its channel id.
    pub fn add_topic<M: RosMsg>(&mut self, name: &str, qos: Qos) -> Result<u16, BagError> {
        let type_name = M::type_name();
        let schema = match self.schemas.get(&type_name) {
            Some(&id) => id,
            None => {
                let err = self.mcap_err();
                let id = self
                    .mcap
                    .add_schema(&type_name, "ros2msg", M::schema().as_bytes())
                    .map_err(err)?;
                self.schemas.insert(type_name.clone(), id);
                id
            }
        };
        let metadata = BTreeMap::from([
            ("offered_qos_profiles".to_string(), qos.rosbag2_yaml()),
            ("topic_type_hash".to_string(), String::new()),
        ]);
        let err = self.mcap_err();
        let id = self
            .mcap
            .add_channel(schema, name, "cdr", &metadata)
            .map_err(err)?;
        self.topics.insert(
            id,
            (
                BagTopic {
                    name: name.to_string(),
                    type_name,
                    qos,
                    count: 0,
                },
                0,
            ),
        );
        Ok(id)
    }

    /// Writes `msg` on channel `channel` at `stamp_ns` (log and publish time).
    pub fn write<M: RosMsg>(
        &mut self,
        channel: u16,
        stamp_ns: u64,
        msg: &M,
    ) -> Result<(), BagError> {
        let Some((topic, seq)) = self.topics.get_mut(&channel) else {
            return Err(BagError::UnknownChannel(channel));
        };
        let data = crate::msg::to_cdr(msg).map_err(|source| BagError::Cdr {
            topic: topic.name.clone(),
            source,
        })?;
        *seq += 1;
        topic.count += 1;
        let header = mcap::records::MessageHeader {
            channel_id: channel,
            sequence: *seq,
            log_time: stamp_ns,
            publish_time: stamp_ns,
        };
        self.start = Some(self.start.map_or(stamp_ns, |s| s.min(stamp_ns)));
        self.end = self.end.max(stamp_ns);
        let err = self.mcap_err();
        self.mcap
            .write_to_known_channel(&header, &data)
            .map_err(err)
    }

    /// Finishes the MCAP file and writes `metadata.yaml`.
    pub fn finish(mut self) -> Result<BagSummary, BagError> {
        let err = self.mcap_err();
        self.mcap.finish().map_err(err)?;
        let topics: Vec<BagTopic> = self.topics.values().map(|(t, _)| t.clone()).collect();
        let summary = BagSummary {
            message_count: topics.iter().map(|t| t.count).sum(),
            topics,
            start_ns: self.start.unwrap_or(0),
            end_ns: self.end,
        };
        let path = self.dir.join("metadata.yaml");
        std::fs::write(&path, metadata_yaml(&summary, &self.file_name))
            .map_err(|source| BagError::Io { path, source })?;
        Ok(summary)
    }
}

/// Indents every line of `text` by `n` spaces.
fn indent(text: &str, n: usize) -> String {
    let pad = " ".repeat(n);
    text.lines()
        .map(|l| format!("{pad}{l}\n"))
        .collect::<String>()
}

/// rosbag2's `metadata.yaml` (version 9, Jazzy) of a finished bag.
fn metadata_yaml(s: &BagSummary, file: &str) -> String {
    let duration = s.end_ns.saturating_sub(s.start_ns);
    let mut y =
        String::from("rosbag2_bagfile_information:\n  version: 9\n  storage_identifier: mcap\n");
    y.push_str(&format!(
        "  duration:\n    nanoseconds: {duration}\n  starting_time:\n    nanoseconds_since_epoch: {}\n  message_count: {}\n  topics_with_message_count:\n",
        s.start_ns, s.message_count
    ));
    for t in &s.topics {
        // offered_qos_profiles is a YAML document inside a string, as rosbag2 writes it.
        let qos = t.qos.rosbag2_yaml();
        y.push_str(&format!(
            "    - topic_metadata:\n        name: {}\n        type: {}\n        serialization_format: cdr\n        offered_qos_profiles: |\n{}        type_description_hash: \"\"\n      message_count: {}\n",
            t.name,
            t.type_name,
            indent(&qos, 10),
            t.count
        ));
    }
    y.push_str(&format!(
        "  compression_format: \"\"\n  compression_mode: \"\"\n  relative_file_paths:\n    - {file}\n  files:\n    - path: {file}\n      starting_time:\n        nanoseconds_since_epoch: {}\n      duration:\n        nanoseconds: {duration}\n      message_count: {}\n  custom_data: ~\n  ros_distro: jazzy\n",
        s.start_ns, s.message_count
    ));
    y
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::msg::{geometry_msgs::Twist, nav_msgs::Path as PathMsg};
    use crate::qos::Topic;

    #[test]
    fn the_bag_reads_back_with_the_mcap_reader() {
        let dir = std::env::temp_dir().join(format!("fusionnav-bag-test-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let mut bag = BagWriter::create(&dir).unwrap();
        let cmd = bag
            .add_topic::<Twist>("/cmd_vel", Topic::CmdVel.qos())
            .unwrap();
        let plan = bag
            .add_topic::<PathMsg>("/plan", Topic::Plan.qos())
            .unwrap();
        let mut t = Twist::default();
        for i in 0..5u64 {
            t.linear.x = i as f64 * 0.1;
            bag.write(cmd, 1_000 + i * 100_000_000, &t).unwrap();
        }
        bag.write(plan, 2_000, &PathMsg::default()).unwrap();
        assert!(matches!(
            bag.write(99, 0, &t),
            Err(BagError::UnknownChannel(99))
        ));
        let s = bag.finish().unwrap();
        assert_eq!(
            (s.message_count, s.start_ns, s.end_ns),
            (6, 1_000, 400_001_000)
        );
        let bytes = std::fs::read(dir.join(format!(
            "{}_0.mcap",
            dir.file_name().unwrap().to_string_lossy()
        )))
        .unwrap();
        let mut n = 0;
        for m in mcap::MessageStream::new(&bytes).unwrap() {
            let m = m.unwrap();
            let schema = m.channel.schema.as_ref().unwrap();
            assert_eq!(schema.encoding, "ros2msg");
            assert_eq!(m.channel.message_encoding, "cdr");
            if m.channel.topic == "/cmd_vel" {
                assert_eq!(schema.name, "geometry_msgs/msg/Twist");
                let tw: Twist = crate::msg::from_cdr(&m.data).unwrap();
                assert_eq!(tw.linear.x, (m.sequence - 1) as f64 * 0.1);
                assert!(m.channel.metadata["offered_qos_profiles"].contains("depth: 10"));
            }
            n += 1;
        }
        assert_eq!(n, 6);
        let meta = std::fs::read_to_string(dir.join("metadata.yaml")).unwrap();
        let docs = yaml_rust2::YamlLoader::load_from_str(&meta).unwrap();
        let info = &docs[0]["rosbag2_bagfile_information"];
        assert_eq!(info["message_count"].as_i64(), Some(6));
        let topics = info["topics_with_message_count"].as_vec().unwrap();
        assert_eq!(topics[1]["topic_metadata"]["name"].as_str(), Some("/plan"));
        assert_eq!(topics[0]["message_count"].as_i64(), Some(5));
        let qos = topics[1]["topic_metadata"]["offered_qos_profiles"]
            .as_str()
            .unwrap();
        let q = yaml_rust2::YamlLoader::load_from_str(qos).unwrap();
        assert_eq!(q[0][0]["durability"].as_str(), Some("transient_local"));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
