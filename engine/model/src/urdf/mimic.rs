//! `<mimic joint= multiplier= offset=>`: a joint whose position is `multiplier · q_leader +
//! offset` (a gripper's second finger, a Robotiq linkage). The follower gets no coordinate of
//! its own ([`Joint::dof`] is `None`, [`Joint::mimic`] says how it follows), so the controller
//! never sees it and the dynamics are the reduced ones; the plant enforces the coupling.
//!
//! Checked here, each error at the follower's line: the leader exists and moves, the two move
//! alike (both rotational or both prismatic), multiplier and offset are finite, and there is no
//! cycle. A chain (a follower of a follower) is resolved to its first independent joint. A
//! `<mimic>` on a fixed joint (which has no position to couple) is ignored, with a warning
//! naming the joint and its line.

use crate::error::{Location, ModelError};
use crate::robot::{Joint, JointKind, Mimic};
use std::collections::HashMap;
use std::path::Path;

/// A direct (unresolved) mimic: leader joint index, multiplier, offset.
type Direct = (usize, f64, f64);

/// Resolves the `<mimic>` of every joint, renumbers the coordinates of the independent moving
/// joints (followers get none) and returns their count. `sources[i]` and `lines[i]` are the
/// urdf-rs joint and the line of `joints[i]`. Adds one warning per follower to `warnings`.
pub(super) fn couple(
    path: &Path,
    sources: &[&urdf_rs::Joint],
    lines: &[Option<usize>],
    joints: &mut [Joint],
    warnings: &mut Vec<String>,
) -> Result<usize, ModelError> {
    let loc = |i: usize| Location {
        file: path.to_path_buf(),
        line: lines.get(i).copied().flatten(),
    };
    let names: Vec<String> = joints.iter().map(|j| j.name.clone()).collect();
    let invalid = |i: usize, what: String| ModelError::InvalidValue {
        loc: loc(i),
        element: "joint",
        name: names[i].clone(),
        what,
    };
    let index: HashMap<&str, usize> = joints
        .iter()
        .enumerate()
        .map(|(i, j)| (j.name.as_str(), i))
        .collect();
    let mut direct: Vec<Option<Direct>> = vec![None; joints.len()];
    for (i, source) in sources.iter().enumerate() {
        let Some(mimic) = &source.mimic else { continue };
        if joints[i].kind == JointKind::Fixed {
            // Nothing to couple: a fixed joint has no position (Talos's published files).
            warnings.push(format!(
                "{}: joint \"{}\" is fixed; its <mimic> of \"{}\" is ignored",
                loc(i),
                names[i],
                mimic.joint
            ));
            continue;
        }
        direct[i] = Some(check(joints, &index, i, mimic).map_err(|what| invalid(i, what))?);
    }
    let resolved = (0..joints.len())
        .map(|i| resolve(&direct, i).map_err(|what| invalid(i, what)))
        .collect::<Result<Vec<_>, _>>()?;
    let mut dof = 0;
    for (joint, r) in joints.iter_mut().zip(&resolved) {
        joint.mimic = None;
        joint.dof = None;
        if joint.kind != JointKind::Fixed && r.is_none() {
            joint.dof = Some(dof);
            dof += 1;
        }
    }
    for i in 0..joints.len() {
        let Some((leader, multiplier, offset)) = resolved[i] else {
            continue;
        };
        let Some(leader_dof) = joints[leader].dof else {
            return Err(invalid(
                i,
                "its <mimic> leader has no coordinate".to_owned(),
            ));
        };
        joints[i].mimic = Some(Mimic {
            leader,
            leader_dof,
            multiplier,
            offset,
        });
        warnings.push(format!(
            "{}: joint \"{}\" mimics \"{}\" (q = {multiplier} · q_{} + {offset}): enforced in the plant as a rigid coupling; not one of the controller's joints",
            loc(i),
            names[i],
            names[leader],
            names[leader],
        ));
    }
    Ok(dof)
}

/// The direct coupling of joint `i` to the joint its `<mimic>` names, or what is wrong with it.
fn check(
    joints: &[Joint],
    index: &HashMap<&str, usize>,
    i: usize,
    mimic: &urdf_rs::Mimic,
) -> Result<Direct, String> {
    let name = mimic.joint.as_str();
    let multiplier = mimic.multiplier.unwrap_or(1.0);
    let offset = mimic.offset.unwrap_or(0.0);
    let Some(&leader) = index.get(name) else {
        return Err(format!(
            "its <mimic> names joint \"{name}\", which the robot lacks"
        ));
    };
    if !(multiplier.is_finite() && offset.is_finite()) {
        return Err(format!(
            "its <mimic> multiplier {multiplier} and offset {offset} must be finite"
        ));
    }
    let prismatic = |k: JointKind| k == JointKind::Prismatic;
    let (kind, leader_kind) = (joints[i].kind, joints[leader].kind);
    if leader_kind == JointKind::Fixed {
        return Err(format!("its <mimic> leader \"{name}\" is a fixed joint"));
    }
    if prismatic(kind) != prismatic(leader_kind) {
        return Err(format!(
            "it is {} and its <mimic> leader \"{name}\" is {}: a mimic couples two rotational or two prismatic joints",
            kind_name(kind),
            kind_name(leader_kind)
        ));
    }
    Ok((leader, multiplier, offset))
}

/// Joint `i`'s coupling to the first independent joint up its chain of mimics (`None` if `i`
/// is independent), or the cycle it is on.
fn resolve(direct: &[Option<Direct>], i: usize) -> Result<Option<Direct>, String> {
    let Some((mut leader, mut multiplier, mut offset)) = direct[i] else {
        return Ok(None);
    };
    let mut steps = 0;
    while let Some((next, m, o)) = direct[leader] {
        // q_i = multiplier·(m·q_next + o) + offset.
        offset += multiplier * o;
        multiplier *= m;
        leader = next;
        steps += 1;
        if steps > direct.len() {
            return Err(
                "its <mimic> chain is a cycle (it never reaches an independent joint)".to_owned(),
            );
        }
    }
    if leader == i {
        return Err("it mimics itself".to_owned());
    }
    Ok(Some((leader, multiplier, offset)))
}

fn kind_name(kind: JointKind) -> &'static str {
    match kind {
        JointKind::Revolute => "revolute",
        JointKind::Continuous => "continuous",
        JointKind::Prismatic => "prismatic",
        JointKind::Fixed => "fixed",
    }
}

#[cfg(test)]
mod tests {
    use crate::urdf::{parse_urdf, LoadOptions};
    use crate::ModelError;
    use std::path::Path;

    /// A base with three fingers `a`, `b`, `c` (prismatic along y unless `kinds` says otherwise)
    /// and the `<mimic>` elements given per joint.
    fn gripper(mimics: [&str; 3], kinds: [&str; 3]) -> String {
        let mut text = String::from("<robot name=\"g\">\n  <link name=\"base\"/>\n");
        for (name, (mimic, kind)) in ["a", "b", "c"].iter().zip(mimics.iter().zip(kinds)) {
            text.push_str(&format!(
                "  <link name=\"{name}\"><inertial><mass value=\"0.1\"/>\n    <inertia ixx=\"1e-4\" ixy=\"0\" ixz=\"0\" iyy=\"1e-4\" iyz=\"0\" izz=\"1e-4\"/></inertial></link>\n  <joint name=\"j{name}\" type=\"{kind}\"><parent link=\"base\"/><child link=\"{name}\"/>\n    <axis xyz=\"0 1 0\"/><limit lower=\"-1\" upper=\"1\" effort=\"10\" velocity=\"1\"/>{mimic}</joint>\n"
            ));
        }
        text + "</robot>\n"
    }

    fn load(text: &str) -> Result<crate::LoadedModel, ModelError> {
        parse_urdf(text, Path::new("g.urdf"), &LoadOptions::default())
    }

    const P3: [&str; 3] = ["prismatic"; 3];

    #[test]
    fn a_follower_has_no_coordinate_and_couples_to_its_leader() {
        let text = gripper(
            [
                "",
                r#"<mimic joint="ja" multiplier="-1" offset="0.01"/>"#,
                "",
            ],
            P3,
        );
        let loaded = load(&text).unwrap();
        let m = &loaded.model;
        assert_eq!(m.dof, 2);
        let names: Vec<&str> = m.moving_joints().map(|j| j.name.as_str()).collect();
        assert_eq!(names, ["ja", "jc"]);
        let jb = &m.joints[m.joint_index("jb").unwrap()];
        let mimic = jb.mimic.unwrap();
        assert_eq!((jb.dof, mimic.leader_dof), (None, 0));
        assert_eq!(m.joints[mimic.leader].name, "ja");
        assert_eq!((mimic.multiplier, mimic.offset), (-1.0, 0.01));
        assert_eq!(jb.coordinate(), Some((0, -1.0)));
        assert_eq!(m.joints[m.joint_index("jc").unwrap()].dof, Some(1));
        assert_eq!(loaded.warnings.len(), 1, "{:?}", loaded.warnings);
        let w = &loaded.warnings[0];
        assert!(w.starts_with("g.urdf:9: joint \"jb\" mimics \"ja\""), "{w}");
        assert!(w.contains("rigid coupling"), "{w}");
    }

    #[test]
    fn a_chain_of_mimics_resolves_to_its_first_independent_joint() {
        // c = 2·b + 0.1, b = 3·a + 0.2  →  c = 6·a + 0.5.
        let text = gripper(
            [
                "",
                r#"<mimic joint="ja" multiplier="3" offset="0.2"/>"#,
                r#"<mimic joint="jb" multiplier="2" offset="0.1"/>"#,
            ],
            P3,
        );
        let m = load(&text).unwrap().model;
        assert_eq!(m.dof, 1);
        let jc = m.joints[m.joint_index("jc").unwrap()].mimic.unwrap();
        assert_eq!(m.joints[jc.leader].name, "ja");
        assert!((jc.multiplier - 6.0).abs() < 1e-15 && (jc.offset - 0.5).abs() < 1e-15);
        // Defaults: multiplier 1, offset 0.
        let text = gripper(["", r#"<mimic joint="ja"/>"#, ""], P3);
        let m = load(&text).unwrap().model;
        let jb = m.joints[m.joint_index("jb").unwrap()].mimic.unwrap();
        assert_eq!((jb.multiplier, jb.offset), (1.0, 0.0));
    }

    /// The error of loading `text`, as displayed.
    fn error(text: &str) -> String {
        load(text).unwrap_err().to_string()
    }

    #[test]
    fn bad_mimics_are_errors_at_the_followers_line() {
        let unknown = error(&gripper(["", r#"<mimic joint="jz"/>"#, ""], P3));
        assert!(unknown.starts_with("g.urdf:9: joint \"jb\""), "{unknown}");
        assert!(
            unknown.contains("\"jz\", which the robot lacks"),
            "{unknown}"
        );
        let cycle = error(&gripper(
            [r#"<mimic joint="jb"/>"#, r#"<mimic joint="ja"/>"#, ""],
            P3,
        ));
        assert!(cycle.contains("g.urdf:5: joint \"ja\""), "{cycle}");
        assert!(cycle.contains("cycle"), "{cycle}");
        let own = error(&gripper(["", "", r#"<mimic joint="jc"/>"#], P3));
        assert!(own.contains("g.urdf:13: joint \"jc\""), "{own}");
        let mixed = error(&gripper(
            ["", r#"<mimic joint="ja"/>"#, ""],
            ["revolute", "prismatic", "prismatic"],
        ));
        assert!(
            mixed.contains("it is prismatic and its <mimic> leader \"ja\" is revolute"),
            "{mixed}"
        );
        let fixed = error(&gripper(
            ["", r#"<mimic joint="ja"/>"#, ""],
            ["fixed", "prismatic", "prismatic"],
        ));
        assert!(fixed.contains("leader \"ja\" is a fixed joint"), "{fixed}");
        let nan = error(&gripper(
            ["", r#"<mimic joint="ja" multiplier="nan"/>"#, ""],
            P3,
        ));
        assert!(nan.contains("must be finite"), "{nan}");
    }
}
