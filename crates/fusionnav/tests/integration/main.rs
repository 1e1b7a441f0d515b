//! Integration tests of the fusionnav library (one binary; one module per stage).

mod astar;
mod barn;
mod fuzz;
mod improved;
mod io;
mod jps;
mod navigation;
mod paper_profile;
mod sim;
mod tune;
