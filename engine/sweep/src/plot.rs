//! `[plot]`: what `sweep.png` shows — metrics of the runs against one axis (lines, one per
//! value of a second axis) or over two axes (heat maps), one panel per metric and per value
//! of a facet axis.

use crate::axes::{format_value, Axis};
use crate::error::SweepError;
use crate::row::SweepRow;
use crate::table::{summary_scalars, Scalars};
use forcelab_plot::{GridFigure, GridPanel, PanelBody, XAxis};
use serde::{Deserialize, Serialize};
use std::ops::Range;
use toml::Spanned;

/// The most metrics and facet values one `sweep.png` shows.
pub const MAX_PANELS: usize = 48;

/// How the metric is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PlotKind {
    /// The metric against `x`, one line per value of `y` (if given).
    Lines,
    /// The metric over `x` and `y`, a coloured cell per pair.
    Heatmap,
}

/// A validated `[plot]` table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlotSpec {
    /// Lines or heat map.
    pub kind: PlotKind,
    /// The `summary.json` keys drawn, one row of panels each.
    pub metrics: Vec<String>,
    /// The axis along x (by its name).
    pub x: String,
    /// The second axis: the lines (lines) or the y axis (heat map, required).
    pub y: Option<String>,
    /// An axis with one column of panels per value.
    pub facet: Option<String>,
}

/// `[plot]` as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawPlot {
    #[serde(default)]
    kind: Option<Spanned<String>>,
    #[serde(default)]
    metric: Option<Spanned<String>>,
    #[serde(default)]
    metrics: Option<Spanned<Vec<String>>>,
    x: Spanned<String>,
    #[serde(default)]
    y: Option<Spanned<String>>,
    #[serde(default)]
    facet: Option<Spanned<String>>,
}

/// Checks `[plot]` against the axes: `x`, `y` and `facet` name distinct axes, a heat map
/// has `y`, and there is `metric` or `metrics` (not both).
pub(crate) fn read_plot(
    raw: &Spanned<RawPlot>,
    axes: &[Axis],
    at: &dyn Fn(Range<usize>, &str, String) -> SweepError,
) -> Result<PlotSpec, SweepError> {
    let p = raw.get_ref();
    let kind = match p.kind.as_ref().map(|k| (k.get_ref().as_str(), k.span())) {
        None | Some(("lines", _)) => PlotKind::Lines,
        Some(("heatmap", _)) => PlotKind::Heatmap,
        Some((other, span)) => {
            let message = format!("unknown kind `{other}`; expected lines or heatmap");
            return Err(at(span, "plot.kind", message));
        }
    };
    let metrics = match (&p.metric, &p.metrics) {
        (Some(m), None) => vec![m.get_ref().clone()],
        (None, Some(m)) if !m.get_ref().is_empty() => m.get_ref().clone(),
        _ => {
            let message = "give `metric` (a summary.json key) or a non-empty `metrics` list";
            return Err(at(raw.span(), "plot", message.into()));
        }
    };
    let axis = |name: &Spanned<String>, key: &str| -> Result<usize, SweepError> {
        axes.iter()
            .position(|a| &a.key == name.get_ref())
            .ok_or_else(|| {
                let names: Vec<&str> = axes.iter().map(|a| a.key.as_str()).collect();
                let message = format!(
                    "`{}` is not an axis of this sweep (axes: {})",
                    name.get_ref(),
                    names.join(", ")
                );
                at(name.span(), key, message)
            })
    };
    let x = axis(&p.x, "plot.x")?;
    let y = p.y.as_ref().map(|y| axis(y, "plot.y")).transpose()?;
    let facet = p
        .facet
        .as_ref()
        .map(|f| axis(f, "plot.facet"))
        .transpose()?;
    let named = [Some(x), y, facet];
    let distinct = named
        .iter()
        .flatten()
        .collect::<std::collections::BTreeSet<_>>()
        .len()
        == named.iter().flatten().count();
    if !distinct {
        return Err(at(
            raw.span(),
            "plot",
            "x, y and facet must be different axes".into(),
        ));
    }
    if kind == PlotKind::Heatmap && y.is_none() {
        return Err(at(
            raw.span(),
            "plot.y",
            "a heat map needs `y`, a second axis".into(),
        ));
    }
    let facets = facet.map_or(1, |f| axes[f].values.len());
    if metrics.len() * facets > MAX_PANELS {
        let message = format!(
            "{} metrics × {facets} facet values is more than {MAX_PANELS} panels",
            metrics.len()
        );
        return Err(at(raw.span(), "plot", message));
    }
    Ok(PlotSpec {
        kind,
        metrics,
        x: p.x.get_ref().clone(),
        y: p.y.as_ref().map(|y| y.get_ref().clone()),
        facet: p.facet.as_ref().map(|f| f.get_ref().clone()),
    })
}

impl PlotSpec {
    /// The figure of `rows`: one row of panels per metric, one column per facet value.
    /// Each cell or point is the mean of the metric over the variants that share its axis
    /// values (the axes not drawn vary among them) and ended `ok`; one with none is a gap. An
    /// error names a metric that no variant's summary has as a number.
    pub fn figure(
        &self,
        title: &str,
        axes: &[Axis],
        rows: &[SweepRow],
    ) -> Result<GridFigure, String> {
        let find = |name: &str| axes.iter().position(|a| a.key == name);
        let x = find(&self.x).ok_or_else(|| format!("no axis `{}`", self.x))?;
        let y = self.y.as_deref().and_then(find);
        let facet = self.facet.as_deref().and_then(find);
        let scalars: Vec<Scalars> = rows.iter().map(|r| summary_scalars(&r.summary)).collect();
        for metric in &self.metrics {
            if !scalars
                .iter()
                .any(|s| s.get(metric).is_some_and(is_plottable))
            {
                let mut known: Vec<&str> = scalars
                    .iter()
                    .flat_map(|s| s.iter())
                    .filter(|(_, v)| is_plottable(v))
                    .map(|(k, _)| k.as_str())
                    .collect();
                known.sort_unstable();
                known.dedup();
                return Err(format!(
                    "[plot] metric `{metric}` is not a number or boolean in any variant's summary.json (those there: {})",
                    known.join(", ")
                ));
            }
        }
        let facet_count = facet.map_or(1, |f| axes[f].values.len());
        let mut panels = Vec::with_capacity(self.metrics.len() * facet_count);
        for metric in &self.metrics {
            for f in 0..facet_count {
                let select = Select {
                    x,
                    y,
                    facet: facet.map(|a| (a, f)),
                };
                panels.push(self.panel(metric, axes, rows, &scalars, &select));
            }
        }
        Ok(GridFigure {
            title: title.to_string(),
            panels,
            columns: facet_count,
        })
    }

    /// One panel: `metric` for facet value `select.facet`.
    fn panel(
        &self,
        metric: &str,
        axes: &[Axis],
        rows: &[SweepRow],
        scalars: &[Scalars],
        select: &Select,
    ) -> GridPanel {
        let x_axis = &axes[select.x];
        let y_count = select.y.map_or(1, |y| axes[y].values.len());
        let values: Vec<Vec<Option<f64>>> = (0..y_count)
            .map(|j| {
                (0..x_axis.values.len())
                    .map(|i| mean(rows, scalars, metric, select, i, j))
                    .collect()
            })
            .collect();
        let y_labels: Vec<String> = select
            .y
            .map(|y| axes[y].values.iter().map(format_value).collect())
            .unwrap_or_else(|| vec![metric.to_string()]);
        let title = match select.facet {
            Some((f, v)) => format!(
                "{metric} — {} = {}",
                axes[f].key,
                format_value(&axes[f].values[v])
            ),
            None => metric.to_string(),
        };
        let body = match self.kind {
            PlotKind::Heatmap => PanelBody::Heatmap {
                y_label: select.y.map(|y| axes[y].key.clone()).unwrap_or_default(),
                y: y_labels,
                values,
                value_label: metric.to_string(),
            },
            PlotKind::Lines => PanelBody::Lines {
                y_label: metric.to_string(),
                series: y_labels.into_iter().zip(values).collect(),
            },
        };
        GridPanel {
            title,
            x_label: x_axis.key.clone(),
            x: x_positions(x_axis, self.kind),
            body,
        }
    }
}

/// Which axes a panel draws: x, the optional y, and the facet axis with its value.
struct Select {
    x: usize,
    y: Option<usize>,
    facet: Option<(usize, usize)>,
}

/// A metric that can be drawn: a number, or a boolean (as 0 or 1).
fn is_plottable(v: &serde_json::Value) -> bool {
    v.is_number() || v.is_boolean()
}

/// A plottable metric's value (a boolean as 0 or 1).
fn plotted_value(v: &serde_json::Value) -> Option<f64> {
    v.as_f64()
        .or_else(|| v.as_bool().map(|b| f64::from(u8::from(b))))
}

/// The mean of `metric` over the `ok` rows at x position `i`, y position `j` and the
/// panel's facet value (`scalars`: each row's summary as [`summary_scalars`] flattens it).
fn mean(
    rows: &[SweepRow],
    scalars: &[Scalars],
    metric: &str,
    select: &Select,
    i: usize,
    j: usize,
) -> Option<f64> {
    let at = |r: &SweepRow, axis: usize, position: usize| {
        r.variant.positions.get(axis) == Some(&position)
    };
    let values: Vec<f64> = rows
        .iter()
        .zip(scalars)
        .filter(|(r, _)| r.status == "ok" && at(r, select.x, i))
        .filter(|(r, _)| select.y.is_none_or(|y| at(r, y, j)))
        .filter(|(r, _)| select.facet.is_none_or(|(f, v)| at(r, f, v)))
        .filter_map(|(_, s)| s.get(metric).and_then(plotted_value))
        .filter(|v| v.is_finite())
        .collect();
    (!values.is_empty()).then(|| values.iter().sum::<f64>() / values.len() as f64)
}

/// The x positions: numbers to scale where every value is a number and the panel is lines,
/// else categories in axis order.
fn x_positions(axis: &Axis, kind: PlotKind) -> XAxis {
    let numbers: Option<Vec<f64>> = axis
        .values
        .iter()
        .map(|v| v.as_float().or_else(|| v.as_integer().map(|i| i as f64)))
        .collect();
    match numbers {
        Some(n) if kind == PlotKind::Lines => XAxis::Numbers(n),
        _ => XAxis::Categories(axis.values.iter().map(format_value).collect()),
    }
}
