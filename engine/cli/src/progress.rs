//! The terminal progress bar of `forcelab run` and `forcelab render`, and [`Both`], which
//! runs two observers in turn.

use forcelab_runtime::{Interruption, Manifest, RunObserver, StepView, Summary};
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;

/// A progress bar on a terminal only: over simulated time, or over video frames when filming
/// (the frame count is set by the video recorder, the simulated time shown as a message).
pub(crate) struct Progress {
    /// The bar, when stderr is a terminal and the command is not `--quiet`.
    bar: Option<ProgressBar>,
    /// Whether the bar counts video frames rather than simulated milliseconds.
    frames: bool,
}

impl Progress {
    /// A bar over `duration_s` of simulated time.
    pub(crate) fn new(duration_s: f64, quiet: bool) -> Self {
        let len = (duration_s * 1000.0).round() as u64;
        let template = "{bar:40} {pos}/{len} ms simulated  {elapsed} [{eta} left]";
        Self {
            bar: Self::styled(len, template, quiet),
            frames: false,
        }
    }

    /// A bar over `frames` video frames.
    pub(crate) fn frames(frames: u64, quiet: bool) -> Self {
        let template = "{bar:40} {pos}/{len} frames  {msg}  {elapsed} [{eta} left]";
        Self {
            bar: Self::styled(frames, template, quiet),
            frames: true,
        }
    }

    /// A bar of `len` steps drawn with `template`, or none when quiet or not on a terminal.
    fn styled(len: u64, template: &str, quiet: bool) -> Option<ProgressBar> {
        (!quiet && std::io::stderr().is_terminal()).then(|| {
            let bar = ProgressBar::new(len);
            bar.set_style(
                ProgressStyle::with_template(template)
                    .unwrap_or_else(|_| ProgressStyle::default_bar()),
            );
            bar
        })
    }

    /// A handle on the bar (shared, not a copy), if one is shown.
    pub(crate) fn bar(&self) -> Option<ProgressBar> {
        self.bar.clone()
    }

    /// Removes the bar.
    pub(crate) fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

impl RunObserver for Progress {
    /// Printed on stderr (above the bar, when one is shown).
    fn warning(&mut self, message: &str) {
        match &self.bar {
            Some(bar) => bar.suspend(|| eprintln!("warning: {message}")),
            None => eprintln!("warning: {message}"),
        }
    }

    fn progress(&mut self, sim_time_s: f64, _duration_s: f64) {
        let Some(bar) = &self.bar else {
            return;
        };
        let ms = (sim_time_s * 1000.0).round() as u64;
        if self.frames {
            bar.set_message(format!("{ms} ms simulated"));
        } else {
            bar.set_position(ms);
        }
    }
}

/// Two observers, in turn.
pub(crate) struct Both<'a>(pub &'a mut dyn RunObserver, pub &'a mut dyn RunObserver);

impl RunObserver for Both<'_> {
    fn started(&mut self, manifest: &Manifest) {
        self.0.started(manifest);
        self.1.started(manifest);
    }

    fn warning(&mut self, message: &str) {
        self.0.warning(message);
        self.1.warning(message);
    }

    fn progress(&mut self, sim_time_s: f64, duration_s: f64) {
        self.0.progress(sim_time_s, duration_s);
        self.1.progress(sim_time_s, duration_s);
    }

    fn after_step(&mut self, view: &StepView<'_>) {
        self.0.after_step(view);
        self.1.after_step(view);
    }

    fn should_stop(&self) -> bool {
        self.0.should_stop() || self.1.should_stop()
    }

    fn finished(&mut self, summary: &Summary) {
        self.0.finished(summary);
        self.1.finished(summary);
    }

    /// The first one's, else the second's.
    fn interruption(&self) -> Option<Interruption> {
        self.0.interruption().or_else(|| self.1.interruption())
    }
}
