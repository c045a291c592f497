//! The `run` and `check` subcommands.

use crate::progress::{Both, Progress};
use crate::video::{video_target, VideoOverrides};
use anyhow::{bail, Context, Result};
use forcelab_film::{VideoRecorder, VideoReport};
use forcelab_render::RenderError;
use forcelab_runtime::{output_dir, run_scene, RunError, RunObserver, RunOptions, RunReport};
use forcelab_scene::Scene;
use std::path::{Path, PathBuf};

/// What `run_scene` returns.
type RunResult = Result<RunReport, RunError>;

/// What `forcelab run` films, if anything.
#[derive(Debug, Clone, Default)]
pub struct VideoArgs {
    /// `--video PATH`.
    pub video: Option<PathBuf>,
    /// `--frames DIR`.
    pub frames: Option<PathBuf>,
    /// `--ffmpeg`.
    pub ffmpeg: bool,
    /// `--size`, `--fps`, `--speed`.
    pub overrides: VideoOverrides,
}

/// `forcelab run` of the loaded `scene` (read from `scene_path`); `watch` sees the run too
/// (signals, time limits, the supervisor's progress reports).
pub fn run(
    scene: &Scene,
    scene_path: &Path,
    out: Option<PathBuf>,
    quiet: bool,
    video: VideoArgs,
    watch: &mut dyn RunObserver,
) -> Result<()> {
    let target = video_target(video.video, video.frames, video.ffmpeg)?;
    if target.is_none() && video.overrides.any() {
        bail!("--size, --fps and --speed need --video PATH or --frames DIR");
    }
    video.overrides.check(scene)?;
    let options = RunOptions {
        out_dir: out,
        search: None,
    };
    let dir = output_dir(scene, &options);
    let recorder = target.map(|t| VideoRecorder::new(scene, video.overrides.apply(scene), t));
    // The run draws plot.png at its end, of a failed run's partial log too.
    let (result, video) = run_filmed(scene, &options, quiet, recorder, watch);
    let report = result.map_err(|e| {
        let ended = match e {
            RunError::Interrupted { .. } => "was interrupted",
            RunError::Timeout { .. } => "timed out",
            _ => "failed",
        };
        anyhow::Error::new(e).context(format!(
            "run of {} {ended}; what was written so far is in {}",
            scene_path.display(),
            dir.display()
        ))
    });
    if let Ok(report) = &report {
        print_report(&scene.name, report);
    }
    let video = video.map(report_video).transpose();
    match (report, video) {
        (Err(run), Err(video)) => {
            eprintln!("warning: {video:#}");
            Err(run)
        }
        (Err(e), _) | (_, Err(e)) => Err(e),
        (Ok(_), Ok(_)) => Ok(()),
    }
}

/// Runs `scene` with a progress bar and, if given, the video recorder; returns the run's and
/// the video's results.
fn run_filmed(
    scene: &Scene,
    options: &RunOptions,
    quiet: bool,
    recorder: Option<VideoRecorder>,
    watch: &mut dyn RunObserver,
) -> (RunResult, Option<Result<VideoReport, RenderError>>) {
    let Some(mut recorder) = recorder else {
        let mut progress = Progress::new(scene.duration_s, quiet);
        let result = run_scene(scene, options, &mut Both(&mut progress, watch));
        progress.finish();
        return (result, None);
    };
    let mut progress = Progress::frames(recorder.expected_frames(scene.duration_s), quiet);
    if let Some(bar) = progress.bar() {
        let frames = bar.clone();
        recorder.on_frames(move |n| frames.set_position(n));
        recorder.on_warning(move |w| bar.suspend(|| eprintln!("warning: {w}")));
    } else {
        recorder.on_warning(|w| eprintln!("warning: {w}"));
    }
    let mut filmed = Both(&mut progress, &mut recorder);
    let result = run_scene(scene, options, &mut Both(&mut filmed, watch));
    progress.finish();
    (result, Some(recorder.finish()))
}

/// Prints the video line, or turns the video error into the command's error.
fn report_video(video: Result<VideoReport, RenderError>) -> Result<()> {
    let v = video.context("no video (the run's log, summary and plot are written)")?;
    let s = &v.stats;
    eprintln!(
        "video: {} frames ({:.2} s of video) in {}, {:.0} kB, {:.1} frames/s rendered on {}",
        s.frames,
        s.duration_s,
        s.path.display(),
        s.bytes as f64 / 1e3,
        s.frames as f64 / v.wall_s.max(1e-9),
        v.adapter
    );
    Ok(())
}

/// Prints the run's summary lines.
fn print_report(name: &str, report: &RunReport) {
    let s = &report.summary;
    say!(
        "{}: {:.3} s simulated in {} physics steps, {} control ticks, {:.2} s wall ({:.2}x real time)",
        name, s.sim_time_s, s.physics_steps, s.control_ticks, s.wall_time_s, s.real_time_factor
    );
    say!(
        "peak contact force {:.3} N, {} contact losses, {} torque saturations{}",
        s.peak_contact_force_n,
        s.contact_losses,
        s.torque_saturations,
        s.final_force_error_n
            .map(|e| format!(", final force error {e:.4} N"))
            .unwrap_or_default()
    );
    if let Some(refined) = s.impact_refined_steps {
        say!(
            "impact substeps: {refined} of {} physics steps refined",
            s.physics_steps
        );
    }
    for line in controller_lines(s) {
        say!("{line}");
    }
    say!("outputs in {}", report.out_dir.display());
}

/// What the plugin answered besides OK, for the console: each count with its first message.
fn controller_lines(s: &forcelab_runtime::Summary) -> Vec<String> {
    let mut lines = Vec::new();
    let first = |m: &Option<String>| {
        m.as_deref()
            .map(|m| format!("; first at {m}"))
            .unwrap_or_default()
    };
    if s.controller_warnings > 0 {
        lines.push(format!(
            "controller: {} ticks answered Warning{}",
            s.controller_warnings,
            first(&s.controller_first_warning)
        ));
    }
    if s.controller_discards > 0 {
        lines.push(format!(
            "controller: {} ticks answered Discard (the previous command held){}",
            s.controller_discards,
            first(&s.controller_first_discard)
        ));
    }
    // The first non-finite value of each log channel (the run went on; the column holds it).
    lines.extend(
        s.controller_messages
            .iter()
            .filter(|m| m.contains("(its first non-finite value)"))
            .map(|m| format!("controller: warning: {m}")),
    );
    lines
}

/// `forcelab check` of the loaded `scene` (read from `scene_path`).
pub fn check(scene: &Scene, scene_path: &Path) -> Result<()> {
    let summary = forcelab_runtime::check_scene(scene)
        .with_context(|| format!("{} is not runnable", scene_path.display()))?;
    for warning in &summary.warnings {
        eprintln!("warning: {warning}");
    }
    say!("{}: ok ({summary})", scene_path.display());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn console_lines_name_answers_and_non_finite_channels() {
        let s = forcelab_runtime::Summary {
            controller_warnings: 3,
            controller_first_warning: Some("tick 4: slow".into()),
            controller_messages: vec![
                "tick 4: slow".into(),
                "tick 9: log channel `fe` is NaN (its first non-finite value)".into(),
            ],
            ..Default::default()
        };
        let lines = controller_lines(&s);
        assert_eq!(
            lines,
            [
                "controller: 3 ticks answered Warning; first at tick 4: slow",
                "controller: warning: tick 9: log channel `fe` is NaN (its first non-finite value)"
            ]
        );
    }
}
