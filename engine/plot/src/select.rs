//! Which columns go into which panel, with which colour.

use crate::figure::{Figure, Panel, Series, Shading};
use crate::log::TIME;
use crate::units::{axis_label, partner, unit_of};
use crate::{Log, PlotError};
use forcelab_units::quantity;
use plotters::style::{Color, RGBAColor, RGBColor, BLACK};
use std::borrow::Cow;

/// Line colours (matplotlib's tab10), in assignment order.
pub(crate) const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

/// Fill of the contact bands (from `true_in_contact`).
pub(crate) const CONTACT: RGBAColor = RGBAColor(120, 120, 120, 0.2);

/// Fills of the regime strips (from `ctl_regime`), one per distinct value.
const REGIMES: [RGBColor; 6] = [
    RGBColor(255, 187, 120),
    RGBColor(152, 223, 138),
    RGBColor(174, 199, 232),
    RGBColor(255, 152, 150),
    RGBColor(197, 176, 213),
    RGBColor(219, 219, 141),
];

/// Column flagging rows in contact.
const IN_CONTACT: &str = "true_in_contact";

/// Lines are drawn relative to their start when the panel's span exceeds this many times the widest line's.
const OFFSET_RATIO: f64 = 5.0;

/// Most joints drawn in one paper-figure panel.
const MAX_JOINTS: usize = 6;

/// A joint whose range is below this share of the widest joint's range is left out of the paper figure.
const STILL_SHARE: f64 = 0.05;

/// Most plugin panels the paper figure adds by default.
pub const MAX_PLUGIN_PANELS: usize = 3;

/// The paper-style figure: force, position and velocity panels, then the plugin's channels
/// (`plugin`), with contact and regime shading.
pub(crate) fn paper<'a>(log: &'a Log, plugin: &PluginPanels) -> Result<Figure<'a>, PlotError> {
    let time = timeline(log)?;
    let joints = moving_joints(log);
    let groups = [
        force_group(log),
        position_group(log, &joints),
        velocity_group(log, &joints),
    ];
    let mut panels: Vec<Panel> = groups
        .into_iter()
        .filter_map(|g| g.map(|g| g.panel(log)))
        .collect();
    let plugin_groups = match plugin {
        PluginPanels::Default => {
            let drawn: Vec<&str> = panels
                .iter()
                .flat_map(|p| p.series.iter().map(|s| s.column))
                .collect();
            let fresh: Vec<String> = varying_plugin_columns(log)
                .into_iter()
                .filter(|c| !drawn.contains(&c.as_str()))
                .collect();
            let mut g = unit_groups(log, &fresh)?;
            g.truncate(MAX_PLUGIN_PANELS);
            g
        }
        PluginPanels::Columns(names) => unit_groups(log, names)?,
    };
    panels.extend(plugin_groups.into_iter().map(|g| g.panel(log)));
    if panels.is_empty() {
        return Err(no_data(log, "no force, position or velocity column"));
    }
    Ok(Figure {
        time,
        panels,
        shadings: shadings(log, time),
    })
}

/// Any columns, one panel per unit (in order of first appearance), with contact and regime shading.
pub(crate) fn channels<'a>(log: &'a Log, channels: &[String]) -> Result<Figure<'a>, PlotError> {
    let time = timeline(log)?;
    if channels.is_empty() {
        return Err(no_data(log, "no channels given"));
    }
    let panels = unit_groups(log, channels)?
        .into_iter()
        .map(|g| g.panel(log))
        .collect();
    Ok(Figure {
        time,
        panels,
        shadings: shadings(log, time),
    })
}

/// Which of the plugin's columns get panels under the paper figure.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub enum PluginPanels {
    /// Its `ctl_*` columns that vary, one panel per unit, at most [`MAX_PLUGIN_PANELS`].
    #[default]
    Default,
    /// These columns (any of the log's), one panel per unit; empty for none.
    Columns(Vec<String>),
}

/// The plugin's `ctl_*` columns whose finite values are not all equal, but for a regime flag
/// (drawn as strips).
fn varying_plugin_columns(log: &Log) -> Vec<String> {
    log.names()
        .filter(|n| n.starts_with("ctl_") && !n.contains("regime"))
        .filter(|n| span(log.column(n).unwrap_or(&[])) > 0.0)
        .map(str::to_string)
        .collect()
}

/// The named columns grouped by unit, groups in order of first appearance.
fn unit_groups<'a>(log: &'a Log, names: &[String]) -> Result<Vec<Group<'a>>, PlotError> {
    let mut groups: Vec<Group> = Vec::new();
    for name in names {
        let name = log.name(name)?;
        let unit = unit_of(log, name);
        match groups.iter_mut().find(|g| g.unit == unit) {
            Some(g) => g.columns.push(name),
            None => groups.push(Group {
                quantity: quantity(unit).to_string(),
                unit,
                columns: vec![name],
                relative: false,
            }),
        }
    }
    Ok(groups)
}

/// Columns sharing a panel.
struct Group<'a> {
    quantity: String,
    unit: &'static str,
    columns: Vec<&'a str>,
    /// Whether to draw each line relative to its start when the offsets would flatten the motion.
    relative: bool,
}

impl<'a> Group<'a> {
    /// A group named `quantity [unit]` from the columns that have the first column's unit.
    fn of(log: &Log, quantity: &str, columns: Vec<&'a str>) -> Option<Self> {
        let unit = unit_of(log, columns.first()?);
        let columns = columns
            .into_iter()
            .filter(|c| unit_of(log, c) == unit)
            .collect();
        Some(Group {
            quantity: quantity.to_string(),
            unit,
            columns,
            relative: false,
        })
    }

    /// The start value to subtract from each column, when the lines' offsets dwarf their motion.
    fn offsets(&self, log: &Log) -> Option<Vec<f64>> {
        let start = |c: &str| {
            log.column(partner(log, c).unwrap_or(c))
                .and_then(first_finite)
                .unwrap_or(0.0)
        };
        let offsets: Vec<f64> = self.columns.iter().map(|c| start(c)).collect();
        let spans: Vec<f64> = self
            .columns
            .iter()
            .map(|c| span(log.column(c).unwrap_or(&[])))
            .collect();
        let all: Vec<f64> = self
            .columns
            .iter()
            .flat_map(|c| log.column(c).unwrap_or(&[]).iter().copied())
            .collect();
        let widest = spans.iter().copied().fold(0.0, f64::max);
        (self.relative && widest > 0.0 && span(&all) > OFFSET_RATIO * widest).then_some(offsets)
    }

    /// The panel: references dashed, in their measured partner's colour (black when it has none here).
    fn panel(self, log: &'a Log) -> Panel<'a> {
        let offsets = self.offsets(log);
        let mut next = PALETTE.iter().cycle();
        let mut colors: Vec<(&str, RGBColor)> = Vec::new();
        for &c in self.columns.iter().filter(|c| !is_reference(c)) {
            colors.push((c, *next.next().unwrap_or(&BLACK)));
        }
        let series = self
            .columns
            .iter()
            .enumerate()
            .map(|(i, &c)| {
                let own = colors.iter().find(|(n, _)| *n == c).map(|(_, col)| *col);
                let paired = partner(log, c)
                    .and_then(|p| colors.iter().find(|(n, _)| *n == p))
                    .map(|(_, col)| *col);
                let (label, values) = shifted(
                    c,
                    log.column(c).unwrap_or(&[]),
                    offsets.as_ref().map(|o| o[i]),
                );
                Series {
                    column: c,
                    label,
                    values,
                    color: own.or(paired).unwrap_or(BLACK),
                    dashed: is_reference(c),
                }
            })
            .collect();
        let quantity = match offsets {
            Some(_) => format!("Δ {}", self.quantity),
            None => self.quantity,
        };
        Panel {
            y_label: axis_label(&quantity, self.unit),
            series,
            include_zero: self.unit == "N",
        }
    }
}

/// The label and values of a column, minus `offset` when there is one (`q_j2_rad − 0.350`).
fn shifted<'a>(name: &str, values: &'a [f64], offset: Option<f64>) -> (String, Cow<'a, [f64]>) {
    match offset {
        Some(o) if o != 0.0 => {
            let sign = if o > 0.0 { '−' } else { '+' };
            (
                format!("{name} {sign} {:.3}", o.abs()),
                values.iter().map(|v| v - o).collect(),
            )
        }
        _ => (name.to_string(), Cow::Borrowed(values)),
    }
}

fn first_finite(values: &[f64]) -> Option<f64> {
    values.iter().copied().find(|v| v.is_finite())
}

fn is_reference(name: &str) -> bool {
    name.starts_with("ref_")
}

fn timeline(log: &Log) -> Result<&[f64], PlotError> {
    let time = log.require(TIME)?;
    if time.is_empty() {
        return Err(no_data(log, "the log has a header but no rows"));
    }
    Ok(time)
}

fn no_data(log: &Log, reason: &str) -> PlotError {
    PlotError::NoData {
        path: log.path().to_path_buf(),
        reason: reason.to_string(),
    }
}

/// Measured, true and filtered forces, then the force references (drawn last, on top).
fn force_group(log: &Log) -> Option<Group<'_>> {
    let names: Vec<&str> = log.names().collect();
    let pick =
        |f: &dyn Fn(&str) -> bool| names.iter().copied().filter(|n| f(n)).collect::<Vec<_>>();
    let mut columns = pick(&|n| n == "force_measured_n" || n == "true_contact_force_n");
    columns.extend(pick(&|n| n.starts_with("ctl_") && n.contains("filt")));
    if columns.is_empty() {
        columns = pick(&|n| n.contains("force") && !is_reference(n) && unit_of(log, n) == "N");
    }
    columns.extend(pick(&|n| is_reference(n) && n.contains("force")));
    Group::of(log, "force", columns)
}

/// Tool positions when the log has them, else the moving joints' positions; with their references.
fn position_group<'a>(log: &'a Log, joints: &[&'a str]) -> Option<Group<'a>> {
    let tool: Vec<&str> = log
        .names()
        .filter(|n| n.contains("tool") && unit_of(log, n) == "m")
        .collect();
    let (quantity, mut columns) = match tool.is_empty() {
        false => ("tool position", tool),
        true if joints.iter().any(|j| unit_of(log, j) == "m") => {
            ("joint position", joints.to_vec())
        }
        true => ("joint angle", joints.to_vec()),
    };
    let refs: Vec<&str> = log
        .names()
        .filter(|n| partner(log, n).is_some_and(|p| columns.contains(&p)))
        .collect();
    columns.extend(refs);
    Group::of(log, quantity, columns).map(|g| Group {
        relative: true,
        ..g
    })
}

/// Tool velocities when the log has them, else the moving joints' true velocities; plus `ctl_*vel*`.
fn velocity_group<'a>(log: &'a Log, joints: &[&'a str]) -> Option<Group<'a>> {
    let tool: Vec<&str> = log
        .names()
        .filter(|n| n.contains("tool") && unit_of(log, n) == "m/s")
        .collect();
    let quantity = if tool.is_empty() {
        "joint velocity"
    } else {
        "tool velocity"
    };
    let mut columns = tool;
    if columns.is_empty() {
        columns = joints.iter().filter_map(|q| velocity_of(log, q)).collect();
    }
    columns.extend(
        log.names()
            .filter(|n| n.starts_with("ctl_") && n.contains("vel")),
    );
    Group::of(log, quantity, columns)
}

/// `true_qd_<joint>_<unit>_s` for the position column `q_<joint>_<unit>`.
fn velocity_of<'a>(log: &'a Log, q: &str) -> Option<&'a str> {
    let wanted = format!("true_qd_{}_s", q.strip_prefix("q_")?);
    log.names().find(|n| *n == wanted)
}

/// Joint position columns (`q_*`) that move or have a reference, at most [`MAX_JOINTS`].
fn moving_joints(log: &Log) -> Vec<&str> {
    let joints: Vec<(&str, f64)> = log
        .names()
        .filter(|n| n.starts_with("q_") && matches!(unit_of(log, n), "rad" | "m"))
        .map(|n| (n, span(log.column(n).unwrap_or(&[]))))
        .collect();
    let widest = joints.iter().map(|(_, s)| *s).fold(0.0, f64::max);
    let referenced = |q: &str| log.names().any(|n| partner(log, n) == Some(q));
    joints
        .into_iter()
        .filter(|&(q, s)| referenced(q) || s >= STILL_SHARE * widest)
        .map(|(q, _)| q)
        .take(MAX_JOINTS)
        .collect()
}

fn span(values: &[f64]) -> f64 {
    let finite = values.iter().copied().filter(|v| v.is_finite());
    let (lo, hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    if hi >= lo {
        hi - lo
    } else {
        0.0
    }
}

/// Contact bands from `true_in_contact`, regime strips from a `ctl_*regime*` column.
fn shadings(log: &Log, time: &[f64]) -> Vec<Shading> {
    let mut out = Vec::new();
    if let Some(flag) = log.column(IN_CONTACT) {
        let spans = spans(time, |i| flag[i] > 0.5);
        out.push(Shading {
            label: "in contact".into(),
            color: CONTACT,
            spans,
            strip: false,
        });
    }
    let regime = log
        .names()
        .find(|n| n.starts_with("ctl_") && n.contains("regime"));
    if let Some(values) = regime.and_then(|r| log.column(r)) {
        out.extend(regime_shadings(time, values));
    }
    out
}

fn regime_shadings(time: &[f64], values: &[f64]) -> Vec<Shading> {
    let mut distinct: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
    distinct.sort_by(f64::total_cmp);
    distinct.dedup();
    distinct
        .iter()
        .zip(REGIMES.iter().cycle())
        .map(|(&value, color)| Shading {
            label: format!("regime {value}"),
            color: color.to_rgba(),
            spans: spans(time, |i| values[i] == value),
            strip: true,
        })
        .collect()
}

/// Merged `[t_i, t_{i+1})` spans of the rows where `on(i)` holds (the last row lasts one typical step).
pub(crate) fn spans(time: &[f64], on: impl Fn(usize) -> bool) -> Vec<(f64, f64)> {
    let step = if time.len() > 1 {
        (time[time.len() - 1] - time[0]) / (time.len() - 1) as f64
    } else {
        0.0
    };
    let mut out: Vec<(f64, f64)> = Vec::new();
    for i in (0..time.len()).filter(|&i| on(i) && time[i].is_finite()) {
        let end = time
            .get(i + 1)
            .copied()
            .filter(|t| t.is_finite())
            .unwrap_or(time[i] + step);
        match out.last_mut() {
            Some(last) if last.1 == time[i] => last.1 = end,
            _ => out.push((time[i], end)),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const HEADER: &str = "time_s,q_j1_rad,q_j2_rad,q_j3_rad,force_measured_n,ref_q_j2,ref_force_n,\
ctl_force_filtered_n,ctl_regime,true_qd_j1_rad_s,true_qd_j2_rad_s,true_qd_j3_rad_s,true_contact_force_n,true_in_contact";

    fn log() -> Log {
        let rows = "0,0,0,0,0,0,0,0,0,0,0,0,0,0\n1,0,1,1,5,1,5,5,1,0,1,1,5,1\n";
        Log::parse(&format!("{HEADER}\n{rows}"), "x.csv").unwrap()
    }

    fn labels<'a>(panel: &'a Panel) -> Vec<&'a str> {
        panel.series.iter().map(|s| s.label.as_str()).collect()
    }

    #[test]
    fn paper_figure_picks_force_position_velocity() {
        let log = log();
        let fig = paper(&log, &PluginPanels::Default).unwrap();
        assert_eq!(
            fig.panels.len(),
            3,
            "the plugin's filtered force is in the force panel"
        );
        let [force, position, velocity] = &fig.panels[..] else {
            unreachable!()
        };
        assert_eq!(force.y_label, "force [N]");
        assert_eq!(
            labels(force),
            [
                "force_measured_n",
                "true_contact_force_n",
                "ctl_force_filtered_n",
                "ref_force_n"
            ]
        );
        assert_eq!(position.y_label, "joint angle [rad]");
        assert_eq!(labels(position), ["q_j2_rad", "q_j3_rad", "ref_q_j2"]);
        assert_eq!(labels(velocity), ["true_qd_j2_rad_s", "true_qd_j3_rad_s"]);
        assert_eq!(position.series[2].color, position.series[0].color);
        assert!(position.series[2].dashed && !position.series[0].dashed);
        assert_eq!(force.series[3].color, BLACK);
        assert_eq!(fig.shadings.len(), 3);
        assert_eq!(fig.shadings[0].spans, [(1.0, 2.0)]);
    }

    #[test]
    fn plugin_panels_add_the_plugin_s_columns_by_unit() {
        let header = format!("{HEADER},ctl_MezXVel_m_s,ctl_Fdot_n_s,ctl_gain");
        let rows = "0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,2
1,0,1,1,5,1,5,5,1,0,1,1,5,1,0.1,3,2
";
        let log = Log::parse(&format!("{header}\n{rows}"), "x.csv").unwrap();
        let fig = paper(&log, &PluginPanels::Default).unwrap();
        let extra: Vec<&str> = fig.panels[3..].iter().map(|p| p.y_label.as_str()).collect();
        assert_eq!(
            extra,
            ["velocity [m/s]", "force rate [N/s]"],
            "ctl_gain is constant"
        );
        let none = paper(&log, &PluginPanels::Columns(Vec::new())).unwrap();
        assert_eq!(none.panels.len(), 3);
        let chosen = ["ctl_gain", "ctl_MezXVel_m_s"].map(String::from).to_vec();
        let fig = paper(&log, &PluginPanels::Columns(chosen)).unwrap();
        assert_eq!(fig.panels.len(), 5);
        assert_eq!(labels(&fig.panels[3]), ["ctl_gain"]);
        let bad = PluginPanels::Columns(vec!["ctl_nope".into()]);
        assert!(paper(&log, &bad).is_err());
    }

    #[test]
    fn channels_group_by_unit_and_require_columns() {
        let log = log();
        let names = ["force_measured_n", "q_j2_rad", "ref_force_n", "ctl_regime"].map(String::from);
        let fig = channels(&log, &names).unwrap();
        let got: Vec<Vec<&str>> = fig.panels.iter().map(labels).collect();
        assert_eq!(
            got,
            [
                vec!["force_measured_n", "ref_force_n"],
                vec!["q_j2_rad"],
                vec!["ctl_regime"]
            ]
        );
        let err = channels(&log, &["nope".to_string()]).unwrap_err();
        assert!(matches!(err, PlotError::MissingColumn { column, .. } if column == "nope"));
        assert!(matches!(channels(&log, &[]), Err(PlotError::NoData { .. })));
    }

    #[test]
    fn spans_merge_consecutive_rows() {
        let t = [0.0, 0.1, 0.2, 0.3, 0.4, 0.5];
        let on = [0, 1, 1, 0, 1, 1];
        let s = spans(&t, |i| on[i] == 1);
        assert_eq!(s.len(), 2);
        assert_eq!(s[0], (0.1, 0.3));
        assert!((s[1].0 - 0.4).abs() < 1e-12 && (s[1].1 - 0.6).abs() < 1e-9);
    }
}
