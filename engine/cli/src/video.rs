//! Filming runs: `forcelab run --video/--frames` ([`VideoRecorder`]) and `forcelab render`
//! ([`render_still`]).
//!
//! The simulation thread only samples instants with a [`FrameClock`] and copies poses into a
//! [`FrameState`]; a [`RenderThread`] renders and encodes them, fed through a bounded channel.
//! The renderer is created at the first physics step, from the model and environment the run
//! actually simulates. If that fails (no graphics adapter), the run goes on without video: its
//! log, summary and plot are written, and the command then reports the video error.

use crate::commands::Progress;
use anyhow::{bail, Context, Result};
use forcelab_plant::Plant;
use forcelab_render::{
    write_png, BlockSpec, CameraSpec, FrameClock, FrameState, Overlays, RenderError,
    RenderSettings, RenderThread, Renderer, SceneGeometry, VideoSink, VideoStats,
};
use forcelab_runtime::{run_scene, RunObserver, RunOptions, StepView};
use forcelab_scene::{Preset, Scene, VideoSpec, VIDEO_MAX_FPS, VIDEO_SIDE_PX};
use indicatif::ProgressBar;
use nalgebra::{Isometry3, Vector3};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Relative slack when comparing a step's time with a requested instant.
const TIME_SLACK: f64 = 1e-9;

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
}

/// Where `forcelab run` writes its video.
#[derive(Debug, Clone)]
pub struct VideoTarget {
    /// An `.mp4` file, or a directory of numbered PNG frames.
    pub path: PathBuf,
    /// Encode through the `ffmpeg` program when it is on PATH (MP4 only).
    pub prefer_ffmpeg: bool,
}

impl VideoTarget {
    /// `--video PATH` (must end in `.mp4`) or `--frames DIR`; creates the parent directory.
    pub fn new(
        video: Option<PathBuf>,
        frames: Option<PathBuf>,
        ffmpeg: bool,
    ) -> Result<Option<Self>> {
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
        Ok(Some(Self {
            path,
            prefer_ffmpeg: ffmpeg,
        }))
    }
}

fn is_mp4(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("mp4"))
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

/// A finite number > 0.
pub fn parse_positive(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err(format!("`{text}`: expected a number > 0")),
    }
}

/// `--at T`: seconds of simulated time, `1.5s`, `1.5` or `1500ms`.
pub fn parse_time(text: &str) -> Result<f64, String> {
    let t = text.trim();
    let (number, scale) = if let Some(ms) = t.strip_suffix("ms") {
        (ms, 1e-3)
    } else {
        (t.strip_suffix('s').unwrap_or(t), 1.0)
    };
    match number.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v >= 0.0 => Ok(v * scale),
        _ => Err(format!(
            "`{text}`: expected a time ≥ 0 such as 1.5s, 1.5 or 1500ms"
        )),
    }
}

/// The renderer's settings for a `[video]` table.
pub fn render_settings(spec: &VideoSpec) -> RenderSettings {
    RenderSettings {
        width: spec.width_px,
        height: spec.height_px,
        background: spec.background_rgba.map(|v| v as f32),
        camera: CameraSpec {
            eye_m: spec.camera_eye_m,
            target_m: spec.camera_target_m,
            up: spec.camera_up,
            fov_deg: spec.camera_fov_deg,
        },
        overlays: Overlays {
            force_arrow: spec.overlay_force_arrow,
            force_arrow_m_per_n: spec.force_arrow_m_per_n,
            time: spec.overlay_time,
            force_trace: spec.overlay_force_trace,
            ..Overlays::default()
        },
        msaa: spec.msaa,
    }
}

/// Frames a video of `duration_s` simulated seconds holds: frame 0 at t = 0, then every
/// `speed / fps` seconds up to the end.
pub fn expected_frames(duration_s: f64, spec: &VideoSpec) -> u64 {
    let interval = spec.speed / spec.fps;
    (duration_s / interval * (1.0 + TIME_SLACK)).floor() as u64 + 1
}

/// What the scene says about drawing: the block's colour and the link the force arrow starts at.
#[derive(Debug, Clone)]
struct Look {
    block_rgba: [f32; 4],
    force_link: Option<String>,
}

impl Look {
    fn of(scene: &Scene) -> Self {
        let preset = scene.environment.as_ref().map(|e| e.preset);
        Self {
            block_rgba: block_colour(preset),
            force_link: scene
                .robot
                .tool_link
                .clone()
                .or_else(|| scene.robot.contact_links.first().cloned()),
        }
    }

    /// The scene geometry of the model and the plant's environment block.
    fn geometry(&self, view: &StepView<'_>) -> Result<SceneGeometry, RenderError> {
        let block = view.plant.environment().map(|env| BlockSpec {
            // The plant's collider: thickness (size_m.z) along the body x = the normal.
            size_m: [env.size_m.z, env.size_m.x, env.size_m.y],
            rgba: self.block_rgba,
        });
        SceneGeometry::from_model(view.model, block)
    }

    fn poser(&self, view: &StepView<'_>) -> Poser {
        Poser {
            links: view.model.links.len(),
            force_link: self
                .force_link
                .as_deref()
                .and_then(|name| view.model.link_index(name)),
        }
    }
}

fn block_colour(preset: Option<Preset>) -> [f32; 4] {
    match preset {
        Some(Preset::BubbleSheet) => [0.72, 0.84, 0.93, 1.0],
        Some(Preset::SoftSpring) => [0.88, 0.78, 0.42, 1.0],
        Some(Preset::RubberPad) => [0.25, 0.25, 0.27, 1.0],
        Some(Preset::Aluminium) | None => [0.66, 0.69, 0.74, 1.0],
    }
}

/// Copies what one frame shows out of the plant.
#[derive(Debug, Clone, Copy)]
struct Poser {
    links: usize,
    force_link: Option<usize>,
}

impl Poser {
    fn frame(&self, view: &StepView<'_>) -> FrameState {
        let plant: &Plant = view.plant;
        let block_pose = plant.surface_pose();
        let point = |l| {
            plant
                .link_pose(l)
                .map(|p: Isometry3<f64>| p.translation.vector.into())
        };
        FrameState {
            time_s: view.time_s,
            link_poses: (0..self.links)
                .map(|l| plant.link_pose(l).unwrap_or_else(Isometry3::identity))
                .collect(),
            block_pose,
            force_n: if view.force_measured_n.is_finite() {
                view.force_measured_n
            } else {
                0.0
            },
            force_point_m: self.force_link.and_then(point),
            // Pushing into the surface: −n, the body's −x.
            force_dir: block_pose.map(|p| (p.rotation * -Vector3::x()).into()),
        }
    }
}

/// What a finished video reports.
#[derive(Debug, Clone)]
pub struct VideoReport {
    /// The sink's statistics.
    pub stats: VideoStats,
    /// The adapter that rendered.
    pub adapter: String,
    /// Wall time from the renderer's start to the finished file, s.
    pub wall_s: f64,
}

enum State {
    /// Before the first physics step.
    Pending,
    Running {
        thread: RenderThread,
        poser: Poser,
        started: Instant,
    },
    Failed(RenderError),
}

/// The [`RunObserver`] of `forcelab run --video`: samples frames and feeds the render thread.
pub struct VideoRecorder {
    target: VideoTarget,
    spec: VideoSpec,
    look: Look,
    clock: FrameClock,
    bar: Option<ProgressBar>,
    state: State,
}

impl VideoRecorder {
    /// A recorder for `scene` with `spec`, writing to `target`; `bar` counts frames.
    pub fn new(scene: &Scene, spec: VideoSpec, target: VideoTarget) -> Self {
        Self {
            clock: FrameClock::new(spec.fps, spec.speed),
            look: Look::of(scene),
            target,
            spec,
            bar: None,
            state: State::Pending,
        }
    }

    /// Shows the frames sent on `bar`.
    pub fn set_bar(&mut self, bar: Option<ProgressBar>) {
        self.bar = bar;
    }

    /// Frames a run of `duration_s` simulated seconds gives.
    pub fn expected_frames(&self, duration_s: f64) -> u64 {
        expected_frames(duration_s, &self.spec)
    }

    /// Starts the renderer for the run's model; on failure the run goes on without video.
    fn start(&mut self, view: &StepView<'_>) {
        self.state = match self.spawn(view) {
            Ok(thread) => State::Running {
                thread,
                poser: self.look.poser(view),
                started: Instant::now(),
            },
            Err(e) => {
                self.discard_output();
                let warn = || eprintln!("warning: no video: {e}; the run goes on without it");
                match &self.bar {
                    Some(bar) => bar.suspend(warn),
                    None => warn(),
                }
                State::Failed(e)
            }
        };
    }

    fn spawn(&self, view: &StepView<'_>) -> Result<RenderThread, RenderError> {
        let geometry = self.look.geometry(view)?;
        let settings = render_settings(&self.spec);
        let (w, h, fps) = (settings.width, settings.height, self.spec.fps);
        let sink = VideoSink::open(&self.target.path, w, h, fps, self.target.prefer_ffmpeg)?;
        RenderThread::spawn(geometry, settings, sink)
    }

    /// Removes what a failed start left: an MP4 file, or an empty frame directory.
    fn discard_output(&self) {
        let path = &self.target.path;
        if is_mp4(path) && path.is_file() {
            let _ = std::fs::remove_file(path);
        } else if path.is_dir() {
            let _ = std::fs::remove_dir(path);
        }
    }

    /// Sends every frame due at this step (one state, repeated when steps are longer than the
    /// frame interval).
    fn sample(&mut self, view: &StepView<'_>) {
        let State::Running { thread, poser, .. } = &self.state else {
            return;
        };
        let mut frame = None;
        while self.clock.due(view.time_s) {
            let state = frame.get_or_insert_with(|| poser.frame(view)).clone();
            if thread.send(state).is_err() {
                self.stop();
                return;
            }
        }
        if let (Some(bar), Some(_)) = (&self.bar, frame) {
            bar.set_position(self.clock.frames_emitted());
        }
    }

    /// The render thread stopped early: keep its error.
    fn stop(&mut self) {
        if let State::Running { thread, .. } = std::mem::replace(&mut self.state, State::Pending) {
            let error = thread
                .finish()
                .err()
                .unwrap_or_else(|| RenderError::Device("the render thread stopped early".into()));
            self.state = State::Failed(error);
        }
    }

    /// Renders what is queued and finalises the video.
    pub fn finish(self) -> Result<VideoReport, RenderError> {
        match self.state {
            State::Pending => Err(RenderError::Input("the run made no physics step".into())),
            State::Failed(e) => Err(e),
            State::Running {
                thread, started, ..
            } => {
                let adapter = thread.adapter_info().to_string();
                let stats = thread.finish()?;
                Ok(VideoReport {
                    stats,
                    adapter,
                    wall_s: started.elapsed().as_secs_f64(),
                })
            }
        }
    }
}

impl RunObserver for VideoRecorder {
    fn after_step(&mut self, view: &StepView<'_>) {
        if matches!(self.state, State::Pending) {
            self.start(view);
        }
        self.sample(view);
    }
}

/// The observer of `forcelab render`: one frame at the first step at or after `at_s`.
struct Still {
    at_s: f64,
    settings: RenderSettings,
    look: Look,
    path: PathBuf,
    /// Simulated time of the frame written and the adapter, once done.
    result: Option<Result<(f64, String), RenderError>>,
}

impl Still {
    fn shoot(&self, view: &StepView<'_>) -> Result<(f64, String), RenderError> {
        let geometry = self.look.geometry(view)?;
        let mut renderer = Renderer::new(&geometry, &self.settings)?;
        let frame = self.look.poser(view).frame(view);
        let rgba = renderer.render(&frame)?;
        write_png(&self.path, self.settings.width, self.settings.height, rgba)?;
        Ok((view.time_s, renderer.adapter_info()))
    }
}

impl RunObserver for Still {
    fn after_step(&mut self, view: &StepView<'_>) {
        if self.result.is_none() && view.time_s + TIME_SLACK * self.at_s.max(1.0) >= self.at_s {
            self.result = Some(self.shoot(view));
        }
    }

    /// The run ends at the tick after the image.
    fn should_stop(&self) -> bool {
        self.result.is_some()
    }
}

/// What `forcelab render` needs.
#[derive(Debug, Clone)]
pub struct StillRequest {
    /// The scene file.
    pub scene: PathBuf,
    /// Simulated time of the image, s.
    pub at_s: f64,
    /// The PNG to write.
    pub png: PathBuf,
    /// Where the run's outputs go (default: a temporary directory, removed afterwards).
    pub out: Option<PathBuf>,
    /// `--size`.
    pub size: Option<(u32, u32)>,
    /// No progress bar.
    pub quiet: bool,
}

/// `forcelab render SCENE --at T OUT.png`: runs the scene headless and writes the instant `T`.
pub fn render_still(request: &StillRequest) -> Result<()> {
    let scene = forcelab_scene::load_scene(&request.scene)?;
    if request.at_s > scene.duration_s {
        bail!(
            "--at {} s is past the end of {} ({} s)",
            request.at_s,
            request.scene.display(),
            scene.duration_s
        );
    }
    let overrides = VideoOverrides {
        size: request.size,
        ..VideoOverrides::default()
    };
    let mut still = Still {
        at_s: request.at_s,
        settings: render_settings(&overrides.apply(&scene)),
        look: Look::of(&scene),
        path: request.png.clone(),
        result: None,
    };
    let temp = request
        .out
        .is_none()
        .then(|| std::env::temp_dir().join(format!("forcelab-render-{}", std::process::id())));
    let options = RunOptions {
        out_dir: request.out.clone().or_else(|| temp.clone()),
        search: None,
    };
    let run = run_with_progress(&scene, &options, request.quiet, &mut still);
    if let Some(dir) = &temp {
        let _ = std::fs::remove_dir_all(dir);
    }
    report_still(request, still.result, run)
}

/// Runs `scene` with a progress bar over simulated time and `observer`.
fn run_with_progress(
    scene: &Scene,
    options: &RunOptions,
    quiet: bool,
    observer: &mut dyn RunObserver,
) -> Result<(), forcelab_runtime::RunError> {
    let mut progress = Progress::new(scene.duration_s, quiet);
    let result = run_scene(
        scene,
        options,
        &mut crate::commands::Both(&mut progress, observer),
    );
    progress.finish();
    result.map(|_| ())
}

fn report_still(
    request: &StillRequest,
    still: Option<Result<(f64, String), RenderError>>,
    run: Result<(), forcelab_runtime::RunError>,
) -> Result<()> {
    let png = request.png.display();
    match still {
        Some(Ok((t, adapter))) => {
            say!("{png}: the scene at t = {t:.6} s ({adapter})");
            if let Err(e) = run {
                eprintln!("warning: the run failed after the image was taken: {e}");
            }
            Ok(())
        }
        Some(Err(e)) => Err(e).with_context(|| format!("cannot render {png}")),
        None => Err(match run {
            Err(e) => anyhow::Error::new(e).context(format!(
                "the run stopped before t = {} s; no image",
                request.at_s
            )),
            Ok(()) => anyhow::anyhow!("no physics step reached t = {} s; no image", request.at_s),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scene_defaults_are_the_renderer_defaults() {
        assert_eq!(
            render_settings(&VideoSpec::default()),
            RenderSettings::default()
        );
    }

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

    #[test]
    fn sizes_are_even_and_bounded() {
        assert_eq!(parse_size("1280x720"), Ok((1280, 720)));
        assert_eq!(parse_size("320X240"), Ok((320, 240)));
        assert!(parse_size("321x240").is_err());
        assert!(parse_size("8x8").is_err());
        assert!(parse_size("1280").is_err());
        assert!(parse_size("axb").is_err());
    }

    #[test]
    fn rates_are_positive() {
        assert_eq!(parse_fps("60"), Ok(60.0));
        assert!(parse_fps("0").is_err());
        assert!(parse_fps("1000").is_err());
        assert_eq!(parse_positive("0.05"), Ok(0.05));
        assert!(parse_positive("nan").is_err());
    }

    #[test]
    fn frame_count_follows_duration_fps_and_speed() {
        let spec = |fps, speed| VideoSpec {
            fps,
            speed,
            ..VideoSpec::default()
        };
        assert_eq!(expected_frames(2.0, &spec(30.0, 1.0)), 61);
        assert_eq!(expected_frames(0.01, &spec(30.0, 0.05)), 7);
        assert_eq!(expected_frames(2.5, &spec(30.0, 1.0)), 76);
    }
}
