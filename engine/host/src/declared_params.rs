//! The scene's `[controller.params]` checked against the parameters the plugin declares
//! (ABI 1.2, `fl_descriptor.params`) before `create`, and completed with the declared defaults.
//!
//! An unknown name, a wrong kind, a number out of range, a per-joint array of the wrong length
//! or a missing required parameter is a scene error at the parameter's line; the plugin is
//! never created. A plugin that declares nothing (ABI 1.0/1.1) gets the scene's table as is.

use forcelab_scene::{Scene, SceneError};
use forcelab_sdk::{DeclView, ParamKind, ParamValue};
use std::collections::BTreeMap;

/// The parameters to hand the plugin: the scene's, checked, plus the declared defaults.
pub fn checked_params(
    scene: &Scene,
    declared: Option<&[DeclView]>,
    plugin: &str,
    n_joints: usize,
) -> Result<BTreeMap<String, ParamValue>, SceneError> {
    let given = &scene.controller.params;
    let Some(declared) = declared else {
        return Ok(given.clone());
    };
    for (name, value) in given {
        let key = format!("controller.params.{name}");
        let Some(decl) = declared.iter().find(|d| d.name == *name) else {
            return Err(scene.error_at(&key, unknown(name, plugin, declared)));
        };
        check_value(decl, value, n_joints)
            .map_err(|e| scene.error_at(&key, format!("parameter `{name}` of {plugin}: {e}")))?;
    }
    let mut params = given.clone();
    for decl in declared.iter().filter(|d| !given.contains_key(&d.name)) {
        if decl.required {
            return Err(scene.error_at(
                "controller.params",
                format!(
                    "{plugin} requires parameter `{}` ({}{}); add it to [controller.params]",
                    decl.name,
                    decl.kind.map_or("?", ParamKind::describe),
                    unit_text(decl)
                ),
            ));
        }
        if let Some(value) = decl.default_value() {
            params.insert(decl.name.clone(), value);
        }
    }
    Ok(params)
}

/// A change of parameter `name` to `value` during a run, checked as the scene's value was
/// (a declared name, its kind and range, a per-joint array's length); the reason it is refused.
pub fn check_change(
    declared: Option<&[DeclView]>,
    name: &str,
    value: &ParamValue,
    plugin: &str,
    n_joints: usize,
) -> Result<(), String> {
    let Some(declared) = declared else {
        return Err(format!(
            "{plugin} declares no parameters (ABI 1.2 `params`), so none can be checked and changed"
        ));
    };
    let Some(decl) = declared.iter().find(|d| d.name == name) else {
        return Err(unknown(name, plugin, declared));
    };
    check_value(decl, value, n_joints)
}

/// "unknown parameter `kpp` for joint_pd (did you mean `kp_nm_rad`?; declared: ...)".
fn unknown(name: &str, plugin: &str, declared: &[DeclView]) -> String {
    let names: Vec<&str> = declared.iter().map(|d| d.name.as_str()).collect();
    let nearest = names
        .iter()
        .map(|n| (edit_distance(name, n), *n))
        .min()
        .filter(|(d, n)| *d <= 2.max(n.len() / 3));
    let hint = nearest.map_or(String::new(), |(_, n)| format!("did you mean `{n}`? "));
    let list = if names.is_empty() {
        "it declares none".to_string()
    } else {
        format!("declared: {}", names.join(", "))
    };
    format!(
        "unknown parameter `{name}` for {plugin} ({hint}{list}; `forcelab plugin info` lists them)"
    )
}

/// Levenshtein distance of two short names.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diagonal = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let next = (row[j + 1] + 1)
                .min(row[j] + 1)
                .min(diagonal + usize::from(ca != *cb));
            diagonal = row[j + 1];
            row[j + 1] = next;
        }
    }
    row[b.len()]
}

fn unit_text(decl: &DeclView) -> String {
    if decl.unit.is_empty() {
        String::new()
    } else {
        format!(", {}", decl.unit)
    }
}

/// The kind and range check, plus a per-joint array's length.
fn check_value(decl: &DeclView, value: &ParamValue, n_joints: usize) -> Result<(), String> {
    decl.check(value)?;
    match (decl.kind, value) {
        (Some(ParamKind::PerJoint), ParamValue::Numbers(v)) if v.len() != n_joints => Err(format!(
            "expected a number or an array of {n_joints} numbers (one per joint), found an array of {}",
            v.len()
        )),
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn near_names_are_suggested() {
        assert_eq!(edit_distance("kp_nm_rad", "kp_nm_rad"), 0);
        assert_eq!(edit_distance("kpp_nm_rad", "kp_nm_rad"), 1);
        assert_eq!(edit_distance("kd_nms_rad", "kd_nm_s_rad"), 1);
        let spec = forcelab_sdk::ParamSpec::number(c"x", c"", 1.0, c"");
        let d = |n: &str| DeclView {
            name: n.to_string(),
            ..spec.view()
        };
        let declared = [d("kp_nm_rad"), d("kd_nm_s_rad")];
        let text = unknown("kd_nms_rad", "joint_pd", &declared);
        assert!(text.contains("did you mean `kd_nm_s_rad`?"), "{text}");
        let text = unknown("zzz", "joint_pd", &declared);
        assert!(!text.contains("did you mean"), "{text}");
    }
}
