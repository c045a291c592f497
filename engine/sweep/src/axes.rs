//! Axes, how they combine (grid or zip), and the variants they make with their stable ids.

use sha2::{Digest, Sha256};
use std::collections::{BTreeMap, BTreeSet};
use std::ops::Range;

/// The most variants one sweep may have.
pub const MAX_VARIANTS: usize = 1_000_000;

/// How the axes combine into variants.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Combine {
    /// Every combination of the axes' values (the product); the last axis varies fastest.
    Grid,
    /// The i-th values of all axes together; every axis has the same number of values.
    Zip,
}

/// One axis: a scene key by its dotted path (or a group of keys set together, or the base
/// scene itself) and the values it takes.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// The axis's name: the column name in `sweep.csv` and the name in ids. For a one-key
    /// axis, the scene key's dotted path (`environment.stiffness_n_m`, `seed`), whose last
    /// part carries the unit; for a group, its `name`; `base` for the base-scene axis.
    pub key: String,
    /// The values shown in ids and in `sweep.csv`, in order: the key's values; a group's
    /// labels; the base scenes' file stems.
    pub values: Vec<toml::Value>,
    /// What the axis sets in a variant's scene.
    pub(crate) target: Target,
    /// Byte span of the key (or name) in the sweep file.
    pub(crate) key_span: Range<usize>,
}

/// What an axis sets in the scene.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Target {
    /// The scene key [`Axis::key`] to each of [`Axis::values`].
    Key,
    /// Several keys together: value `i` sets `keys[j]` to `groups[i][j]`.
    Group {
        /// The scene keys, dotted.
        keys: Vec<String>,
        /// One value per key, for each of the axis's values.
        groups: Vec<Vec<toml::Value>>,
    },
    /// The base scene: value `i` is the sweep's base scene `i`.
    Base,
}

impl Axis {
    /// The scene keys this axis sets and, for its value at `position`, their values (none
    /// for the base-scene axis).
    pub(crate) fn settings(&self, position: usize) -> Vec<(&str, toml::Value)> {
        match &self.target {
            Target::Key => self
                .values
                .get(position)
                .map(|v| vec![(self.key.as_str(), v.clone())])
                .unwrap_or_default(),
            Target::Group { keys, groups } => groups
                .get(position)
                .map(|g| {
                    keys.iter()
                        .map(String::as_str)
                        .zip(g.iter().cloned())
                        .collect()
                })
                .unwrap_or_default(),
            Target::Base => Vec::new(),
        }
    }
}

/// One point of the sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct Variant {
    /// Its position among all the sweep's variants (0-based).
    pub index: usize,
    /// Its id, derived from the axis values only: `kp_nm_rad-20__seed-3`. Names
    /// `runs/<id>/`.
    pub id: String,
    /// The value of each axis, in axis order (as shown: a group's label, a base scene's
    /// file stem).
    pub values: Vec<toml::Value>,
    /// The position of each axis's value among that axis's values.
    pub positions: Vec<usize>,
}

/// A value as written in ids and in `sweep.csv`: numbers in their shortest round-trip form,
/// strings as they are, arrays joined by `;`.
pub fn format_value(value: &toml::Value) -> String {
    match value {
        toml::Value::String(s) => s.clone(),
        toml::Value::Integer(i) => i.to_string(),
        toml::Value::Float(f) => f.to_string(),
        toml::Value::Boolean(b) => b.to_string(),
        toml::Value::Datetime(d) => d.to_string(),
        toml::Value::Array(items) => items.iter().map(format_value).collect::<Vec<_>>().join(";"),
        toml::Value::Table(t) => t.to_string().trim().replace('\n', "; "),
    }
}

/// The variants of `axes` combined by `combine`; an error names the offending axis (by its
/// index) and says why.
pub(crate) fn expand(axes: &[Axis], combine: Combine) -> Result<Vec<Variant>, (usize, String)> {
    if combine == Combine::Grid {
        for (i, axis) in axes.iter().enumerate() {
            let mut seen = BTreeSet::new();
            if let Some(v) = axis.values.iter().find(|v| !seen.insert(format_value(v))) {
                let v = format_value(v);
                return Err((i, format!("axis `{}` repeats the value {v}", axis.key)));
            }
        }
    }
    let points = match combine {
        Combine::Grid => grid(axes)?,
        Combine::Zip => zip(axes)?,
    };
    let names = column_names(axes);
    let variants: Vec<Variant> = points
        .into_iter()
        .enumerate()
        .map(|(index, positions)| {
            let values: Vec<toml::Value> = axes
                .iter()
                .zip(&positions)
                .map(|(a, p)| a.values[*p].clone())
                .collect();
            Variant {
                index,
                id: variant_id(&names, &values),
                values,
                positions,
            }
        })
        .collect();
    let mut first_of = BTreeMap::new();
    for v in &variants {
        if let Some(first) = first_of.insert(v.id.as_str(), v.index) {
            let message = format!(
                "variants {first} and {} have the same values (id `{}`)",
                v.index, v.id
            );
            return Err((0, message));
        }
    }
    Ok(variants)
}

/// The product of the axes' value positions, the last axis fastest.
fn grid(axes: &[Axis]) -> Result<Vec<Vec<usize>>, (usize, String)> {
    let mut count: usize = 1;
    for (i, axis) in axes.iter().enumerate() {
        count = count
            .checked_mul(axis.values.len())
            .filter(|c| *c <= MAX_VARIANTS)
            .ok_or((i, format!("more than {} variants", MAX_VARIANTS)))?;
    }
    let mut points = Vec::with_capacity(count);
    for n in 0..count {
        let mut rest = n;
        let mut positions = vec![0; axes.len()];
        for (slot, axis) in positions.iter_mut().zip(axes).rev() {
            let len = axis.values.len();
            *slot = rest % len;
            rest /= len;
        }
        points.push(positions);
    }
    Ok(points)
}

/// The i-th values of every axis together (as positions).
fn zip(axes: &[Axis]) -> Result<Vec<Vec<usize>>, (usize, String)> {
    let Some(first) = axes.first() else {
        return Ok(vec![Vec::new()]);
    };
    let len = first.values.len();
    if let Some((i, axis)) = axes.iter().enumerate().find(|(_, a)| a.values.len() != len) {
        return Err((
            i,
            format!(
                "combine = \"zip\" needs axes of one length: `{}` has {} values, `{}` has {len}",
                axis.key,
                axis.values.len(),
                first.key
            ),
        ));
    }
    Ok((0..len).map(|n| vec![n; axes.len()]).collect())
}

/// The name of each axis in ids: the key's last part, or the whole key where two axes share
/// a last part.
fn column_names(axes: &[Axis]) -> Vec<String> {
    let last = |k: &str| k.rsplit('.').next().unwrap_or(k).to_string();
    let mut counts = BTreeMap::new();
    for a in axes {
        *counts.entry(last(&a.key)).or_insert(0usize) += 1;
    }
    axes.iter()
        .map(|a| {
            let l = last(&a.key);
            if counts.get(&l).copied().unwrap_or(0) > 1 {
                a.key.clone()
            } else {
                l
            }
        })
        .collect()
}

/// `name-value` pairs joined by `__`, in characters `[A-Za-z0-9_.-]`. Where a value had to be
/// changed to fit (or the id would be over 120 characters), a hash of the exact values is
/// added so that ids stay distinct.
fn variant_id(names: &[String], values: &[toml::Value]) -> String {
    if names.is_empty() {
        return "base".into();
    }
    let exact: Vec<String> = names
        .iter()
        .zip(values)
        .map(|(n, v)| format!("{n}-{}", format_value(v)))
        .collect();
    let exact = exact.join("__");
    let safe: String = exact
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '_' | '.' | '-') {
                c
            } else {
                '_'
            }
        })
        .collect();
    let hash = || {
        let digest = Sha256::digest(exact.as_bytes());
        digest
            .iter()
            .take(4)
            .map(|b| format!("{b:02x}"))
            .collect::<String>()
    };
    if safe.len() > 120 {
        let head: String = safe.chars().take(100).collect();
        format!("{head}-h{}", hash())
    } else if safe != exact || safe.contains("..") {
        format!("{}-h{}", safe.replace("..", "_."), hash())
    } else {
        safe
    }
}
