//! forcelab robot model (under construction).
pub mod robot;
pub use robot::*;
