//! Integration tests: astar.
