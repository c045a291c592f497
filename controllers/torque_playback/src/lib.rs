//! torque_playback (under construction).
