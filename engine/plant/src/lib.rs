//! forcelab plant (under construction).
