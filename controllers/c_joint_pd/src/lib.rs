//! c_joint_pd (under construction).
