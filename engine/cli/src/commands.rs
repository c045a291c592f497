//! The subcommands.

use anyhow::{Context, Result};
use forcelab_runtime::{output_dir, run_scene, RunObserver, RunOptions};
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

/// A progress bar over simulated time, shown on a terminal only.
struct Progress {
    bar: Option<ProgressBar>,
}

impl Progress {
    fn new(duration_s: f64, quiet: bool) -> Self {
        let bar = (!quiet && std::io::stderr().is_terminal()).then(|| {
            let bar = ProgressBar::new((duration_s * 1000.0).round() as u64);
            bar.set_style(
                ProgressStyle::with_template(
                    "{bar:40} {pos}/{len} ms simulated  {elapsed} [{eta} left]",
                )
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
            );
            bar
        });
        Self { bar }
    }
}

impl RunObserver for Progress {
    fn progress(&mut self, sim_time_s: f64, _duration_s: f64) {
        if let Some(bar) = &self.bar {
            bar.set_position((sim_time_s * 1000.0).round() as u64);
        }
    }
}

/// `forcelab run`.
pub fn run(scene_path: &Path, out: Option<PathBuf>, quiet: bool) -> Result<()> {
    let scene = forcelab_scene::load_scene(scene_path)?;
    let options = RunOptions {
        out_dir: out,
        search: None,
    };
    let dir = output_dir(&scene, &options);
    let mut progress = Progress::new(scene.duration_s, quiet);
    let result = run_scene(&scene, &options, &mut progress);
    if let Some(bar) = &progress.bar {
        bar.finish_and_clear();
    }
    // A failed run keeps its partial log: plot that too.
    if dir.join("log.csv").is_file() {
        if let Err(e) = crate::plot_cmd::plot_run(&dir) {
            eprintln!("warning: no plot.png: {e:#}");
        }
    }
    let report = result.with_context(|| {
        format!(
            "run of {} failed; what was written so far is in {}",
            scene_path.display(),
            dir.display()
        )
    })?;
    let s = &report.summary;
    println!(
        "{}: {:.3} s simulated in {} physics steps, {} control ticks, {:.2} s wall ({:.2}x real time)",
        scene.name, s.sim_time_s, s.physics_steps, s.control_ticks, s.wall_time_s, s.real_time_factor
    );
    println!(
        "peak contact force {:.3} N, {} contact losses, {} torque saturations{}",
        s.peak_contact_force_n,
        s.contact_losses,
        s.torque_saturations,
        s.final_force_error_n
            .map(|e| format!(", final force error {e:.4} N"))
            .unwrap_or_default()
    );
    println!("outputs in {}", report.out_dir.display());
    Ok(())
}

/// `forcelab check`.
pub fn check(scene_path: &Path) -> Result<()> {
    let scene = forcelab_scene::load_scene(scene_path)?;
    let summary = forcelab_runtime::check_scene(&scene)
        .with_context(|| format!("{} is not runnable", scene_path.display()))?;
    println!("{}: ok ({summary})", scene_path.display());
    Ok(())
}
