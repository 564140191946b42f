//! qddot harness library.
