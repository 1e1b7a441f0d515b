//! Integration tests of the fusionnav library (one binary; one module per stage).

mod astar;
mod costmap;
mod fuzz;
mod improved;
mod io;
mod jps;
mod navigation;
mod node_loop;
mod paper_profile;
mod reach;
mod realtime;
mod sim;
