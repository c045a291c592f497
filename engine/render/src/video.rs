//! Image and video output: [`write_png`], [`Mp4Writer`] (openh264 + muxide), [`FrameSequence`]
//! (PNG files), [`FfmpegPipe`] (the `ffmpeg` program, libx264) and the [`VideoSink`] over them.

use crate::RenderError;
use openh264::encoder::{BitRate, Encoder, EncoderConfig, FrameRate, FrameType, IntraFramePeriod};
use openh264::formats::{RgbaSliceU8, YUVBuffer};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, Command, Stdio};

/// What a finished video sink wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct VideoStats {
    /// The file or directory written.
    pub path: PathBuf,
    /// Frames written.
    pub frames: u64,
    /// Video duration, s (frames / fps).
    pub duration_s: f64,
    /// Bytes written.
    pub bytes: u64,
}

/// Writes an RGBA8 image (top row first) as a PNG file.
pub fn write_png(path: &Path, width: u32, height: u32, rgba: &[u8]) -> Result<(), RenderError> {
    check_len(rgba, width, height)?;
    let file = File::create(path).map_err(|e| RenderError::io(path, e))?;
    let mut encoder = png::Encoder::new(BufWriter::new(file), width, height);
    encoder.set_color(png::ColorType::Rgba);
    encoder.set_depth(png::BitDepth::Eight);
    let encode = |e: png::EncodingError| RenderError::Encode(format!("{}: {e}", path.display()));
    let mut writer = encoder.write_header().map_err(encode)?;
    writer.write_image_data(rgba).map_err(encode)?;
    writer.finish().map_err(encode)
}

/// Checks that `rgba` holds exactly `width × height` pixels.
fn check_len(rgba: &[u8], width: u32, height: u32) -> Result<(), RenderError> {
    let expected = width as usize * height as usize * 4;
    if rgba.len() == expected {
        Ok(())
    } else {
        Err(RenderError::Input(format!(
            "{} bytes for a {width}×{height} RGBA image ({expected} expected)",
            rgba.len()
        )))
    }
}

/// An H.264 MP4 file encoded in-process (openh264, muxed by muxide): no system packages needed.
pub struct Mp4Writer {
    path: PathBuf,
    encoder: Encoder,
    muxer: muxide::api::Muxer<BufWriter<File>>,
    yuv: YUVBuffer,
    /// Input size and the even encoded size.
    input: (u32, u32),
    even: (u32, u32),
    cropped: Vec<u8>,
    fps: f64,
    frames: u64,
}

/// Bits per pixel per frame of the encoder's target bitrate: about what H.264's baseline
/// profile needs for rendered scenes without visible blocks (openh264's own default, 120 kbit/s
/// whatever the size, is 0.013 at 640×480 and 30 frames/s).
pub const BITS_PER_PIXEL: f64 = 0.12;

/// The target bitrate for `width × height` frames at `fps`, bit/s: [`BITS_PER_PIXEL`] of the
/// pixel rate, within 0.25 to 50 Mbit/s.
pub fn bitrate_bps(width: u32, height: u32, fps: f64) -> u32 {
    let bps = f64::from(width) * f64::from(height) * fps * BITS_PER_PIXEL;
    bps.clamp(250_000.0, 50_000_000.0) as u32
}

impl Mp4Writer {
    /// Creates `path` for `width × height` frames at `fps`; odd sizes are cropped to even.
    pub fn create(path: &Path, width: u32, height: u32, fps: f64) -> Result<Self, RenderError> {
        let even = (width & !1, height & !1);
        if even.0 == 0 || even.1 == 0 || !(fps.is_finite() && fps > 0.0) {
            return Err(RenderError::Input(format!(
                "cannot encode {width}×{height} at {fps} fps"
            )));
        }
        let config = EncoderConfig::new()
            .bitrate(BitRate::from_bps(bitrate_bps(even.0, even.1, fps)))
            .max_frame_rate(FrameRate::from_hz(fps as f32))
            .skip_frames(false)
            .intra_frame_period(IntraFramePeriod::from_num_frames((fps * 2.0).ceil() as u32));
        let encoder = Encoder::with_api_config(openh264::OpenH264API::from_source(), config)
            .map_err(|e| RenderError::Encode(format!("openh264: {e}")))?;
        let file = File::create(path).map_err(|e| RenderError::io(path, e))?;
        let muxer = muxide::api::MuxerBuilder::new(BufWriter::new(file))
            .video(muxide::api::VideoCodec::H264, even.0, even.1, fps)
            .build()
            .map_err(|e| RenderError::Encode(format!("mp4: {e}")))?;
        Ok(Self {
            path: path.to_path_buf(),
            encoder,
            muxer,
            yuv: YUVBuffer::new(even.0 as usize, even.1 as usize),
            input: (width, height),
            even,
            cropped: Vec::new(),
            fps,
            frames: 0,
        })
    }

    /// Encodes one RGBA8 frame of the size given at creation.
    pub fn push(&mut self, rgba: &[u8]) -> Result<(), RenderError> {
        check_len(rgba, self.input.0, self.input.1)?;
        let frame = crop_to_even(rgba, self.input, self.even, &mut self.cropped);
        let dims = (self.even.0 as usize, self.even.1 as usize);
        self.yuv.read_rgba8(RgbaSliceU8::new(frame, dims));
        let encoded = self
            .encoder
            .encode(&self.yuv)
            .map_err(|e| RenderError::Encode(format!("openh264: {e}")))?;
        let keyframe = matches!(encoded.frame_type(), FrameType::IDR | FrameType::I);
        let bytes = encoded.to_vec();
        let pts = self.frames as f64 / self.fps;
        self.muxer
            .write_video(pts, &bytes, keyframe)
            .map_err(|e| RenderError::Encode(format!("mp4 frame {}: {e}", self.frames)))?;
        self.frames += 1;
        Ok(())
    }

    /// Finalises the MP4 (moov box), flushes and syncs the file (a full disk is an error here,
    /// never a silently truncated file) and returns what was written.
    pub fn finish(mut self) -> Result<VideoStats, RenderError> {
        let stats = self
            .muxer
            .finish_in_place_with_stats()
            .map_err(|e| RenderError::Encode(format!("mp4: {e}")))?;
        let file = self
            .muxer
            .into_writer()
            .into_inner()
            .map_err(|e| RenderError::io(&self.path, e.into_error()))?;
        file.sync_all()
            .map_err(|e| RenderError::io(&self.path, e))?;
        Ok(VideoStats {
            path: self.path,
            frames: stats.video_frames,
            duration_s: self.frames as f64 / self.fps,
            bytes: stats.bytes_written,
        })
    }
}

/// `rgba` itself if `input` is already `even`, else its top-left `even` part copied to `buf`.
fn crop_to_even<'a>(
    rgba: &'a [u8],
    input: (u32, u32),
    even: (u32, u32),
    buf: &'a mut Vec<u8>,
) -> &'a [u8] {
    if even == input {
        return rgba;
    }
    let (row_in, row_out) = (input.0 as usize * 4, even.0 as usize * 4);
    buf.clear();
    for row in rgba.chunks_exact(row_in).take(even.1 as usize) {
        buf.extend_from_slice(&row[..row_out]);
    }
    buf
}

/// Numbered PNG files `frame_000000.png`, `frame_000001.png`, ... in a directory.
pub struct FrameSequence {
    dir: PathBuf,
    size: (u32, u32),
    fps: f64,
    frames: u64,
    bytes: u64,
}

impl FrameSequence {
    /// Creates `dir` (and its parents) for `width × height` frames at `fps`.
    pub fn create(dir: &Path, width: u32, height: u32, fps: f64) -> Result<Self, RenderError> {
        std::fs::create_dir_all(dir).map_err(|e| RenderError::io(dir, e))?;
        Ok(Self {
            dir: dir.to_path_buf(),
            size: (width, height),
            fps,
            frames: 0,
            bytes: 0,
        })
    }

    /// Writes the next frame.
    pub fn push(&mut self, rgba: &[u8]) -> Result<(), RenderError> {
        let path = self.dir.join(format!("frame_{:06}.png", self.frames));
        write_png(&path, self.size.0, self.size.1, rgba)?;
        self.bytes += std::fs::metadata(&path).map_or(0, |m| m.len());
        self.frames += 1;
        Ok(())
    }

    /// Returns what was written.
    pub fn finish(self) -> Result<VideoStats, RenderError> {
        Ok(VideoStats {
            path: self.dir,
            frames: self.frames,
            duration_s: self.frames as f64 / self.fps,
            bytes: self.bytes,
        })
    }
}

/// An MP4 encoded by an `ffmpeg` child process (libx264, yuv420p) fed raw RGBA on stdin.
pub struct FfmpegPipe {
    path: PathBuf,
    child: Child,
    stdin: Option<ChildStdin>,
    /// What ffmpeg writes on its standard error, collected by a thread (so it never blocks).
    stderr: Option<std::thread::JoinHandle<String>>,
    size: (u32, u32),
    fps: f64,
    frames: u64,
}

impl FfmpegPipe {
    /// Whether an `ffmpeg` program can be run.
    pub fn available() -> bool {
        Command::new("ffmpeg")
            .arg("-version")
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .status()
            .is_ok_and(|s| s.success())
    }

    /// Starts `ffmpeg` writing `path`; odd sizes are cropped to even by the filter.
    pub fn spawn(path: &Path, width: u32, height: u32, fps: f64) -> Result<Self, RenderError> {
        let mut child = Command::new("ffmpeg")
            .args(["-hide_banner", "-loglevel", "error", "-y", "-f", "rawvideo"])
            .args(["-pix_fmt", "rgba", "-s", &format!("{width}x{height}")])
            .args(["-r", &fps.to_string(), "-i", "-"])
            .args(["-vf", "crop=trunc(iw/2)*2:trunc(ih/2)*2"])
            .args(["-c:v", "libx264", "-pix_fmt", "yuv420p"])
            .arg(path)
            .stdin(Stdio::piped())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|e| RenderError::io("ffmpeg", e))?;
        let stdin = child.stdin.take();
        let stderr = child.stderr.take().map(|mut pipe| {
            std::thread::spawn(move || {
                let mut text = String::new();
                // A read error leaves what was read: the message is best effort.
                let _ = std::io::Read::read_to_string(&mut pipe, &mut text);
                text
            })
        });
        Ok(Self {
            path: path.to_path_buf(),
            child,
            stdin,
            stderr,
            size: (width, height),
            fps,
            frames: 0,
        })
    }

    /// Sends one frame to ffmpeg.
    pub fn push(&mut self, rgba: &[u8]) -> Result<(), RenderError> {
        check_len(rgba, self.size.0, self.size.1)?;
        let stdin = self
            .stdin
            .as_mut()
            .ok_or_else(|| RenderError::Encode("ffmpeg input already closed".into()))?;
        stdin
            .write_all(rgba)
            .map_err(|e| RenderError::Encode(format!("ffmpeg stopped reading frames: {e}")))?;
        self.frames += 1;
        Ok(())
    }

    /// Closes ffmpeg's input, waits for it and checks its exit status.
    pub fn finish(mut self) -> Result<VideoStats, RenderError> {
        drop(self.stdin.take());
        let status = self
            .child
            .wait()
            .map_err(|e| RenderError::io("ffmpeg", e))?;
        let said = self
            .stderr
            .take()
            .and_then(|t| t.join().ok())
            .unwrap_or_default();
        if !status.success() {
            let said = said.trim();
            let said = said
                .lines()
                .last()
                .unwrap_or("nothing on its standard error");
            return Err(RenderError::Encode(format!(
                "ffmpeg failed writing {} ({status}): {said}",
                self.path.display()
            )));
        }
        Ok(VideoStats {
            bytes: std::fs::metadata(&self.path).map_or(0, |m| m.len()),
            path: self.path,
            frames: self.frames,
            duration_s: self.frames as f64 / self.fps,
        })
    }
}

/// Where rendered frames go.
// One sink per run, so its size does not matter; unboxed variants keep matching simple.
#[allow(clippy::large_enum_variant)]
pub enum VideoSink {
    /// In-process H.264 MP4.
    Mp4(Mp4Writer),
    /// Numbered PNG files.
    Frames(FrameSequence),
    /// MP4 through the `ffmpeg` program.
    Ffmpeg(FfmpegPipe),
}

impl VideoSink {
    /// A sink for `path`: without an `.mp4` extension a [`FrameSequence`] directory, else an MP4
    /// through `ffmpeg` when `prefer_ffmpeg` and it is on PATH, else [`Mp4Writer`].
    pub fn open(
        path: &Path,
        width: u32,
        height: u32,
        fps: f64,
        prefer_ffmpeg: bool,
    ) -> Result<Self, RenderError> {
        let is_mp4 = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("mp4"));
        Ok(match (is_mp4, prefer_ffmpeg && FfmpegPipe::available()) {
            (false, _) => Self::Frames(FrameSequence::create(path, width, height, fps)?),
            (true, true) => Self::Ffmpeg(FfmpegPipe::spawn(path, width, height, fps)?),
            (true, false) => Self::Mp4(Mp4Writer::create(path, width, height, fps)?),
        })
    }

    /// Adds one RGBA8 frame.
    pub fn push(&mut self, rgba: &[u8]) -> Result<(), RenderError> {
        match self {
            Self::Mp4(w) => w.push(rgba),
            Self::Frames(w) => w.push(rgba),
            Self::Ffmpeg(w) => w.push(rgba),
        }
    }

    /// Finalises the output.
    pub fn finish(self) -> Result<VideoStats, RenderError> {
        match self {
            Self::Mp4(w) => w.finish(),
            Self::Frames(w) => w.finish(),
            Self::Ffmpeg(w) => w.finish(),
        }
    }
}

/// Unit tests of the bitrate choice.
#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bitrate_grows_with_the_pixel_rate_within_its_bounds() {
        assert_eq!(bitrate_bps(640, 480, 30.0), 1_105_920);
        assert_eq!(bitrate_bps(1280, 720, 30.0), 3_317_760);
        assert_eq!(bitrate_bps(16, 16, 1.0), 250_000);
        assert_eq!(bitrate_bps(4096, 4096, 240.0), 50_000_000);
    }
}
