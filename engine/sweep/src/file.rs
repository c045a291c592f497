//! Reading a sweep file: the base scene, the axes and how they combine, every error located
//! at its line before any variant runs.

use crate::axes::{expand, Axis, Combine, Target, Variant, MAX_VARIANTS};
use crate::base_scene::{get_key, set_key, Resolver};
use crate::error::SweepError;
use crate::plot::{read_plot, PlotSpec, RawPlot};
use serde::Deserialize;
use std::ops::Range;
use std::path::{Path, PathBuf};
use toml::Spanned;

/// A validated sweep: the base scene, its axes and the variants they make.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// The sweep file.
    pub file: PathBuf,
    /// The base scene files, resolved against the sweep file's directory: `base`, or the
    /// values of the `base` axis in order.
    pub base_paths: Vec<PathBuf>,
    /// How the axes combine.
    pub combine: Combine,
    /// The axes, in file order.
    pub axes: Vec<Axis>,
    /// Every variant, in order (grid: the last axis varies fastest).
    pub variants: Vec<Variant>,
    /// `[plot]`: what `sweep.png` shows, if the file asks for it.
    pub plot: Option<PlotSpec>,
    /// The SHA-256 of the sweep file's text, which tells shards of one sweep.
    pub sha256: String,
    /// One resolver per base scene, in the order of [`Sweep::base_paths`].
    pub(crate) resolvers: Vec<Resolver>,
    /// The index of the `base` axis, if there is one.
    pub(crate) base_axis: Option<usize>,
}

/// The file as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSweep {
    #[serde(default)]
    base: Option<Spanned<String>>,
    #[serde(default)]
    combine: Option<Spanned<String>>,
    #[serde(default)]
    axis: Vec<Spanned<RawAxis>>,
    #[serde(default)]
    plot: Option<Spanned<RawPlot>>,
}

/// One `[[axis]]` as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawAxis {
    #[serde(default)]
    key: Option<Spanned<String>>,
    #[serde(default)]
    name: Option<Spanned<String>>,
    #[serde(default)]
    keys: Option<Spanned<Vec<String>>>,
    #[serde(default)]
    labels: Option<Spanned<Vec<toml::Value>>>,
    #[serde(default)]
    values: Option<Spanned<Vec<toml::Value>>>,
    #[serde(default)]
    linspace: Option<Spanned<RawRange>>,
    #[serde(default)]
    logspace: Option<Spanned<RawRange>>,
    #[serde(default)]
    seeds: Option<Spanned<i64>>,
}

/// `{ from, to, count }` of `linspace` and `logspace`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRange {
    from: f64,
    to: f64,
    count: i64,
}

/// Reads and validates the sweep file at `path` and its base scene.
pub fn load_sweep(path: &Path) -> Result<Sweep, SweepError> {
    let text = forcelab_files::read_text(path, forcelab_files::Cap::SCENE).map_err(|e| {
        SweepError::Io {
            path: path.to_path_buf(),
            message: format!("cannot read the sweep file: {e}"),
        }
    })?;
    parse_sweep(&text, path)
}

/// Validates the sweep `text` read from `path` (used in messages and to find the base scene,
/// which is read from disk).
pub fn parse_sweep(text: &str, path: &Path) -> Result<Sweep, SweepError> {
    let raw: RawSweep = toml::from_str(text).map_err(|e| {
        let offset = e.span().map_or(0, |s| s.start);
        SweepError::at(
            path,
            text,
            offset,
            "",
            e.message().trim().replace('\n', "; "),
        )
    })?;
    let at = |span: Range<usize>, key: &str, message: String| {
        SweepError::at(path, text, span.start, key, message)
    };
    let combine = match raw
        .combine
        .as_ref()
        .map(|c| (c.get_ref().as_str(), c.span()))
    {
        None | Some(("grid", _)) => Combine::Grid,
        Some(("zip", _)) => Combine::Zip,
        Some((other, span)) => {
            return Err(at(
                span,
                "combine",
                format!("unknown combination `{other}`; expected grid or zip"),
            ))
        }
    };
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let mut axes = Vec::with_capacity(raw.axis.len());
    for (i, axis) in raw.axis.iter().enumerate() {
        axes.push(read_axis(axis, i, &at)?);
    }
    let base_axis = axes.iter().position(|a| a.target == Target::Base);
    let bases: Vec<(String, Range<usize>)> = match (&raw.base, base_axis) {
        (Some(b), None) => vec![(b.get_ref().clone(), b.span())],
        (None, Some(i)) => base_values(&raw.axis[i], &mut axes[i], &at)?,
        (Some(b), Some(_)) => {
            let message = "give `base` or an axis with key = \"base\", not both".into();
            return Err(at(b.span(), "base", message));
        }
        (None, None) => {
            return Err(at(
                0..0,
                "base",
                "missing `base`: the base scene's path".into(),
            ))
        }
    };
    let mut resolvers = Vec::with_capacity(bases.len());
    for (base, span) in &bases {
        let base_path = dir.join(base);
        let resolver = Resolver::load(&base_path).map_err(|e| match e {
            SweepError::Io { path: p, message } => at(
                span.clone(),
                "base",
                format!("cannot read the base scene {}: {message}", p.display()),
            ),
            other => other,
        })?;
        resolvers.push(resolver);
    }
    for axis in &axes {
        for resolver in &resolvers {
            check_keys(resolver, axis, path, text)?;
        }
    }
    let variants = expand(&axes, combine).map_err(|(axis, message)| {
        let a = &raw.axis[axis];
        at(a.span(), &format!("axis[{axis}]"), message)
    })?;
    let plot = match &raw.plot {
        Some(p) => Some(read_plot(p, &axes, &at)?),
        None => None,
    };
    Ok(Sweep {
        file: path.to_path_buf(),
        base_paths: resolvers
            .iter()
            .map(|r| r.base_path().to_path_buf())
            .collect(),
        combine,
        axes,
        variants,
        plot,
        sha256: crate::resume::sha256_hex(text.as_bytes()),
        resolvers,
        base_axis,
    })
}

/// The base scenes named by the `base` axis (strings), whose shown values become their file
/// stems.
fn base_values(
    raw: &Spanned<RawAxis>,
    axis: &mut Axis,
    at: &dyn Fn(Range<usize>, &str, String) -> SweepError,
) -> Result<Vec<(String, Range<usize>)>, SweepError> {
    let span = raw
        .get_ref()
        .values
        .as_ref()
        .map_or(raw.span(), |v| v.span());
    let mut bases = Vec::with_capacity(axis.values.len());
    for value in &mut axis.values {
        let Some(file) = value.as_str().map(str::to_string) else {
            let message = "the `base` axis takes base scene paths (strings)".into();
            return Err(at(span, "base", message));
        };
        let stem = Path::new(&file)
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| file.clone());
        *value = toml::Value::String(stem);
        bases.push((file, span.clone()));
    }
    Ok(bases)
}

/// One axis: a key (or `base`), or a `name`d group of `keys`; and its values, exactly one
/// of `values`, `linspace`, `logspace`, `seeds` (a group: `values` only).
fn read_axis(
    raw: &Spanned<RawAxis>,
    index: usize,
    at: &dyn Fn(Range<usize>, &str, String) -> SweepError,
) -> Result<Axis, SweepError> {
    let a = raw.get_ref();
    let field = |f: &str| format!("axis[{index}].{f}");
    let whole = format!("axis[{index}]");
    let values = axis_values(a, index, raw.span(), at)?;
    match (&a.key, &a.name, &a.keys) {
        (Some(key), None, None) => {
            if a.labels.is_some() {
                let message = "`labels` go with a group (`name` and `keys`)".into();
                return Err(at(raw.span(), &whole, message));
            }
            let k = key.get_ref().clone();
            if k.is_empty() || k.split('.').any(str::is_empty) {
                return Err(at(
                    key.span(),
                    &field("key"),
                    "not a dotted scene key".into(),
                ));
            }
            let target = if k == "base" {
                Target::Base
            } else {
                Target::Key
            };
            if target == Target::Base && a.values.is_none() {
                let message = "the `base` axis takes `values`: base scene paths".into();
                return Err(at(raw.span(), &whole, message));
            }
            Ok(Axis {
                key: k,
                values,
                target,
                key_span: key.span(),
            })
        }
        (None, Some(name), Some(keys)) => read_group(a, name, keys, values, index, at),
        _ => {
            let message = "an axis has `key`, or `name` and `keys` (a group of keys set together)";
            Err(at(raw.span(), &whole, message.into()))
        }
    }
}

/// The values of an axis as given: exactly one of `values`, `linspace`, `logspace`, `seeds`.
fn axis_values(
    a: &RawAxis,
    index: usize,
    span: Range<usize>,
    at: &dyn Fn(Range<usize>, &str, String) -> SweepError,
) -> Result<Vec<toml::Value>, SweepError> {
    let name = |field: &str| format!("axis[{index}].{field}");
    let given = [
        a.values.is_some(),
        a.linspace.is_some(),
        a.logspace.is_some(),
        a.seeds.is_some(),
    ];
    if given.iter().filter(|g| **g).count() != 1 {
        let what = a
            .key
            .as_ref()
            .or(a.name.as_ref())
            .map_or("", |k| k.get_ref());
        return Err(at(
            span,
            &format!("axis[{index}]"),
            format!("axis `{what}` needs exactly one of values, linspace, logspace, seeds"),
        ));
    }
    if let Some(v) = &a.values {
        if v.get_ref().is_empty() {
            return Err(at(v.span(), &name("values"), "an empty list".into()));
        }
        Ok(v.get_ref().clone())
    } else if let Some(r) = &a.linspace {
        range(r, false).map_err(|m| at(r.span(), &name("linspace"), m))
    } else if let Some(r) = &a.logspace {
        range(r, true).map_err(|m| at(r.span(), &name("logspace"), m))
    } else if let Some(n) = &a.seeds {
        seeds(*n.get_ref()).map_err(|m| at(n.span(), &name("seeds"), m))
    } else {
        Ok(Vec::new())
    }
}

/// A group: `name`, `keys` and `values` (one array per value, one item per key), with
/// optional `labels` (default: each value's first item) shown in ids and `sweep.csv`.
fn read_group(
    a: &RawAxis,
    name: &Spanned<String>,
    keys: &Spanned<Vec<String>>,
    groups: Vec<toml::Value>,
    index: usize,
    at: &dyn Fn(Range<usize>, &str, String) -> SweepError,
) -> Result<Axis, SweepError> {
    let field = |f: &str| format!("axis[{index}].{f}");
    let n = name.get_ref();
    let valid_name = !n.is_empty()
        && n.chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '.' | '-'));
    if !valid_name || n == "base" {
        let message = "a group's name is made of [A-Za-z0-9_.-] and is not `base`".into();
        return Err(at(name.span(), &field("name"), message));
    }
    let key_list = keys.get_ref();
    let bad_key = key_list
        .iter()
        .find(|k| k.is_empty() || k.split('.').any(str::is_empty) || k.as_str() == "base");
    if key_list.is_empty() || bad_key.is_some() {
        let message = format!(
            "`keys` is a non-empty list of dotted scene keys{}",
            bad_key.map(|k| format!(" (not `{k}`)")).unwrap_or_default()
        );
        return Err(at(keys.span(), &field("keys"), message));
    }
    let values_span = a.values.as_ref().map_or(keys.span(), |v| v.span());
    let mut rows = Vec::with_capacity(groups.len());
    for (i, g) in groups.into_iter().enumerate() {
        match g {
            toml::Value::Array(items) if items.len() == key_list.len() => rows.push(items),
            _ => {
                let message = format!(
                    "value {i} is not an array of {} items, one per key",
                    key_list.len()
                );
                return Err(at(values_span, &field("values"), message));
            }
        }
    }
    let labels = match &a.labels {
        Some(l) if l.get_ref().len() != rows.len() => {
            let message = format!("{} labels for {} values", l.get_ref().len(), rows.len());
            return Err(at(l.span(), &field("labels"), message));
        }
        Some(l) => l.get_ref().clone(),
        None => rows.iter().map(|r| r[0].clone()).collect(),
    };
    Ok(Axis {
        key: n.clone(),
        values: labels,
        target: Target::Group {
            keys: key_list.clone(),
            groups: rows,
        },
        key_span: name.span(),
    })
}

/// `count` numbers from `from` to `to`, both included exactly: evenly spaced, or
/// geometrically (`log`, both ends > 0); the inner ones rounded to 15 significant digits.
fn range(r: &Spanned<RawRange>, log: bool) -> Result<Vec<toml::Value>, String> {
    let RawRange { from, to, count } = *r.get_ref();
    if !(1..=MAX_VARIANTS as i64).contains(&count) {
        return Err(format!("count {count} is outside [1, {MAX_VARIANTS}]"));
    }
    if !from.is_finite() || !to.is_finite() {
        return Err("from and to must be finite".into());
    }
    if log && (from <= 0.0 || to <= 0.0) {
        return Err("logspace needs from > 0 and to > 0".into());
    }
    let n = count as usize;
    let value = |i: usize| -> f64 {
        if i == 0 {
            return from;
        }
        if i + 1 == n {
            return to;
        }
        let t = i as f64 / (n - 1) as f64;
        let v = if log {
            10f64.powf(from.log10() + (to.log10() - from.log10()) * t)
        } else {
            from + (to - from) * t
        };
        significant_15(v)
    };
    Ok((0..n).map(|i| toml::Value::Float(value(i))).collect())
}

/// `v` rounded to 15 significant digits, which drops the last bits of rounding noise
/// (`0.30000000000000004` → `0.3`, `99999.99999999999` → `100000`).
fn significant_15(v: f64) -> f64 {
    format!("{v:.14e}").parse().unwrap_or(v)
}

/// Seeds `0..n`.
fn seeds(n: i64) -> Result<Vec<toml::Value>, String> {
    if !(1..=MAX_VARIANTS as i64).contains(&n) {
        return Err(format!("seeds = {n} is outside [1, {MAX_VARIANTS}]"));
    }
    Ok((0..n).map(toml::Value::Integer).collect())
}

/// Each key an axis sets must be a scene key: one in the base scene, or one the scene reader
/// accepts when the axis's first value is set in it.
fn check_keys(resolver: &Resolver, axis: &Axis, file: &Path, text: &str) -> Result<(), SweepError> {
    for (key, first) in axis.settings(0) {
        check_key(resolver, key, first, axis, file, text)?;
    }
    Ok(())
}

/// One key of [`check_keys`].
fn check_key(
    resolver: &Resolver,
    key: &str,
    first: toml::Value,
    axis: &Axis,
    file: &Path,
    text: &str,
) -> Result<(), SweepError> {
    let at = |message: String| SweepError::at(file, text, axis.key_span.start, key, message);
    if get_key(resolver.base(), key).is_some() {
        return Ok(());
    }
    let mut doc = resolver.base().clone();
    set_key(&mut doc, key, first).map_err(at)?;
    match resolver.validate(&doc, resolver.base_path()) {
        Err(e) if e.message.starts_with("unknown key") => Err(at(format!(
            "not a scene key: the base scene {} does not have it and the scene reader refuses it ({})",
            resolver.base_path().display(),
            e.message
        ))),
        _ => Ok(()),
    }
}
