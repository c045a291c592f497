//! `forcelab render SCENE PNG --at T`: runs a scene headless up to a simulated instant and
//! writes one PNG image of it.

use crate::progress::{Both, Progress};
use crate::video::VideoOverrides;
use anyhow::{bail, Context, Result};
use forcelab_film::{render_settings, Look, TIME_SLACK};
use forcelab_render::{write_png, RenderError, RenderSettings, Renderer};
use forcelab_runtime::{run_scene, RunObserver, RunOptions, StepView};
use forcelab_scene::Scene;
use std::path::PathBuf;

/// The observer of `forcelab render`: one frame at the first step at or after `at_s`.
struct Still {
    /// Simulated time of the image, s.
    at_s: f64,
    /// The renderer's settings.
    settings: RenderSettings,
    /// How the scene is drawn.
    look: Look,
    /// The PNG to write.
    path: PathBuf,
    /// The measured force (simulated time, N) at each step of the trace's window before the
    /// image, for its force inset.
    history: Vec<(f64, f64)>,
    /// Simulated time of the frame written and the adapter, once done.
    result: Option<Result<(f64, String), RenderError>>,
}

impl Still {
    /// Renders the step of `view` and writes the PNG; returns its time and the adapter.
    fn shoot(&self, view: &StepView<'_>) -> Result<(f64, String), RenderError> {
        let geometry = self.look.geometry(view)?;
        let mut renderer = Renderer::new(&geometry, &self.settings)?;
        for &(time_s, force_n) in &self.history {
            renderer.trace_sample(time_s, force_n);
        }
        let frame = self.look.poser(view).frame(view);
        let rgba = renderer.render(&frame)?;
        write_png(&self.path, self.settings.width, self.settings.height, rgba)?;
        Ok((view.time_s, renderer.adapter_info()))
    }
}

impl RunObserver for Still {
    fn after_step(&mut self, view: &StepView<'_>) {
        if self.result.is_some() {
            return;
        }
        if view.time_s + TIME_SLACK * self.at_s.max(1.0) >= self.at_s {
            self.result = Some(self.shoot(view));
            return;
        }
        let window_start_s = self.at_s - self.settings.overlays.trace_window_s;
        if view.time_s >= window_start_s && view.force_measured_n.is_finite() {
            self.history.push((view.time_s, view.force_measured_n));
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

/// The temporary directory of a render's run outputs when the request keeps none (`--out`
/// not given), removed after the run.
pub fn scratch_dir(request: &StillRequest) -> Option<PathBuf> {
    request
        .out
        .is_none()
        .then(|| std::env::temp_dir().join(format!("forcelab-render-{}", std::process::id())))
}

/// `forcelab render SCENE --at T OUT.png` of the loaded `scene`: runs it headless and writes
/// the instant `T`; `watch` sees the run too.
pub fn render_still(
    request: &StillRequest,
    scene: &Scene,
    watch: &mut dyn RunObserver,
) -> Result<()> {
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
        settings: render_settings(&overrides.apply(scene)),
        look: Look::of(scene),
        path: request.png.clone(),
        history: Vec::new(),
        result: None,
    };
    let temp = scratch_dir(request);
    let options = RunOptions {
        out_dir: request.out.clone().or_else(|| temp.clone()),
        search: None,
    };
    let run = run_with_progress(scene, &options, request.quiet, &mut Both(&mut still, watch));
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
    let result = run_scene(scene, options, &mut Both(&mut progress, observer));
    progress.finish();
    result.map(|_| ())
}

/// Prints the image's line, or turns what went wrong into the command's error.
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
