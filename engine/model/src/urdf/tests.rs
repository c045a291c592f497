//! Loader tests: the real robot files, the urdf-rs quirks, and one test per error class, each
//! checking that the message names the file, the line and the element.

use super::*;
use crate::robot::JointKind;
use nalgebra::Matrix3;

fn parse(text: &str) -> Result<LoadedModel, ModelError> {
    parse_urdf(text, Path::new("robots/x.urdf"), &LoadOptions::default())
}

fn err(text: &str) -> String {
    match parse(text) {
        Ok(_) => panic!("expected an error"),
        Err(e) => e.to_string(),
    }
}

fn assert_mentions(message: &str, parts: &[&str]) {
    for p in parts {
        assert!(message.contains(p), "{message:?} lacks {p:?}");
    }
}

const INERTIAL: &str = r#"<inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>"#;

/// A two-link robot whose child link and joint are given; the child link is on line 3, the
/// joint on line 4.
fn two_links(child: &str, joint: &str) -> String {
    format!("<robot name=\"r\">\n<link name=\"base\"/>\n{child}\n{joint}\n</robot>")
}

fn link_b() -> String {
    format!("<link name=\"b\">{INERTIAL}</link>")
}

fn revolute(extra: &str) -> String {
    format!(
        r#"<joint name="j" type="revolute"><parent link="base"/><child link="b"/>{extra}<limit lower="-1" upper="1" effort="2" velocity="3"/></joint>"#
    )
}

fn robots_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots")
}

#[test]
fn dd_arm_loads_in_order_without_warnings() {
    let loaded = load_urdf(
        &robots_dir().join("dd_arm_ii/dd_arm_ii.urdf"),
        &LoadOptions::default(),
    )
    .unwrap();
    assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
    let m = &loaded.model;
    assert_eq!((m.dof, m.links.len(), m.joints.len()), (6, 10, 9));
    assert_eq!(m.links[0].name, "base_link");
    let names: Vec<&str> = m.moving_joints().map(|j| j.name.as_str()).collect();
    assert_eq!(names, ["j1", "j2", "j3", "j4", "j5", "j6"]);
    let j2 = &m.joints[m.joint_index("j2").unwrap()];
    assert_eq!(
        (j2.effort_limit, j2.velocity_limit, j2.damping, j2.friction),
        (660.0, 3.0, 2.0, 8.0)
    );
    assert!(m.links[m.link_index("tcp").unwrap()].inertial.is_none());
    let ee = &m.links[m.link_index("end_effector").unwrap()];
    assert_eq!(ee.inertial.unwrap().mass_kg, 0.57);
    assert_eq!(ee.collisions.len(), 1);
    assert!(
        ee.visuals[0].rgba.is_some(),
        "named material colour is looked up"
    );
}

#[test]
fn beam_rig_inertia_about_pivot_is_sheet_total() {
    let loaded = load_urdf(
        &robots_dir().join("beam_rig/beam_rig.urdf"),
        &LoadOptions::default(),
    )
    .unwrap();
    assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
    let m = &loaded.model;
    assert_eq!(m.dof, 1);
    let mut d = nalgebra::DMatrix::zeros(1, 1);
    crate::Dynamics::new(m).mass_matrix(m, &[0.0], &mut d);
    assert!(
        (d[(0, 0)] / 4.00e-2 - 1.0).abs() < 1e-3,
        "J_total = {}",
        d[(0, 0)]
    );
    let mut g = [1.0];
    crate::Dynamics::new(m).gravity_torques(m, &[0.3], &mut g);
    assert!(g[0].abs() < 1e-12, "horizontal swing: no gravity torque");
}

#[test]
fn continuous_is_unlimited_and_missing_effort_velocity_are_infinite() {
    let joint = r#"<joint name="j" type="continuous"><parent link="base"/><child link="b"/><axis xyz="0 0 2"/><limit effort="5"/></joint>"#;
    let loaded = parse(&two_links(&link_b(), joint)).unwrap();
    let j = &loaded.model.joints[0];
    assert_eq!(j.kind, JointKind::Continuous);
    assert_eq!((j.lower, j.upper), (f64::NEG_INFINITY, f64::INFINITY));
    assert_eq!((j.effort_limit, j.velocity_limit), (5.0, f64::INFINITY));
    assert_eq!(j.axis.into_inner(), Vector3::z(), "axis normalised");
}

#[test]
fn missing_axis_warns_with_line() {
    let loaded = parse(&two_links(&link_b(), &revolute(""))).unwrap();
    assert_eq!(loaded.warnings.len(), 1);
    assert_mentions(
        &loaded.warnings[0],
        &["robots/x.urdf:4", "joint \"j\"", "<axis>"],
    );
    assert_eq!(loaded.model.joints[0].axis.into_inner(), Vector3::x());
}

#[test]
fn inertia_is_rotated_into_the_link_frame() {
    let child = r#"<link name="b"><inertial><origin xyz="1 2 3" rpy="0 0 1.5707963267948966"/><mass value="2"/><inertia ixx="1" ixy="0" ixz="0" iyy="2" iyz="0" izz="3"/></inertial></link>"#;
    let loaded = parse(&two_links(child, &revolute("<axis xyz=\"0 0 1\"/>"))).unwrap();
    let b = loaded.model.links[1].inertial.unwrap();
    assert_eq!(b.com_m, Vector3::new(1.0, 2.0, 3.0));
    let expect = Matrix3::from_diagonal(&Vector3::new(2.0, 1.0, 3.0));
    assert!(
        (b.inertia_kg_m2 - expect).norm() < 1e-12,
        "{}",
        b.inertia_kg_m2
    );
}

#[test]
fn package_meshes_resolve_through_package_paths() {
    let dir = std::env::temp_dir().join(format!("forcelab-model-mesh-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("pkg/meshes")).unwrap();
    std::fs::write(dir.join("pkg/meshes/a.stl"), "solid a\nendsolid a\n").unwrap();
    let child = format!(
        r#"<link name="b">{INERTIAL}<visual><geometry><mesh filename="package://pkg/meshes/a.stl" scale="2 2 2"/></geometry></visual></link>"#
    );
    let text = two_links(&child, &revolute("<axis xyz=\"0 0 1\"/>"));
    let opts = LoadOptions {
        package_paths: vec![dir.join("nothing"), dir.clone()],
        ..LoadOptions::default()
    };
    let loaded = parse_urdf(&text, Path::new("x.urdf"), &opts).unwrap();
    let Shape::Mesh { path, scale } = &loaded.model.links[1].visuals[0].shape else {
        panic!("not a mesh")
    };
    assert_eq!(
        (path.clone(), *scale),
        (dir.join("pkg/meshes/a.stl"), Vector3::repeat(2.0))
    );
    let message = parse(&text).unwrap_err().to_string();
    assert_mentions(
        &message,
        &[
            "robots/x.urdf:3",
            "link \"b\"",
            "package://pkg/meshes/a.stl",
        ],
    );
    let relative = text.replace("package://pkg/", "");
    let message = parse(&relative).unwrap_err().to_string();
    assert_mentions(&message, &["robots/x.urdf:3", "tried: robots/meshes/a.stl"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_mesh_that_is_not_a_regular_file_is_named_with_what_it_is() {
    let dir = std::env::temp_dir().join(format!("forcelab-model-dirmesh-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("meshes/a.stl")).unwrap();
    let child = format!(
        r#"<link name="b">{INERTIAL}<visual><geometry><mesh filename="meshes/a.stl"/></geometry></visual></link>"#
    );
    let text = two_links(&child, &revolute("<axis xyz=\"0 0 1\"/>"));
    let e = parse_urdf(&text, &dir.join("x.urdf"), &LoadOptions::default()).unwrap_err();
    assert_mentions(
        &e.to_string(),
        &[
            "x.urdf:3",
            "link \"b\"",
            "mesh \"meshes/a.stl\"",
            "it is a directory, not a regular file",
        ],
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn urdf_paths_that_are_not_regular_files_are_refused_at_once() {
    let e = load_urdf(&std::env::temp_dir(), &LoadOptions::default()).unwrap_err();
    let message = e.to_string();
    assert_mentions(
        &message,
        &["cannot read the URDF file: it is a directory, not a regular file"],
    );
    assert_eq!(message.matches("directory").count(), 1, "{message}");
    #[cfg(unix)]
    {
        let e = load_urdf(Path::new("/dev/zero"), &LoadOptions::default()).unwrap_err();
        assert_mentions(
            &e.to_string(),
            &["/dev/zero: cannot read the URDF file: it is a character device"],
        );
    }
}

#[test]
fn io_error_names_the_file() {
    let e = load_urdf(Path::new("/nonexistent/r.urdf"), &LoadOptions::default()).unwrap_err();
    assert_mentions(&e.to_string(), &["/nonexistent/r.urdf", "cannot read"]);
}

#[test]
fn malformed_xml_gives_line() {
    let message = err("<robot name=\"r\">\n<link name=\"a\">\n<inertial>\n</link>\n</robot>");
    assert_mentions(
        &message,
        &[
            "robots/x.urdf:4:",
            "malformed URDF",
            "</link> closes <inertial>",
        ],
    );
    assert!(parse("<robot name=\"r\">\n<link name=\"a\"\n</robot>").is_err());
}

#[test]
fn unsupported_and_misspelt_joint_types_name_line_and_joint() {
    for kind in ["floating", "planar", "revolut"] {
        let joint = format!(
            r#"<joint name="j" type="{kind}"><parent link="base"/><child link="b"/></joint>"#
        );
        let message = err(&two_links(&link_b(), &joint));
        assert_mentions(
            &message,
            &["robots/x.urdf:4", "joint \"j\"", &format!("\"{kind}\"")],
        );
    }
}

#[test]
fn missing_inertial_on_moving_child_is_an_error_but_massless_fixed_frames_are_fine() {
    let message = err(&two_links(
        "<link name=\"b\"/>",
        &revolute("<axis xyz=\"0 0 1\"/>"),
    ));
    assert_eq!(
        message,
        "robots/x.urdf:3: link \"b\" has no <inertial>; a link moved by joint \"j\" needs a mass and inertia"
    );
    let fixed = r#"<joint name="j" type="fixed"><parent link="base"/><child link="b"/></joint>"#;
    assert!(parse(&two_links("<link name=\"b\"/>", fixed)).is_ok());
}

#[test]
fn non_positive_mass_is_an_error() {
    let child = link_b().replace("value=\"1\"", "value=\"-0.5\"");
    let message = err(&two_links(&child, &revolute("<axis xyz=\"0 0 1\"/>")));
    assert_mentions(
        &message,
        &[
            "robots/x.urdf:3",
            "<mass value=\"-0.5\">",
            "link \"b\"",
            "negative",
        ],
    );
}

#[test]
fn invalid_inertias_are_errors() {
    for (tensor, why) in [
        (
            r#"ixx="0.1" ixy="0" ixz="0" iyy="-0.1" iyz="0" izz="0.1""#,
            "positive definite",
        ),
        (
            r#"ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0""#,
            "positive definite",
        ),
    ] {
        let child = link_b().replace(
            r#"ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1""#,
            tensor,
        );
        let message = err(&two_links(&child, &revolute("<axis xyz=\"0 0 1\"/>")));
        assert_mentions(&message, &["robots/x.urdf:3", "link \"b\"", why]);
    }
}

#[test]
fn zero_axis_is_an_error() {
    let message = err(&two_links(&link_b(), &revolute("<axis xyz=\"0 0 0\"/>")));
    assert_mentions(&message, &["robots/x.urdf:4", "joint \"j\"", "axis"]);
}

#[test]
fn unknown_links_are_errors() {
    let joint = revolute("<axis xyz=\"0 0 1\"/>").replace("link=\"b\"", "link=\"nope\"");
    let message = err(&two_links(&link_b(), &joint));
    assert_mentions(
        &message,
        &["robots/x.urdf:4", "joint \"j\"", "child link \"nope\""],
    );
}

#[test]
fn tree_errors_two_roots_cycle_two_parents_duplicates() {
    let fixed = |name: &str, parent: &str, child: &str| {
        format!(
            r#"<joint name="{name}" type="fixed"><parent link="{parent}"/><child link="{child}"/></joint>"#
        )
    };
    let two_roots = two_links(&link_b(), "");
    assert_mentions(
        &err(&two_roots),
        &["robots/x.urdf:3", "\"base\", \"b\"", "exactly one root"],
    );
    let cycle = format!(
        "<robot name=\"r\">\n<link name=\"base\"/>\n<link name=\"a\"/>\n<link name=\"b\"/>\n{}\n{}\n{}\n</robot>",
        fixed("j1", "base", "a"),
        fixed("j2", "b", "b"),
        fixed("j3", "a", "base")
    );
    // No root: the cycle through the first link, its joints in order from the first in the file.
    assert_mentions(
        &err(&cycle),
        &[
            "robots/x.urdf:5",
            "cycle: \"j1\" (base → a), \"j3\" (a → base);",
        ],
    );
    let self_loop = cycle.replace(&fixed("j3", "a", "base"), "");
    assert_mentions(
        &err(&self_loop),
        &["robots/x.urdf:6", "cycle: \"j2\" (b → b);"],
    );
    // A detached cycle of three beside a rooted tree, written out of order.
    let three = format!(
        "<robot name=\"r\">\n<link name=\"base\"/>\n<link name=\"a\"/>\n<link name=\"b\"/>\n<link name=\"c\"/>\n{}\n{}\n{}\n</robot>",
        fixed("jc", "b", "c"),
        fixed("ja", "c", "a"),
        fixed("jb", "a", "b")
    );
    assert_mentions(
        &err(&three),
        &[
            "robots/x.urdf:6",
            "cycle: \"jc\" (b → c), \"ja\" (c → a), \"jb\" (a → b);",
        ],
    );
    let two_parents = two_links(
        &link_b(),
        &format!("{}{}", fixed("j1", "base", "b"), fixed("j2", "base", "b")),
    );
    assert_mentions(
        &err(&two_parents),
        &["robots/x.urdf:4", "link \"b\"", "\"j1\" and \"j2\""],
    );
    let duplicate = two_links(&format!("{}\n{}", link_b(), link_b()), "");
    assert_mentions(&err(&duplicate), &["robots/x.urdf:4", "link name \"b\""]);
}

#[test]
fn truncated_or_garbled_files_give_errors_not_panics() {
    let text = std::fs::read_to_string(robots_dir().join("dd_arm_ii/dd_arm_ii.urdf")).unwrap();
    let cuts = (0..text.len())
        .step_by(53)
        .filter(|&i| text.is_char_boundary(i));
    for cut in cuts {
        let _ = parse(&text[..cut]);
        let garbled = format!("{}/é<{}", &text[..cut], &text[cut..]);
        let _ = parse(&garbled);
    }
}

#[test]
fn geometry_sizes_must_be_finite_and_positive() {
    for geometry in [
        r#"<cylinder radius="nan" length="1"/>"#,
        r#"<box size="0.6 -1 0.12"/>"#,
        r#"<sphere radius="0"/>"#,
        r#"<box size="1 1 1e9"/>"#,
        r#"<mesh filename="m.stl" scale="nan 1 1"/>"#,
    ] {
        let child = format!(
            "<link name=\"b\">{INERTIAL}<collision><geometry>{geometry}</geometry></collision></link>"
        );
        let message = err(&two_links(&child, &revolute("")));
        assert_mentions(
            &message,
            &["robots/x.urdf:3", "link \"b\"", "must be finite"],
        );
    }
}

#[test]
fn joint_dynamics_must_be_finite_and_non_negative() {
    for dynamics in [
        r#"<dynamics damping="nan"/>"#,
        r#"<dynamics damping="-1e308"/>"#,
        r#"<dynamics friction="inf"/>"#,
    ] {
        let message = err(&two_links(&link_b(), &revolute(dynamics)));
        // The element with the attribute at fault, as written.
        let written = &dynamics[..dynamics.len() - 2];
        assert_mentions(
            &message,
            &["robots/x.urdf:4", written, "joint \"j\"", "must be finite"],
        );
    }
}

#[test]
fn masses_and_inertias_beyond_physics_are_errors() {
    let heavy = r#"<link name="b"><inertial><mass value="1e308"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>"#;
    assert_mentions(
        &err(&two_links(heavy, &revolute(""))),
        &[
            "robots/x.urdf:3",
            "<mass value=\"1e308\">",
            "link \"b\"",
            "exceeds 1e6 kg",
        ],
    );
    let big = r#"<link name="b"><inertial><mass value="1"/><inertia ixx="1e308" ixy="0" ixz="0" iyy="1e308" iyz="0" izz="1e308"/></inertial></link>"#;
    assert_mentions(
        &err(&two_links(big, &revolute(""))),
        &[
            "robots/x.urdf:3",
            "<inertia ixx=\"1e308\">",
            "exceeds 1e6 kg·m²",
        ],
    );
}

#[test]
fn zero_effort_and_velocity_mean_unlimited_with_a_warning() {
    let joint = r#"<joint name="j" type="revolute"><parent link="base"/><child link="b"/><limit lower="-1" upper="1" effort="0" velocity="0"/></joint>"#;
    let loaded = parse(&two_links(&link_b(), joint)).expect("loads");
    let j = &loaded.model.joints[loaded.model.joint_index("j").expect("j")];
    assert_eq!(
        (j.effort_limit, j.velocity_limit),
        (f64::INFINITY, f64::INFINITY)
    );
    let warnings = loaded.warnings.join("\n");
    assert_mentions(&warnings, &["effort=\"0\"", "velocity=\"0\"", "unlimited"]);
}

#[test]
fn two_roots_and_deep_nesting_are_refused_with_their_line() {
    let two = "<robot name=\"a\"><link name=\"l\"/></robot>\n<robot name=\"b\"/>";
    assert_mentions(
        &err(two),
        &["robots/x.urdf:2:", "second root element <robot>"],
    );
    let deep = format!(
        "<robot name=\"r\">\n{}{}</robot>",
        "<link>".repeat(100_000),
        "</link>".repeat(100_000)
    );
    assert_mentions(&err(&deep), &["robots/x.urdf:2:", "at most 64"]);
}

#[test]
fn package_uris_with_three_slashes_resolve_like_two() {
    let dir = std::env::temp_dir().join(format!("forcelab-pkg-{}", std::process::id()));
    let mesh_dir = dir.join("pkg/meshes");
    std::fs::create_dir_all(&mesh_dir).expect("dir");
    std::fs::write(mesh_dir.join("m.stl"), "solid m\nendsolid m\n").expect("mesh");
    let child = format!(
        "<link name=\"b\">{INERTIAL}<visual><geometry><mesh filename=\"package:///pkg/meshes/m.stl\"/></geometry></visual></link>"
    );
    let opts = LoadOptions {
        package_paths: vec![dir.clone()],
        ..LoadOptions::default()
    };
    let loaded = parse_urdf(
        &two_links(&child, &revolute("")),
        Path::new("x.urdf"),
        &opts,
    );
    let model = loaded.expect("the mesh is found").model;
    let b = &model.links[model.link_index("b").expect("b")];
    match &b.visuals[0].shape {
        Shape::Mesh { path, .. } => assert_eq!(path, &mesh_dir.join("m.stl")),
        other => panic!("expected a mesh, got {other:?}"),
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The two-link robot plus `extra` (links and joints) before `</robot>`.
fn with_welded(child: &str, extra: &str) -> String {
    format!(
        "<robot name=\"r\">\n<link name=\"base\"/>\n{child}\n{}\n{extra}\n</robot>",
        revolute("")
    )
}

/// A fixed joint welding link `c` to `b`, 0.1 m along x.
const WELD_C: &str = r#"<joint name="w" type="fixed"><parent link="b"/><child link="c"/><origin xyz="0.1 0 0"/></joint>"#;

#[test]
fn mass_properties_are_checked_on_the_merged_bodies() {
    // A point mass (zero inertia) welded to b loads: the body is b with it.
    let point = r#"<link name="c"><inertial><mass value="0.5"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>"#;
    let loaded = parse(&with_welded(&link_b(), &format!("{point}\n{WELD_C}"))).expect("loads");
    let c = &loaded.model.links[loaded.model.link_index("c").expect("c")];
    assert_eq!(c.inertial.map(|i| i.mass_kg), Some(0.5), "kept as written");
    // A moving link without <inertial> whose welded link has the mass loads too.
    let massive_c = format!("<link name=\"c\">{INERTIAL}</link>");
    let bare_b = "<link name=\"b\"/>";
    assert!(parse(&with_welded(bare_b, &format!("{massive_c}\n{WELD_C}"))).is_ok());
    // A moving body that is only a point mass (as Pinocchio loads it) gets the inertia of its
    // mass at POINT_MASS_RADIUS_M, with a warning: the physics engine inverts it.
    let point_b = r#"<link name="b"><inertial><mass value="1"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>"#;
    let loaded = parse(&two_links(point_b, &revolute(""))).expect("a point mass loads");
    assert_mentions(
        &loaded.warnings.join("\n"),
        &[
            "robots/x.urdf:3",
            "link \"b\"",
            "1 kg point mass",
            "1.000e-6 kg·m²",
        ],
    );
    let b = &loaded.model.links[loaded.model.link_index("b").expect("b")];
    assert_eq!(b.inertial.map(|i| i.inertia_kg_m2[(0, 0)]), Some(1e-6));
    let frame_c = "<link name=\"c\"/>";
    // A moving body with no mass anywhere is still a missing <inertial>, naming the joint.
    assert_mentions(
        &err(&with_welded(bare_b, &format!("{frame_c}\n{WELD_C}"))),
        &["link \"b\"", "joint \"j\""],
    );
}

#[test]
fn the_triangle_inequality_has_a_tolerance_and_a_repair() {
    let link = |izz: f64| {
        format!(
            r#"<link name="b"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="{izz}"/></inertial></link>"#
        )
    };
    // 0.05 % over (CAD rounding): loads as written, with a warning giving the amount.
    let loaded = parse(&two_links(&link(0.2001), &revolute(""))).expect("within tolerance");
    let b = &loaded.model.links[loaded.model.link_index("b").expect("b")];
    assert_eq!(b.inertial.map(|i| i.inertia_kg_m2[(2, 2)]), Some(0.2001));
    assert_mentions(
        &loaded.warnings.join("\n"),
        &["link \"b\"", "5.000e-4", "used as written"],
    );
    // 50 % over: as written (as Pinocchio), with a warning that names the scene key.
    let loaded = parse(&two_links(&link(0.3), &revolute(""))).expect("as written");
    let b = &loaded.model.links[loaded.model.link_index("b").expect("b")];
    assert_eq!(b.inertial.map(|i| i.inertia_kg_m2[(2, 2)]), Some(0.3));
    assert_mentions(
        &loaded.warnings.join("\n"),
        &[
            "x.urdf:3",
            "link \"b\"",
            "5.000e-1",
            "used as written",
            "robot.balance_inertia = true",
        ],
    );
    // With balance_inertia: repaired to equality, and said.
    let opts = LoadOptions {
        balance_inertia: true,
        ..LoadOptions::default()
    };
    let loaded = parse_urdf(
        &two_links(&link(0.3), &revolute("")),
        Path::new("x.urdf"),
        &opts,
    )
    .expect("repaired");
    let b = &loaded.model.links[loaded.model.link_index("b").expect("b")];
    let i = b.inertial.expect("inertial").inertia_kg_m2;
    assert!(
        (i[(0, 0)] - 0.15).abs() < 1e-12 && (i[(1, 1)] - 0.15).abs() < 1e-12,
        "{i}"
    );
    assert_eq!(i[(2, 2)], 0.3);
    assert_mentions(
        &loaded.warnings.join("\n"),
        &["repaired", "5.0000e-2 kg·m² each"],
    );
}
