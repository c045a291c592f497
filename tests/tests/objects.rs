//! Worlds of objects end to end (issue 26): scenes with `[[objects]]` run through the library
//! with real plugins from disk, judged on the physics in `log.csv` and `summary.json`.
//!
//! - a free block set on a fixed table stays there; pushed along a path it stops at a wall;
//! - a compliant object pressed by the arm deflects by F/k;
//! - `[environment]` and the same box written as a compliant object give the same contact;
//! - a moving object follows its path; a fixed OBJ mesh bears the arm like the box it meshes;
//! - the bundled tasks score what they should (`scenes/tasks/`).

use forcelab_runtime::Summary;
use forcelab_tests::{repo_path, run_scene_file, toml_path, Csv, TempDir};
use std::path::PathBuf;

/// The DD Arm II in the tool-down pose (tcp at (0.564, 0, 0.1514) m) under joint PD, lowering
/// its tool by `lower_rad` of j2 over 1 s from t = 0.1 s and holding: the arm_press setup.
fn arm_scene(name: &str, duration_s: f64, lower_rad: f64, objects: &str) -> String {
    let urdf = toml_path(&repo_path("robots/dd_arm_ii/dd_arm_ii.urdf"));
    format!(
        r#"name = "{name}"
duration_s = {duration_s:?}
seed = 1

[timing]
control_rate_hz = 300.0

[robot]
urdf = {urdf}
tool_link = "tcp"
contact_links = ["end_effector"]

[robot.initial_q]
j2 = 0.35
j3 = -1.92

[robot.sensor]
joint = "tool_mount"

{objects}

[controller]
plugin = "joint_pd"

[controller.params]
kp_nm_rad = [2000.0, 4000.0, 2000.0, 50.0, 50.0, 10.0]
kd_nm_s_rad = [150.0, 250.0, 100.0, 2.0, 2.0, 0.3]
velocity_window = [5, 5, 5, 3, 3, 3]

[references.q_j2]
profile = "ramp"
from = 0.35
to = {to:?}
start_s = 0.1
end_s = 1.1

[references.q_j3]
profile = "constant"
value = -1.92
"#,
        to = 0.35 - lower_rad
    )
}

/// Runs `text`; the summary, the log and the directory (kept alive by the `TempDir`).
fn run(label: &str, text: &str) -> (Summary, Csv, TempDir) {
    let dir = TempDir::new(label);
    let file = dir.write("scene.toml", text);
    let out = dir.join("out");
    let report = run_scene_file(&file, &out).unwrap_or_else(|e| panic!("{label}: {e}"));
    assert_eq!(
        report.summary.status, "ok",
        "{label}: {:?}",
        report.summary.error
    );
    let log = Csv::log(&out);
    (report.summary, log, dir)
}

/// The last value of column `name`.
fn last(log: &Csv, name: &str) -> f64 {
    *log.col(name).last().unwrap_or(&f64::NAN)
}

/// A box object's TOML.
fn object_box(name: &str, position: [f64; 3], size: [f64; 3], mount: &str) -> String {
    format!(
        "[[objects]]\nname = \"{name}\"\n[objects.pose]\nposition_m = {position:?}\n\
         [objects.geometry]\nshape = \"box\"\nsize_m = {size:?}\n[objects.mount]\n{mount}\n"
    )
}

#[test]
fn a_free_block_rests_on_a_table_and_the_arm_away_leaves_it_there() {
    // The table's top at z = 0.05 m; the block (20 mm cube of steel) set on it, far from the
    // tool, with the arm holding still above.
    let mut objects = object_box(
        "table",
        [0.9, 0.0, 0.025],
        [0.2, 0.2, 0.05],
        "type = \"fixed\"",
    );
    objects += &object_box(
        "block",
        [0.9, 0.0, 0.06],
        [0.02, 0.02, 0.02],
        "type = \"free\"",
    );
    objects = objects.replace(
        "name = \"block\"",
        "name = \"block\"\ndensity_kg_m3 = 7850.0\nfriction = 0.5",
    );
    let (summary, log, _dir) = run("free_block_rests", &arm_scene("rest", 1.0, 0.0, &objects));
    let z = log.col("true_pose_block_z_m");
    let x = log.col("true_pose_block_x_m");
    // Rigid contact: it settles within a micrometre of the table and does not creep.
    let sag = z.iter().map(|z| (z - 0.06).abs()).fold(0.0, f64::max);
    let creep = x.iter().map(|x| (x - 0.9).abs()).fold(0.0, f64::max);
    assert!(sag < 1e-5, "block sank or bounced by {sag} m");
    assert!(creep < 1e-6, "block crept by {creep} m");
    assert!(summary.contacts["block"].first_contact_time_s.is_none());
    assert!(
        log.header.iter().all(|h| !h.contains("true_pose_table")),
        "a fixed table has no pose columns"
    );
}

#[test]
fn a_compliant_object_pressed_by_the_arm_deflects_by_f_over_k() {
    // A 1e5 N/m pad under the tool, 10 mm below it; the arm presses about 20 N into it.
    let k = 1e5;
    let mount = format!("type = \"compliant\"\nstiffness_n_m = {k:?}\ndamping_n_s_m = 50.0");
    let mut objects = object_box("pad", [0.564, 0.0, 0.116], [0.2, 0.2, 0.05], &mount);
    objects = objects.replace(
        "name = \"pad\"",
        "name = \"pad\"\nmass_kg = 0.1\ninertia_kg_m2 = [1e-4, 1e-4, 1e-4, 0.0, 0.0, 0.0]",
    );
    let (summary, log, _dir) = run(
        "compliant_press",
        &arm_scene("press", 2.5, 0.0235, &objects),
    );
    let force = last(&log, "true_contact_force_pad_n");
    let deflection = 0.116 - last(&log, "true_pose_pad_z_m");
    assert!(force > 5.0, "the arm should press the pad: {force} N");
    let expected = force / k;
    assert!(
        (deflection - expected).abs() < 0.02 * expected,
        "deflection {deflection} m vs F/k = {expected} m ({force} N)"
    );
    // The pad's contact is the run's contact, and the table lists it.
    assert_eq!(
        summary.peak_contact_force_n,
        summary.contacts["pad"].peak_force_n
    );
    assert!((last(&log, "true_contact_force_n") - force).abs() < 1e-12);
}

#[test]
fn the_environment_and_the_same_box_as_an_object_press_alike() {
    // [environment] with the aluminium preset is the box on its normal; the object below is the
    // same box (top 10 mm under the tool) on a compliant z mount with the preset.
    let env = "[environment]\npreset = \"aluminium\"\nsurface_point_m = [0.564, 0.0, 0.141]\n\
               surface_normal = [0.0, 0.0, 1.0]\nsize_m = [0.2, 0.2, 0.05]";
    let object = object_box(
        "block",
        [0.564, 0.0, 0.116],
        [0.2, 0.2, 0.05],
        "type = \"compliant\"\npreset = \"aluminium\"",
    );
    let (a, log_a, _da) = run("env_press", &arm_scene("env", 2.5, 0.0235, env));
    let (b, log_b, _db) = run("object_press", &arm_scene("obj", 2.5, 0.0235, &object));
    let fa = last(&log_a, "true_contact_force_n");
    let fb = last(&log_b, "true_contact_force_block_n");
    assert!(fa > 5.0, "{fa}");
    assert!((fa - fb).abs() < 0.01 * fa, "held force {fa} N vs {fb} N");
    let (ta, tb) = (a.first_contact_time_s, b.first_contact_time_s);
    assert!(
        ta.zip(tb).is_some_and(|(ta, tb)| (ta - tb).abs() < 2e-3),
        "{ta:?} vs {tb:?}"
    );
    assert_eq!(a.contacts.keys().collect::<Vec<_>>(), ["environment"]);
}

#[test]
fn a_moving_object_follows_its_path() {
    let mount =
        "type = \"moving\"\namplitude_m = [0.0, 0.05, 0.0]\nfrequency_hz = 1.0\nphase_rad = 0.5";
    let objects = object_box("shuttle", [1.0, 0.0, 0.3], [0.05, 0.05, 0.05], mount);
    let (_summary, log, _dir) = run("moving_path", &arm_scene("moving", 1.0, 0.0, &objects));
    let t = log.col("time_s");
    let y = log.col("true_pose_shuttle_y_m");
    // The row's pose is the one at the tick (the kinematic target of the step that ended there).
    let worst = t
        .iter()
        .zip(&y)
        .map(|(t, y)| {
            let expected = 0.05 * ((std::f64::consts::TAU * t + 0.5).sin() - 0.5f64.sin());
            (y - expected).abs()
        })
        .fold(0.0, f64::max);
    assert!(worst < 1e-9, "moving object off its path by {worst} m");
    assert!(log
        .col("true_pose_shuttle_x_m")
        .iter()
        .all(|x| (x - 1.0).abs() < 1e-12));
}

#[test]
fn an_event_gives_a_moving_object_a_new_path_from_where_it_is() {
    // A conveyor carries a box along x at 0.1 m/s; at 0.5 s an event reverses it at 0.2 m/s.
    let mount = "type = \"moving\"\npoints = [[0.0, 0.0, 0.0, 0.0], [10.0, 1.0, 0.0, 0.0]]";
    let objects = object_box("parcel", [1.0, 0.5, 0.3], [0.05, 0.05, 0.05], mount)
        + "\n[[events]]\nat_s = 0.5\naction = \"set_object_motion\"\nobject = \"parcel\"\n\
           points = [[0.0, 0.0, 0.0, 0.0], [1.0, -0.2, 0.0, 0.0]]\n";
    let (_summary, log, _dir) = run(
        "object_motion_event",
        &arm_scene("conveyor", 1.0, 0.0, &objects),
    );
    let t = log.col("time_s");
    let x = log.col("true_pose_parcel_x_m");
    for (t, x) in t.iter().zip(&x) {
        // The event applies at the first physics step at or after 0.5 s.
        let expected = if *t <= 0.5 {
            1.0 + 0.1 * t
        } else {
            1.05 - 0.2 * (t - 0.5)
        };
        assert!((x - expected).abs() < 2e-4, "t {t}: x {x} vs {expected}");
    }
}

#[test]
fn a_fixed_obj_mesh_bears_the_arm_like_the_box_it_meshes() {
    let dir = TempDir::new("mesh_cube");
    // A 0.2 × 0.2 × 0.05 m box as an OBJ of 12 triangles, centred on its frame.
    let (hx, hy, hz) = (0.1, 0.1, 0.025);
    let mut obj = String::new();
    for i in 0..8 {
        let s = |bit: usize, h: f64| if i & bit != 0 { h } else { -h };
        obj += &format!("v {} {} {}\n", s(1, hx), s(2, hy), s(4, hz));
    }
    for f in [
        "1 3 4 2", "5 6 8 7", "1 2 6 5", "3 7 8 4", "1 5 7 3", "2 4 8 6",
    ] {
        obj += &format!("f {f}\n");
    }
    let mesh = dir.write("cube.obj", &obj);
    let object = format!(
        "[[objects]]\nname = \"slab\"\n[objects.pose]\nposition_m = [0.564, 0.0, 0.116]\n\
         [objects.geometry]\nshape = \"mesh\"\nfile = {}\n[objects.mount]\ntype = \"fixed\"\n",
        toml_path(&mesh)
    );
    let boxed = object_box(
        "slab",
        [0.564, 0.0, 0.116],
        [0.2, 0.2, 0.05],
        "type = \"fixed\"",
    );
    let (_m, log_mesh, _d1) = run("mesh_press", &arm_scene("mesh", 2.5, 0.0235, &object));
    let (_b, log_box, _d2) = run("box_press", &arm_scene("box", 2.5, 0.0235, &boxed));
    let fm = last(&log_mesh, "true_contact_force_slab_n");
    let fb = last(&log_box, "true_contact_force_slab_n");
    assert!(fb > 5.0, "{fb}");
    assert!((fm - fb).abs() < 0.01 * fb, "mesh {fm} N vs box {fb} N");
}

#[test]
fn a_mesh_that_is_not_a_mesh_is_an_error_at_its_key_and_overlaps_are_warned() {
    let dir = TempDir::new("bad_mesh");
    let junk = dir.write("part.obj", "this is no mesh\nv 1 2\n");
    let object = format!(
        "[[objects]]\nname = \"part\"\n[objects.geometry]\nshape = \"mesh\"\nfile = {}\n\
         [objects.mount]\ntype = \"fixed\"\n",
        toml_path(&junk)
    );
    let file = dir.write("scene.toml", &arm_scene("bad_mesh", 0.1, 0.0, &object));
    let error = match run_scene_file(&file, &dir.join("out")) {
        Ok(_) => panic!("a junk mesh ran"),
        Err(e) => e.to_string(),
    };
    assert!(error.contains("objects[0].geometry.file"), "{error}");
    assert!(
        error.contains("part.obj") && error.contains("line 2"),
        "{error}"
    );
    assert!(error.contains("scene.toml:"), "{error}");
    // A box whose top is 1.96 mm above the tool tip (z = 0.1534 m): a warning naming both and
    // the depth.
    let overlap = object_box(
        "bump",
        [0.564, 0.0, 0.1284],
        [0.05, 0.05, 0.05],
        "type = \"fixed\"",
    );
    let (summary, _log, _d) = run("overlap", &arm_scene("overlap", 0.01, 0.0, &overlap));
    let warning = summary
        .warnings
        .iter()
        .find(|w| w.contains("interpenetrating"))
        .unwrap_or_else(|| panic!("no overlap warning: {:?}", summary.warnings));
    assert!(
        warning.contains("`robot` and `bump`") && warning.contains("by 1.961 mm"),
        "{warning}"
    );
    assert!(warning.contains("objects[0].pose"), "{warning}");
}

/// Runs the bundled task `name` (scenes/tasks/<name>.toml), its paths made absolute.
fn run_task(name: &str) -> (serde_json::Value, TempDir) {
    let path = repo_path(&format!("scenes/tasks/{name}.toml"));
    let text = std::fs::read_to_string(&path).expect("task scene");
    let urdf = toml_path(&repo_path("robots/dd_arm_ii/dd_arm_ii.urdf"));
    let text = text.replace("\"../../robots/dd_arm_ii/dd_arm_ii.urdf\"", &urdf);
    let dir = TempDir::new(name);
    let file = dir.write("scene.toml", &text);
    let out: PathBuf = dir.join("out");
    let report = run_scene_file(&file, &out).unwrap_or_else(|e| panic!("{name}: {e}"));
    assert_eq!(report.summary.status, "ok", "{name}");
    (forcelab_tests::read_summary(&out), dir)
}

#[test]
fn the_push_block_task_puts_the_block_against_the_wall() {
    let (s, _dir) = run_task("push_block");
    let num = |k: &str| s[k].as_f64().unwrap_or_else(|| panic!("{k}: {}", s[k]));
    // The wall's face is at x = 0.671 m, the block 40 mm long: its centre stops at 0.651 m.
    assert!(
        (num("block_final_x_m") - 0.651).abs() < 5e-4,
        "{}",
        s["block_final_x_m"]
    );
    assert!(num("block_final_y_m").abs() < 1e-3);
    assert!(num("block_final_yaw_rad").abs() < 0.02);
    assert!((num("block_travel_m") - 0.05).abs() < 5e-4);
    // Sliding friction of the 0.377 kg block is 1.1 N; pressed on the wall the push grows.
    assert!(num("push_force_mean_n") > 1.0);
    assert!(num("push_force_peak_n") > 10.0);
    assert!(
        s["contacts"]["wall"]["peak_force_n"].as_f64() == Some(0.0),
        "the robot never touches the wall"
    );
}

#[test]
fn the_surface_following_task_keeps_its_force_on_the_drum() {
    let (s, _dir) = run_task("surface_following");
    let num = |k: &str| s[k].as_f64().unwrap_or_else(|| panic!("{k}: {}", s[k]));
    assert_eq!(num("contact_fraction"), 1.0, "the tool left the drum");
    assert!(
        num("normal_force_rms_error_n") < 3.0,
        "{}",
        s["normal_force_rms_error_n"]
    );
    assert!(num("path_error_rms_m") < 2e-3, "{}", s["path_error_rms_m"]);
    assert_eq!(s["contacts"]["drum"]["contact_losses"].as_u64(), Some(0));
}
