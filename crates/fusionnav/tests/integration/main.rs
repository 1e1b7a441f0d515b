//! Integration tests of the fusionnav library (one binary; one module per stage).

mod astar;
mod improved;
mod io;
mod navigation;
mod paper_profile;
mod sim;
mod tune;
