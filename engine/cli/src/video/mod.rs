//! Filming runs (`forcelab run --video/--frames`): the command-line arguments ([`args`]), the
//! scene→renderer adapter ([`adapter`], shared with `forcelab render`) and the recorder
//! ([`recorder`]).

pub mod adapter;
pub mod args;
pub mod recorder;

pub use args::{
    parse_fps, parse_positive, parse_size, parse_speed, parse_time, VideoOverrides, VideoTarget,
};
pub use recorder::{VideoRecorder, VideoReport};
