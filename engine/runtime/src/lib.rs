//! forcelab runtime (under construction).
