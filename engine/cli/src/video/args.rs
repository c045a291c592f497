//! What the command line says about video: the `--size`/`--fps`/`--speed`/`--at` parsers,
//! the [`VideoOverrides`] of the scene's `[video]` table and the [`VideoTarget`] of a run.

use anyhow::{bail, Context, Result};
use forcelab_devices::bounds::number_text;
use forcelab_film::{is_mp4, VideoTarget};
use forcelab_scene::{Scene, VideoSpec, MAX_DURATION_S, VIDEO_MAX_FPS, VIDEO_SIDE_PX, VIDEO_SPEED};
use std::path::PathBuf;

/// The command-line overrides of the scene's `[video]` table.
#[derive(Debug, Clone, Default)]
pub struct VideoOverrides {
    /// `--size WxH`.
    pub size: Option<(u32, u32)>,
    /// `--fps F`.
    pub fps: Option<f64>,
    /// `--speed S`.
    pub speed: Option<f64>,
}

impl VideoOverrides {
    /// Whether any override was given.
    pub fn any(&self) -> bool {
        self.size.is_some() || self.fps.is_some() || self.speed.is_some()
    }

    /// The scene's `[video]` (or the defaults) with these overrides applied.
    pub fn apply(&self, scene: &Scene) -> VideoSpec {
        let mut spec = scene.video.clone().unwrap_or_default();
        if let Some((w, h)) = self.size {
            (spec.width_px, spec.height_px) = (w, h);
        }
        spec.fps = self.fps.unwrap_or(spec.fps);
        spec.speed = self.speed.unwrap_or(spec.speed);
        spec
    }

    /// Whether the video of `scene` with these overrides stays within the frame count a
    /// video may have (`forcelab_scene::VIDEO_MAX_FRAMES`), as the scene's own `[video]`
    /// table must.
    pub fn check(&self, scene: &Scene) -> Result<()> {
        self.apply(scene)
            .check_frames(scene.duration_s)
            .map_err(|e| anyhow::anyhow!("--fps/--speed: {e}"))
    }
}

/// `--video PATH` (must end in `.mp4`) or `--frames DIR`, where `forcelab run` writes its
/// video; creates the parent directory.
pub fn video_target(
    video: Option<PathBuf>,
    frames: Option<PathBuf>,
    ffmpeg: bool,
) -> Result<Option<VideoTarget>> {
    let path = match (video, frames) {
        (Some(_), Some(_)) => bail!("give either --video or --frames, not both"),
        (Some(path), None) if !is_mp4(&path) => {
            bail!(
                "--video {}: the file name must end in .mp4 (use --frames DIR for PNG frames)",
                path.display()
            )
        }
        (Some(path), None) | (None, Some(path)) => path,
        (None, None) => return Ok(None),
    };
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent)
            .with_context(|| format!("cannot create {}", parent.display()))?;
    }
    if ffmpeg && is_mp4(&path) && !forcelab_render::FfmpegPipe::available() {
        eprintln!(
            "warning: --ffmpeg: no `ffmpeg` on PATH; encoding with the built-in H.264 encoder"
        );
    }
    Ok(Some(VideoTarget {
        path,
        prefer_ffmpeg: ffmpeg,
    }))
}

/// `--size WxH`: two even sizes within the scene format's limits.
pub fn parse_size(text: &str) -> Result<(u32, u32), String> {
    let (w, h) = text
        .split_once(['x', 'X', '×'])
        .ok_or_else(|| format!("`{text}`: expected WIDTHxHEIGHT, e.g. 1280x720"))?;
    let side = |s: &str| -> Result<u32, String> {
        let v: u32 = s
            .trim()
            .parse()
            .map_err(|_| format!("`{s}` is not a pixel count"))?;
        let (min, max) = VIDEO_SIDE_PX;
        if !(min..=max).contains(&v) || v & 1 != 0 {
            return Err(format!("{v} px: sides must be even, {min}…{max}"));
        }
        Ok(v)
    };
    Ok((side(w)?, side(h)?))
}

/// `--fps F`: in (0, 240].
pub fn parse_fps(text: &str) -> Result<f64, String> {
    let v = parse_positive(text)?;
    if v > VIDEO_MAX_FPS {
        return Err(format!("{v} fps: at most {VIDEO_MAX_FPS}"));
    }
    Ok(v)
}

/// `--speed S`: within the range of the scene's `video.speed` (1e-4 … 1000).
pub fn parse_speed(text: &str) -> Result<f64, String> {
    let v = parse_positive(text)?;
    if !VIDEO_SPEED.contains(v) {
        return Err(format!(
            "{}: the speed {}",
            number_text(v),
            VIDEO_SPEED.describe()
        ));
    }
    Ok(v)
}

/// A finite number > 0.
pub fn parse_positive(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err(format!("`{text}`: expected a number > 0")),
    }
}

/// `--at T`: seconds of simulated time, `1.5s`, `1.5` or `1500ms`, at most the longest scene
/// (3600 s; the scene's own duration is checked once it is read).
pub fn parse_time(text: &str) -> Result<f64, String> {
    let t = text.trim();
    let (number, scale) = if let Some(ms) = t.strip_suffix("ms") {
        (ms, 1e-3)
    } else {
        (t.strip_suffix('s').unwrap_or(t), 1.0)
    };
    match number.trim().parse::<f64>().map(|v| v * scale) {
        Ok(t) if t.is_finite() && (0.0..=MAX_DURATION_S).contains(&t) => Ok(t),
        _ => Err(format!(
            "`{text}`: expected a time ≥ 0 and ≤ {MAX_DURATION_S} s such as 1.5s, 1.5 or 1500ms"
        )),
    }
}

/// Unit tests of this module.
#[cfg(test)]
mod tests {
    use super::*;

    /// `--at` takes seconds with or without `s`, or milliseconds.
    #[test]
    fn times_accept_seconds_and_milliseconds() {
        assert_eq!(parse_time("1.5s"), Ok(1.5));
        assert_eq!(parse_time("1.5"), Ok(1.5));
        assert_eq!(parse_time("1500ms"), Ok(1.5));
        assert_eq!(parse_time(" 0 "), Ok(0.0));
        assert!(parse_time("-1s").is_err());
        assert!(parse_time("1.5 min").is_err());
        assert!(parse_time("").is_err());
    }

    /// `--size` takes two even sides within the limits.
    #[test]
    fn sizes_are_even_and_bounded() {
        assert_eq!(parse_size("1280x720"), Ok((1280, 720)));
        assert_eq!(parse_size("320X240"), Ok((320, 240)));
        assert!(parse_size("321x240").is_err());
        assert!(parse_size("8x8").is_err());
        assert!(parse_size("1280").is_err());
        assert!(parse_size("axb").is_err());
    }

    /// `--fps` and `--speed` take finite numbers > 0, fps at most the maximum.
    #[test]
    fn rates_are_positive() {
        assert_eq!(parse_fps("60"), Ok(60.0));
        assert!(parse_fps("0").is_err());
        assert!(parse_fps("1000").is_err());
        assert_eq!(parse_positive("0.05"), Ok(0.05));
        assert!(parse_positive("nan").is_err());
        // --speed: the scene's range.
        assert_eq!(parse_speed("0.05"), Ok(0.05));
        assert_eq!(parse_speed("1000"), Ok(1000.0));
        assert_eq!(
            parse_speed("1001"),
            Err("1001: the speed must be ≥ 1e-4 and ≤ 1000".to_string())
        );
        assert!(parse_speed("1e-300").is_err());
        assert!(parse_fps("241").is_err());
        // --at: at most the longest scene.
        assert!(parse_time("3601s").is_err());
        assert!(parse_time("1e300ms").is_err());
        assert_eq!(parse_time("3600s"), Ok(3600.0));
    }
}
