//! End-to-end tests of forcelab.
