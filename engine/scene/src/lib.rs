//! forcelab scene (under construction).
