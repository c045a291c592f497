//! forcelab SDK (under construction).
pub mod abi;
