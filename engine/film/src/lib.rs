//! forcelab runs on film, for `forcelab run --video/--frames`, `forcelab render` and the Python
//! package's `forcelab.run(video=...)`:
//!
//! - `adapter`: the scene → renderer mapping: [`render_settings`] of a `[video]` table,
//!   [`expected_frames`] of a run, and the [`Look`] and [`Poser`] that turn a physics step
//!   into a frame (the robot, the environment block, the scene's `[[objects]]` in their
//!   colours, and the robot's contact forces on them).
//! - `target`: where a video goes ([`VideoTarget`]: an `.mp4` file or a directory of PNG
//!   frames).
//! - `recorder`: [`VideoRecorder`], the run observer that samples frames and feeds the render
//!   thread, and the [`VideoReport`] of a finished video.

#![forbid(unsafe_code)]

mod adapter;
mod recorder;
mod target;

pub use adapter::{expected_frames, render_settings, Look, Poser, DEFAULT_OBJECT_RGBA, TIME_SLACK};
pub use recorder::{VideoRecorder, VideoReport};
pub use target::{is_mp4, VideoTarget};
