//! MP4 output re-opened with a demuxer, PNG frame sequences, and the render thread.

mod common;

use forcelab_render::{FrameSequence, Mp4Writer, RenderSettings, RenderThread, VideoSink};
use std::path::{Path, PathBuf};

/// A moving colour gradient, `width × height` RGBA8.
fn test_frame(width: u32, height: u32, k: u32) -> Vec<u8> {
    let mut rgba = Vec::with_capacity((width * height * 4) as usize);
    for y in 0..height {
        for x in 0..width {
            rgba.extend([(x + 4 * k) as u8, (y + 2 * k) as u8, (x ^ y) as u8, 255]);
        }
    }
    rgba
}

fn out_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_TARGET_TMPDIR")).join(name)
}

/// Opens `path` with the `mp4` demuxer: (samples, width, height, duration in s) of its track.
fn demux(path: &Path) -> (u32, u16, u16, f64) {
    let file = std::fs::File::open(path).expect("mp4 exists");
    let size = file.metadata().expect("mp4 metadata").len();
    let reader = mp4::Mp4Reader::read_header(std::io::BufReader::new(file), size)
        .expect("mp4 header parses");
    assert_eq!(reader.tracks().len(), 1, "one video track");
    let track = reader.tracks().values().next().expect("a track");
    assert_eq!(
        track.media_type().expect("media type"),
        mp4::MediaType::H264
    );
    (
        track.sample_count(),
        track.width(),
        track.height(),
        track.duration().as_secs_f64(),
    )
}

#[test]
fn mp4_has_the_frames_size_and_duration_written() {
    let path = out_path("thirty_frames.mp4");
    let mut writer = Mp4Writer::create(&path, 320, 240, 30.0).expect("writer");
    for k in 0..30 {
        writer
            .push(&test_frame(320, 240, k))
            .expect("frame encodes");
    }
    let stats = writer.finish().expect("mp4 finishes");
    assert_eq!(stats.frames, 30);
    assert!((stats.duration_s - 1.0).abs() < 1e-9);
    let (samples, w, h, duration) = demux(&path);
    assert_eq!((samples, w, h), (30, 320, 240));
    assert!((duration - 1.0).abs() < 0.05, "duration {duration} s");
}

#[test]
fn odd_sizes_are_cropped_to_even() {
    let path = out_path("odd.mp4");
    let mut writer = Mp4Writer::create(&path, 321, 241, 25.0).expect("writer");
    for k in 0..5 {
        writer
            .push(&test_frame(321, 241, k))
            .expect("frame encodes");
    }
    writer.finish().expect("mp4 finishes");
    let (samples, w, h, _) = demux(&path);
    assert_eq!((samples, w, h), (5, 320, 240));
}

#[test]
fn wrong_frame_size_is_an_error() {
    let mut writer = Mp4Writer::create(&out_path("bad.mp4"), 64, 48, 30.0).expect("writer");
    assert!(writer.push(&[0; 16]).is_err());
}

#[test]
fn frame_sequence_writes_numbered_pngs() {
    let dir = out_path("frames");
    let _ = std::fs::remove_dir_all(&dir);
    let mut seq = FrameSequence::create(&dir, 16, 8, 10.0).expect("dir");
    for k in 0..3 {
        seq.push(&test_frame(16, 8, k)).expect("png");
    }
    let stats = seq.finish().expect("finish");
    assert_eq!(stats.frames, 3);
    assert!((stats.duration_s - 0.3).abs() < 1e-12);
    for k in 0..3 {
        assert!(dir.join(format!("frame_{k:06}.png")).is_file());
    }
}

#[test]
fn render_thread_encodes_a_rendered_clip() {
    let mut arm = common::arm();
    let settings = RenderSettings {
        width: 320,
        height: 240,
        ..Default::default()
    };
    let path = out_path("arm_clip.mp4");
    let sink = VideoSink::open(&path, 320, 240, 30.0, false).expect("sink");
    let thread = match RenderThread::spawn(arm.geometry.clone(), settings, sink) {
        Ok(t) => t,
        Err(e @ forcelab_render::RenderError::NoAdapter { .. }) => {
            eprintln!("SKIPPED (no graphics adapter): {e}");
            return;
        }
        Err(e) => panic!("render thread: {e}"),
    };
    eprintln!("adapter: {}", thread.adapter_info());
    for k in 0..30 {
        let mut q = common::Q;
        q[1] += 0.005 * k as f64;
        thread
            .send(arm.frame(&q, k as f64 / 30.0, k as f64))
            .expect("frame queued");
    }
    let stats = thread.finish().expect("clip finishes");
    assert_eq!(stats.frames, 30);
    let (samples, w, h, duration) = demux(&path);
    assert_eq!((samples, w, h), (30, 320, 240));
    assert!((duration - 1.0).abs() < 0.05, "duration {duration} s");
}
