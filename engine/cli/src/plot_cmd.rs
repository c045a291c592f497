//! `forcelab plot LOG.csv [--channels a,b,c] [--out plot.png|.svg]` (the figure itself is
//! `forcelab_runtime::plot_log`'s, the one a run draws).

use anyhow::{bail, Result};
use forcelab_runtime::plot_log;
use std::path::{Path, PathBuf};

/// Plots `log` (the paper-style figure, or `channels`, one panel per unit) and prints where it
/// went, after a warning for each drawn column with NaN, empty or infinite cells.
pub fn plot(log: &Path, channels: Option<Vec<String>>, out: Option<PathBuf>) -> Result<()> {
    let channels = channels.map(|list| {
        list.iter()
            .map(|c| c.trim().to_string())
            .filter(|c| !c.is_empty())
            .collect::<Vec<_>>()
    });
    if channels.as_ref().is_some_and(Vec::is_empty) {
        bail!("--channels is empty: name columns of {}", log.display());
    }
    let (written, not_drawn) = plot_log(log, channels, out)?;
    for column in not_drawn {
        eprintln!("warning: {}: {column}", log.display());
    }
    say!("wrote {}", written.display());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run_dir(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("forcelab-plot-cmd-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let rows = "time_s,q_j1_rad,force_measured_n,true_in_contact\n0,0,0,0\n0.001,0.1,2,1\n0.002,0.2,3,1\n";
        std::fs::write(dir.join("log.csv"), rows).unwrap();
        dir
    }

    #[test]
    fn channels_default_to_channels_png_and_svg_by_extension() {
        let dir = run_dir("channels");
        let log = dir.join("log.csv");
        plot(
            &log,
            Some(vec!["force_measured_n".into(), " q_j1_rad".into()]),
            None,
        )
        .unwrap();
        assert!(dir.join("channels.png").exists());
        plot(&log, None, Some(dir.join("fig.svg"))).unwrap();
        assert!(std::fs::read_to_string(dir.join("fig.svg"))
            .unwrap()
            .contains("force_measured_n"));
        let err = plot(&log, Some(vec!["nope".into()]), None).unwrap_err();
        assert!(format!("{err:#}").contains("nope"), "{err:#}");
        assert!(plot(&log, Some(vec![" ".into()]), None).is_err());
        std::fs::remove_dir_all(dir).unwrap();
    }
}
