//! Figures of a family of runs: panels in a grid, each a heat map over two categories or
//! lines of a value against one axis (`forcelab sweep`'s `sweep.png`).

use crate::figure::{output, Drawing};
use crate::{font, PlotError, PlotOptions};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// A grid of panels under one title.
#[derive(Debug, Clone, PartialEq)]
pub struct GridFigure {
    /// The title above the panels.
    pub title: String,
    /// The panels, row by row.
    pub panels: Vec<GridPanel>,
    /// Panels per row (at least 1).
    pub columns: usize,
}

/// One panel.
#[derive(Debug, Clone, PartialEq)]
pub struct GridPanel {
    /// The panel's title (the metric, and the facet's value).
    pub title: String,
    /// The x axis's label (the axis name, which ends in its unit).
    pub x_label: String,
    /// The x positions.
    pub x: XAxis,
    /// What is drawn over them.
    pub body: PanelBody,
}

/// The positions along x.
#[derive(Debug, Clone, PartialEq)]
pub enum XAxis {
    /// Numbers, drawn to scale (in the order given).
    Numbers(Vec<f64>),
    /// Categories, evenly spaced in the order given.
    Categories(Vec<String>),
}

impl XAxis {
    /// The number of positions.
    pub fn len(&self) -> usize {
        match self {
            XAxis::Numbers(v) => v.len(),
            XAxis::Categories(v) => v.len(),
        }
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// A panel's content; `None` values (a variant that failed or lacks the metric) are gaps,
/// grey cells in a heat map.
#[derive(Debug, Clone, PartialEq)]
pub enum PanelBody {
    /// A heat map: `values[j][i]` at x position `i` and y category `j`, coloured on the
    /// panel's own scale (its colour bar is labelled `value_label`).
    Heatmap {
        /// The y axis's label.
        y_label: String,
        /// The y categories, bottom to top.
        y: Vec<String>,
        /// One row per y category, one value per x position.
        values: Vec<Vec<Option<f64>>>,
        /// The colour bar's label (the metric).
        value_label: String,
    },
    /// Lines: one per series, one value per x position.
    Lines {
        /// The y axis's label (the metric).
        y_label: String,
        /// `(legend label, values)` per line.
        series: Vec<(String, Vec<Option<f64>>)>,
    },
}

/// Draws `fig` to `out` (`.png` or `.svg`).
pub fn grid_figure(fig: &GridFigure, out: &Path, opts: &PlotOptions) -> Result<(), PlotError> {
    if fig.panels.is_empty() || fig.panels.iter().any(|p| p.x.is_empty()) {
        return Err(PlotError::NoData {
            path: out.to_path_buf(),
            reason: "no panel, or a panel without x positions".into(),
        });
    }
    output(&Grid(fig), out, opts)
}

/// [`GridFigure`] as a [`Drawing`].
struct Grid<'a>(&'a GridFigure);

impl Drawing for Grid<'_> {
    type Out = ();
    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> Result<(), String> {
        draw_grid(&root, self.0).map_err(|e| e.to_string())?;
        root.present().map_err(|e| e.to_string())
    }
}

/// Text size for an image of `height` px with `rows` panel rows.
fn font_px(width: u32, height: u32, rows: usize, columns: usize) -> u32 {
    let per_panel = (height as f64 / rows.max(1) as f64).min(width as f64 / columns.max(1) as f64);
    ((per_panel / 26.0) as u32).clamp(9, 18)
}

type DrawResult<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

fn draw_grid<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &GridFigure,
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let columns = fig.columns.max(1);
    let rows = fig.panels.len().div_ceil(columns);
    let (w, h) = root.dim_in_pixel();
    let px = font_px(w, h, rows, columns);
    let body = root.titled(&fig.title, (font::FAMILY, px * 4 / 3).into_font())?;
    let areas = body.split_evenly((rows, columns));
    for (panel, area) in fig.panels.iter().zip(areas.iter()) {
        match &panel.body {
            PanelBody::Heatmap { .. } => heatmap(area, panel, px)?,
            PanelBody::Lines { .. } => lines(area, panel, px)?,
        }
    }
    Ok(())
}

/// The x labels of `x` at the category/number positions.
fn x_label(x: &XAxis, v: f64) -> String {
    match x {
        XAxis::Numbers(_) => short(v),
        XAxis::Categories(c) => {
            let i = v.round();
            if (v - i).abs() < 1e-6 && i >= 0.0 {
                c.get(i as usize).cloned().unwrap_or_default()
            } else {
                String::new()
            }
        }
    }
}

/// A cell's number in 3 significant digits (`118`, `4.02`, `0.0367`, `1.6e-6`), short enough
/// to fit its cell.
fn short(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    if v.abs() >= 1e4 || v.abs() < 1e-2 {
        return format!("{v:.1e}");
    }
    let decimals = (2 - v.abs().log10().floor() as i32).max(0) as usize;
    let s = format!("{v:.decimals$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        &s
    };
    if s == "-0" {
        "0".into()
    } else {
        s.to_string()
    }
}

fn heatmap<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &GridPanel,
    px: u32,
) -> DrawResult<DB> {
    let PanelBody::Heatmap {
        y_label,
        y,
        values,
        value_label,
    } = &panel.body
    else {
        return Ok(());
    };
    let nx = panel.x.len();
    let ny = y.len().max(1);
    let finite = values
        .iter()
        .flatten()
        .flatten()
        .copied()
        .filter(|v| v.is_finite());
    let (lo, hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    let (plot_area, bar_area) =
        area.split_horizontally(area.dim_in_pixel().0.saturating_sub(px * 6));
    let font = (font::FAMILY, px).into_font();
    let x_cats = match &panel.x {
        XAxis::Categories(c) => XAxis::Categories(c.clone()),
        XAxis::Numbers(v) => XAxis::Categories(v.iter().map(|n| short(*n)).collect()),
    };
    let mut chart = ChartBuilder::on(&plot_area)
        .caption(&panel.title, font.clone())
        .margin(px / 2)
        .x_label_area_size(px * 3)
        .y_label_area_size(px * 7)
        .build_cartesian_2d(-0.5..nx as f64 - 0.5, -0.5..ny as f64 - 0.5)?;
    let y_cats = XAxis::Categories(y.clone());
    chart
        .configure_mesh()
        .disable_mesh()
        .x_labels(nx.min(12) * 2 + 1)
        .y_labels(ny.min(12) * 2 + 1)
        .x_label_formatter(&|v| x_label(&x_cats, *v))
        .y_label_formatter(&|v| x_label(&y_cats, *v))
        .x_desc(&panel.x_label)
        .y_desc(y_label)
        .label_style(font.clone())
        .draw()?;
    let text = nx * ny <= 120;
    for (j, row) in values.iter().enumerate() {
        for (i, v) in row.iter().enumerate() {
            let (x0, y0) = (i as f64 - 0.5, j as f64 - 0.5);
            let color = match v {
                Some(v) if v.is_finite() => colormap(unit(*v, lo, hi)),
                _ => RGBColor(200, 200, 200),
            };
            chart.draw_series(std::iter::once(Rectangle::new(
                [(x0, y0), (x0 + 1.0, y0 + 1.0)],
                color.filled(),
            )))?;
            if text {
                let label = v.filter(|v| v.is_finite()).map_or("—".to_string(), short);
                let ink = if unit(v.unwrap_or(lo), lo, hi) > 0.6 {
                    BLACK
                } else {
                    WHITE
                };
                let style = (font::FAMILY, px * 4 / 5)
                    .into_font()
                    .color(&ink)
                    .pos(text_center());
                chart.draw_series(std::iter::once(Text::new(
                    label,
                    (i as f64, j as f64),
                    style,
                )))?;
            }
        }
    }
    color_bar(&bar_area, lo, hi, value_label, px)
}

/// The centre anchor for cell labels.
fn text_center() -> plotters::style::text_anchor::Pos {
    use plotters::style::text_anchor::{HPos, Pos, VPos};
    Pos::new(HPos::Center, VPos::Center)
}

/// `v` on `[lo, hi]` as a fraction in [0, 1] (0.5 when the range is empty).
fn unit(v: f64, lo: f64, hi: f64) -> f64 {
    if hi > lo {
        ((v - lo) / (hi - lo)).clamp(0.0, 1.0)
    } else {
        0.5
    }
}

/// A perceptually ordered colour for `t` in [0, 1] (viridis, by its key colours).
fn colormap(t: f64) -> RGBColor {
    const KEYS: [(u8, u8, u8); 6] = [
        (68, 1, 84),
        (65, 68, 135),
        (42, 120, 142),
        (34, 168, 132),
        (122, 209, 81),
        (253, 231, 37),
    ];
    let x = t.clamp(0.0, 1.0) * (KEYS.len() - 1) as f64;
    let i = (x.floor() as usize).min(KEYS.len() - 2);
    let f = x - i as f64;
    let mix = |a: u8, b: u8| (a as f64 + (b as f64 - a as f64) * f).round() as u8;
    let (a, b) = (KEYS[i], KEYS[i + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

fn color_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    lo: f64,
    hi: f64,
    label: &str,
    px: u32,
) -> DrawResult<DB> {
    if !lo.is_finite() {
        return Ok(());
    }
    let font = (font::FAMILY, px * 4 / 5).into_font();
    let mut chart = ChartBuilder::on(area)
        .margin_top(px * 3)
        .margin_bottom(px * 4)
        .y_label_area_size(0)
        .right_y_label_area_size(px * 4)
        .build_cartesian_2d(0.0..1.0, lo..if hi > lo { hi } else { lo + 1.0 })?;
    let (_, top) = (lo, if hi > lo { hi } else { lo + 1.0 });
    let steps = 64;
    for k in 0..steps {
        let a = lo + (top - lo) * k as f64 / steps as f64;
        let b = lo + (top - lo) * (k + 1) as f64 / steps as f64;
        let color = colormap((k as f64 + 0.5) / steps as f64);
        chart.draw_series(std::iter::once(Rectangle::new(
            [(0.0, a), (1.0, b)],
            color.filled(),
        )))?;
    }
    chart
        .configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_labels(5)
        .y_label_formatter(&|v| short(*v))
        .y_desc(label)
        .label_style(font)
        .draw()?;
    Ok(())
}

/// Line colours: the time figures' palette.
const LINE_COLORS: [RGBColor; 8] = crate::select::PALETTE;

fn lines<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &GridPanel,
    px: u32,
) -> DrawResult<DB> {
    let PanelBody::Lines { y_label, series } = &panel.body else {
        return Ok(());
    };
    let xs: Vec<f64> = match &panel.x {
        XAxis::Numbers(v) => v.clone(),
        XAxis::Categories(c) => (0..c.len()).map(|i| i as f64).collect(),
    };
    let (x_lo, x_hi) = span(xs.iter().copied(), 0.5);
    let (y_lo, y_hi) = span(
        series.iter().flat_map(|(_, v)| v.iter().flatten().copied()),
        0.05,
    );
    let font = (font::FAMILY, px).into_font();
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, font.clone())
        .margin(px / 2)
        .x_label_area_size(px * 3)
        .y_label_area_size(px * 5)
        .build_cartesian_2d(x_lo..x_hi, y_lo..y_hi)?;
    let x_axis = panel.x.clone();
    let categories = matches!(x_axis, XAxis::Categories(_));
    chart
        .configure_mesh()
        .x_labels(if categories { xs.len() * 2 + 1 } else { 8 })
        .x_label_formatter(&|v| x_label(&x_axis, *v))
        .y_label_formatter(&|v| short(*v))
        .x_desc(&panel.x_label)
        .y_desc(y_label)
        .label_style(font.clone())
        .draw()?;
    for (k, (label, values)) in series.iter().enumerate() {
        let color = LINE_COLORS[k % LINE_COLORS.len()];
        let points: Vec<(f64, f64)> = xs
            .iter()
            .zip(values)
            .filter_map(|(x, v)| v.filter(|v| v.is_finite()).map(|v| (*x, v)))
            .collect();
        let drawn = chart.draw_series(LineSeries::new(points.clone(), color.stroke_width(2)))?;
        if series.len() > 1 {
            drawn.label(label.clone()).legend(move |(x, y)| {
                PathElement::new([(x, y), (x + 16, y)], color.stroke_width(2))
            });
        }
        chart.draw_series(points.iter().map(|p| Circle::new(*p, 3, color.filled())))?;
    }
    if series.len() > 1 {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .label_font(font)
            .draw()?;
    }
    Ok(())
}

/// The range of `values` widened by `pad` of itself (or by ±1 when it is a point; 0..1 when
/// there are none).
fn span(values: impl Iterator<Item = f64>, pad: f64) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let width = if hi > lo { hi - lo } else { 1.0 };
    let pad = if hi > lo { width * pad } else { 1.0 };
    (lo - pad, hi + pad)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn figure(body: PanelBody, x: XAxis) -> GridFigure {
        GridFigure {
            title: "t".into(),
            columns: 2,
            panels: vec![GridPanel {
                title: "p".into(),
                x_label: "d0_deg".into(),
                x,
                body,
            }],
        }
    }

    #[test]
    fn a_heat_map_colours_cells_by_value() {
        let out = std::env::temp_dir().join(format!("forcelab-grid-{}.png", std::process::id()));
        let body = PanelBody::Heatmap {
            y_label: "material".into(),
            y: vec!["a".into(), "b".into()],
            values: vec![
                vec![Some(0.0), Some(1.0), None],
                vec![Some(2.0), Some(3.0), Some(4.0)],
            ],
            value_label: "final_force_n".into(),
        };
        let x = XAxis::Numbers(vec![-10.0, 0.0, 10.0]);
        grid_figure(&figure(body, x), &out, &PlotOptions::default()).unwrap();
        let img = image::open(&out).unwrap().to_rgb8();
        assert_eq!(img.dimensions(), (1200, 800));
        // The lowest value is viridis' dark purple, the highest its yellow: both are there.
        let has = |c: [u8; 3]| img.pixels().any(|p| p.0 == c);
        assert!(has([68, 1, 84]), "the lowest cell's colour");
        assert!(has([253, 231, 37]), "the highest cell's colour");
        assert!(has([200, 200, 200]), "the missing cell is grey");
        std::fs::remove_file(out).ok();
    }

    #[test]
    fn lines_skip_missing_points_and_refuse_an_empty_figure() {
        let out = std::env::temp_dir().join(format!("forcelab-grid-l-{}.svg", std::process::id()));
        let body = PanelBody::Lines {
            y_label: "peak_n".into(),
            series: vec![
                ("a".into(), vec![Some(1.0), None]),
                ("b".into(), vec![Some(2.0), Some(3.0)]),
            ],
        };
        let x = XAxis::Categories(vec!["x".into(), "y".into()]);
        grid_figure(&figure(body.clone(), x), &out, &PlotOptions::default()).unwrap();
        let svg = std::fs::read_to_string(&out).unwrap();
        assert!(svg.contains("peak_n") && svg.contains("d0_deg"));
        std::fs::remove_file(&out).ok();
        let empty = figure(body, XAxis::Numbers(Vec::new()));
        assert!(matches!(
            grid_figure(&empty, &out, &PlotOptions::default()),
            Err(PlotError::NoData { .. })
        ));
    }

    #[test]
    fn numbers_are_short() {
        assert_eq!(short(4.0), "4");
        assert_eq!(short(0.1234567), "0.123");
        assert_eq!(short(2.0e6), "2.0e6");
        assert_eq!(short(-0.0), "0");
        assert_eq!(short(117.998), "118");
        assert_eq!(short(-0.3190), "-0.319");
        assert_eq!(short(4.0186), "4.02");
        assert_eq!(short(1.62e-6), "1.6e-6");
        assert_eq!(short(2.5), "2.5");
        assert_eq!(unit(5.0, 0.0, 10.0), 0.5);
        assert_eq!(colormap(0.0), RGBColor(68, 1, 84));
        assert_eq!(colormap(1.0), RGBColor(253, 231, 37));
    }
}
