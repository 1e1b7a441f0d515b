//! The ROS 2 (Jazzy) message types the nodes and the bags use, defined once with serde.
//!
//! Each struct has the fields of its `.msg` definition in order, with the ROS 2 types
//! (`int32` as `i32`, `float32[]` as `Vec<f32>`, `float64[36]` as [`Covariance`], nested types
//! as their structs), so that serializing one with CDR (little endian, after the 4-byte
//! encapsulation header) gives exactly the bytes an `rclcpp` node puts on the wire and
//! `ros2 bag` writes ([`to_cdr`], [`from_cdr`]). [`RosMsg`] gives each type its ROS name, its
//! DDS name (`nav_msgs::msg::dds_::OccupancyGrid_`) and its `ros2msg` definition with the
//! definitions it depends on, as rosbag2's MCAP storage writes schemas.
//!
//! ```
//! use fusionnav_ros2::msg::{builtin_interfaces::Time, from_cdr, std_msgs::Header, to_cdr, RosMsg};
//! let h = Header { stamp: Time { sec: 3, nanosec: 5 }, frame_id: "map".into() };
//! let bytes = to_cdr(&h).unwrap();
//! // encapsulation (CDR little endian), sec, nanosec, string length 4, "map\0"
//! assert_eq!(bytes, [0, 1, 0, 0, 3, 0, 0, 0, 5, 0, 0, 0, 4, 0, 0, 0, b'm', b'a', b'p', 0]);
//! assert_eq!(from_cdr::<Header>(&bytes).unwrap(), h);
//! assert_eq!(Header::dds_type_name(), "std_msgs::msg::dds_::Header_");
//! ```

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

/// A ROS 2 message type: its names and its definition.
pub trait RosMsg: Serialize + DeserializeOwned + Clone {
    /// The package, e.g. `nav_msgs`.
    const PACKAGE: &'static str;
    /// The type's name, e.g. `OccupancyGrid`.
    const NAME: &'static str;
    /// The `.msg` text of this type (field lines only).
    const DEFINITION: &'static str;
    /// The types this definition uses, each once, in the order `ros2msg` schemas list them.
    fn dependencies() -> Vec<(&'static str, &'static str, &'static str)> {
        Vec::new()
    }

    /// `package/msg/Name`, as `ros2 topic info` and rosbag2 name a type.
    fn type_name() -> String {
        format!("{}/msg/{}", Self::PACKAGE, Self::NAME)
    }

    /// `package::msg::dds_::Name_`, the DDS type name.
    fn dds_type_name() -> String {
        format!("{}::msg::dds_::{}_", Self::PACKAGE, Self::NAME)
    }

    /// The `ros2msg` schema: this definition, then each dependency after a line of 80 `=` and
    /// `MSG: package/Name` (the layout of rosbag2's MCAP storage and Foxglove).
    fn schema() -> String {
        let mut s = Self::DEFINITION.to_string();
        for (pkg, name, def) in Self::dependencies() {
            s.push_str(&"=".repeat(80));
            s.push_str(&format!("\nMSG: {pkg}/{name}\n{def}"));
        }
        s
    }
}

/// Why bytes are not a message.
#[derive(Debug, thiserror::Error)]
pub enum CdrError {
    /// Fewer than the 4 bytes of the encapsulation header.
    #[error("CDR data of {0} bytes has no encapsulation header")]
    Short(usize),
    /// An encapsulation other than CDR little or big endian.
    #[error("unsupported CDR encapsulation {0:#06x}")]
    Encapsulation(u16),
    /// The payload does not decode.
    #[error("CDR: {0}")]
    Cdr(#[from] cdr_encoding::Error),
}

/// The CDR bytes of a message: the encapsulation header of CDR little endian, then the payload.
pub fn to_cdr<M: Serialize>(msg: &M) -> Result<Vec<u8>, CdrError> {
    let payload = cdr_encoding::to_vec::<M, byteorder::LittleEndian>(msg)?;
    let mut out = Vec::with_capacity(payload.len() + 4);
    out.extend_from_slice(&[0, 1, 0, 0]);
    out.extend_from_slice(&payload);
    Ok(out)
}

/// A message from its CDR bytes (encapsulation header, little or big endian payload).
pub fn from_cdr<M: DeserializeOwned>(bytes: &[u8]) -> Result<M, CdrError> {
    if bytes.len() < 4 {
        return Err(CdrError::Short(bytes.len()));
    }
    let kind = u16::from_be_bytes([bytes[0], bytes[1]]);
    let payload = &bytes[4..];
    let (m, _) = match kind {
        0x0001 => cdr_encoding::from_bytes::<M, byteorder::LittleEndian>(payload)?,
        0x0000 => cdr_encoding::from_bytes::<M, byteorder::BigEndian>(payload)?,
        other => return Err(CdrError::Encapsulation(other)),
    };
    Ok(m)
}

macro_rules! ros_msg {
    ($t:ty, $pkg:literal, $name:literal, $def:expr, [$($dep:ty),*]) => {
        impl RosMsg for $t {
            const PACKAGE: &'static str = $pkg;
            const NAME: &'static str = $name;
            const DEFINITION: &'static str = $def;
            fn dependencies() -> Vec<(&'static str, &'static str, &'static str)> {
                vec![$((<$dep>::PACKAGE, <$dep>::NAME, <$dep>::DEFINITION)),*]
            }
        }
    };
}

/// `builtin_interfaces`.
pub mod builtin_interfaces {
    use super::*;

    /// `builtin_interfaces/Time`.
    #[derive(
        Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize,
    )]
    pub struct Time {
        /// Seconds.
        pub sec: i32,
        /// Nanoseconds, `0..1e9`.
        pub nanosec: u32,
    }

    impl Time {
        /// The time of `nanos` nanoseconds (clamped to what the message can hold).
        pub fn from_nanos(nanos: i64) -> Self {
            let sec = nanos.div_euclid(1_000_000_000);
            let nanosec = nanos.rem_euclid(1_000_000_000) as u32;
            match i32::try_from(sec) {
                Ok(sec) => Self { sec, nanosec },
                Err(_) if sec < 0 => Self {
                    sec: i32::MIN,
                    nanosec: 0,
                },
                Err(_) => Self {
                    sec: i32::MAX,
                    nanosec: 999_999_999,
                },
            }
        }

        /// The time of `s` seconds (non-finite or negative: zero).
        pub fn from_secs_f64(s: f64) -> Self {
            if s.is_finite() && s > 0.0 {
                Self::from_nanos((s * 1e9).round().min(i64::MAX as f64) as i64)
            } else {
                Self::default()
            }
        }

        /// Nanoseconds.
        pub fn nanos(&self) -> i64 {
            self.sec as i64 * 1_000_000_000 + self.nanosec as i64
        }

        /// Seconds.
        pub fn secs_f64(&self) -> f64 {
            self.sec as f64 + self.nanosec as f64 * 1e-9
        }
    }
    ros_msg!(
        Time,
        "builtin_interfaces",
        "Time",
        "int32 sec\nuint32 nanosec\n",
        []
    );

    /// `builtin_interfaces/Duration`.
    #[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
    pub struct Duration {
        /// Seconds.
        pub sec: i32,
        /// Nanoseconds.
        pub nanosec: u32,
    }
    ros_msg!(
        Duration,
        "builtin_interfaces",
        "Duration",
        "int32 sec\nuint32 nanosec\n",
        []
    );
}

/// `std_msgs`.
pub mod std_msgs {
    use super::builtin_interfaces::Time;
    use super::*;

    /// `std_msgs/Header`.
    #[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
    pub struct Header {
        /// Stamp.
        pub stamp: Time,
        /// Frame.
        pub frame_id: String,
    }
    ros_msg!(
        Header,
        "std_msgs",
        "Header",
        "builtin_interfaces/Time stamp\nstring frame_id\n",
        [Time]
    );

    /// `std_msgs/UInt32`.
    #[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
    pub struct UInt32 {
        /// The value.
        pub data: u32,
    }
    ros_msg!(UInt32, "std_msgs", "UInt32", "uint32 data\n", []);

    /// `std_msgs/ColorRGBA`.
    #[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
    pub struct ColorRGBA {
        /// Red, 0..1.
        pub r: f32,
        /// Green, 0..1.
        pub g: f32,
        /// Blue, 0..1.
        pub b: f32,
        /// Opacity, 0..1.
        pub a: f32,
    }
    ros_msg!(
        ColorRGBA,
        "std_msgs",
        "ColorRGBA",
        "float32 r\nfloat32 g\nfloat32 b\nfloat32 a\n",
        []
    );
}

/// `rosgraph_msgs`.
pub mod rosgraph_msgs {
    use super::builtin_interfaces::Time;
    use super::*;

    /// `rosgraph_msgs/Clock`: the simulated time on `/clock`.
    #[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
    pub struct Clock {
        /// The time.
        pub clock: Time,
    }
    ros_msg!(
        Clock,
        "rosgraph_msgs",
        "Clock",
        "builtin_interfaces/Time clock\n",
        [Time]
    );
}

/// `float64[36]`: a 6x6 covariance, row-major (serde derives stop at 32 elements).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Covariance(pub [f64; 36]);

impl Default for Covariance {
    fn default() -> Self {
        Self([0.0; 36])
    }
}

impl Serialize for Covariance {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeTuple;
        let mut t = s.serialize_tuple(36)?;
        for v in &self.0 {
            t.serialize_element(v)?;
        }
        t.end()
    }
}

impl<'de> Deserialize<'de> for Covariance {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = Covariance;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("36 float64 values")
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                mut seq: A,
            ) -> Result<Covariance, A::Error> {
                let mut out = [0.0; 36];
                for (i, slot) in out.iter_mut().enumerate() {
                    *slot = seq
                        .next_element()?
                        .ok_or_else(|| serde::de::Error::invalid_length(i, &self))?;
                }
                Ok(Covariance(out))
            }
        }
        d.deserialize_tuple(36, V)
    }
}

/// `geometry_msgs`.
pub mod geometry_msgs {
    use super::std_msgs::Header;
    use super::*;

    /// `geometry_msgs/Point`.
    #[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
    pub struct Point {
        /// x, m.
        pub x: f64,
        /// y, m.
        pub y: f64,
        /// z, m.
        pub z: f64,
    }
    ros_msg!(
        Point,
        "geometry_msgs",
        "Point",
        "float64 x\nfloat64 y\nfloat64 z\n",
        []
    );

    /// `geometry_msgs/Vector3`.
    #[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
    pub struct Vector3 {
        /// x.
        pub x: f64,
        /// y.
        pub y: f64,
        /// z.
        pub z: f64,
    }
    ros_msg!(
        Vector3,
        "geometry_msgs",
        "Vector3",
        "float64 x\nfloat64 y\nfloat64 z\n",
        []
    );

    /// `geometry_msgs/Quaternion` (the message's default is the identity).
    #[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
    pub struct Quaternion {
        /// x.
        pub x: f64,
        /// y.
        pub y: f64,
        /// z.
        pub z: f64,
        /// w.
        pub w: f64,
    }
    impl Default for Quaternion {
        fn default() -> Self {
            Self {
                x: 0.0,
                y: 0.0,
                z: 0.0,
                w: 1.0,
            }
        }
    }
    ros_msg!(
        Quaternion,
        "geometry_msgs",
        "Quaternion",
        "float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n",
        []
    );

    /// `geometry_msgs/Pose`.
    #[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
    pub struct Pose {
        /// Position.
        pub position: Point,
        /// Orientation.
        pub orientation: Quaternion,
    }
    ros_msg!(
        Pose,
        "geometry_msgs",
        "Pose",
        "Point position\nQuaternion orientation\n",
        [Point, Quaternion]
    );

    /// `geometry_msgs/PoseStamped`: what RViz2's "2D Goal Pose" sends on `/goal_pose`.
    #[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
    pub struct PoseStamped {
        /// Header.
        pub header: Header,
        /// Pose.
        pub pose: Pose,
    }
    ros_msg!(
        PoseStamped,
        "geometry_msgs",
        "PoseStamped",
        "std_msgs/Header header\nPose pose\n",
        [Header, builtin_interfaces::Time, Pose, Point, Quaternion]
    );

    /// `geometry_msgs/Twist`.
    #[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
    pub struct Twist {
        /// Linear velocity, m/s.
        pub linear: Vector3,
        /// Angular velocity, rad/s.
        pub angular: Vector3,
    }
    ros_msg!(
        Twist,
        "geometry_msgs",
        "Twist",
        "Vector3 linear\nVector3 angular\n",
        [Vector3]
    );

    /// `geometry_msgs/PoseWithCovariance`.
    #[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
    pub struct PoseWithCovariance {
        /// Pose.
        pub pose: Pose,
        /// Covariance.
        pub covariance: Covariance,
    }
    ros_msg!(
        PoseWithCovariance,
        "geometry_msgs",
        "PoseWithCovariance",
        "Pose pose\nfloat64[36] covariance\n",
        [Pose, Point, Quaternion]
    );

    /// `geometry_msgs/TwistWithCovariance`.
    #[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
    pub struct TwistWithCovariance {
        /// Twist.
        pub twist: Twist,
        /// Covariance.
        pub covariance: Covariance,
    }
    ros_msg!(
        TwistWithCovariance,
        "geometry_msgs",
        "TwistWithCovariance",
        "Twist twist\nfloat64[36] covariance\n",
        [Twist, Vector3]
    );

    /// `geometry_msgs/Transform`.
    #[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
    pub struct Transform {
        /// Translation, m.
        pub translation: Vector3,
        /// Rotation.
        pub rotation: Quaternion,
    }
    ros_msg!(
        Transform,
        "geometry_msgs",
        "Transform",
        "Vector3 translation\nQuaternion rotation\n",
        [Vector3, Quaternion]
    );

    /// `geometry_msgs/TransformStamped`.
    #[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
    pub struct TransformStamped {
        /// Header (the parent frame).
        pub header: Header,
        /// The child frame.
        pub child_frame_id: String,
        /// The transform.
        pub transform: Transform,
    }
    ros_msg!(
        TransformStamped,
        "geometry_msgs",
        "TransformStamped",
        "std_msgs/Header header\nstring child_frame_id\nTransform transform\n",
        [
            Header,
            builtin_interfaces::Time,
            Transform,
            Vector3,
            Quaternion
        ]
    );
}

/// `tf2_msgs`.
pub mod tf2_msgs {
    use super::geometry_msgs::{Quaternion, Transform, TransformStamped, Vector3};
    use super::std_msgs::Header;
    use super::*;

    /// `tf2_msgs/TFMessage`, on `/tf`.
    #[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
    pub struct TFMessage {
        /// The transforms.
        pub transforms: Vec<TransformStamped>,
    }
    ros_msg!(
        TFMessage,
        "tf2_msgs",
        "TFMessage",
        "geometry_msgs/TransformStamped[] transforms\n",
        [
            TransformStamped,
            Header,
            builtin_interfaces::Time,
            Transform,
            Vector3,
            Quaternion
        ]
    );
}

/// `nav_msgs`.
pub mod nav_msgs {
    use super::builtin_interfaces::Time;
    use super::geometry_msgs::*;
    use super::std_msgs::Header;
    use super::*;

    /// `nav_msgs/MapMetaData`.
    #[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
    pub struct MapMetaData {
        /// When the map was loaded.
        pub map_load_time: Time,
        /// m/cell.
        pub resolution: f32,
        /// Cells.
        pub width: u32,
        /// Cells.
        pub height: u32,
        /// Pose of the corner of cell (0, 0).
        pub origin: Pose,
    }
    ros_msg!(
        MapMetaData,
        "nav_msgs",
        "MapMetaData",
        "builtin_interfaces/Time map_load_time\nfloat32 resolution\nuint32 width\nuint32 height\ngeometry_msgs/Pose origin\n",
        [Time, Pose, Point, Quaternion]
    );

    /// `nav_msgs/OccupancyGrid`.
    #[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
    pub struct OccupancyGrid {
        /// Header.
        pub header: Header,
        /// Size, resolution, origin.
        pub info: MapMetaData,
        /// Row-major from cell (0, 0): -1 unknown, 0..=100 occupancy in percent.
        pub data: Vec<i8>,
    }
    ros_msg!(
        OccupancyGrid,
        "nav_msgs",
        "OccupancyGrid",
        "std_msgs/Header header\nMapMetaData info\nint8[] data\n",
        [Header, Time, MapMetaData, Pose, Point, Quaternion]
    );

    /// `nav_msgs/Odometry`.
    #[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
    pub struct Odometry {
        /// Header (the pose's frame).
        pub header: Header,
        /// The twist's frame.
        pub child_frame_id: String,
        /// Pose.
        pub pose: PoseWithCovariance,
        /// Twist.
        pub twist: TwistWithCovariance,
    }
    ros_msg!(
        Odometry,
        "nav_msgs",
        "Odometry",
        "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/PoseWithCovariance pose\ngeometry_msgs/TwistWithCovariance twist\n",
        [
            Header,
            Time,
            PoseWithCovariance,
            Pose,
            Point,
            Quaternion,
            TwistWithCovariance,
            Twist,
            Vector3
        ]
    );

    /// `nav_msgs/Path`.
    #[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
    pub struct Path {
        /// Header.
        pub header: Header,
        /// The poses.
        pub poses: Vec<PoseStamped>,
    }
    ros_msg!(
        Path,
        "nav_msgs",
        "Path",
        "std_msgs/Header header\ngeometry_msgs/PoseStamped[] poses\n",
        [Header, Time, PoseStamped, Pose, Point, Quaternion]
    );
}

/// `sensor_msgs`.
pub mod sensor_msgs {
    use super::builtin_interfaces::Time;
    use super::std_msgs::Header;
    use super::*;

    /// `sensor_msgs/LaserScan`.
    #[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
    pub struct LaserScan {
        /// Header (the laser's frame).
        pub header: Header,
        /// First beam's angle, rad.
        pub angle_min: f32,
        /// Last beam's angle, rad.
        pub angle_max: f32,
        /// Between beams, rad.
        pub angle_increment: f32,
        /// Between measurements, s.
        pub time_increment: f32,
        /// Between scans, s.
        pub scan_time: f32,
        /// Minimum valid range, m.
        pub range_min: f32,
        /// Maximum valid range, m.
        pub range_max: f32,
        /// Ranges, m (`+inf`: no return).
        pub ranges: Vec<f32>,
        /// Intensities (may be empty).
        pub intensities: Vec<f32>,
    }
    ros_msg!(
        LaserScan,
        "sensor_msgs",
        "LaserScan",
        "std_msgs/Header header\nfloat32 angle_min\nfloat32 angle_max\nfloat32 angle_increment\nfloat32 time_increment\nfloat32 scan_time\nfloat32 range_min\nfloat32 range_max\nfloat32[] ranges\nfloat32[] intensities\n",
        [Header, Time]
    );

    /// `sensor_msgs/CompressedImage` (a field of `visualization_msgs/Marker`).
    #[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
    pub struct CompressedImage {
        /// Header.
        pub header: Header,
        /// Format.
        pub format: String,
        /// Bytes.
        pub data: Vec<u8>,
    }
    ros_msg!(
        CompressedImage,
        "sensor_msgs",
        "CompressedImage",
        "std_msgs/Header header\nstring format\nuint8[] data\n",
        [Header, Time]
    );
}

/// `visualization_msgs` (Jazzy's `Marker`, with texture and mesh file fields).
pub mod visualization_msgs {
    use super::builtin_interfaces::{Duration, Time};
    use super::geometry_msgs::{Point, Pose, Quaternion, Vector3};
    use super::sensor_msgs::CompressedImage;
    use super::std_msgs::{ColorRGBA, Header};
    use super::*;

    /// `visualization_msgs/UVCoordinate`.
    #[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
    pub struct UVCoordinate {
        /// u.
        pub u: f32,
        /// v.
        pub v: f32,
    }
    ros_msg!(
        UVCoordinate,
        "visualization_msgs",
        "UVCoordinate",
        "float32 u\nfloat32 v\n",
        []
    );

    /// `visualization_msgs/MeshFile`.
    #[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
    pub struct MeshFile {
        /// File name.
        pub filename: String,
        /// Bytes.
        pub data: Vec<u8>,
    }
    ros_msg!(
        MeshFile,
        "visualization_msgs",
        "MeshFile",
        "string filename\nuint8[] data\n",
        []
    );

    /// `visualization_msgs/Marker`.
    #[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
    pub struct Marker {
        /// Header.
        pub header: Header,
        /// Namespace.
        pub ns: String,
        /// Id within the namespace.
        pub id: i32,
        /// Shape ([`Marker::CYLINDER`], ...).
        #[serde(rename = "type")]
        pub kind: i32,
        /// [`Marker::ADD`], [`Marker::DELETE`], [`Marker::DELETEALL`].
        pub action: i32,
        /// Pose.
        pub pose: Pose,
        /// Size, m.
        pub scale: Vector3,
        /// Colour.
        pub color: ColorRGBA,
        /// How long it lasts (0 = forever).
        pub lifetime: Duration,
        /// Follows its frame.
        pub frame_locked: bool,
        /// Points (lists and strips).
        pub points: Vec<Point>,
        /// Per-point colours.
        pub colors: Vec<ColorRGBA>,
        /// Texture resource.
        pub texture_resource: String,
        /// Texture.
        pub texture: CompressedImage,
        /// Texture coordinates.
        pub uv_coordinates: Vec<UVCoordinate>,
        /// Text.
        pub text: String,
        /// Mesh resource.
        pub mesh_resource: String,
        /// Mesh file.
        pub mesh_file: MeshFile,
        /// Use the mesh's materials.
        pub mesh_use_embedded_materials: bool,
    }

    impl Marker {
        /// `type` of a cylinder.
        pub const CYLINDER: i32 = 3;
        /// `action`: add or modify.
        pub const ADD: i32 = 0;
        /// `action`: delete this marker.
        pub const DELETE: i32 = 2;
        /// `action`: delete all markers.
        pub const DELETEALL: i32 = 3;
    }

    ros_msg!(
        Marker,
        "visualization_msgs",
        "Marker",
        "int32 ARROW=0\nint32 CUBE=1\nint32 SPHERE=2\nint32 CYLINDER=3\nint32 LINE_STRIP=4\nint32 LINE_LIST=5\nint32 CUBE_LIST=6\nint32 SPHERE_LIST=7\nint32 POINTS=8\nint32 TEXT_VIEW_FACING=9\nint32 MESH_RESOURCE=10\nint32 TRIANGLE_LIST=11\nint32 ARROW_STRIP=12\nint32 ADD=0\nint32 MODIFY=0\nint32 DELETE=2\nint32 DELETEALL=3\nstd_msgs/Header header\nstring ns\nint32 id\nint32 type\nint32 action\ngeometry_msgs/Pose pose\ngeometry_msgs/Vector3 scale\nstd_msgs/ColorRGBA color\nbuiltin_interfaces/Duration lifetime\nbool frame_locked\ngeometry_msgs/Point[] points\nstd_msgs/ColorRGBA[] colors\nstring texture_resource\nsensor_msgs/CompressedImage texture\nUVCoordinate[] uv_coordinates\nstring text\nstring mesh_resource\nMeshFile mesh_file\nbool mesh_use_embedded_materials\n",
        [
            Header,
            Time,
            Pose,
            Point,
            Quaternion,
            Vector3,
            ColorRGBA,
            Duration,
            CompressedImage,
            UVCoordinate,
            MeshFile
        ]
    );

    /// `visualization_msgs/MarkerArray`.
    #[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
    pub struct MarkerArray {
        /// The markers.
        pub markers: Vec<Marker>,
    }
    ros_msg!(
        MarkerArray,
        "visualization_msgs",
        "MarkerArray",
        "Marker[] markers\n",
        [
            Marker,
            Header,
            Time,
            Pose,
            Point,
            Quaternion,
            Vector3,
            ColorRGBA,
            Duration,
            CompressedImage,
            UVCoordinate,
            MeshFile
        ]
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn schemas_name_every_dependency_once() {
        let s = nav_msgs::OccupancyGrid::schema();
        assert!(s.starts_with("std_msgs/Header header\n"));
        for dep in [
            "MSG: std_msgs/Header",
            "MSG: builtin_interfaces/Time",
            "MSG: nav_msgs/MapMetaData",
            "MSG: geometry_msgs/Pose",
            "MSG: geometry_msgs/Point",
            "MSG: geometry_msgs/Quaternion",
        ] {
            assert_eq!(s.matches(&format!("{dep}\n")).count(), 1, "{dep}");
        }
        assert_eq!(
            nav_msgs::OccupancyGrid::type_name(),
            "nav_msgs/msg/OccupancyGrid"
        );
        assert_eq!(
            geometry_msgs::PoseStamped::dds_type_name(),
            "geometry_msgs::msg::dds_::PoseStamped_"
        );
    }

    #[test]
    fn cdr_layouts_match_ros() {
        // Odometry: the covariance is 36 doubles with no length prefix.
        let o = nav_msgs::Odometry::default();
        let b = to_cdr(&o).unwrap();
        // header (4 + 4 + 4 + 1 "\0" -> pad to 16), child "" (4 + 1 -> 24 pad), then
        // pose: 7 doubles + 36, twist: 6 doubles + 36.
        assert_eq!(b.len() - 4, 24 + 8 * (7 + 36 + 6 + 36));
        assert_eq!(from_cdr::<nav_msgs::Odometry>(&b).unwrap(), o);
        let mut m = visualization_msgs::MarkerArray::default();
        m.markers.push(visualization_msgs::Marker {
            kind: visualization_msgs::Marker::CYLINDER,
            ..Default::default()
        });
        let b = to_cdr(&m).unwrap();
        assert_eq!(from_cdr::<visualization_msgs::MarkerArray>(&b).unwrap(), m);
        assert!(matches!(
            from_cdr::<std_msgs::UInt32>(&[0, 1]),
            Err(CdrError::Short(2))
        ));
        assert!(from_cdr::<std_msgs::Header>(&[0, 1, 0, 0, 9, 9]).is_err());
    }

    #[test]
    fn times_convert() {
        use builtin_interfaces::Time;
        assert_eq!(
            Time::from_secs_f64(1.5),
            Time {
                sec: 1,
                nanosec: 500_000_000
            }
        );
        assert_eq!(
            Time::from_nanos(-1),
            Time {
                sec: -1,
                nanosec: 999_999_999
            }
        );
        assert_eq!(Time::from_secs_f64(f64::NAN), Time::default());
        assert_eq!(Time { sec: 2, nanosec: 5 }.nanos(), 2_000_000_005);
    }
}
