//! [`VideoRecorder`], the observer that films a run (`forcelab run --video/--frames`,
//! `forcelab.run(video=...)`), and the [`VideoReport`] of a finished video.
//!
//! The simulation thread only samples instants with a [`FrameClock`] and copies poses into a
//! [`FrameState`](forcelab_render::FrameState); a [`RenderThread`] renders and encodes them,
//! fed through a bounded channel. The renderer is created at the first physics step, from the
//! model and environment the run actually simulates. If that fails (no graphics adapter), the
//! run goes on without video: its log, summary and plot are written, and [`VideoRecorder::finish`]
//! returns the video error (a warning callback hears it at once).

use crate::adapter::{expected_frames, render_settings, Look, Poser};
use crate::target::{is_mp4, VideoTarget};
use forcelab_render::{FrameClock, RenderError, RenderThread, VideoSink, VideoStats};
use forcelab_runtime::{RunObserver, StepView};
use forcelab_scene::{Scene, VideoSpec};
use std::time::Instant;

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

/// A callback told the frames sent so far.
type FramesCallback = Box<dyn FnMut(u64) + Send>;

/// A callback told why there will be no video.
type WarningCallback = Box<dyn FnMut(&str) + Send>;

/// Where a recorder stands.
enum State {
    /// Before the first physics step.
    Pending,
    /// The renderer runs.
    Running {
        /// The render and encode thread.
        thread: RenderThread,
        /// Copies each frame out of the plant.
        poser: Poser,
        /// When the renderer started.
        started: Instant,
    },
    /// No video: the renderer could not start, or stopped early.
    Failed(RenderError),
}

/// The [`RunObserver`] of `forcelab run --video`: samples frames and feeds the render thread.
pub struct VideoRecorder {
    /// Where the video goes.
    target: VideoTarget,
    /// The `[video]` table, overrides applied.
    spec: VideoSpec,
    /// How the scene is drawn.
    look: Look,
    /// Which simulated instants are frames.
    clock: FrameClock,
    /// Told the frames sent so far, after each step that sent one.
    on_frames: Option<FramesCallback>,
    /// Told why there will be no video, when the renderer cannot start.
    on_warning: Option<WarningCallback>,
    /// Where the recorder stands.
    state: State,
}

impl VideoRecorder {
    /// A recorder for `scene` with `spec`, writing to `target`.
    pub fn new(scene: &Scene, spec: VideoSpec, target: VideoTarget) -> Self {
        Self {
            clock: FrameClock::new(spec.fps, spec.speed),
            look: Look::of(scene),
            target,
            spec,
            on_frames: None,
            on_warning: None,
            state: State::Pending,
        }
    }

    /// Calls `f` with the frames sent so far (a progress display).
    pub fn on_frames(&mut self, f: impl FnMut(u64) + Send + 'static) {
        self.on_frames = Some(Box::new(f));
    }

    /// Calls `f` with the warning when the renderer cannot start (the run goes on).
    pub fn on_warning(&mut self, f: impl FnMut(&str) + Send + 'static) {
        self.on_warning = Some(Box::new(f));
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
                if let Some(warn) = &mut self.on_warning {
                    warn(&format!("no video: {e}; the run goes on without it"));
                }
                State::Failed(e)
            }
        };
    }

    /// Opens the sink and starts the render thread for the model of `view`.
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
        if let (Some(report), Some(_)) = (&mut self.on_frames, frame) {
            report(self.clock.frames_emitted());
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
