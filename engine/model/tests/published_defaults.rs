//! Published URDFs load by default, with warnings, as Pinocchio and MuJoCo load them (issue 25):
//! small synthetic files, each the pattern of a published robot that forcelab used to refuse.
//!
//! - Talos: a `<mimic>` on a fixed joint, ignored with a warning.
//! - TIAGo: a link welded to the base whose own inertia is unphysical, judged with the merged
//!   body (MuJoCo's `fusestatic`); an error when the merged body is unphysical too.
//! - iCub: principal moments negative by rounding noise, taken as zero; clearly negative ones on
//!   a moving body stay errors.
//! - human, romeo: massless links between the joints of a ball-like hip, accepted when the
//!   joint-space mass matrix at the start pose is positive definite (with a placeholder mass);
//!   an error naming the joint when it is singular there.
//! - A malformed `<collision>` is skipped and recorded per link, so that a contact link that
//!   lost one is an error.

use forcelab_model::{
    parse_urdf, urdf::PLACEHOLDER_FRACTION, Dynamics, LoadOptions, LoadedModel, ModelError,
    RobotModel,
};
use nalgebra::DMatrix;
use std::path::Path;

fn load(text: &str) -> Result<LoadedModel, ModelError> {
    parse_urdf(text, Path::new("pub.urdf"), &LoadOptions::default())
}

fn loads(text: &str) -> LoadedModel {
    load(text).unwrap_or_else(|e| panic!("expected to load: {e}"))
}

fn error(text: &str) -> String {
    match load(text) {
        Ok(loaded) => panic!("expected an error, loaded with {:?}", loaded.warnings),
        Err(e) => e.to_string(),
    }
}

fn assert_mentions(message: &str, parts: &[&str]) {
    for p in parts {
        assert!(message.contains(p), "{message:?} lacks {p:?}");
    }
}

/// The one warning that contains `needle`.
fn warning<'a>(loaded: &'a LoadedModel, needle: &str) -> &'a str {
    let found: Vec<&String> = loaded
        .warnings
        .iter()
        .filter(|w| w.contains(needle))
        .collect();
    assert_eq!(found.len(), 1, "{needle:?} in {:?}", loaded.warnings);
    found[0]
}

/// `<robot>` around `body` (one element a line, so lines are easy to count: `<robot>` is line
/// 1, the first line of `body` line 2).
fn robot(body: &[&str]) -> String {
    format!("<robot name=\"r\">\n{}\n</robot>\n", body.join("\n"))
}

/// An `<inertial>` of mass `m` kg at `xyz`, with diagonal inertia `d` kg·m² (and `ixy`).
fn inertial(m: f64, xyz: &str, d: [f64; 3], ixy: f64) -> String {
    format!(
        "<inertial><origin xyz=\"{xyz}\"/><mass value=\"{m}\"/><inertia ixx=\"{}\" ixy=\"{ixy}\" ixz=\"0\" iyy=\"{}\" iyz=\"0\" izz=\"{}\"/></inertial>",
        d[0], d[1], d[2]
    )
}

fn link(name: &str, inertial: &str) -> String {
    format!("<link name=\"{name}\">{inertial}</link>")
}

fn revolute(name: &str, parent: &str, child: &str, axis: &str, limits: (f64, f64)) -> String {
    format!(
        "<joint name=\"{name}\" type=\"revolute\"><parent link=\"{parent}\"/><child link=\"{child}\"/><axis xyz=\"{axis}\"/><limit lower=\"{}\" upper=\"{}\" effort=\"10\" velocity=\"2\"/></joint>",
        limits.0, limits.1
    )
}

fn fixed(name: &str, parent: &str, child: &str, extra: &str) -> String {
    format!(
        "<joint name=\"{name}\" type=\"fixed\"><parent link=\"{parent}\"/><child link=\"{child}\"/><origin xyz=\"0.1 0 0\"/>{extra}</joint>"
    )
}

const SOLID: [f64; 3] = [0.01, 0.01, 0.01];

fn mass_matrix(model: &RobotModel, q: &[f64]) -> DMatrix<f64> {
    let mut m = DMatrix::zeros(model.dof, model.dof);
    Dynamics::new(model).mass_matrix(model, q, &mut m);
    m
}

#[test]
fn a_mimic_on_a_fixed_joint_is_ignored_with_a_warning_naming_it_and_its_line() {
    // Talos's gripper: a fixed joint that <mimic>s the moving one.
    let text = robot(&[
        &link("base", &inertial(1.0, "0 0 0", SOLID, 0.0)),
        &link("finger", &inertial(0.1, "0 0 0", SOLID, 0.0)),
        &link("tip", &inertial(0.05, "0 0 0", SOLID, 0.0)),
        &revolute("gripper_joint", "base", "finger", "0 0 1", (-1.0, 1.0)),
        &fixed(
            "tip_joint",
            "finger",
            "tip",
            "<mimic joint=\"gripper_joint\" multiplier=\"-1\"/>",
        ),
    ]);
    let loaded = loads(&text);
    let w = warning(&loaded, "tip_joint");
    assert_mentions(
        w,
        &[
            "pub.urdf:6:",
            "joint \"tip_joint\" is fixed",
            "<mimic> of \"gripper_joint\" is ignored",
        ],
    );
    let m = &loaded.model;
    assert_eq!(m.dof, 1);
    assert!(m.mimic_followers().next().is_none(), "nothing follows");
    // Even a fixed joint's <mimic> of a joint the robot lacks: there is nothing to couple.
    let missing = text.replace("<mimic joint=\"gripper_joint\"", "<mimic joint=\"nothing\"");
    assert_mentions(
        warning(&loads(&missing), "tip_joint"),
        &["of \"nothing\" is ignored"],
    );
    // A moving joint that mimics a joint the robot lacks stays an error.
    let moving = text.replace(
        &fixed(
            "tip_joint",
            "finger",
            "tip",
            "<mimic joint=\"gripper_joint\" multiplier=\"-1\"/>",
        ),
        &revolute("tip_joint", "finger", "tip", "0 0 1", (-1.0, 1.0))
            .replace("</joint>", "<mimic joint=\"nothing\"/></joint>"),
    );
    assert_mentions(
        &error(&moving),
        &["pub.urdf:6:", "\"nothing\", which the robot lacks"],
    );
}

/// TIAGo's `base_antenna_left_link`: principal moments −3.5e-8, 3.5e-8, 9.1e-8 kg·m².
fn antenna() -> String {
    link(
        "antenna",
        &inertial(0.001, "0 0 0", [-3.5e-8, 3.5e-8, 9.1e-8], 0.0),
    )
}

#[test]
fn a_welded_links_unphysical_inertia_is_a_warning_when_its_merged_body_is_physical() {
    // Welded to the root (the world's body) ...
    let base = link("base", &inertial(28.0, "0 0 0.1", [1.0, 1.0, 1.5], 0.0));
    let text = robot(&[
        &base,
        &antenna(),
        &link("arm", &inertial(2.0, "0 0 0.1", SOLID, 0.0)),
        &fixed("antenna_joint", "base", "antenna", ""),
        &revolute("arm_joint", "base", "arm", "0 0 1", (-1.0, 1.0)),
    ]);
    let loaded = loads(&text);
    let w = warning(&loaded, "link \"antenna\"");
    assert_mentions(
        w,
        &[
            "pub.urdf:3:",
            "its own inertia is not physical",
            "-3.5000e-8, 3.5000e-8, 9.1000e-8",
            "not positive definite, nor semi-definite",
            "welded by fixed joints into the body of \"base\" (welded to the world)",
            "loaded as part of it",
        ],
    );
    // Kept as written (the merged body is what the dynamics sees).
    let a = &loaded.model.links[loaded.model.link_index("antenna").expect("antenna")];
    assert_eq!(a.inertial.map(|i| i.inertia_kg_m2[(0, 0)]), Some(-3.5e-8));
    // ... and to a moving link: the merged moving body is physical.
    let text = robot(&[
        &link("base", ""),
        &link("arm", &inertial(2.0, "0 0 0.1", SOLID, 0.0)),
        &antenna(),
        &revolute("arm_joint", "base", "arm", "0 0 1", (-1.0, 1.0)),
        &fixed("antenna_joint", "arm", "antenna", ""),
    ]);
    assert_mentions(
        warning(&loads(&text), "link \"antenna\""),
        &[
            "pub.urdf:4:",
            "into the body of \"arm\", whose merged inertia is",
        ],
    );
    // A welded link breaking the triangle inequality beyond its tolerance: used as written,
    // as on a moving link, with the warning naming the key that repairs it.
    let lopsided = link(
        "antenna",
        &inertial(0.1, "0 0 0", [0.001, 0.001, 0.01], 0.0),
    );
    let text = text.replace(&antenna(), &lopsided);
    assert_mentions(
        warning(&loads(&text), "link \"antenna\""),
        &[
            "pub.urdf:4:",
            "triangle inequality",
            "used as written",
            "robot.balance_inertia = true",
        ],
    );
}

#[test]
fn a_welded_links_unphysical_inertia_is_an_error_when_its_merged_body_is_unphysical() {
    // A light moving link and a welded one with a grossly negative moment.
    let text = robot(&[
        &link("base", ""),
        &link("arm", &inertial(0.1, "0 0 0", [1e-4, 1e-4, 1e-4], 0.0)),
        &link("bad", &inertial(0.1, "0 0 0", [-1.0, 1.0, 1.0], 0.0)),
        &revolute("arm_joint", "base", "arm", "0 0 1", (-1.0, 1.0)),
        &fixed("bad_joint", "arm", "bad", ""),
    ]);
    assert_mentions(
        &error(&text),
        &[
            "pub.urdf:4:",
            "link \"bad\" has a physically invalid inertia",
            "include a negative one",
            "welded by fixed joints into the body of \"arm\"",
            "not physical either",
        ],
    );
    // On the world's body too.
    let text = robot(&[
        &link("base", &inertial(1.0, "0 0 0", [0.01, 0.01, 0.01], 0.0)),
        &link("bad", &inertial(0.1, "0 0 0", [-1.0, 1.0, 1.0], 0.0)),
        &link("arm", &inertial(1.0, "0 0 0.1", SOLID, 0.0)),
        &fixed("bad_joint", "base", "bad", ""),
        &revolute("arm_joint", "base", "arm", "0 0 1", (-1.0, 1.0)),
    ]);
    assert_mentions(
        &error(&text),
        &[
            "pub.urdf:3:",
            "link \"bad\"",
            "(welded to the world)",
            "not physical either",
        ],
    );
}

#[test]
fn moments_negative_by_rounding_noise_are_zero_and_clearly_negative_ones_on_a_moving_body_errors() {
    // iCub: −1.4e-20, 0, 1.4e-20 kg·m² (ixy = 1.4e-20) on a welded link of zero mass.
    let noise = link("frame", &inertial(0.0, "0 0 0", [0.0, 0.0, 0.0], 1.4e-20));
    let text = robot(&[
        &link("base", ""),
        &link("arm", &inertial(1.0, "0 0 0.1", SOLID, 0.0)),
        &noise,
        &revolute("arm_joint", "base", "arm", "0 0 1", (-1.0, 1.0)),
        &fixed("frame_joint", "arm", "frame", ""),
    ]);
    let loaded = loads(&text);
    assert_mentions(
        warning(&loaded, "link \"frame\""),
        &[
            "pub.urdf:4:",
            "-1.4000e-20, 0.0000e0, 1.4000e-20",
            "negative ones within rounding",
            "taken as zero",
        ],
    );
    let frame = &loaded.model.links[loaded.model.link_index("frame").expect("frame")];
    let i = frame.inertial.expect("kept").inertia_kg_m2;
    let smallest = i.symmetric_eigen().eigenvalues.min();
    assert!(smallest >= 0.0, "zeroed: {i}");
    // Relative noise (1e-11 below zero with 0.05 the largest: under 1e-9 of it) on a moving link
    // whose welded link makes the body positive definite.
    let text = robot(&[
        &link("base", ""),
        &link("arm", &inertial(1.0, "0 0 0", [-1e-11, 0.05, 0.05], 0.0)),
        &link("tip", &inertial(1.0, "0 0 0", SOLID, 0.0)),
        &revolute("arm_joint", "base", "arm", "0 0 1", (-1.0, 1.0)),
        &fixed("tip_joint", "arm", "tip", ""),
    ]);
    assert_mentions(
        warning(&loads(&text), "link \"arm\""),
        &["pub.urdf:3:", "-1.0000e-11", "taken as zero"],
    );
    // Clearly negative (1e-3 of 0.05) on the moving link: an error naming it and its line.
    let text = text.replace("ixx=\"-0.00000000001\"", "ixx=\"-0.00005\"");
    assert_mentions(
        &error(&text),
        &[
            "pub.urdf:3:",
            "link \"arm\" has a physically invalid inertia",
            "-5.0000e-5",
            "negative one",
        ],
    );
}

/// A ball-like hip: `hip_z` (z) moves the massless `hip_1`, `hip_x` (x, limits `x_limits`)
/// the massless `hip_2`, `hip_y` (y) the thigh, 0.4 m long, of 5 kg.
#[test]
fn a_moving_point_mass_whose_moments_are_noise_gets_a_tiny_inertia_and_a_warning() {
    // iCub's r_upper_leg: 2.175 kg, principal moments 0, 4.5e-34, 4.1e-18 kg·m².
    let text = robot(&[
        &link("base", &inertial(1.0, "0 0 0", SOLID, 0.0)),
        &link(
            "thigh",
            &inertial(2.175, "0 -0.16 0", [0.0, 4.07592e-18, 0.0], 0.0),
        ),
        &revolute("hip", "base", "thigh", "1 0 0", (-1.0, 1.0)),
    ]);
    let loaded = loads(&text);
    assert_mentions(
        warning(&loaded, "point mass"),
        &[
            "pub.urdf:3:",
            "link \"thigh\"",
            "2.175 kg point mass",
            "2.175e-6 kg·m²",
        ],
    );
    let m = mass_matrix(&loaded.model, &[0.0]);
    // m r² about the hip, plus the given m (1 mm)²: 4e-5 of it.
    let expected = 2.175 * 0.16 * 0.16;
    assert!(((m[(0, 0)] - expected) / expected - 2.175e-6 / expected).abs() < 1e-9);
    // Welded (no moving joint), the same point mass needs nothing: merged into its body.
    let welded = text.replace(
        &revolute("hip", "base", "thigh", "1 0 0", (-1.0, 1.0)),
        &fixed("hip", "base", "thigh", ""),
    );
    assert!(!loads(&welded)
        .warnings
        .iter()
        .any(|w| w.contains("point mass")));
}

fn ball_hip(x_limits: (f64, f64), hip_2_inertial: &str) -> String {
    robot(&[
        &link("pelvis", &inertial(10.0, "0 0 0", [0.1, 0.1, 0.1], 0.0)),
        &link("hip_1", ""),
        &link("hip_2", hip_2_inertial),
        &link("thigh", &inertial(5.0, "0 0 -0.2", [0.07, 0.07, 0.01], 0.0)),
        &revolute("hip_z", "pelvis", "hip_1", "0 0 1", (-1.0, 1.0)),
        &revolute("hip_x", "hip_1", "hip_2", "1 0 0", x_limits),
        &revolute("hip_y", "hip_2", "thigh", "0 1 0", (-1.5, 1.5)),
    ])
}

#[test]
fn massless_links_of_a_ball_hip_load_with_a_placeholder_mass_and_a_warning() {
    let loaded = loads(&ball_hip((-1.0, 1.0), ""));
    for (name, joint, line) in [("hip_1", "hip_z", 3), ("hip_2", "hip_x", 4)] {
        let w = warning(&loaded, &format!("link \"{name}\""));
        assert_mentions(
            w,
            &[
                &format!("pub.urdf:{line}:"),
                "has no <inertial>",
                &format!("moved by joint \"{joint}\""),
                "the 5.0000 kg it moves",
                "positive definite at the start pose",
                "placeholder mass of 5.000e-9 kg",
            ],
        );
    }
    let model = &loaded.model;
    let hip = model.links[model.link_index("hip_1").expect("hip_1")]
        .inertial
        .expect("the placeholder");
    assert!((hip.mass_kg - 5.0 * PLACEHOLDER_FRACTION).abs() < 1e-20);
    // The placeholder barely moves the dynamics: the mass matrix with it and without it.
    let mut bare = model.clone();
    for name in ["hip_1", "hip_2"] {
        let l = bare.link_index(name).expect("link");
        bare.links[l].inertial = None;
    }
    let q = [0.3, -0.4, 0.5];
    let (with, without) = (mass_matrix(model, &q), mass_matrix(&bare, &q));
    let scale = without.amax();
    assert!((with - &without).amax() <= 1e-8 * scale, "{without}");
    // A zero-mass <inertial> is the same as none.
    let zero = ball_hip((-1.0, 1.0), &inertial(0.0, "0 0 0", [0.0, 0.0, 0.0], 0.0));
    assert_mentions(
        warning(&loads(&zero), "link \"hip_2\""),
        &["placeholder mass"],
    );
}

#[test]
fn a_massless_link_is_an_error_naming_the_joint_when_the_mass_matrix_is_singular_at_the_start() {
    // hip_x limited to [1.5707963267948966, 2]: the start (0 clamped) is π/2, where hip_y's axis
    // lines up with hip_z's (gimbal lock): nothing resists hip_z − hip_y.
    let locked = error(&ball_hip((std::f64::consts::FRAC_PI_2, 2.0), ""));
    assert_mentions(
        &locked,
        &[
            "moves no mass in some direction at the start pose",
            "the joint-space mass matrix is singular",
            "\"hip_1\", \"hip_2\"",
        ],
    );
    assert!(
        locked.starts_with("pub.urdf:6: joint \"hip_z\"")
            || locked.starts_with("pub.urdf:8: joint \"hip_y\""),
        "{locked}"
    );
    // Two collinear axes in a row: singular everywhere.
    let collinear = ball_hip((-1.0, 1.0), "").replace(
        "<child link=\"hip_2\"/><axis xyz=\"1 0 0\"/>",
        "<child link=\"hip_2\"/><axis xyz=\"0 0 1\"/>",
    );
    assert_mentions(&error(&collinear), &["moves no mass", "joint \"hip_"]);
    // A massless link that moves nothing: the joint moving it moves no mass at all.
    let text = robot(&[
        &link("base", ""),
        &link("arm", &inertial(1.0, "0 0 0.1", SOLID, 0.0)),
        &link("tip", ""),
        &revolute("arm_joint", "base", "arm", "0 0 1", (-1.0, 1.0)),
        &revolute("tip_joint", "arm", "tip", "0 1 0", (-1.0, 1.0)),
    ]);
    assert_eq!(
        error(&text),
        "pub.urdf:4: link \"tip\" has no <inertial>; a link moved by joint \"tip_joint\" needs a mass and inertia"
    );
    let zero = text.replace(
        "<link name=\"tip\"></link>",
        &link("tip", &inertial(0.0, "0 0 0", [0.0, 0.0, 0.0], 1e-30)),
    );
    assert_mentions(
        &error(&zero),
        &["pub.urdf:4:", "link \"tip\" has mass 0 kg"],
    );
}

#[test]
fn the_start_pose_is_zero_clamped_into_the_limits() {
    let text = robot(&[
        &link("base", ""),
        &link("a", &inertial(1.0, "0 0 0.1", SOLID, 0.0)),
        &link("b", &inertial(1.0, "0 0 0.1", SOLID, 0.0)),
        &link("c", &inertial(1.0, "0 0 0.1", SOLID, 0.0)),
        &revolute("ja", "base", "a", "0 0 1", (-3.07, -0.07)),
        &revolute("jb", "a", "b", "0 1 0", (0.1, 1.0)),
        &revolute("jc", "b", "c", "0 1 0", (-1.0, 1.0)),
    ]);
    assert_eq!(loads(&text).model.zero_clamped_q(), [-0.07, 0.1, 0.0]);
}

#[test]
fn skipped_collisions_are_recorded_per_link_and_fatal_only_for_a_contact_link() {
    let text = robot(&[
        &link("base", ""),
        "<link name=\"tool\">",
        &inertial(1.0, "0 0 0.1", SOLID, 0.0),
        "<visual><origin rpy=\"0 0\"/><geometry><sphere radius=\"0.02\"/></geometry></visual>",
        "<collision><origin xyz=\"0 0 abc\"/><geometry><sphere radius=\"0.02\"/></geometry></collision>",
        "<collision><geometry><capsule radius=\"0.02\" length=\"0.1\"/></geometry></collision>",
        "<collision><geometry><box size=\"0.1 0.1 0.1\"/></geometry></collision>",
        "</link>",
        "<link name=\"arm\">",
        &inertial(1.0, "0 0 0.1", SOLID, 0.0),
        "<visual><origin rpy=\"0 0\"/><geometry><sphere radius=\"0.02\"/></geometry></visual>",
        "</link>",
        &revolute("arm_joint", "base", "arm", "0 0 1", (-1.0, 1.0)),
        &revolute("tool_joint", "arm", "tool", "0 1 0", (-1.0, 1.0)),
    ]);
    let loaded = loads(&text);
    let lines: Vec<(&str, Option<usize>)> = loaded
        .skipped_collisions
        .iter()
        .map(|s| (s.link.as_str(), s.loc.line))
        .collect();
    assert_eq!(
        lines,
        [("tool", Some(6)), ("tool", Some(7))],
        "visuals are not recorded"
    );
    let tool = &loaded.model.links[loaded.model.link_index("tool").expect("tool")];
    assert_eq!(tool.collisions.len(), 1, "the box is kept");
    loaded
        .check_contact_links(&["arm".to_owned()])
        .expect("arm lost only a visual");
    let message = loaded
        .check_contact_links(&["arm".to_owned(), "tool".to_owned()])
        .expect_err("tool lost two collisions")
        .to_string();
    assert_mentions(
        &message,
        &[
            "pub.urdf:6:",
            "link \"tool\" is one of the scene's contact links",
            "<origin xyz=\"0 0 abc\"> in a <collision> of link \"tool\"",
        ],
    );
}
