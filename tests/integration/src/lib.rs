//! Tests that need more than one of the project's crates, so that no crate has to depend on another only for
//! its tests: the master's closed loop against the core library's, and the export layer's C boundary driven
//! with the master's callbacks. The tests are in `tests/`; this library is empty.
