//! Integration tests: improved.
