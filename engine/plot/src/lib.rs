//! Figures of a forcelab run from its `log.csv` alone (this crate knows nothing of the simulator).
//!
//! * [`paper_figure`]: stacked force / position / velocity panels on one time axis, in the style of
//!   Volpe & Khosla's force-control figures, then the plugin's channels (one panel per unit,
//!   [`PluginPanels`]); contact shaded from `true_in_contact`, controller
//!   regimes from a `ctl_*regime*` column as coloured strips along the top of each panel.
//! * [`channels_figure`]: any columns, **one panel per unit** (columns sharing a unit share a panel,
//!   panels in order of first appearance).
//! * [`grid_figure`]: a family of runs, panels in a grid, each a heat map over two categories or
//!   lines against one axis ([`GridFigure`]; `forcelab sweep`'s `sweep.png`).
//!
//! Units come from the column-name suffix (`_n` N, `_nm` N·m, `_rad` rad, `_rad_s` rad/s, `_m` m, …;
//! `forcelab_units`' table, the one the engine names its columns by);
//! a unitless reference `ref_X` takes the unit of its measured column `X_<unit>`. Output is PNG or
//! SVG by the output file's extension, drawn with plotters and a bundled DejaVu Sans font (no system
//! fonts or libraries). `NaN`, empty and infinite cells are gaps in the lines, and each drawing call
//! returns the columns that had them ([`NotDrawn`]) so that the caller can warn.

#![forbid(unsafe_code)]

mod error;
mod figure;
mod font;
mod grid_figure;
mod log;
mod select;
mod units;

#[cfg(test)]
mod tests;

pub use error::PlotError;
pub use figure::NotDrawn;
pub use grid_figure::{grid_figure, GridFigure, GridPanel, PanelBody, XAxis};
pub use log::{Log, TIME};
pub use select::{PluginPanels, MAX_PLUGIN_PANELS};
pub use units::{suffix_unit, unit_of};

use std::path::Path;

/// Size and title of a figure.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PlotOptions {
    /// Image width in pixels (200..=8000).
    pub width_px: u32,
    /// Image height in pixels (200..=8000).
    pub height_px: u32,
    /// Title above the panels; `None` or empty for none.
    pub title: Option<String>,
    /// The plugin panels under [`paper_figure`]'s own.
    pub plugin_panels: PluginPanels,
    /// When set, [`paper_figure`] makes the image taller (up to 4000 px) so that each panel
    /// gets at least this many pixels.
    pub min_panel_height_px: Option<u32>,
}

impl Default for PlotOptions {
    fn default() -> Self {
        PlotOptions {
            width_px: 1200,
            height_px: 800,
            title: None,
            plugin_panels: PluginPanels::Default,
            min_panel_height_px: None,
        }
    }
}

/// Draws the paper-style figure of a run to `out` (`.png` or `.svg`); returns the drawn columns
/// that had NaN, empty or infinite cells (left out of the lines), for a warning.
pub fn paper_figure(log: &Log, out: &Path, opts: &PlotOptions) -> Result<Vec<NotDrawn>, PlotError> {
    let fig = select::paper(log, &opts.plugin_panels)?;
    let mut opts = opts.clone();
    if let Some(each) = opts.min_panel_height_px {
        let n = u32::try_from(fig.panels.len()).unwrap_or(u32::MAX);
        opts.height_px = opts.height_px.max(n.saturating_mul(each).min(4000));
    }
    draw(&fig, out, &opts)
}

/// Draws the named columns, one panel per unit, to `out` (`.png` or `.svg`); returns the
/// columns that had NaN, empty or infinite cells, as [`paper_figure`] does.
pub fn channels_figure(
    log: &Log,
    channels: &[String],
    out: &Path,
    opts: &PlotOptions,
) -> Result<Vec<NotDrawn>, PlotError> {
    draw(&select::channels(log, channels)?, out, opts)
}

fn draw(
    fig: &figure::Figure<'_>,
    out: &Path,
    opts: &PlotOptions,
) -> Result<Vec<NotDrawn>, PlotError> {
    figure::render(fig, out, opts)?;
    Ok(figure::not_drawn(fig))
}
