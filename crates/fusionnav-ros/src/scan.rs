//! Laser scans: ray casting in a simulated world, and marking and clearing from scans. They
//! live in the library ([`fusionnav::sim::scan`]), shared with the ROS 2 nodes.

pub use fusionnav::sim::scan::*;
