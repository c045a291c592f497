//! Whole-scene tests: a full example, every kind of error with its location, paths.

use std::path::{Path, PathBuf};

use crate::*;
use forcelab_devices::force_torque::Delivery;
use forcelab_devices::latency::LatencySpec;
use forcelab_devices::strain_gauge::StrainGaugeConfig;
use forcelab_plant::{SensorJointConfig, SpringHardening};

const FILE: &str = "scenes/demo/x.toml";

/// A minimal valid scene; text appended to it starts on line 12.
const BASE: &str = r#"name = "t"
duration_s = 2.0

[timing]
control_rate_hz = 1000.0

[robot]
urdf = "robot.urdf"

[controller]
plugin = "joint_pd"
"#;

const FULL: &str = r#"name = "arm_press"
description = "DD Arm II presses its tool on an aluminium block"
duration_s = 2.0
seed = 7

[timing]
control_rate_hz = 300.0
physics_dt_s = 9.803921568627451e-5

[robot]
urdf = "../../robots/dd_arm_ii/dd_arm_ii.urdf"
package_paths = ["../../robots"]
tool_link = "tcp"
contact_links = ["end_effector"]
gravity_m_s2 = [0.0, 0.0, -9.81]
joint_dynamics = false
[robot.initial_q]
j2 = 0.35
j3 = -1
[robot.initial_qd]
j1 = 0.1
[robot.sensor]
joint = "tool_mount"
stiffness_n_m = [1.0e7, 9.1e6, 9.1e6]

[environment]
preset = "aluminium"
stiffness_n_m = 4e6
mass_kg = 0.2
friction = 0.5
surface_point_m = [0.564, 0.0, 0.14]
surface_normal = [0.0, 0.0, 2.0]
d0_m = 0.001

[controller]
plugin = "plugins/libjoint_pd.so"
command = "rate"
[controller.params]
kp_nm_rad = [400.0, 400, 200.0]
enabled = true
gain = 3
label = "press"
log_path = "logs/ctrl.csv"

[references.q_j2]
profile = "ramp"
from = 0.35
to = 0.40
start_s = 0.2
end_s = 1.0

[references.force]
profile = "table"
points = [[0.0, 0.0], [1.0, 10.0]]

[[events]]
at_s = 1.5
action = "move_surface"
delta_m = 0.001

[[events]]
at_s = 0.5
action = "set_reference"
reference = "force"
profile = "step"
before = 10.0
after = 20.0
"#;

fn parse(text: &str) -> Result<Scene, SceneError> {
    parse_scene(text, Path::new(FILE))
}

fn scene(text: &str) -> Scene {
    match parse(text) {
        Ok(s) => s,
        Err(e) => panic!("unexpected error: {e}"),
    }
}

fn error(text: &str) -> SceneError {
    match parse(text) {
        Ok(_) => panic!("scene parsed but should not have:\n{text}"),
        Err(e) => e,
    }
}

/// Asserts the error's position, key path and that its message contains `needle`.
fn assert_error(text: &str, line: usize, column: usize, key_path: &str, needle: &str) {
    let e = error(text);
    assert_eq!(
        (e.line, e.column, e.key_path.as_str()),
        (line, column, key_path),
        "{e}"
    );
    assert!(e.message.contains(needle), "`{needle}` not in: {e}");
    assert_eq!(e.file, PathBuf::from(FILE));
}

fn with(tail: &str) -> String {
    format!("{BASE}{tail}")
}

fn dir() -> PathBuf {
    PathBuf::from("scenes/demo")
}

#[test]
fn parses_the_base_scene_with_defaults() {
    let s = scene(BASE);
    assert_eq!(s.name, "t");
    assert_eq!(s.description, "");
    assert_eq!(s.seed, 0);
    assert_eq!(s.dir, dir());
    assert_eq!(s.path, PathBuf::from(FILE));
    assert_eq!(s.text, BASE);
    assert_eq!(s.timing.steps_per_tick, 10);
    assert_eq!(s.robot.urdf, dir().join("robot.urdf"));
    assert_eq!(s.robot.gravity_m_s2, [0.0, 0.0, -9.81]);
    assert!(s.robot.joint_dynamics);
    assert!(s.robot.sensor.is_none() && s.environment.is_none());
    assert_eq!(s.controller.command, CommandKind::JointTorque);
    assert!(s.references.is_empty() && s.events.is_empty());
    assert_eq!(s.output.dir, None);
    assert_eq!(s.safety, Safety::default());
}

#[test]
fn parses_a_full_example() {
    let s = scene(FULL);
    assert_eq!(s.name, "arm_press");
    assert_eq!(s.seed, 7);
    assert_eq!(s.duration_s, 2.0);
    assert_eq!(s.timing.steps_per_tick, 34);
    assert!((s.timing.physics_dt_s - 1.0 / 300.0 / 34.0).abs() < 1e-18);

    let r = &s.robot;
    assert_eq!(r.urdf, dir().join("../../robots/dd_arm_ii/dd_arm_ii.urdf"));
    assert_eq!(r.package_paths, vec![dir().join("../../robots")]);
    assert_eq!(r.tool_link.as_deref(), Some("tcp"));
    assert_eq!(r.contact_links, vec!["end_effector".to_string()]);
    assert!(!r.joint_dynamics);
    assert_eq!(r.initial_q.get("j2"), Some(&0.35));
    assert_eq!(r.initial_q.get("j3"), Some(&-1.0));
    assert_eq!(r.initial_qd.get("j1"), Some(&0.1));
    let sensor = r
        .sensor
        .as_ref()
        .map(|s| (s.joint.as_str(), s.stiffness, s.damping));
    assert_eq!(
        sensor,
        Some((
            "tool_mount",
            [1.0e7, 9.1e6, 9.1e6, 1.6e4, 1.1e4, 1.1e4],
            SensorJointConfig::DEFAULT_DAMPING
        ))
    );

    let env = s.environment.as_ref().map(|e| {
        (
            e.preset,
            e.material,
            e.friction,
            e.surface_normal,
            e.size_m,
            e.d0_m,
        )
    });
    let material = Material {
        stiffness_n_m: 4e6,
        damping_n_s_m: 100.0,
        mass_kg: 0.2,
        hardening: None,
    };
    assert_eq!(
        env,
        Some((
            Preset::Aluminium,
            material,
            0.5,
            [0.0, 0.0, 1.0],
            [0.2, 0.2, 0.05],
            0.001
        ))
    );

    let c = &s.controller;
    assert_eq!(
        c.plugin,
        dir().join("plugins/libjoint_pd.so").to_string_lossy()
    );
    assert_eq!(c.command, CommandKind::JointRate);
    let p = |k: &str| c.params.get(k).cloned();
    assert_eq!(
        p("kp_nm_rad"),
        Some(ParamValue::Numbers(vec![400.0, 400.0, 200.0]))
    );
    assert_eq!(p("enabled"), Some(ParamValue::Bool(true)));
    assert_eq!(p("gain"), Some(ParamValue::Number(3.0)));
    assert_eq!(p("label"), Some(ParamValue::Text("press".into())));

    let names: Vec<&str> = s.references.iter().map(|r| r.name.as_str()).collect();
    assert_eq!(names, ["force", "q_j2"]);
    let ramp = Profile::Ramp {
        from: 0.35,
        to: 0.40,
        start_s: 0.2,
        end_s: 1.0,
    };
    assert_eq!(s.references[1].profile, ramp);

    let times: Vec<f64> = s.events.iter().map(|e| e.at_s).collect();
    assert_eq!(times, [0.5, 1.5], "events are sorted by time");
    let step = Profile::Step {
        before: 10.0,
        after: 20.0,
        at_s: 0.5,
    };
    let set_force = EventAction::SetReference {
        name: "force".into(),
        profile: step,
    };
    assert_eq!(
        s.events[0].action, set_force,
        "a step's at_s is the event's"
    );
    assert_eq!(
        s.events[1].action,
        EventAction::MoveSurface { delta_m: 0.001 }
    );
}

#[test]
fn parses_the_readme_example() {
    let readme = include_str!("../../../scenes/README.md");
    // The first block that is a whole scene (others are fragments, such as `[controller.fmu]`).
    let example = readme
        .split("```toml\n")
        .skip(1)
        .filter_map(|rest| rest.split("```").next())
        .find(|block| block.starts_with("name = "))
        .unwrap_or_default();
    let s = scene(example);
    assert_eq!(s.timing.steps_per_tick, 34);
    assert!(s.environment.is_some() && s.robot.sensor.is_some());
    assert!(!s.references.is_empty() && !s.events.is_empty());
}

#[test]
fn the_error_display_names_file_line_column_and_key() {
    let e = error(&with("[controller.params]\nkp = { a = 1 }\n"));
    assert_eq!(
        e.to_string(),
        "scenes/demo/x.toml:13:6: `controller.params.kp`: expected a number, boolean, string or array of numbers"
    );
    let e = error(&with("[safety]\nmax_kinetic_energy_j = \"big\"\n"));
    assert_eq!(
        e.to_string(),
        "scenes/demo/x.toml:13:24: `safety.max_kinetic_energy_j`: expected a number, found a string"
    );
}

#[test]
fn rejects_unknown_keys_at_top_level() {
    let text = format!("colour = \"red\"\n{BASE}");
    assert_error(
        &text,
        1,
        1,
        "colour",
        "unknown key `colour`; allowed keys: `name`",
    );
    assert!(error(&text).message.contains("`safety`"));
}

#[test]
fn rejects_unknown_keys_in_nested_tables() {
    let safety = with("[safety]\nmax_speed = 3.0\n");
    assert_error(
        &safety,
        13,
        1,
        "safety.max_speed",
        "`max_joint_speed_rad_s`",
    );
    let sensor = with("[robot.sensor]\njoint = \"j\"\n  stifness_n_m = [1, 2, 3]\n");
    assert_error(
        &sensor,
        14,
        3,
        "robot.sensor.stifness_n_m",
        "unknown key `stifness_n_m`",
    );
    let event = with("[environment]\npreset = \"aluminium\"\nsurface_point_m = [0, 0, 0]\n[[events]]\nat_s = 1\naction = \"move_surface\"\ndelta_m = 1\nvalue = 2\n");
    assert_error(
        &event,
        19,
        1,
        "events[0].value",
        "allowed keys: `at_s`, `action`, `delta_m`",
    );
}

#[test]
fn rejects_wrong_types() {
    let text = BASE.replace("duration_s = 2.0", "duration_s = \"2\"");
    assert_error(
        &text,
        2,
        14,
        "duration_s",
        "expected a number, found a string",
    );
    let seed = format!("seed = 1.5\n{BASE}");
    assert_error(&seed, 1, 8, "seed", "expected an integer, found a float");
    let timing = BASE.replace("[timing]\ncontrol_rate_hz = 1000.0", "timing = 3\n");
    assert_error(
        &timing,
        4,
        10,
        "timing",
        "expected a table, found an integer",
    );
    let vector = with("[robot.sensor]\njoint = \"j\"\ndamping_n_s_m = [1, 2]\n");
    assert_error(
        &vector,
        14,
        17,
        "robot.sensor.damping_n_s_m",
        "expected an array of 3 numbers",
    );
    let element = with("[controller.params]\nkp = [1.0, \"x\"]\n");
    assert_error(
        &element,
        13,
        12,
        "controller.params.kp[1]",
        "expected a number, found a string",
    );
}

#[test]
fn rejects_out_of_range_values() {
    let long = BASE.replace("duration_s = 2.0", "duration_s = 4000.0");
    assert_error(
        &long,
        2,
        14,
        "duration_s",
        "4000 is out of range: must be > 0 and ≤ 3600",
    );
    let seed = format!("seed = -1\n{BASE}");
    assert_error(&seed, 1, 8, "seed", "out of range: must be ≥ 0");
    let rate = BASE.replace("1000.0", "0");
    assert_error(
        &rate,
        5,
        19,
        "timing.control_rate_hz",
        "must be ≥ 1 and ≤ 100000",
    );
    let safety = with("[safety]\nmax_joint_speed_rad_s = -5\n");
    assert_error(
        &safety,
        13,
        25,
        "safety.max_joint_speed_rad_s",
        "must be > 0",
    );
    let normal = with("[environment]\npreset = \"aluminium\"\nsurface_point_m = [0, 0, 0]\nsurface_normal = [0, 0, 0]\n");
    assert_error(&normal, 15, 18, "environment.surface_normal", "non-zero");
    let preset = with("[environment]\npreset = \"steel\"\nsurface_point_m = [0, 0, 0]\n");
    assert_error(
        &preset,
        13,
        10,
        "environment.preset",
        "expected one of aluminium, bubble_sheet",
    );
    let command = BASE.replace(
        "plugin = \"joint_pd\"",
        "plugin = \"joint_pd\"\ncommand = \"force\"",
    );
    assert_error(
        &command,
        12,
        11,
        "controller.command",
        "expected one of torque, rate",
    );
}

#[test]
fn rejects_a_physics_dt_that_does_not_divide_the_period() {
    let text = BASE.replace(
        "control_rate_hz = 1000.0",
        "control_rate_hz = 300.0\nphysics_dt_s = 1e-4",
    );
    let e = error(&text);
    assert_eq!(
        (e.line, e.column, e.key_path.as_str()),
        (6, 16, "timing.physics_dt_s")
    );
    for part in [
        "T = 0.00333",
        "T/dt = 33.33",
        "nearest valid physics_dt_s = T/33 = 1.0101",
    ] {
        assert!(e.message.contains(part), "`{part}` not in: {e}");
    }
    let too_big = BASE.replace(
        "control_rate_hz = 1000.0",
        "control_rate_hz = 1000.0\nphysics_dt_s = 0.002",
    );
    assert_error(
        &too_big,
        6,
        16,
        "timing.physics_dt_s",
        "must be ≥ 1e-7 and ≤ 0.001",
    );
}

#[test]
fn accepts_a_physics_dt_that_divides_the_period() {
    let text = BASE.replace(
        "control_rate_hz = 1000.0",
        "control_rate_hz = 1000.0\nphysics_dt_s = 2.5e-4",
    );
    let t = scene(&text).timing;
    assert_eq!(t.steps_per_tick, 4);
    assert_eq!(t.physics_dt_s, 2.5e-4);
}

#[test]
fn default_physics_dt() {
    let t300 = scene(&BASE.replace("1000.0", "300.0")).timing;
    assert_eq!(t300.steps_per_tick, 34);
    assert!((t300.physics_dt_s - 98.0392e-6).abs() < 1e-10);
    assert!((t300.control_period_s - 1.0 / 300.0).abs() < 1e-18);
    let t1000 = scene(BASE).timing;
    assert_eq!(t1000.steps_per_tick, 10);
    assert!((t1000.physics_dt_s - 1e-4).abs() < 1e-18);
}

#[test]
fn rejects_missing_required_keys() {
    let urdf = BASE.replace("urdf = \"robot.urdf\"\n", "");
    assert_error(&urdf, 7, 1, "robot.urdf", "missing required key `urdf`");
    let name = BASE.replace("name = \"t\"\n", "");
    assert_error(&name, 1, 1, "name", "missing required key `name`");
    let controller = BASE.replace("[controller]\nplugin = \"joint_pd\"\n", "");
    assert_error(
        &controller,
        1,
        1,
        "controller",
        "missing required key `controller`",
    );
    let joint = with("[robot.sensor]\nstiffness_n_m = [1, 2, 3]\n");
    assert_error(
        &joint,
        12,
        1,
        "robot.sensor.joint",
        "missing required key `joint`",
    );
    let point = with("[environment]\npreset = \"rubber_pad\"\n");
    assert_error(
        &point,
        12,
        1,
        "environment.surface_point_m",
        "missing required key",
    );
}

#[test]
fn rejects_bad_profiles() {
    let ramp =
        with("[references.q]\nprofile = \"ramp\"\nfrom = 0\nto = 1\nstart_s = 1.0\nend_s = 0.5\n");
    assert_error(&ramp, 17, 9, "references.q.end_s", "must be > start_s = 1");
    let kind = with("[references.q]\nprofile = \"square\"\n");
    assert_error(
        &kind,
        13,
        11,
        "references.q.profile",
        "unknown profile `square`",
    );
    let order = with("[references.q]\nprofile = \"table\"\npoints = [[0, 1], [2, 3], [2, 4]]\n");
    assert_error(
        &order,
        14,
        27,
        "references.q.points[2]",
        "must be greater than the previous",
    );
    let empty = with("[references.q]\nprofile = \"table\"\npoints = []\n");
    assert_error(&empty, 14, 10, "references.q.points", "at least one");
    let sine =
        with("[references.q]\nprofile = \"sine\"\noffset = 0\namplitude = 1\nfrequency_hz = -1\n");
    assert_error(&sine, 16, 16, "references.q.frequency_hz", "must be ≥ 0");
    let step = with("[references.q]\nprofile = \"step\"\nbefore = 0\nafter = 1\n");
    assert_error(
        &step,
        12,
        1,
        "references.q.at_s",
        "missing required key `at_s`",
    );
    let foreign = with("[references.q]\nprofile = \"constant\"\nvalue = 1\nfrom = 0\n");
    assert_error(
        &foreign,
        15,
        1,
        "references.q.from",
        "allowed keys: `profile`, `value`",
    );
    let name = with("[references.\"q-1\"]\nprofile = \"constant\"\nvalue = 1\n");
    assert_error(&name, 12, 1, "references.q-1", "invalid reference name");
}

#[test]
fn rejects_events_naming_unknown_references() {
    let text = with(
        "[references.q]\nprofile = \"constant\"\nvalue = 1\n\
         [[events]]\nat_s = 0.1\naction = \"set_reference\"\nreference = \"q\"\nprofile = \"constant\"\nvalue = 2\n\
         [[events]]\nat_s = 0.5\naction = \"set_reference\"\nreference = \"nope\"\nprofile = \"constant\"\nvalue = 1\n",
    );
    assert_error(
        &text,
        24,
        13,
        "events[1].reference",
        "unknown reference `nope` (defined: q)",
    );
}

#[test]
fn rejects_bad_events() {
    let late = with("[[events]]\nat_s = 3.0\naction = \"set_reference\"\n");
    assert_error(&late, 13, 8, "events[0].at_s", "must be ≥ 0 and ≤ 2");
    let no_env = with("[[events]]\nat_s = 1.0\naction = \"move_surface\"\ndelta_m = 0.01\n");
    assert_error(
        &no_env,
        14,
        10,
        "events[0].action",
        "needs an [environment]",
    );
    let action = with("[[events]]\nat_s = 1.0\naction = \"explode\"\n");
    assert_error(
        &action,
        14,
        10,
        "events[0].action",
        "unknown action `explode`",
    );
    let env = "[environment]\npreset = \"aluminium\"\nsurface_point_m = [0, 0, 0]\n";
    let nothing = with(&format!(
        "{env}[[events]]\nat_s = 1.0\naction = \"set_environment\"\n"
    ));
    assert_error(&nothing, 17, 10, "events[0].action", "at least one of");
}

#[test]
fn reads_environment_events() {
    let text = with(
        "[environment]\npreset = \"aluminium\"\nsurface_point_m = [0, 0, 0]\n\
         [[events]]\nat_s = 1.0\naction = \"set_environment\"\npreset = \"bubble_sheet\"\ndamping_n_s_m = 2\n",
    );
    let expected = EventAction::SetEnvironment {
        preset: Some(Preset::BubbleSheet),
        stiffness_n_m: None,
        damping_n_s_m: Some(2.0),
        hardening: None,
    };
    assert_eq!(scene(&text).events[0].action, expected);

    let text = with(
        "[environment]\npreset = \"aluminium\"\nsurface_point_m = [0, 0, 0]\n\
         [[events]]\nat_s = 1.0\naction = \"set_environment\"\nhardening_depth_m = 0.002\nhardened_stiffness_n_m = 1e6\n",
    );
    let expected = EventAction::SetEnvironment {
        preset: None,
        stiffness_n_m: None,
        damping_n_s_m: None,
        hardening: Some(SpringHardening {
            depth_m: 0.002,
            stiffness_n_m: 1e6,
        }),
    };
    assert_eq!(scene(&text).events[0].action, expected);
}

/// The bubble sheet hardens by default (sheet §3.5); the keys override it or add hardening to
/// any preset.
#[test]
fn reads_environment_hardening() {
    let env = |preset: &str, extra: &str| {
        let text = with(&format!(
            "[environment]\npreset = \"{preset}\"\nsurface_point_m = [0, 0, 0]\n{extra}"
        ));
        scene(&text).environment.map(|e| e.material.hardening)
    };
    let sheet = Some(SpringHardening {
        depth_m: 0.003,
        stiffness_n_m: 2.0e6,
    });
    assert_eq!(env("bubble_sheet", ""), Some(sheet));
    assert_eq!(Preset::BubbleSheet.material().hardening, sheet);
    assert_eq!(env("aluminium", ""), Some(None));
    for p in [Preset::Aluminium, Preset::SoftSpring, Preset::RubberPad] {
        assert_eq!(p.hardening(), None, "{p:?}");
    }
    let own = "hardening_depth_m = 0.001\nhardened_stiffness_n_m = 3e5\n";
    let expected = Some(Some(SpringHardening {
        depth_m: 0.001,
        stiffness_n_m: 3e5,
    }));
    assert_eq!(env("soft_spring", own), expected);
    assert_eq!(env("bubble_sheet", own), expected);
}

#[test]
fn rejects_bad_hardening() {
    let env = "[environment]\npreset = \"aluminium\"\nsurface_point_m = [0, 0, 0]\n";
    // Lines: [environment] is line 12, so the first extra key is on line 15.
    assert_error(
        &with(&format!("{env}hardening_depth_m = 0.003\n")),
        15,
        21,
        "environment.hardening_depth_m",
        "needs `hardened_stiffness_n_m` too",
    );
    assert_error(
        &with(&format!("{env}hardened_stiffness_n_m = 2e6\n")),
        15,
        26,
        "environment.hardened_stiffness_n_m",
        "needs `hardening_depth_m` too",
    );
    assert_error(
        &with(&format!(
            "{env}hardening_depth_m = 0\nhardened_stiffness_n_m = 2e6\n"
        )),
        15,
        21,
        "environment.hardening_depth_m",
        "must be > 0",
    );
    assert_error(
        &with(&format!(
            "{env}hardening_depth_m = 0.003\nhardened_stiffness_n_m = -1\n"
        )),
        16,
        26,
        "environment.hardened_stiffness_n_m",
        "must be ≥ 1 and ≤ 1e8",
    );
    assert_error(
        &with(&format!("{env}hardened_stiffness_n_m = \"stiff\"\n")),
        15,
        26,
        "environment.hardened_stiffness_n_m",
        "expected a number",
    );
    let event = with(&format!(
        "{env}[[events]]\nat_s = 1.0\naction = \"set_environment\"\nhardening_depth_m = 0.003\n"
    ));
    assert_error(
        &event,
        18,
        21,
        "events[0].hardening_depth_m",
        "needs `hardened_stiffness_n_m` too",
    );
}

#[test]
fn events_with_equal_times_keep_file_order() {
    let env = "[environment]\npreset = \"soft_spring\"\nsurface_point_m = [0, 0, 0]\n";
    let ev = |d: f64, t: f64| {
        format!("[[events]]\nat_s = {t:?}\naction = \"move_surface\"\ndelta_m = {d:?}\n")
    };
    let text = with(&format!(
        "{env}{}{}{}",
        ev(1.0, 1.0),
        ev(2.0, 0.5),
        ev(3.0, 1.0)
    ));
    let deltas: Vec<EventAction> = scene(&text).events.into_iter().map(|e| e.action).collect();
    let moves: Vec<EventAction> = [2.0, 1.0, 3.0]
        .map(|delta_m| EventAction::MoveSurface { delta_m })
        .into();
    assert_eq!(deltas, moves);
}

#[test]
fn resolves_path_params_and_plugin_paths() {
    let s = scene(FULL);
    let param = s.controller.params.get("log_path").cloned();
    let resolved = dir().join("logs/ctrl.csv").to_string_lossy().into_owned();
    assert_eq!(param, Some(ParamValue::Text(resolved)));
    let absolute =
        with("[controller.params]\nmodel_path = \"/opt/m.bin\"\nnot_a_path_key = \"a/b\"\n");
    let params = scene(&absolute).controller.params;
    assert_eq!(
        params.get("model_path"),
        Some(&ParamValue::Text("/opt/m.bin".into()))
    );
    assert_eq!(
        params.get("not_a_path_key"),
        Some(&ParamValue::Text("a/b".into()))
    );
    let named = scene(BASE).controller.plugin;
    assert_eq!(named, "joint_pd");
    let bare = parse_scene(BASE, Path::new("x.toml")).map(|s| (s.dir, s.robot.urdf));
    assert_eq!(
        bare,
        Ok((PathBuf::from("."), PathBuf::from("./robot.urdf")))
    );
}

#[test]
fn reports_toml_syntax_errors_with_position() {
    let e = error(&with("[safety\n"));
    assert_eq!((e.line, e.key_path.as_str()), (12, ""), "{e}");
    assert!(e.column >= 1, "{e}");
}

#[test]
fn load_scene_reads_the_file_and_reports_io_errors() {
    let dir = std::env::temp_dir().join(format!("forcelab-scene-test-{}", std::process::id()));
    let file = dir.join("s.toml");
    let written = std::fs::create_dir_all(&dir).and_then(|()| std::fs::write(&file, FULL));
    assert!(written.is_ok(), "{written:?}");
    let loaded = load_scene(&file);
    let _ = std::fs::remove_dir_all(&dir);
    let s = loaded.map_err(|e| e.to_string());
    assert_eq!(
        s.as_ref().map(|s| (s.text.as_str(), s.dir.clone())),
        Ok((FULL, dir.clone()))
    );

    let missing = load_scene(Path::new("/nonexistent/forcelab/x.toml"));
    let e = missing.err().map(|e| (e.line, e.column, e.to_string()));
    assert!(
        matches!(&e, Some((0, 0, m)) if m.starts_with("/nonexistent/forcelab/x.toml: cannot read")),
        "{e:?}"
    );
}

#[test]
fn parses_the_realism_sections() {
    let s = scene(&with(
        r#"
[sensors.force_torque]
force_noise_n = 0.2
torque_noise_nm = 0.01
delivery = "on_request"
max_request_rate_hz = 200.0
tool_frame = "tcp"
[sensors.resolvers]
flicker_probability = 0.1
[sensors.velocity]
window = [5, 5, 5, 3, 3, 3]
[actuators]
lag_time_constant_s = 0.002
[processor]
routines = ["xg"]
[model_error]
mass_scale = 1.1
joint_origin_rpy_rad = { j2 = [0.01745, 0.0, 0.0] }
link_mass_kg = { end_effector = 0.6 }
"#,
    ));
    let ft = s.sensors.force_torque.expect("ft");
    assert_eq!(ft.sensor.force_noise_n, 0.2);
    assert_eq!(ft.sensor.sample_rate_hz, 416.0);
    assert_eq!(ft.delivery, Delivery::OnRequest { max_rate_hz: 200.0 });
    assert_eq!(ft.tool_frame.as_deref(), Some("tcp"));
    assert_eq!(s.sensors.resolvers.expect("res").bits, 16);
    assert_eq!(
        s.sensors.velocity.expect("vel").windows,
        vec![5, 5, 5, 3, 3, 3]
    );
    assert_eq!(s.actuators.amplifier.lag_time_constant_s, 0.002);
    assert_eq!(s.processor.expect("proc").routines, vec!["xg".to_string()]);
    let me = s.model_error.expect("model error");
    assert_eq!(me.mass_scale, 1.1);
    assert_eq!(me.joint_origin_rpy_rad["j2"], [0.01745, 0.0, 0.0]);
    assert_eq!(s.timing.latency, LatencySpec::None);
}

#[test]
fn device_checks_are_located_in_the_scene() {
    // The device's own validate() finds the noise floor; the scene names the table.
    let e = error(&with("[sensors.force_torque]\nforce_noise_n = 0.2\n"));
    assert_eq!((e.line, e.key_path.as_str()), (12, "sensors.force_torque"));
    assert!(e.message.contains("torque-noise floor"), "{e}");
    // An unknown routine is located at its array element.
    let e = error(&with("[processor]\nroutines = [\"xg\",\n  \"nope\"]\n"));
    assert_eq!((e.line, e.column), (14, 3), "{e}");
    assert!(e.message.contains("unknown routine `nope`"), "{e}");
}

#[test]
fn later_errors_find_the_line_of_any_key_read() {
    let s = scene(&with("[robot.initial_q]\nj2 = 0.3\nj9 = 1.0\n"));
    let e = s.error_at("robot.initial_q.j9", "no such joint");
    assert_eq!((e.line, e.column), (14, 6), "{e}");
    assert_eq!(e.key_path, "robot.initial_q.j9");
    // A key that was never read falls back to its enclosing key.
    let e = s.error_at("robot.initial_q.j7", "no such joint");
    assert_eq!(e.line, 12, "{e}");
    let none = s.error_at("nothing.here", "x");
    assert_eq!((none.line, none.column), (0, 0));
}

#[test]
fn latency_keys_are_exclusive_and_bounded() {
    let text = BASE.replace(
        "control_rate_hz = 1000.0",
        "control_rate_hz = 1000.0\nlatency_s = 0.0005",
    );
    assert_eq!(
        scene(&text).timing.latency,
        LatencySpec::Fixed { seconds: 0.0005 }
    );
    let both = BASE.replace(
        "control_rate_hz = 1000.0",
        "control_rate_hz = 1000.0\nlatency_s = 0.0005\nlatency_fraction = 0.5",
    );
    assert_error(&both, 7, 20, "timing.latency_fraction", "at most one");
    let long = BASE.replace(
        "control_rate_hz = 1000.0",
        "control_rate_hz = 1000.0\nlatency_s = 0.01",
    );
    assert_error(&long, 6, 13, "timing.latency_s", "out of range");
}

#[test]
fn rejects_bad_realism_values() {
    assert_error(
        &with("[sensors.force_torque]\ndelivery = \"sometimes\"\n"),
        13,
        12,
        "sensors.force_torque.delivery",
        "unknown delivery",
    );
    assert_error(
        &with("[sensors.velocity]\nwindow = 0\n"),
        13,
        10,
        "sensors.velocity.window",
        "out of range",
    );
    assert_error(
        &with("[actuators]\nlag = 1\n"),
        13,
        1,
        "actuators.lag",
        "unknown key",
    );
}

#[test]
fn video_table_is_optional_and_takes_the_renderer_defaults() {
    assert_eq!(scene(BASE).video, None);
    let s = scene(&with("[video]\n"));
    assert_eq!(s.video, Some(VideoSpec::default()));
    let d = VideoSpec::default();
    assert_eq!(
        (d.width_px, d.height_px, d.fps, d.speed, d.msaa),
        (640, 480, 30.0, 1.0, 4)
    );
}

#[test]
fn video_table_reads_every_key() {
    let s = scene(&with(
        r#"[video]
width_px = 1280
height_px = 720
fps = 60
speed = 0.05
background_rgba = [0, 0, 0, 1]
camera_eye_m = [1.0, -1.0, 1.0]
camera_target_m = [0.5, 0.0, 0.1]
camera_up = [0, 0, 2]
camera_fov_deg = 30
overlay_force_arrow = false
force_arrow_m_per_n = 0.002
overlay_time = false
overlay_force_trace = false
msaa = 1
"#,
    ));
    let v = s.video.expect("video");
    assert_eq!(
        (v.width_px, v.height_px, v.fps, v.speed),
        (1280, 720, 60.0, 0.05)
    );
    assert_eq!(v.background_rgba, [0.0, 0.0, 0.0, 1.0]);
    assert_eq!(v.camera_eye_m, [1.0, -1.0, 1.0]);
    assert_eq!(v.camera_target_m, [0.5, 0.0, 0.1]);
    assert_eq!(v.camera_up, [0.0, 0.0, 2.0]);
    assert_eq!(v.camera_fov_deg, 30.0);
    assert!(!v.overlay_force_arrow && !v.overlay_time && !v.overlay_force_trace);
    assert_eq!((v.force_arrow_m_per_n, v.msaa), (0.002, 1));
}

#[test]
fn rejects_bad_video_values() {
    assert_error(
        &with("[video]\nwidth_px = 641\n"),
        13,
        12,
        "video.width_px",
        "odd",
    );
    assert_error(
        &with("[video]\nfps = 500\n"),
        13,
        7,
        "video.fps",
        "out of range",
    );
    assert_error(&with("[video]\nmsaa = 2\n"), 13, 8, "video.msaa", "1 or 4");
    assert_error(
        &with("[video]\nbackground_rgba = [1, 1, 1]\n"),
        13,
        19,
        "video.background_rgba",
        "4 numbers",
    );
    assert_error(
        &with("[video]\ncamera_eye_m = [0, 0, 3]\ncamera_target_m = [0, 0, 0]\n"),
        14,
        19,
        "video.camera_target_m",
        "not along the view",
    );
    assert_error(
        &with("[video]\nfov = 30\n"),
        13,
        1,
        "video.fov",
        "unknown key",
    );
}

#[test]
fn reads_the_rate_servo_table_with_sheet_defaults() {
    assert_eq!(scene(BASE).actuators.rate_servo, None);
    let s = scene(&with("[actuators.rate_servo]\n"));
    let d = s.actuators.rate_servo.expect("rate servo");
    assert_eq!(d, Default::default());
    // K_p = 0.040·2π·20 / (0.06·30·0.75) = 3.7234 A·s/rad: 20 Hz on the loaded beam.
    assert!((d.kp_a_s_rad - 3.7234).abs() < 1e-4, "{}", d.kp_a_s_rad);
    assert_eq!(
        (
            d.ki_a_rad,
            d.kd_a_s2_rad,
            d.servo_rate_hz,
            d.current_limit_a
        ),
        (0.0, 0.0, 1000.0, 3.0)
    );
    assert_eq!(
        (
            d.torque_constant_nm_a,
            d.gear_ratio,
            d.efficiency,
            d.max_rate_rad_s
        ),
        (0.06, 30.0, 0.75, 3.0)
    );
    let s = scene(&with(
        "[actuators]\ndamping_scale = 0.5\n[actuators.rate_servo]\nkp_a_s_rad = 1.63\nki_a_rad = 2\nkd_a_s2_rad = 0.001\nservo_rate_hz = 500\ncurrent_limit_a = 1\ntorque_constant_nm_a = 0.05\ngear_ratio = 20\nefficiency = 1\nmax_rate_rad_s = 2.5\n",
    ));
    assert_eq!(s.actuators.damping_scale, 0.5);
    let r = s.actuators.rate_servo.expect("rate servo");
    assert_eq!(
        (r.kp_a_s_rad, r.ki_a_rad, r.kd_a_s2_rad, r.servo_rate_hz),
        (1.63, 2.0, 0.001, 500.0)
    );
    assert_eq!(
        (
            r.current_limit_a,
            r.torque_constant_nm_a,
            r.gear_ratio,
            r.efficiency,
            r.max_rate_rad_s
        ),
        (1.0, 0.05, 20.0, 1.0, 2.5)
    );
}

#[test]
fn rejects_bad_rate_servo_values() {
    assert_error(
        &with("[actuators.rate_servo]\nefficiency = 1.5\n"),
        13,
        14,
        "actuators.rate_servo.efficiency",
        "out of range",
    );
    assert_error(
        &with("[actuators.rate_servo]\nkp_a_s_rad = 0\n"),
        13,
        14,
        "actuators.rate_servo.kp_a_s_rad",
        "out of range",
    );
    assert_error(
        &with("[actuators.rate_servo]\nki_a_rad = -1\n"),
        13,
        12,
        "actuators.rate_servo.ki_a_rad",
        "out of range",
    );
    assert_error(
        &with("[actuators.rate_servo]\nkp = 1\n"),
        13,
        1,
        "actuators.rate_servo.kp",
        "unknown key",
    );
    assert_error(
        &with("[actuators.rate_servo]\nservo_rate_hz = \"fast\"\n"),
        13,
        17,
        "actuators.rate_servo.servo_rate_hz",
        "",
    );
}

/// `BASE` with a compliant sensor joint, then `tail`.
fn with_sensor_joint(tail: &str) -> String {
    let base = BASE.replace(
        "urdf = \"robot.urdf\"\n",
        "urdf = \"robot.urdf\"\n[robot.sensor]\njoint = \"gauge\"\n",
    );
    format!("{base}{tail}")
}

#[test]
fn reads_the_strain_gauge_table_with_sheet_defaults() {
    assert_eq!(scene(BASE).sensors.strain_gauge, None);
    let s = scene(&with_sensor_joint("[sensors.strain_gauge]\n"));
    let g = s.sensors.strain_gauge.expect("strain gauge");
    assert_eq!(g, StrainGaugeConfig::default());
    assert_eq!(
        (
            g.lowpass_hz,
            g.lowpass_order,
            g.adc_bits,
            g.range_n,
            g.noise_n,
            g.axis
        ),
        (20.0, 2, 12, 10.0, 0.0, 1)
    );
    assert_eq!(s.sensors.force_torque, None);
    let s = scene(&with_sensor_joint(
        "[sensors.strain_gauge]\nlowpass_hz = 50\nlowpass_order = 1\nadc_bits = 16\n\
         range_n = 20.0\nnoise_n = 0.01\naxis = 0\n",
    ));
    let g = s.sensors.strain_gauge.expect("strain gauge");
    assert_eq!(
        (
            g.lowpass_hz,
            g.lowpass_order,
            g.adc_bits,
            g.range_n,
            g.noise_n,
            g.axis
        ),
        (50.0, 1, 16, 20.0, 0.01, 0)
    );
}

#[test]
fn rejects_bad_strain_gauge_values() {
    // `[robot.sensor]` takes lines 9–10: the table header is line 14, its first key line 15.
    let bad = |key: &str| with_sensor_joint(&format!("[sensors.strain_gauge]\n{key}\n"));
    assert_error(
        &bad("lowpass_order = 3"),
        15,
        17,
        "sensors.strain_gauge.lowpass_order",
        "out of range",
    );
    assert_error(
        &bad("lowpass_hz = 0"),
        15,
        14,
        "sensors.strain_gauge.lowpass_hz",
        "out of range",
    );
    assert_error(
        &bad("adc_bits = 2"),
        15,
        12,
        "sensors.strain_gauge.adc_bits",
        "out of range",
    );
    assert_error(
        &bad("range_n = -10"),
        15,
        11,
        "sensors.strain_gauge.range_n",
        "out of range",
    );
    assert_error(
        &bad("noise_n = -0.1"),
        15,
        11,
        "sensors.strain_gauge.noise_n",
        "out of range",
    );
    assert_error(
        &bad("axis = 3"),
        15,
        8,
        "sensors.strain_gauge.axis",
        "out of range",
    );
    assert_error(
        &bad("cutoff_hz = 20"),
        15,
        1,
        "sensors.strain_gauge.cutoff_hz",
        "unknown key",
    );
}

#[test]
fn strain_gauge_excludes_the_lord_sensor_and_needs_a_sensor_joint() {
    let both = with_sensor_joint("[sensors.force_torque]\n[sensors.strain_gauge]\n");
    let e = error(&both);
    assert_eq!(e.key_path, "sensors.strain_gauge", "{e}");
    assert_eq!((e.line, e.column), (15, 1), "{e}");
    assert!(e.message.contains("at most one of"), "{e}");
    assert!(e.message.contains("[sensors.force_torque]"), "{e}");
    // The other order in the file gives the same error.
    let both = with_sensor_joint("[sensors.strain_gauge]\n[sensors.force_torque]\n");
    assert_eq!(error(&both).key_path, "sensors.strain_gauge");
    let e = error(&with("[sensors.strain_gauge]\n"));
    assert_eq!(e.key_path, "sensors.strain_gauge", "{e}");
    assert_eq!((e.line, e.column), (12, 1), "{e}");
    assert!(e.message.contains("[robot.sensor]"), "{e}");
}

#[test]
fn watchdog_limits_are_optional_and_positive() {
    let s = scene(BASE);
    assert_eq!(
        (s.controller.max_step_ms, s.safety.max_wall_s),
        (None, None)
    );
    let s = scene(&with("max_step_ms = 50\n\n[safety]\nmax_wall_s = 2.5\n"));
    assert_eq!(
        (s.controller.max_step_ms, s.safety.max_wall_s),
        (Some(50.0), Some(2.5))
    );
    assert_error(
        &with("max_step_ms = 0\n"),
        12,
        15,
        "controller.max_step_ms",
        "must be > 0 and ≤ 60000",
    );
    assert_error(
        &with("[safety]\nmax_wall_s = -1\n"),
        13,
        14,
        "safety.max_wall_s",
        "must be > 0",
    );
}

// ---- bounded scenes (issue 11): every number in its range, a name that is no path ----------

#[test]
fn integers_beyond_the_toml_range_are_errors() {
    let big = format!("seed = 18446744073709551616\n{BASE}");
    assert_error(&big, 1, 8, "seed", "beyond the range of a TOML integer");
    let max = format!("seed = 9223372036854775807\n{BASE}");
    assert_eq!(scene(&max).seed, i64::MAX as u64);
    // Also where any number goes (integers become numbers).
    let param = with("[controller.params]\nk = 9223372036854775808\n");
    assert_error(
        &param,
        13,
        5,
        "controller.params.k",
        "integer 9223372036854775808 is beyond the range of a TOML integer",
    );
    let hex = with("[controller.params]\nk = 0xffff_ffff_ffff_ffff\n");
    assert_error(&hex, 13, 5, "controller.params.k", "beyond the range");
}

#[test]
fn out_of_range_numbers_give_the_range_in_compact_form() {
    let env = "[environment]\npreset = \"aluminium\"\nsurface_point_m = [0, 0, 0]\n";
    assert_error(
        &with(&format!("{env}stiffness_n_m = 1.8e19\n")),
        15,
        17,
        "environment.stiffness_n_m",
        "1.8e19 is out of range: must be ≥ 1 and ≤ 1e8",
    );
    assert_error(
        &with("[references.force_n]\nprofile = \"constant\"\nvalue = 1.8e19\n"),
        14,
        9,
        "references.force_n.value",
        "1.8e19 is out of range: must be ≥ -1e6 and ≤ 1e6",
    );
    let cases: [(&str, usize, usize, &str, &str); 12] = [
        (
            "[robot.sensor]\njoint = \"s\"\nstiffness_n_m = [1e7, 1e19, 1e7]\n",
            14,
            23,
            "robot.sensor.stiffness_n_m[1]",
            "must be ≥ 1 and ≤ 1e10",
        ),
        (
            &format!("{env}mass_kg = 0\n"),
            15,
            11,
            "environment.mass_kg",
            "must be ≥ 1e-4 and ≤ 1000",
        ),
        (
            &format!("{env}friction = 100\n"),
            15,
            12,
            "environment.friction",
            "must be ≥ 0 and ≤ 10",
        ),
        (
            "[environment]\npreset = \"aluminium\"\nsurface_point_m = [0, 1e9, 0]\n",
            14,
            23,
            "environment.surface_point_m[1]",
            "must be ≥ -100 and ≤ 100",
        ),
        (
            &format!("{env}size_m = [0.2, 0.2, 0]\n"),
            15,
            21,
            "environment.size_m[2]",
            "must be ≥ 1e-4 and ≤ 100",
        ),
        (
            &format!("{env}[[events]]\nat_s = 1\naction = \"move_surface\"\ndelta_m = 100\n"),
            18,
            11,
            "events[0].delta_m",
            "must be ≥ -10 and ≤ 10",
        ),
        (
            "[references.x]\nprofile = \"sine\"\noffset = 0\namplitude = 1\nfrequency_hz = 1e9\n",
            16,
            16,
            "references.x.frequency_hz",
            "must be ≥ 0 and ≤ 100000",
        ),
        (
            "[references.x]\nprofile = \"table\"\npoints = [[0, 1], [1, 1e300]]\n",
            14,
            19,
            "references.x.points[1]",
            "value 1e300 is out of range",
        ),
        (
            "[safety]\nmax_kinetic_energy_j = 1e300\n",
            13,
            24,
            "safety.max_kinetic_energy_j",
            "must be > 0 and ≤ 1e15",
        ),
        (
            "[model_error]\nmass_scale = 1e9\n",
            13,
            14,
            "model_error.mass_scale",
            "must be ≥ 0.001 and ≤ 1000",
        ),
        (
            "[actuators]\nfriction_scale = 1e9\n",
            13,
            18,
            "actuators.friction_scale",
            "must be ≥ 0 and ≤ 1000",
        ),
        (
            "[sensors.force_torque]\nforce_noise_n = 1e9\n",
            13,
            17,
            "sensors.force_torque.force_noise_n",
            "1e9 is out of range: must be ≥ 0 and ≤ 10000",
        ),
    ];
    for (tail, line, column, key, needle) in cases {
        let text = if tail.starts_with("[sensors") {
            with_sensor_joint(tail)
        } else {
            with(tail)
        };
        let line = if text.starts_with(BASE) {
            line
        } else {
            line + 2
        };
        assert_error(&text, line, column, key, needle);
    }
    let gravity = BASE.replace(
        "urdf = \"robot.urdf\"\n",
        "urdf = \"robot.urdf\"\ngravity_m_s2 = [0, 0, -1e5]\n",
    );
    assert_error(
        &gravity,
        9,
        23,
        "robot.gravity_m_s2[2]",
        "must be ≥ -1000 and ≤ 1000",
    );
}

#[test]
fn the_scene_name_is_a_name_not_a_path() {
    for bad in [
        "/abs/dir", "../../x", "a/b", "a\\\\b", "..", ".", "x..y", "my scene", "é",
    ] {
        let text = BASE.replace("name = \"t\"", &format!("name = \"{bad}\""));
        let e = error(&text);
        assert_eq!(
            (e.line, e.column, e.key_path.as_str()),
            (1, 8, "name"),
            "{e}"
        );
        assert!(e.message.contains("--out"), "{e}");
    }
    let e = error(&BASE.replace("name = \"t\"", "name = \"../../x\""));
    assert!(e.message.contains("would leave the out/ directory"), "{e}");
    let e = error(&BASE.replace("name = \"t\"", "name = \"/abs/dir\""));
    assert!(e.message.contains("contains a path separator"), "{e}");
    for good in ["arm_press", "v1.2-final", "A.b_c-9"] {
        let text = BASE.replace("name = \"t\"", &format!("name = \"{good}\""));
        assert_eq!(scene(&text).name, good);
    }
}

#[test]
fn a_scene_shorter_than_one_control_period_is_an_error() {
    // The issue's cases: a 1000 s period (hung for 1e7 steps) and sub-tick durations.
    assert_error(
        &BASE.replace("control_rate_hz = 1000.0", "control_rate_hz = 0.001"),
        5,
        19,
        "timing.control_rate_hz",
        "0.001 is out of range: must be ≥ 1 and ≤ 100000",
    );
    assert_error(
        &BASE.replace("control_rate_hz = 1000.0", "control_rate_hz = 1e-300"),
        5,
        19,
        "timing.control_rate_hz",
        "must be ≥ 1",
    );
    assert_error(
        &BASE.replace("duration_s = 2.0", "duration_s = 5e-324"),
        2,
        14,
        "duration_s",
        "5e-324 s is shorter than one control period (1/control_rate_hz = 0.001 s)",
    );
    assert_error(
        &BASE
            .replace("duration_s = 2.0", "duration_s = 0.5")
            .replace("control_rate_hz = 1000.0", "control_rate_hz = 1.0"),
        2,
        14,
        "duration_s",
        "make duration_s at least 1 s",
    );
    // Exactly one period is one tick.
    let one = BASE.replace("duration_s = 2.0", "duration_s = 0.001");
    assert_eq!(tick_count(0.001, scene(&one).timing.control_period_s), 1);
}

#[test]
fn a_run_of_more_physics_steps_than_the_maximum_is_an_error() {
    let text = BASE
        .replace("duration_s = 2.0", "duration_s = 3600")
        .replace(
            "control_rate_hz = 1000.0",
            "control_rate_hz = 1000.0\nphysics_dt_s = 1e-7",
        );
    assert_error(
        &text,
        6,
        16,
        "timing.physics_dt_s",
        "the run would take 36000000000 physics steps (3600000 control ticks of 10000), more than the 1000000000",
    );
    // The longest scene at the default step is well within it.
    let long = BASE.replace("duration_s = 2.0", "duration_s = 3600");
    assert_eq!(scene(&long).timing.steps_per_tick, 10);
}

#[test]
fn an_initial_speed_over_the_safety_bound_is_an_error_at_its_joint() {
    let text = with("[safety]\nmax_joint_speed_rad_s = 3\n").replace(
        "urdf = \"robot.urdf\"\n",
        "urdf = \"robot.urdf\"\n[robot.initial_qd]\nj1 = 1\nj2 = -5\n",
    );
    assert_error(
        &text,
        11,
        6,
        "robot.initial_qd.j2",
        "-5 is faster than safety.max_joint_speed_rad_s = 3",
    );
}

#[test]
fn a_video_of_too_many_frames_is_an_error() {
    assert_error(
        &with("[video]\nfps = 240\nspeed = 1e-4\n"),
        14,
        9,
        "video.speed",
        "2 s at 240 fps and speed 1e-4 is 4.800001e6 frames, more than the 1000000",
    );
    assert_error(
        &with("[video]\nspeed = 1e-300\n"),
        13,
        9,
        "video.speed",
        "must be ≥ 1e-4 and ≤ 1000",
    );
    assert_eq!(
        VideoSpec::default().check_frames(2.0),
        Ok(()),
        "61 frames are fine"
    );
}

#[test]
fn a_huge_unknown_key_gives_a_short_message() {
    let key = "k".repeat(100_000);
    let e = error(&format!("{BASE}{key} = 1\n"));
    assert_eq!((e.line, e.column), (12, 1), "{e}");
    assert!(e.message.len() < 400, "{} bytes", e.message.len());
    assert!(e.message.contains("… (100000 bytes)"), "{e}");
}

#[test]
fn scene_paths_that_are_not_regular_files_are_refused_before_reading() {
    let e = load_scene(&std::env::temp_dir()).unwrap_err();
    assert_eq!((e.line, e.column), (0, 0));
    assert!(
        e.to_string()
            .ends_with(": cannot read the scene file: it is a directory, not a regular file"),
        "{e}"
    );
    #[cfg(unix)]
    {
        let e = load_scene(Path::new("/dev/zero")).unwrap_err();
        assert_eq!(
            e.to_string(),
            "/dev/zero: cannot read the scene file: it is a character device, not a regular file"
        );
    }
}

#[test]
fn every_bundled_scene_is_within_the_ranges() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
    let mut dirs = vec![root];
    let mut loaded = 0;
    while let Some(dir) = dirs.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                // Sweep files (scenes/SWEEPS.md) are not scenes; forcelab-sweep checks them.
                if !path.ends_with("sweeps") {
                    dirs.push(path);
                }
            } else if path.extension().is_some_and(|e| e == "toml") {
                if let Err(e) = load_scene(&path) {
                    panic!("bundled scene rejected: {e}");
                }
                loaded += 1;
            }
        }
    }
    assert!(loaded >= 29, "{loaded} scenes");
}

#[test]
fn reads_the_fmu_mapping() {
    let fmu = BASE.replace("plugin = \"joint_pd\"", "plugin = \"ctl/pi.fmu\"");
    let defaults = scene(&fmu).controller;
    assert_eq!(defaults.plugin, dir().join("ctl/pi.fmu").to_string_lossy());
    assert_eq!(defaults.fmu, FmuMapping::default());
    let text = format!(
        "{fmu}[controller.fmu]\nq = {{ j1 = \"angle\" }}\nwrench = [\"a\", \"b\", \"c\", \"d\", \"e\", \"f\"]\n\
         wrench_valid = \"ok\"\nreferences = {{ force_n = \"f_ref\" }}\ncommands = {{ j1 = \"u\" }}\n\
         log = [\"x\", \"y\"]\nlogging = true\n"
    );
    let m = scene(&text).controller.fmu;
    let names = |pairs: &[(&str, &str)]| -> std::collections::BTreeMap<String, String> {
        pairs
            .iter()
            .map(|(k, v)| ((*k).into(), (*v).into()))
            .collect()
    };
    assert_eq!(m.q, names(&[("j1", "angle")]));
    assert_eq!(
        m.wrench,
        Some(["a", "b", "c", "d", "e", "f"].map(String::from))
    );
    assert_eq!(m.wrench_valid.as_deref(), Some("ok"));
    assert_eq!(m.references, names(&[("force_n", "f_ref")]));
    assert_eq!(m.commands, names(&[("j1", "u")]));
    assert_eq!(m.log, Some(vec!["x".into(), "y".into()]));
    assert!(m.logging);
}

#[test]
fn rejects_bad_fmu_mappings() {
    let fmu = BASE.replace("plugin = \"joint_pd\"", "plugin = \"pi.fmu\"");
    let bad = |tail: &str| format!("{fmu}[controller.fmu]\n{tail}");
    assert_error(
        &bad("wrench = [\"fx\"]\n"),
        13,
        10,
        "controller.fmu.wrench",
        "expected 6 variable names",
    );
    assert_error(
        &bad("q = { j1 = \"\" }\n"),
        13,
        12,
        "controller.fmu.q.j1",
        "must not be empty",
    );
    assert_error(
        &bad("q = { j1 = 3 }\n"),
        13,
        12,
        "controller.fmu.q.j1",
        "expected a string",
    );
    assert_error(
        &bad("inputs = {}\n"),
        13,
        1,
        "controller.fmu.inputs",
        "unknown key `inputs`",
    );
    assert_error(
        &with("[controller.fmu]\nlogging = true\n"),
        12,
        1,
        "controller.fmu",
        "names no `.fmu` file",
    );
    assert!(plugin_is_path("a.fmu") && plugin_is_path("lib/x") && !plugin_is_path("joint_pd"));
}

#[test]
fn substeps_default_to_rapier_s_and_are_checked() {
    assert_eq!(scene(BASE).timing.substeps, 4);
    let eight = BASE.replace(
        "control_rate_hz = 1000.0",
        "control_rate_hz = 1000.0\nsubsteps = 8",
    );
    assert_eq!(scene(&eight).timing.substeps, 8);
    let zero = BASE.replace(
        "control_rate_hz = 1000.0",
        "control_rate_hz = 1000.0\nsubsteps = 0",
    );
    assert_error(
        &zero,
        6,
        12,
        "timing.substeps",
        "0 substeps: must be a whole number from 1 to 64",
    );
    let half = BASE.replace(
        "control_rate_hz = 1000.0",
        "control_rate_hz = 1000.0\nsubsteps = 2.5",
    );
    assert_error(&half, 6, 12, "timing.substeps", "an integer");
}

#[test]
fn impact_substeps_are_off_by_default_and_checked() {
    use forcelab_plant::ImpactSubsteps;
    assert_eq!(scene(BASE).timing.impact, None);
    let with = |keys: &str| {
        BASE.replace(
            "control_rate_hz = 1000.0",
            &format!("control_rate_hz = 1000.0\n{keys}"),
        )
    };
    assert_eq!(
        scene(&with("impact_substeps = 16")).timing.impact,
        Some(ImpactSubsteps {
            substeps: 16,
            window_s: ImpactSubsteps::DEFAULT_WINDOW_S
        })
    );
    assert_eq!(
        scene(&with(
            "substeps = 1\nimpact_substeps = 4\nimpact_window_s = 0.02"
        ))
        .timing,
        Timing {
            substeps: 1,
            impact: Some(ImpactSubsteps {
                substeps: 4,
                window_s: 0.02
            }),
            ..scene(&with("substeps = 1")).timing
        }
    );
    assert_error(
        &with("impact_substeps = 65"),
        6,
        19,
        "timing.impact_substeps",
        "65 impact_substeps: must be a whole number from 1 to 64 (the substeps of the steps around an impact; off when absent)",
    );
    assert_error(
        &with("impact_substeps = 8\nimpact_window_s = -1.0"),
        7,
        19,
        "timing.impact_window_s",
        "-1 is out of range",
    );
    assert_error(
        &with("impact_window_s = 0.1"),
        6,
        19,
        "timing.impact_window_s",
        "impact_window_s is used only with impact_substeps",
    );
}

#[test]
fn solver_iterations_default_to_rapier_s_and_are_checked() {
    assert_eq!(scene(BASE).timing.solver_iterations, 1);
    let with = |value: &str| {
        BASE.replace(
            "control_rate_hz = 1000.0",
            &format!("control_rate_hz = 1000.0\nsolver_iterations = {value}"),
        )
    };
    assert_eq!(scene(&with("4")).timing.solver_iterations, 4);
    assert_eq!(scene(&with("4")).timing.substeps, 4, "substeps unchanged");
    assert_error(
        &with("65"),
        6,
        21,
        "timing.solver_iterations",
        "65 solver_iterations: must be a whole number from 1 to 64 (constraint-solver iterations per substep; default 1)",
    );
    assert_error(
        &with("0"),
        6,
        21,
        "timing.solver_iterations",
        "from 1 to 64",
    );
    assert_error(
        &with("2.5"),
        6,
        21,
        "timing.solver_iterations",
        "an integer",
    );
}

/// A `[timing]` key of named treatments: absent is `default`, each name reads as its value,
/// `bad` and a number are errors at the key (line 6, column `column`).
fn check_treatment_key<T: PartialEq + std::fmt::Debug + Copy>(
    key: &str,
    read: impl Fn(&Scene) -> T,
    (default, others): ((&str, T), &[(&str, T)]),
    (bad, column, message): (&str, usize, &str),
) {
    assert_eq!(read(&scene(BASE)), default.1);
    let with = |value: &str| {
        BASE.replace(
            "control_rate_hz = 1000.0",
            &format!("control_rate_hz = 1000.0\n{key} = {value}"),
        )
    };
    for other in others {
        assert_eq!(read(&scene(&with(&format!("\"{}\"", other.0)))), other.1);
    }
    assert_eq!(
        read(&scene(&with(&format!("\"{}\"", default.0)))),
        default.1
    );
    let at = format!("timing.{key}");
    assert_error(&with(&format!("\"{bad}\"")), 6, column, &at, message);
    assert_error(&with("1"), 6, column, &at, "a string");
}

#[test]
fn coriolis_defaults_to_explicit_and_is_checked() {
    use crate::Coriolis;
    check_treatment_key(
        "coriolis",
        |s| s.timing.coriolis,
        (
            ("explicit", Coriolis::Explicit),
            &[
                ("midpoint", Coriolis::Midpoint),
                ("semi_implicit", Coriolis::SemiImplicit),
            ],
        ),
        (
            "implicit",
            12,
            "unknown coriolis treatment `implicit`; expected \"explicit\" (the default), \"midpoint\" or \"semi_implicit\"",
        ),
    );
}

#[test]
fn springs_default_to_auto_and_are_checked() {
    use forcelab_plant::SpringIntegration;
    check_treatment_key(
        "springs",
        |s| s.timing.springs,
        (
            ("auto", SpringIntegration::Auto),
            &[("implicit", SpringIntegration::Implicit)],
        ),
        (
            "explicit",
            11,
            "unknown spring treatment `explicit`; expected \"auto\" (the default) or \"implicit\"",
        ),
    );
}

#[test]
fn a_python_controller_is_named_by_module_and_class() {
    let python = BASE.replace("plugin = \"joint_pd\"", "python = \"my.ctl:ForcePd\"");
    let c = scene(&python).controller;
    assert_eq!(
        c.python,
        Some(PythonClass {
            module: "my.ctl".into(),
            class: "ForcePd".into(),
        })
    );
    assert!(c.plugin.is_empty());
    assert_eq!(scene(BASE).controller.python, None);
    for bad in [
        "\"ctl\"",
        "\"ctl:\"",
        "\"1ctl:X\"",
        "\"ctl:X.Y\"",
        "\"a..b:X\"",
    ] {
        let text = BASE.replace("plugin = \"joint_pd\"", &format!("python = {bad}"));
        assert_error(&text, 11, 10, "controller.python", "must be `module:Class`");
    }
    let both = BASE.replace(
        "plugin = \"joint_pd\"",
        "plugin = \"joint_pd\"\npython = \"ctl:X\"",
    );
    assert_error(
        &both,
        12,
        10,
        "controller.python",
        "both name the controller",
    );
}

/// One `[[objects]]` entry: a fixed 0.1 m box called `name`, with `extra` lines in its table.
fn object(name: &str, extra: &str) -> String {
    format!(
        "\n[[objects]]\nname = \"{name}\"\n{extra}\n[objects.geometry]\nshape = \"box\"\n\
         size_m = [0.1, 0.1, 0.1]\n[objects.mount]\ntype = \"fixed\"\n"
    )
}

/// Asserts the error's key path, that its line is that of `line_text` in `text`, and that its
/// message contains `needle`.
fn assert_object_error(text: &str, key_path: &str, line_text: &str, needle: &str) {
    let e = error(text);
    assert_eq!(e.key_path, key_path, "{e}");
    let lines: Vec<&str> = text.lines().collect();
    let line = lines
        .iter()
        .rposition(|l| l.contains(line_text))
        .map(|i| i + 1);
    assert_eq!(Some(e.line), line, "{e}");
    assert!(e.message.contains(needle), "`{needle}` not in: {e}");
}

#[test]
fn objects_are_read_with_their_poses_mounts_and_masses() {
    let text = with(&format!(
        "{}{}",
        object(
            "table",
            "[objects.pose]\nposition_m = [0.5, 0.0, 0.1]\nrpy_rad = [0.0, 0.0, 1.0]"
        ),
        "\n[[objects]]\nname = \"pad\"\nparent = \"table\"\ndensity_kg_m3 = 1100.0\n\
         collides_with = [\"robot\"]\ncolor = [0.1, 0.2, 0.3]\n[objects.geometry]\n\
         shape = \"cylinder\"\nradius_m = 0.02\nlength_m = 0.01\n[objects.mount]\n\
         type = \"compliant\"\npreset = \"rubber_pad\"\naxes = [\"z\", \"rx\"]\n\
         stiffness_nm_rad = 10.0\n"
    ));
    let s = scene(&text);
    assert_eq!(s.objects.len(), 2);
    let table = &s.objects[0];
    assert_eq!(table.pose.position_m, [0.5, 0.0, 0.1]);
    assert!((table.pose.rotation.angle() - 1.0).abs() < 1e-12);
    let pad = &s.objects[1];
    assert_eq!(pad.parent.as_deref(), Some("table"));
    assert_eq!(pad.mass, Some(MassSpec::Density(1100.0)));
    assert_eq!(pad.collides_with, Some(vec!["robot".to_string()]));
    let MountSpec::Compliant(m) = &pad.mount else {
        panic!("compliant: {:?}", pad.mount);
    };
    assert_eq!(m.free_axes, [false, false, true, true, false, false]);
    assert_eq!(m.stiffness, [0.0, 0.0, 5e4, 10.0, 0.0, 0.0]);
    assert_eq!(m.preset_mass_kg, Some(0.05));
}

#[test]
fn bad_objects_are_errors_at_their_keys() {
    let two = format!("{}{}", object("a", ""), object("a", ""));
    assert_object_error(
        &with(&two),
        "objects[1].name",
        "name = \"a\"",
        "a second object named `a`",
    );
    let parent = object("a", "parent = \"nowhere\"");
    assert_object_error(
        &with(&parent),
        "objects[0].parent",
        "parent =",
        "no object named `nowhere`",
    );
    let looped = format!(
        "{}{}",
        object("a", "parent = \"b\""),
        object("b", "parent = \"a\"")
    );
    assert_object_error(
        &with(&looped),
        "objects[0].parent",
        "parent = \"b\"",
        "a loop of parents: a → b → a",
    );
    let name = object("bad name", "");
    assert_object_error(
        &with(&name),
        "objects[0].name",
        "name = \"bad name\"",
        "letters, digits",
    );
    let touch = object("a", "collides_with = [\"ghost\"]");
    assert_object_error(
        &with(&touch),
        "objects[0].collides_with",
        "collides_with",
        "`ghost`",
    );
    let mass = object("a", "mass_kg = 1.0");
    assert_object_error(
        &with(&mass),
        "objects[0].mass_kg",
        "mass_kg",
        "only a `free` or `compliant`",
    );
    let free = object("a", "").replace("type = \"fixed\"", "type = \"free\"");
    assert_object_error(
        &with(&free),
        "objects[0].mount",
        "[objects.mount]",
        "needs a mass",
    );
    let inertia = object(
        "a",
        "mass_kg = 1.0\ninertia_kg_m2 = [1.0, 1.0, 3.0, 0.0, 0.0, 0.0]",
    )
    .replace("type = \"fixed\"", "type = \"free\"");
    assert_object_error(
        &with(&inertia),
        "objects[0].inertia_kg_m2",
        "inertia_kg_m2",
        "triangle inequality",
    );
    let indefinite = object(
        "a",
        "mass_kg = 1.0\ninertia_kg_m2 = [1.0, 1.0, 1.0, 2.0, 0.0, 0.0]",
    )
    .replace("type = \"fixed\"", "type = \"free\"");
    assert_object_error(
        &with(&indefinite),
        "objects[0].inertia_kg_m2",
        "inertia_kg_m2",
        "not positive definite",
    );
    let nan = object("a", "").replace("size_m = [0.1, 0.1, 0.1]", "size_m = [0.1, nan, 0.1]");
    assert_object_error(&with(&nan), "objects[0].geometry.size_m[1]", "size_m", "");
    let degenerate =
        object("a", "").replace("size_m = [0.1, 0.1, 0.1]", "size_m = [0.1, 0.0, 0.1]");
    assert_object_error(
        &with(&degenerate),
        "objects[0].geometry.size_m[1]",
        "size_m",
        "",
    );
    let half = object("a", "density_kg_m3 = 1.0")
        .replace(
            "shape = \"box\"\nsize_m = [0.1, 0.1, 0.1]",
            "shape = \"halfspace\"",
        )
        .replace("type = \"fixed\"", "type = \"free\"");
    assert_object_error(
        &with(&half),
        "objects[0].mount",
        "[objects.mount]",
        "a halfspace",
    );
    let axes = object("a", "").replace(
        "type = \"fixed\"",
        "type = \"compliant\"\npreset = \"aluminium\"\naxes = [\"rx\", \"ry\"]",
    );
    assert_object_error(
        &with(&axes),
        "objects[0].mount.axes",
        "axes =",
        "two compliant rotations",
    );
    let path = object("a", "").replace(
        "type = \"fixed\"",
        "type = \"moving\"\npoints = [[1.0, 0.0, 0.0, 0.0], [0.5, 0.0, 0.0, 0.1]]",
    );
    assert_object_error(
        &with(&path),
        "objects[0].mount.points[1]",
        "points =",
        "must increase",
    );
    let env = format!(
        "\n[environment]\npreset = \"aluminium\"\nsurface_point_m = [0.0, 0.0, 0.0]\n{}",
        object("environment", "")
    );
    assert_object_error(
        &with(&env),
        "objects[0].name",
        "name = \"environment\"",
        "[environment]'s object",
    );
}

#[test]
fn a_task_names_one_of_the_objects() {
    let ok = with(&format!(
        "{}\n[task]\nkind = \"push_block\"\nobject = \"a\"\n",
        object("a", "")
    ));
    let task = scene(&ok).task.unwrap_or_else(|| panic!("a task"));
    assert_eq!(
        (task.kind, task.force_n, task.end_s),
        (TaskKind::PushBlock, 10.0, 2.0)
    );
    let bad = ok.replace("object = \"a\"", "object = \"b\"");
    assert_object_error(&bad, "task.object", "object = \"b\"", "no object named `b`");
    let kind = ok.replace("push_block", "juggle");
    assert_object_error(&kind, "task.kind", "kind = \"juggle\"", "unknown task");
}

#[test]
fn set_object_motion_needs_a_moving_object() {
    let event = "\n[[events]]\nat_s = 0.5\naction = \"set_object_motion\"\nobject = \"a\"\n\
                 amplitude_m = [0.0, 0.1, 0.0]\nfrequency_hz = 1.0\n";
    let fixed = with(&format!("{}{event}", object("a", "")));
    assert_object_error(
        &fixed,
        "events[0].object",
        "object = \"a\"",
        "not a moving object",
    );
    let moving = fixed.replace(
        "type = \"fixed\"",
        "type = \"moving\"\npoints = [[0.0, 0.0, 0.0, 0.0]]",
    );
    let s = scene(&moving);
    assert!(matches!(
        s.events[0].action,
        EventAction::SetObjectMotion { .. }
    ));
}
