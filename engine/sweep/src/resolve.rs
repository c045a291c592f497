//! A variant's resolved scene: the base scene's document with the axis values set and its
//! relative paths made absolute, so that it runs alone from any directory.

use crate::axes::Variant;
use crate::base_scene::{set_key, Resolver};
use crate::error::SweepError;
use crate::file::Sweep;
use forcelab_scene::{parse_scene, SceneError};
use std::path::Path;
use toml::Value;

impl Sweep {
    /// The resolved scene text of `variant`: the base scene with each axis key set to the
    /// variant's value and relative paths made absolute, validated as if read from
    /// `scene_path` (where it is to be written). A scene error makes the variant invalid.
    pub fn resolve(&self, variant: &Variant, scene_path: &Path) -> Result<String, SceneError> {
        let (key, text) = self.resolve_text(variant);
        let text = text.map_err(|message| SceneError {
            file: scene_path.to_path_buf(),
            line: 0,
            column: 0,
            key_path: key,
            message,
        })?;
        parse_scene(&text, scene_path)?;
        Ok(text)
    }

    /// The resolved scene text of `variant` without validating it (to show what was
    /// refused); an error says which value could not be set.
    pub fn resolve_unchecked(&self, variant: &Variant) -> Result<String, String> {
        self.resolve_text(variant).1
    }

    /// The resolved text, or the key that could not be set and why.
    fn resolve_text(&self, variant: &Variant) -> (String, Result<String, String>) {
        let base = self
            .base_axis
            .and_then(|a| variant.positions.get(a))
            .copied()
            .unwrap_or(0);
        let Some(resolver) = self.resolvers.get(base) else {
            return ("base".into(), Err(format!("no base scene {base}")));
        };
        let mut doc = resolver.base().clone();
        for (axis, position) in self.axes.iter().zip(&variant.positions) {
            for (key, value) in axis.settings(*position) {
                // The keys were checked when the sweep was read; this fails only where a
                // value of an earlier axis replaced a table by a value.
                if let Err(message) = set_key(&mut doc, key, value) {
                    return (key.to_string(), Err(message));
                }
            }
        }
        (String::new(), Ok(resolver.text(&doc)))
    }
}

/// The scene at `path` with each dotted key of `settings` set and its relative paths made
/// absolute, so that the text runs from any directory (what `forcelab plugin check` runs);
/// not validated.
pub fn scene_with(path: &Path, settings: &[(&str, Value)]) -> Result<String, SweepError> {
    let resolver = Resolver::load(path)?;
    let mut doc = resolver.base().clone();
    for (key, value) in settings {
        set_key(&mut doc, key, value.clone()).map_err(|message| SweepError::Io {
            path: path.to_path_buf(),
            message: format!("cannot set `{key}`: {message}"),
        })?;
    }
    Ok(resolver.text(&doc))
}
