//! Reading a sweep file: the base scene, the axes and how they combine, every error located
//! at its line before any variant runs.

use crate::axes::{expand, Axis, Combine, Variant};
use crate::error::SweepError;
use crate::resolve::{get_key, set_key, Resolver};
use serde::Deserialize;
use std::ops::Range;
use std::path::{Path, PathBuf};
use toml::Spanned;

/// The most variants one sweep may have.
pub const MAX_VARIANTS: usize = 1_000_000;

/// A validated sweep: the base scene, its axes and the variants they make.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// The sweep file.
    pub file: PathBuf,
    /// The base scene file, resolved against the sweep file's directory.
    pub base_path: PathBuf,
    /// How the axes combine.
    pub combine: Combine,
    /// The axes, in file order.
    pub axes: Vec<Axis>,
    /// Every variant, in order (grid: the last axis varies fastest).
    pub variants: Vec<Variant>,
    /// Resolves variants against the base scene.
    pub(crate) resolver: Resolver,
}

/// The file as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSweep {
    base: Spanned<String>,
    #[serde(default)]
    combine: Option<Spanned<String>>,
    #[serde(default)]
    axis: Vec<Spanned<RawAxis>>,
}

/// One `[[axis]]` as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawAxis {
    key: Spanned<String>,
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
    let base_path = dir.join(raw.base.get_ref());
    let resolver = Resolver::load(&base_path).map_err(|e| match e {
        SweepError::Io { path: p, message } => at(
            raw.base.span(),
            "base",
            format!("cannot read the base scene {}: {message}", p.display()),
        ),
        other => other,
    })?;
    let mut axes = Vec::with_capacity(raw.axis.len());
    for (i, axis) in raw.axis.iter().enumerate() {
        axes.push(read_axis(axis, i, &at)?);
    }
    for axis in &axes {
        check_key(&resolver, axis, path, text)?;
    }
    let variants = expand(&axes, combine).map_err(|(axis, message)| {
        let a = &raw.axis[axis];
        at(a.span(), &format!("axis[{axis}]"), message)
    })?;
    Ok(Sweep {
        file: path.to_path_buf(),
        base_path,
        combine,
        axes,
        variants,
        resolver,
    })
}

/// One axis: its key and values, exactly one of `values`, `linspace`, `logspace`, `seeds`.
fn read_axis(
    raw: &Spanned<RawAxis>,
    index: usize,
    at: &dyn Fn(Range<usize>, &str, String) -> SweepError,
) -> Result<Axis, SweepError> {
    let a = raw.get_ref();
    let name = |field: &str| format!("axis[{index}].{field}");
    let key = a.key.get_ref().clone();
    if key.is_empty() || key.split('.').any(str::is_empty) {
        return Err(at(
            a.key.span(),
            &name("key"),
            "not a dotted scene key".into(),
        ));
    }
    let given = [
        a.values.is_some(),
        a.linspace.is_some(),
        a.logspace.is_some(),
        a.seeds.is_some(),
    ];
    if given.iter().filter(|g| **g).count() != 1 {
        return Err(at(
            raw.span(),
            &format!("axis[{index}]"),
            format!("axis `{key}` needs exactly one of values, linspace, logspace, seeds"),
        ));
    }
    let values = if let Some(v) = &a.values {
        if v.get_ref().is_empty() {
            return Err(at(v.span(), &name("values"), "an empty list".into()));
        }
        v.get_ref().clone()
    } else if let Some(r) = &a.linspace {
        range(r, false).map_err(|m| at(r.span(), &name("linspace"), m))?
    } else if let Some(r) = &a.logspace {
        range(r, true).map_err(|m| at(r.span(), &name("logspace"), m))?
    } else if let Some(n) = &a.seeds {
        seeds(*n.get_ref()).map_err(|m| at(n.span(), &name("seeds"), m))?
    } else {
        Vec::new()
    };
    Ok(Axis {
        key,
        values,
        key_span: a.key.span(),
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

/// An axis must name a scene key: one in the base scene, or one the scene reader accepts
/// when the axis's first value is set in it.
fn check_key(resolver: &Resolver, axis: &Axis, file: &Path, text: &str) -> Result<(), SweepError> {
    let at = |message: String| SweepError::at(file, text, axis.key_span.start, &axis.key, message);
    if get_key(resolver.base(), &axis.key).is_some() {
        return Ok(());
    }
    let mut doc = resolver.base().clone();
    let first = axis
        .values
        .first()
        .cloned()
        .unwrap_or(toml::Value::Integer(0));
    set_key(&mut doc, &axis.key, first).map_err(at)?;
    match resolver.validate(&doc, resolver.base_path()) {
        Err(e) if e.message.starts_with("unknown key") => Err(at(format!(
            "not a scene key: the base scene {} does not have it and the scene reader refuses it ({})",
            resolver.base_path().display(),
            e.message
        ))),
        _ => Ok(()),
    }
}
