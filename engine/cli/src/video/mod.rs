//! Filming runs (`forcelab run --video/--frames`): the command-line arguments ([`args`]); the
//! recorder and the scene→renderer adapter are `forcelab-film`'s.

pub mod args;

pub use args::{
    parse_fps, parse_positive, parse_size, parse_speed, parse_time, video_target, VideoOverrides,
};
