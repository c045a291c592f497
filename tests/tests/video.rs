//! `forcelab run --video/--frames` and `forcelab render` end to end: the MP4 re-opened with a
//! demuxer has one frame per 1/fps of video, the PNG frames are numbered, and a still is a
//! real picture. Without any graphics adapter these tests print `SKIPPED` and pass; they check
//! that the run's log was written anyway.

use forcelab_tests::{forcelab, repo_path, toml_path, TempDir};
use std::ffi::OsStr;
use std::path::{Path, PathBuf};

/// The beam demo cut to `duration_s`, with its URDF path made absolute; in `dir`.
fn short_beam_tap(dir: &TempDir, duration_s: f64) -> PathBuf {
    let demo = repo_path("scenes/demo/beam_tap.toml");
    let text = std::fs::read_to_string(&demo)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", demo.display()));
    let urdf = toml_path(&repo_path("robots/beam_rig/beam_rig.urdf"));
    let text = text
        .replace("duration_s = 2.0", &format!("duration_s = {duration_s:?}"))
        .replace("\"../../robots/beam_rig/beam_rig.urdf\"", &urdf);
    assert!(
        text.contains(&urdf),
        "beam_tap.toml no longer names its URDF as expected"
    );
    dir.write("beam_tap_short.toml", &text)
}

/// Runs the binary; returns (exit code, stderr), printing both streams for the test log.
fn run(args: &[&OsStr]) -> (Option<i32>, String) {
    let output = forcelab(args);
    let stdout = String::from_utf8_lossy(&output.stdout);
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    println!("forcelab {args:?}\n{stdout}{stderr}");
    (output.status.code(), stderr)
}

/// True (after printing why) when the command failed for want of a graphics adapter; the run's
/// log must still have been written to `out`.
fn skipped_without_adapter(code: Option<i32>, stderr: &str, out: &Path) -> bool {
    if code == Some(0) || !stderr.contains("no graphics adapter") {
        return false;
    }
    assert!(
        out.join("log.csv").is_file(),
        "no log.csv despite the video failure"
    );
    println!("SKIPPED (no graphics adapter): {stderr}");
    true
}

/// (samples, width, height) of the only track of an MP4 file, which must be H.264.
fn demux(path: &Path) -> (u32, u16, u16) {
    let file =
        std::fs::File::open(path).unwrap_or_else(|e| panic!("cannot open {}: {e}", path.display()));
    let size = file.metadata().map(|m| m.len()).unwrap_or(0);
    let reader = mp4::Mp4Reader::read_header(std::io::BufReader::new(file), size)
        .unwrap_or_else(|e| panic!("{} does not parse as MP4: {e}", path.display()));
    let tracks: Vec<_> = reader.tracks().values().collect();
    assert_eq!(tracks.len(), 1, "one video track");
    let track = tracks[0];
    assert!(matches!(track.media_type(), Ok(mp4::MediaType::H264)));
    (track.sample_count(), track.width(), track.height())
}

/// Width, height and RGBA8 pixels of a PNG file.
fn read_png(path: &Path) -> (u32, u32, Vec<u8>) {
    let file =
        std::fs::File::open(path).unwrap_or_else(|e| panic!("cannot open {}: {e}", path.display()));
    let mut reader = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .unwrap_or_else(|e| panic!("{} is not a PNG: {e}", path.display()));
    let mut pixels = vec![0; reader.output_buffer_size().unwrap_or(0)];
    let info = reader
        .next_frame(&mut pixels)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!(info.color_type, png::ColorType::Rgba, "RGBA PNG");
    pixels.truncate(info.buffer_size());
    (info.width, info.height, pixels)
}

/// The share of pixels that differ from the top-left pixel (the background) by more than 40
/// on some channel.
fn share_not_background(rgba: &[u8]) -> f64 {
    let background = &rgba[..4];
    let differs = rgba
        .chunks_exact(4)
        .filter(|p| p.iter().zip(background).any(|(a, b)| a.abs_diff(*b) > 40))
        .count();
    differs as f64 / (rgba.len() / 4) as f64
}

#[test]
fn run_with_video_writes_one_frame_per_frame_interval() {
    let dir = TempDir::new("video-mp4");
    let scene = short_beam_tap(&dir, 1.2);
    let (mp4, out) = (dir.join("beam.mp4"), dir.join("out"));
    let (code, stderr) = run(&[
        "run".as_ref(),
        scene.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
        "--quiet".as_ref(),
        "--video".as_ref(),
        mp4.as_os_str(),
        "--fps".as_ref(),
        "30".as_ref(),
        "--size".as_ref(),
        "320x240".as_ref(),
    ]);
    if skipped_without_adapter(code, &stderr, &out) {
        return;
    }
    assert_eq!(code, Some(0), "{stderr}");
    // Frames at 0, 1/30, ..., 36/30 = 1.2 s of simulated time.
    assert_eq!(demux(&mp4), (37, 320, 240));
    assert!(out.join("log.csv").is_file() && out.join("summary.json").is_file());
}

#[test]
fn slow_motion_frames_go_to_numbered_pngs() {
    let dir = TempDir::new("video-frames");
    let scene = short_beam_tap(&dir, 0.1);
    let (frames, out) = (dir.join("frames"), dir.join("out"));
    let (code, stderr) = run(&[
        "run".as_ref(),
        scene.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
        "--quiet".as_ref(),
        "--frames".as_ref(),
        frames.as_os_str(),
        "--fps".as_ref(),
        "20".as_ref(),
        "--speed".as_ref(),
        "0.5".as_ref(),
        "--size".as_ref(),
        "64x48".as_ref(),
    ]);
    if skipped_without_adapter(code, &stderr, &out) {
        return;
    }
    assert_eq!(code, Some(0), "{stderr}");
    // One frame per 25 ms of simulated time: 0, 25, 50, 75, 100 ms.
    let names: Vec<String> = (0..5).map(|k| format!("frame_{k:06}.png")).collect();
    for name in &names {
        assert_eq!(read_png(&frames.join(name)).0, 64, "{name}");
    }
    let count = std::fs::read_dir(&frames).map(Iterator::count).unwrap_or(0);
    assert_eq!(count, names.len(), "frames in {}", frames.display());
}

#[test]
fn render_writes_a_still_of_the_requested_instant() {
    let dir = TempDir::new("video-still");
    let scene = short_beam_tap(&dir, 1.2);
    let (png, out) = (dir.join("still.png"), dir.join("out"));
    let (code, stderr) = run(&[
        "render".as_ref(),
        scene.as_os_str(),
        "--at".as_ref(),
        "1.0s".as_ref(),
        png.as_os_str(),
        "--size".as_ref(),
        "320x240".as_ref(),
        "--out".as_ref(),
        out.as_os_str(),
        "--quiet".as_ref(),
    ]);
    if skipped_without_adapter(code, &stderr, &out) {
        return;
    }
    assert_eq!(code, Some(0), "{stderr}");
    let (w, h, rgba) = read_png(&png);
    assert_eq!((w, h), (320, 240));
    let share = share_not_background(&rgba);
    assert!(
        share > 0.01,
        "only {:.2} % of the pixels are not background",
        share * 100.0
    );
    // The force inset shows the trace of the steps before the instant, as a video frame does
    // (the trace colour of forcelab-render's overlay): not one sample, which draws no line.
    let trace = rgba
        .chunks_exact(4)
        .filter(|p| p[..3] == [255, 200, 40])
        .count();
    assert!(trace > 50, "the force inset holds {trace} trace pixels");
}

#[test]
fn bad_video_arguments_are_refused_before_running() {
    let dir = TempDir::new("video-args");
    let scene = short_beam_tap(&dir, 0.1);
    let out = dir.join("out");
    let (code, stderr) = run(&[
        "run".as_ref(),
        scene.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
        "--video".as_ref(),
        dir.join("beam.avi").as_os_str(),
    ]);
    assert_ne!(code, Some(0));
    assert!(stderr.contains(".mp4"), "{stderr}");
    assert!(!out.exists(), "nothing should have run");
    let (code, stderr) = run(&[
        "render".as_ref(),
        scene.as_os_str(),
        "--at".as_ref(),
        "5s".as_ref(),
        dir.join("s.png").as_os_str(),
    ]);
    assert_ne!(code, Some(0));
    assert!(stderr.contains("past the end"), "{stderr}");
}
