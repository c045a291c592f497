//! `plot.png` of a run: the paper-style figure of its `log.csv`, titled `scene — plugin` and
//! with the plugin panels its scene asked for, from the `manifest.json` beside it (so that the
//! supervising process can draw it from the files after a crash, as the run does at its end).

use forcelab_plot::{
    channels_figure, paper_figure, Log, NotDrawn, PlotError, PlotOptions, PluginPanels,
};
use std::path::{Path, PathBuf};

/// Writes `plot.png` (the paper-style figure) for a run directory holding its `log.csv` and
/// `manifest.json` (gaps in the run's own columns, such as a force before the sensor's first
/// sample, are not warned about).
pub fn plot_run(out_dir: &Path) -> Result<(), PlotError> {
    plot_log(&out_dir.join("log.csv"), None, None).map(drop)
}

/// Draws the figure of a run's `log_path`: the paper-style figure (titled and paneled from the
/// `manifest.json` beside it), or `channels` (one panel per unit), to `out` (default
/// `plot.png` or `channels.png` beside the log); returns where it went and the columns with
/// cells left out. Every [`PlotError`] names its file.
pub fn plot_log(
    log_path: &Path,
    channels: Option<Vec<String>>,
    out: Option<PathBuf>,
) -> Result<(PathBuf, Vec<NotDrawn>), PlotError> {
    let log = Log::read(log_path)?;
    let dir = log_path.parent().unwrap_or(Path::new("."));
    let default_name = if channels.is_some() {
        "channels.png"
    } else {
        "plot.png"
    };
    let out = out.unwrap_or_else(|| dir.join(default_name));
    let manifest = read_manifest(dir);
    let opts = PlotOptions {
        title: Some(run_title(log_path, manifest.as_ref())),
        plugin_panels: plugin_panels(manifest.as_ref()),
        min_panel_height_px: Some(220),
        ..PlotOptions::default()
    };
    let not_drawn = match channels {
        Some(list) => channels_figure(&log, &list, &out, &opts)?,
        None => paper_figure(&log, &out, &opts)?,
    };
    Ok((out, not_drawn))
}

/// The plugin panels a run asked for: `manifest.json`'s `plot_channels` (the scene's
/// `[output] plot_channels`), else the default.
fn plugin_panels(manifest: Option<&serde_json::Value>) -> PluginPanels {
    let list = manifest
        .and_then(|m| m.get("plot_channels"))
        .and_then(serde_json::Value::as_array);
    match list {
        Some(items) => PluginPanels::Columns(
            items
                .iter()
                .filter_map(|v| v.as_str().map(str::to_string))
                .collect(),
        ),
        None => PluginPanels::Default,
    }
}

/// The run's manifest.json beside the log; a missing or unreadable one gives `None` (only the
/// title and the plugin panels depend on it).
fn read_manifest(dir: &Path) -> Option<serde_json::Value> {
    forcelab_files::read_text(&dir.join("manifest.json"), forcelab_files::Cap::MANIFEST)
        .ok()
        .and_then(|text| serde_json::from_str::<serde_json::Value>(&text).ok())
}

/// `scene — plugin` from the run's manifest, else the run directory's name.
fn run_title(log_path: &Path, manifest: Option<&serde_json::Value>) -> String {
    let dir = log_path.parent().unwrap_or(Path::new("."));
    let field = |key: &str| manifest.and_then(|m| m.get(key)?.as_str().map(str::to_string));
    let scene = field("scene_path").map(|p| {
        Path::new(&p)
            .file_stem()
            .map_or(p.clone(), |s| s.to_string_lossy().into_owned())
    });
    let fallback = || {
        dir.file_name().map_or_else(
            || log_path.display().to_string(),
            |n| n.to_string_lossy().into_owned(),
        )
    };
    match (scene, field("plugin_name")) {
        (Some(scene), Some(plugin)) => format!("{scene} — {plugin}"),
        (Some(scene), None) => scene,
        _ => fallback(),
    }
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
        std::fs::write(
            dir.join("manifest.json"),
            r#"{"scene_path":"scenes/demo/beam_tap.toml","plugin_name":"joint_pd"}"#,
        )
        .unwrap();
        dir
    }

    #[test]
    fn plot_run_writes_plot_png_titled_from_the_manifest() {
        let dir = run_dir("run");
        plot_run(&dir).unwrap();
        assert!(dir.join("plot.png").exists());
        assert_eq!(
            run_title(&dir.join("log.csv"), read_manifest(&dir).as_ref()),
            "beam_tap — joint_pd"
        );
        std::fs::remove_dir_all(dir).unwrap();
    }
}
