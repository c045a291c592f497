//! A backend-independent description of a figure (stacked panels on one time axis) and its renderer.

use crate::{font, PlotError, PlotOptions};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::borrow::Cow;
use std::ops::Range;
use std::path::Path;

/// Smallest and largest image side accepted, in pixels.
pub(crate) const SIZE_LIMITS: (u32, u32) = (200, 8000);

/// One line in a panel.
#[derive(Debug, Clone)]
pub(crate) struct Series<'a> {
    /// The log column drawn.
    pub column: &'a str,
    /// Legend label (the column name).
    pub label: String,
    /// One value per row, `NaN` for gaps (borrowed from the log, or offset copies).
    pub values: Cow<'a, [f64]>,
    /// Line colour.
    pub color: RGBColor,
    /// Dashed (references) or solid.
    pub dashed: bool,
}

/// One panel: lines sharing a unit.
#[derive(Debug, Clone)]
pub(crate) struct Panel<'a> {
    /// Y axis label, with unit.
    pub y_label: String,
    /// The lines.
    pub series: Vec<Series<'a>>,
    /// Whether the y range must contain zero (forces).
    pub include_zero: bool,
}

/// Time spans shaded in every panel (contact, controller regimes).
#[derive(Debug, Clone)]
pub(crate) struct Shading {
    /// Legend label.
    pub label: String,
    /// Fill colour.
    pub color: RGBAColor,
    /// `[start, end)` time spans.
    pub spans: Vec<(f64, f64)>,
    /// Drawn as a strip along the top of each panel instead of full height.
    pub strip: bool,
}

/// A whole figure.
#[derive(Debug, Clone)]
pub(crate) struct Figure<'a> {
    /// The shared time axis.
    pub time: &'a [f64],
    /// Panels, top to bottom.
    pub panels: Vec<Panel<'a>>,
    /// Shaded spans.
    pub shadings: Vec<Shading>,
}

/// Where a panel's plotting area landed, in pixels, and its time range (for tests).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Geometry {
    /// Pixel columns of the plotting area.
    pub x: Range<i32>,
    /// Pixel rows of the plotting area.
    pub y: Range<i32>,
    /// Time range of the x axis.
    pub t: Range<f64>,
}

/// Fraction of a panel's height covered by a strip shading.
pub(crate) const STRIP_FRACTION: f64 = 0.06;

/// Sizes derived from the image size.
struct Style {
    font_px: u32,
    title_px: u32,
    y_label_area: u32,
    x_label_area: u32,
    legend_w: u32,
    margin: u32,
}

impl Style {
    fn new(opts: &PlotOptions, legend_text_w: u32) -> Self {
        let scale = (opts.width_px as f64 / 1200.0)
            .min(opts.height_px as f64 / 800.0)
            .max(0.4);
        let font_px = ((15.0 * scale) as u32).max(9);
        Style {
            font_px,
            title_px: font_px * 4 / 3,
            // Tick labels (`-5.0e-3`) and the rotated axis title beside them, whole.
            y_label_area: font_px * 7,
            x_label_area: font_px * 3,
            legend_w: (legend_text_w * 11 / 10 + font_px * 5).min(opts.width_px * 2 / 5),
            margin: font_px / 2 + 2,
        }
    }

    fn font(&self) -> TextStyle<'static> {
        (font::FAMILY, self.font_px).into_font().color(&BLACK)
    }
}

/// Draws `fig` to `out` (PNG or SVG by extension) and returns where each panel landed.
pub(crate) fn render(
    fig: &Figure,
    out: &Path,
    opts: &PlotOptions,
) -> Result<Vec<Geometry>, PlotError> {
    output(&TimeFigure(fig, opts), out, opts)
}

/// Something drawn on a whole image, PNG or SVG.
pub(crate) trait Drawing {
    /// What drawing tells (where panels landed, for tests).
    type Out;
    /// Draws on `root`.
    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> Result<Self::Out, String>;
}

/// The time-axis figure as a [`Drawing`].
struct TimeFigure<'f, 'a>(&'f Figure<'a>, &'f PlotOptions);

impl Drawing for TimeFigure<'_, '_> {
    type Out = Vec<Geometry>;
    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> Result<Self::Out, String> {
        finish(root, self.0, self.1)
    }
}

/// Draws `drawing` in memory and writes it to `out` (PNG or SVG by extension): a failed
/// write is the operating system's own message.
pub(crate) fn output<D: Drawing>(
    drawing: &D,
    out: &Path,
    opts: &PlotOptions,
) -> Result<D::Out, PlotError> {
    check_size(opts)?;
    font::register();
    let draw_err = |e: String| PlotError::Draw {
        path: out.to_path_buf(),
        message: e,
    };
    let ext = out
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let size = (opts.width_px, opts.height_px);
    let write_err = |message: String| PlotError::Write {
        path: out.to_path_buf(),
        message,
    };
    let (told, bytes) = match ext.as_deref() {
        Some("png") => {
            let (w, h) = size;
            let mut rgb = vec![0u8; w as usize * h as usize * 3];
            let area = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
            let told = drawing.draw(area).map_err(draw_err)?;
            (told, encode_png(&rgb, size).map_err(write_err)?)
        }
        Some("svg") => {
            let mut svg = String::new();
            let area = SVGBackend::with_string(&mut svg, size).into_drawing_area();
            (drawing.draw(area).map_err(draw_err)?, svg.into_bytes())
        }
        _ => {
            return Err(PlotError::UnsupportedFormat {
                path: out.to_path_buf(),
            })
        }
    };
    std::fs::write(out, bytes).map_err(|e| write_err(e.to_string()))?;
    Ok(told)
}

/// The PNG file of an RGB image of `size` pixels.
fn encode_png(rgb: &[u8], (w, h): (u32, u32)) -> Result<Vec<u8>, String> {
    use image::ImageEncoder;
    let mut png = Vec::new();
    image::codecs::png::PngEncoder::new(&mut png)
        .write_image(rgb, w, h, image::ColorType::Rgb8)
        .map_err(|e| e.to_string())?;
    Ok(png)
}

/// A column whose non-finite cells (NaN, empty, ±inf) were left out of a figure.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct NotDrawn {
    /// The column.
    pub column: String,
    /// How many of its values are not finite.
    pub count: usize,
    /// How many rows it has.
    pub rows: usize,
}

impl std::fmt::Display for NotDrawn {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "column `{}`: {} of {} values are NaN, empty or infinite; those points are not drawn",
            self.column, self.count, self.rows
        )
    }
}

/// The time column and every drawn column that has non-finite values, each once, in order.
pub(crate) fn not_drawn(fig: &Figure) -> Vec<NotDrawn> {
    let drawn = fig.panels.iter().flat_map(|p| &p.series);
    let columns = std::iter::once((crate::TIME, fig.time))
        .chain(drawn.map(|s| (s.column, s.values.as_ref())));
    let mut found: Vec<NotDrawn> = Vec::new();
    for (column, values) in columns {
        let count = values.iter().filter(|v| !v.is_finite()).count();
        if count > 0 && !found.iter().any(|n| n.column == column) {
            found.push(NotDrawn {
                column: column.to_string(),
                count,
                rows: values.len(),
            });
        }
    }
    found
}

fn check_size(opts: &PlotOptions) -> Result<(), PlotError> {
    let (min, max) = SIZE_LIMITS;
    let ok = |v: u32| (min..=max).contains(&v);
    if ok(opts.width_px) && ok(opts.height_px) {
        return Ok(());
    }
    Err(PlotError::BadSize {
        width_px: opts.width_px,
        height_px: opts.height_px,
        min,
        max,
    })
}

fn finish<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    fig: &Figure,
    opts: &PlotOptions,
) -> Result<Vec<Geometry>, String> {
    let geometry = draw_figure(&root, fig, opts).map_err(|e| e.to_string())?;
    root.present().map_err(|e| e.to_string())?;
    Ok(geometry)
}

type DrawResult<T, DB> = Result<T, DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

fn draw_figure<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &Figure,
    opts: &PlotOptions,
) -> DrawResult<Vec<Geometry>, DB> {
    root.fill(&WHITE)?;
    let style = Style::new(opts, legend_text_width(root, fig, opts)?);
    let body = match opts.title.as_deref().filter(|t| !t.is_empty()) {
        Some(title) => root.titled(title, (font::FAMILY, style.title_px).into_font())?,
        None => root.clone(),
    };
    let t = time_range(fig.time);
    let rows = split_rows(&body, fig.panels.len(), &style);
    let mut geometry = Vec::with_capacity(fig.panels.len());
    for (i, (panel, area)) in fig.panels.iter().zip(&rows).enumerate() {
        let (chart_area, legend_area) =
            area.split_horizontally(area.dim_in_pixel().0.saturating_sub(style.legend_w));
        let last = i + 1 == fig.panels.len();
        let g = draw_panel(&chart_area, fig, panel, t.clone(), last, &style)?;
        let shadings = if i == 0 { fig.shadings.as_slice() } else { &[] };
        let top = g.y.start - legend_area.get_base_pixel().1;
        draw_legend(&legend_area, panel, shadings, top, &style)?;
        geometry.push(g);
    }
    Ok(geometry)
}

/// Splits the body into one row per panel; the bottom row also holds the time axis labels.
fn split_rows<DB: DrawingBackend>(
    body: &DrawingArea<DB, Shift>,
    n: usize,
    style: &Style,
) -> Vec<DrawingArea<DB, Shift>> {
    let height = body.dim_in_pixel().1 as f64;
    let per_panel = (height - style.x_label_area as f64).max(n as f64) / n as f64;
    let breaks: Vec<i32> = (1..n)
        .map(|i| (per_panel * i as f64).round() as i32)
        .collect();
    body.split_by_breakpoints::<i32, i32, _, _>([], breaks)
}

fn legend_text_width<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &Figure,
    opts: &PlotOptions,
) -> DrawResult<u32, DB> {
    let font = Style::new(opts, 0).font();
    let labels = fig
        .panels
        .iter()
        .flat_map(|p| p.series.iter().map(|s| s.label.as_str()));
    let mut widest = 0;
    for label in labels.chain(fig.shadings.iter().map(|s| s.label.as_str())) {
        widest = widest.max(root.estimate_text_size(label, &font)?.0);
    }
    Ok(widest)
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    fig: &Figure,
    panel: &Panel,
    t: Range<f64>,
    last: bool,
    style: &Style,
) -> DrawResult<Geometry, DB> {
    let y = y_range(panel);
    let mut chart = ChartBuilder::on(area)
        .margin_top(style.margin)
        .margin_right(style.margin)
        .margin_left(style.margin)
        .margin_bottom(if last { 0 } else { style.margin })
        .x_label_area_size(if last { style.x_label_area } else { 0 })
        .y_label_area_size(style.y_label_area)
        .build_cartesian_2d(t.clone(), y.clone())?;
    let y_fmt = tick_formatter(&y);
    let t_fmt = tick_formatter(&t);
    chart
        .configure_mesh()
        .x_labels(10)
        .y_labels(6)
        .x_desc(if last { "time [s]" } else { "" })
        .y_desc(panel.y_label.as_str())
        .x_label_formatter(&t_fmt)
        .y_label_formatter(&y_fmt)
        .label_style(style.font())
        .axis_desc_style(style.font())
        .bold_line_style(RGBColor(220, 220, 220))
        .light_line_style(TRANSPARENT)
        .draw()?;
    for shading in &fig.shadings {
        draw_shading(&mut chart, shading, &y)?;
    }
    let max_points = 4 * area.dim_in_pixel().0 as usize;
    for series in &panel.series {
        draw_series(&mut chart, fig.time, series, max_points)?;
    }
    let (x, y_px) = chart.plotting_area().get_pixel_range();
    Ok(Geometry { x, y: y_px, t })
}

type Chart<'a, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

fn draw_shading<DB: DrawingBackend>(
    chart: &mut Chart<DB>,
    shading: &Shading,
    y: &Range<f64>,
) -> DrawResult<(), DB> {
    let bottom = if shading.strip {
        y.end - STRIP_FRACTION * (y.end - y.start)
    } else {
        y.start
    };
    let rects = shading
        .spans
        .iter()
        .map(|&(t0, t1)| Rectangle::new([(t0, bottom), (t1, y.end)], shading.color.filled()));
    chart.draw_series(rects)?;
    Ok(())
}

fn draw_series<DB: DrawingBackend>(
    chart: &mut Chart<DB>,
    time: &[f64],
    series: &Series,
    max_points: usize,
) -> DrawResult<(), DB> {
    let style = series.color.stroke_width(2);
    for segment in segments(time, &series.values) {
        let points = decimate(&segment, max_points);
        if series.dashed {
            chart.draw_series(DashedLineSeries::new(points, 8, 5, style))?;
            continue;
        }
        for run in monotone_runs(&points) {
            chart.draw_series(LineSeries::new(run.iter().copied(), style))?;
        }
    }
    Ok(())
}

fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    shadings: &[Shading],
    top: i32,
    style: &Style,
) -> DrawResult<(), DB> {
    let step = (style.font_px * 3 / 2) as i32;
    let sample = (style.font_px * 2) as i32;
    let x0 = style.margin as i32;
    let rows = area.dim_in_pixel().1 as i32;
    let mut y = top + step / 2;
    for series in &panel.series {
        let line = [(x0, y), (x0 + sample, y)];
        if series.dashed {
            area.draw(&PathElement::new(
                vec![line[0], (x0 + sample / 2 - 2, y)],
                series.color.stroke_width(2),
            ))?;
            area.draw(&PathElement::new(
                vec![(x0 + sample / 2 + 3, y), line[1]],
                series.color.stroke_width(2),
            ))?;
        } else {
            area.draw(&PathElement::new(
                line.to_vec(),
                series.color.stroke_width(2),
            ))?;
        }
        legend_text(area, &series.label, (x0 + sample + 6, y), style)?;
        y += step;
    }
    let room = ((rows - y) / step).max(0) as usize;
    for shading in shadings.iter().take(room) {
        let h = step / 3;
        area.draw(&Rectangle::new(
            [(x0, y - h), (x0 + sample, y + h)],
            shading.color.filled(),
        ))?;
        legend_text(area, &shading.label, (x0 + sample + 6, y), style)?;
        y += step;
    }
    Ok(())
}

fn legend_text<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
    at: (i32, i32),
    style: &Style,
) -> DrawResult<(), DB> {
    let font = style.font().pos(plotters::style::text_anchor::Pos::new(
        plotters::style::text_anchor::HPos::Left,
        plotters::style::text_anchor::VPos::Center,
    ));
    area.draw(&Text::new(text.to_string(), at, font))
}

/// The runs of consecutive rows where both time and value are finite.
pub(crate) fn segments(time: &[f64], values: &[f64]) -> Vec<Vec<(f64, f64)>> {
    let mut out = vec![Vec::new()];
    for (&t, &v) in time.iter().zip(values) {
        if t.is_finite() && v.is_finite() {
            if let Some(s) = out.last_mut() {
                s.push((t, v));
            }
        } else if out.last().is_some_and(|s| !s.is_empty()) {
            out.push(Vec::new());
        }
    }
    out.retain(|s| !s.is_empty());
    out
}

/// Splits a line at its local extrema in y (runs share the break vertex). plotters joins wide lines
/// with unlimited miters, so a spike drawn as one path sprouts long needles; monotone runs turn by at
/// most 90 degrees, which keeps each miter within the line width.
pub(crate) fn monotone_runs(points: &[(f64, f64)]) -> Vec<&[(f64, f64)]> {
    let mut runs = Vec::new();
    let (mut start, mut rising) = (0, None);
    for i in 1..points.len() {
        let dy = points[i].1 - points[i - 1].1;
        let now = (dy != 0.0).then_some(dy > 0.0);
        if now.is_some() && rising.is_some() && now != rising {
            runs.push(&points[start..i]);
            start = i - 1;
        }
        rising = now.or(rising);
    }
    runs.push(&points[start..]);
    runs
}

/// Keeps at most about `max_points` points, preserving each bucket's minimum and maximum (spikes stay visible).
pub(crate) fn decimate(points: &[(f64, f64)], max_points: usize) -> Vec<(f64, f64)> {
    let buckets = (max_points / 2).max(1);
    if points.len() <= max_points.max(2) {
        return points.to_vec();
    }
    let per_bucket = points.len().div_ceil(buckets);
    let mut out = Vec::with_capacity(2 * buckets);
    for chunk in points.chunks(per_bucket) {
        let lo = chunk
            .iter()
            .enumerate()
            .min_by(|a, b| a.1 .1.total_cmp(&b.1 .1))
            .map_or(0, |(i, _)| i);
        let hi = chunk
            .iter()
            .enumerate()
            .max_by(|a, b| a.1 .1.total_cmp(&b.1 .1))
            .map_or(0, |(i, _)| i);
        out.push(chunk[lo.min(hi)]);
        if lo != hi {
            out.push(chunk[lo.max(hi)]);
        }
    }
    out
}

/// The finite span of the time column plus the last row's tick (a unit span for a single row).
pub(crate) fn time_range(time: &[f64]) -> Range<f64> {
    let (lo, hi) = finite_bounds(time.iter().copied()).unwrap_or((0.0, 1.0));
    if hi > lo {
        lo..hi + (hi - lo) / (time.len() - 1) as f64
    } else {
        lo..lo + 1.0
    }
}

/// A padded y range covering every finite value of the panel (and zero when asked).
pub(crate) fn y_range(panel: &Panel) -> Range<f64> {
    let values = panel.series.iter().flat_map(|s| s.values.iter().copied());
    let zero = panel.include_zero.then_some(0.0);
    let Some((lo, hi)) = finite_bounds(values.chain(zero)) else {
        return -1.0..1.0;
    };
    let span = hi - lo;
    if span <= f64::EPSILON * hi.abs().max(lo.abs()).max(1e-300) {
        let half = (hi.abs() * 0.1).max(1e-3);
        return lo - half..hi + half;
    }
    let pad = 0.06 * span;
    let lo = if panel.include_zero && lo == 0.0 {
        lo - 0.02 * span
    } else {
        lo - pad
    };
    lo..hi + pad + STRIP_FRACTION * span
}

fn finite_bounds(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values.filter(|v| v.is_finite()).fold(None, |acc, v| {
        Some(acc.map_or((v, v), |(lo, hi): (f64, f64)| (lo.min(v), hi.max(v))))
    })
}

/// Tick labels with as many decimals as the tick spacing needs; scientific notation for extreme scales.
pub(crate) fn tick_formatter(range: &Range<f64>) -> impl Fn(&f64) -> String {
    let step = (range.end - range.start).abs() / 6.0;
    let magnitude = range.start.abs().max(range.end.abs());
    let scientific = step < 1e-3 || magnitude >= 1e5;
    let decimals = (-step.log10().floor()).clamp(0.0, 6.0) as usize;
    move |v: &f64| {
        let v = if v.abs() < step * 1e-6 { 0.0 } else { *v };
        if scientific {
            format!("{v:.1e}")
        } else {
            format!("{v:.decimals$}")
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segments_skip_nan_gaps() {
        let t = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0];
        let v = [1.0, f64::NAN, 2.0, 3.0, f64::NAN, f64::NAN];
        assert_eq!(
            segments(&t, &v),
            vec![vec![(0.0, 1.0)], vec![(2.0, 2.0), (3.0, 3.0)]]
        );
        assert!(segments(&t, &[f64::NAN; 6]).is_empty());
    }

    #[test]
    fn runs_break_at_extrema() {
        let p = [
            (0.0, 0.0),
            (1.0, 1.0),
            (2.0, 1.0),
            (3.0, 2.0),
            (4.0, -1.0),
            (5.0, 3.0),
        ];
        let runs = monotone_runs(&p);
        assert_eq!(runs, [&p[0..4], &p[3..5], &p[4..6]]);
        assert_eq!(monotone_runs(&p[..1]), [&p[..1]]);
    }

    #[test]
    fn decimation_keeps_spikes() {
        let points: Vec<(f64, f64)> = (0..10_000)
            .map(|i| (i as f64, if i == 4321 { 50.0 } else { 0.0 }))
            .collect();
        let kept = decimate(&points, 400);
        assert!(kept.len() <= 400);
        assert!(kept.contains(&(4321.0, 50.0)));
        assert_eq!(decimate(&points[..10], 400).len(), 10);
    }

    #[test]
    fn ranges_are_padded_and_never_empty() {
        let flat = [2.0; 4];
        let panel = |values, include_zero| Panel {
            y_label: String::new(),
            series: vec![Series {
                column: "a",
                label: "a".into(),
                values: Cow::Borrowed(values),
                color: BLACK,
                dashed: false,
            }],
            include_zero,
        };
        let r = y_range(&panel(&flat, false));
        assert!(r.start < 2.0 && r.end > 2.0);
        let r = y_range(&panel(&[1.0, 3.0, f64::NAN], true));
        assert!(r.start < 0.0 && r.end > 3.0);
        assert_eq!(y_range(&panel(&[f64::NAN], false)), -1.0..1.0);
        assert_eq!(time_range(&[0.5]), 0.5..1.5);
    }

    #[test]
    fn tick_labels_match_the_scale() {
        assert_eq!(tick_formatter(&(0.0..2.0))(&0.5), "0.5");
        assert_eq!(tick_formatter(&(0.0..60.0))(&20.0), "20");
        assert_eq!(tick_formatter(&(-0.51..-0.49))(&-0.5), "-0.500");
        assert_eq!(tick_formatter(&(0.0..1e-5))(&5e-6), "5.0e-6");
    }
}
