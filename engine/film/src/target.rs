//! Where a video goes.

use std::path::{Path, PathBuf};

/// Where a run's video is written.
#[derive(Debug, Clone)]
pub struct VideoTarget {
    /// An `.mp4` file, or a directory of numbered PNG frames.
    pub path: PathBuf,
    /// Encode through the `ffmpeg` program when it is on PATH (MP4 only).
    pub prefer_ffmpeg: bool,
}

/// Whether `path` names an MP4 file (by its extension, any case).
pub fn is_mp4(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("mp4"))
}
