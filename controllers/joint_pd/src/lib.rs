//! joint_pd (under construction).
