//! The process that runs the simulation: [`execute`] does a job under a [`Watch`], as the
//! supervised child (`forcelab __child run ...`) or in forcelab's own process
//! (`--in-process`).

use super::exit::ExitClass;
use super::protocol::{Report, Start};
use super::watch::Watch;
use crate::commands::{self, VideoArgs};
use crate::jobs::Job;
use crate::still::{self, StillRequest};
use crate::video::VideoOverrides;
use anyhow::Result;
use forcelab_runtime::{output_dir, PluginLibrary, PluginSearch, RunOptions, StepDeadline};
use forcelab_scene::Scene;
use std::path::PathBuf;

/// Does `job` under `watch`; prints its error, if any, and returns how it ended.
pub fn execute(job: Job, watch: &mut Watch) -> ExitClass {
    match run_job(job, watch) {
        Ok(()) => ExitClass::Ok,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitClass::of_error(&e)
        }
    }
}

/// Loads the scene, reports the start, and does the job.
fn run_job(job: Job, watch: &mut Watch) -> Result<()> {
    let mut scene = forcelab_scene::load_scene(job.scene())?;
    match job {
        Job::Run(a) => {
            // The scene's file stays the one cited in every error; only these two change.
            if let Some(plugin) = &a.plugin {
                scene.controller.plugin.clone_from(plugin);
            }
            if let Some(ticks) = a.ticks {
                let period_s = scene.timing.control_period_s;
                scene.duration_s = scene.duration_s.min(ticks as f64 * period_s);
            }
            let options = RunOptions {
                out_dir: a.out.clone(),
                search: None,
            };
            watch.start(start(&scene, Some(output_dir(&scene, &options)), false));
            let video = VideoArgs {
                video: a.video,
                frames: a.frames,
                ffmpeg: a.ffmpeg,
                overrides: VideoOverrides {
                    size: a.size,
                    fps: a.fps,
                    speed: a.speed,
                },
            };
            commands::run(&scene, &a.scene, a.out, a.quiet, video, watch)
        }
        Job::Render(a) => {
            let request = StillRequest {
                scene: a.scene,
                at_s: a.at,
                png: a.png,
                out: a.out,
                size: a.size,
                quiet: a.quiet,
            };
            let scratch = still::scratch_dir(&request);
            let dir = request.out.clone().or_else(|| scratch.clone());
            watch.start(start(&scene, dir, scratch.is_some()));
            still::render_still(&request, &scene, watch)
        }
        Job::Check(a) => {
            watch.start(start(&scene, None, false));
            let checked = commands::check(&scene, &a.scene);
            watch.send(&Report::Finished {
                status: if checked.is_ok() { "ok" } else { "error" }.into(),
            });
            checked
        }
    }
}

/// The start report of `scene`, its outputs going to `out_dir`.
fn start(scene: &Scene, out_dir: Option<PathBuf>, scratch: bool) -> Start {
    let plugin = &scene.controller.plugin;
    let deadline = StepDeadline::of(scene);
    // Only to name the plugin if the child dies (in create, say): the run resolves and opens
    // it again (the same loaded library) and reports a failure itself.
    let plugin_path = PluginSearch::standard(&scene.dir).resolve(plugin).ok();
    let plugin_name = plugin_path
        .as_deref()
        .and_then(|path| PluginLibrary::open(path).ok())
        .map(|library| library.name_and_version().0);
    Start {
        scene: scene.path.clone(),
        plugin: plugin_name.unwrap_or_else(|| plugin.clone()),
        plugin_path,
        out_dir,
        scratch,
        control_period_s: scene.timing.control_period_s,
        steps_per_tick: scene.timing.steps_per_tick,
        step_deadline_s: deadline.seconds,
        step_deadline_source: deadline.source(),
        max_wall_s: scene.safety.max_wall_s,
    }
}
