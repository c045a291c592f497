//! The C++ example plugin `cpp_joint_pd` (controllers/cpp_joint_pd, written on the header-only
//! helper `forcelab_controller.hpp`), loaded from disk by the real host:
//! - `scenes/examples/cpp_joint_pd.toml`: after a 0.2 rad/s kick it brings the DD Arm II back
//!   to its start pose, each joint into its Coulomb stick band |e| ≤ friction / kp, its log
//!   channel is the error it acted on, and without gravity compensation the arm sags out of
//!   that band (so g(q) reaches the plugin through the model services);
//! - an exception thrown in step ends the run with an error that carries its what().

use forcelab_model::{load_urdf, LoadOptions};
use forcelab_tests::{read_summary, repo_path, run_scene_file, Csv, TempDir};

const SCENE: &str = "scenes/examples/cpp_joint_pd.toml";
const JOINTS: [&str; 6] = ["j1", "j2", "j3", "j4", "j5", "j6"];

/// The scene's kp_nm_rad, read from the scene file.
fn scene_kp() -> Vec<f64> {
    let text = std::fs::read_to_string(repo_path(SCENE)).expect("scene");
    let table: toml::Table = text.parse().expect("scene TOML");
    table["controller"]["params"]["kp_nm_rad"]
        .as_array()
        .expect("kp_nm_rad array")
        .iter()
        .map(|v| v.as_float().expect("number"))
        .collect()
}

/// Coulomb friction of each actuated joint, N·m, from the URDF.
fn friction_nm() -> Vec<f64> {
    let model = load_urdf(
        &repo_path("robots/dd_arm_ii/dd_arm_ii.urdf"),
        &LoadOptions::default(),
    )
    .expect("URDF")
    .model;
    JOINTS
        .iter()
        .map(|j| {
            model
                .joints
                .iter()
                .find(|joint| joint.name == *j)
                .expect("joint")
                .friction
        })
        .collect()
}

/// Runs the example scene with `extra` lines appended to its [controller.params]; returns the
/// log or the run error's text.
fn run(label: &str, extra: &str) -> (TempDir, Result<Csv, String>) {
    let dir = TempDir::new(label);
    let text = std::fs::read_to_string(repo_path(SCENE)).expect("scene");
    // Placed two folders below a root with `robots/`, as in the repository.
    let scenes = dir.join("scenes/examples");
    std::fs::create_dir_all(&scenes).expect("scenes dir");
    std::os::unix::fs::symlink(repo_path("robots"), dir.join("robots")).expect("robots link");
    let scene = scenes.join("cpp_joint_pd.toml");
    std::fs::write(&scene, format!("{text}{extra}\n")).expect("write scene");
    let out = dir.join("out");
    let result = run_scene_file(&scene, &out)
        .map(|_| Csv::log(&out))
        .map_err(|e| e.to_string());
    (dir, result)
}

/// Per joint: the final |q − q(0)|, rad.
fn final_errors(log: &Csv) -> Vec<f64> {
    JOINTS
        .iter()
        .map(|j| {
            let q = log.col(&format!("q_{j}_rad"));
            (q[q.len() - 1] - q[0]).abs()
        })
        .collect()
}

#[test]
fn cpp_joint_pd_brings_the_kicked_arm_back_into_its_friction_band() {
    let (dir, log) = run("cpp_hold", "");
    let log = log.unwrap_or_else(|e| panic!("cpp_joint_pd: {e}"));
    assert_eq!(read_summary(&dir.join("out"))["status"], "ok");
    let (kp, friction) = (scene_kp(), friction_nm());
    let errors = final_errors(&log);
    println!("cpp_joint_pd final errors (rad): {errors:.5?}");
    for (j, e) in JOINTS.iter().enumerate() {
        let band = friction[j] / kp[j];
        // The PD stops where kp·e no longer beats Coulomb friction: |e| ≤ f/kp (+2 % for the
        // viscous term and the last tick's motion).
        assert!(
            errors[j] <= 1.02 * band,
            "{e}: final error {} rad, band {band} rad",
            errors[j]
        );
    }
    // The kick moved the arm by more than it ends away: the PD pulled it back.
    let kicked: f64 = log
        .col("q_j1_rad")
        .iter()
        .map(|q| q.abs())
        .fold(0.0, f64::max);
    assert!(
        kicked > 2.0 * errors[0],
        "j1 peak {kicked} rad, final {} rad",
        errors[0]
    );

    // The plugin's channel is the largest |q_hold − q| it acted on (q_hold = q at tick 0).
    let channel = log.col("ctl_q_err_max_rad");
    let q: Vec<Vec<f64>> = JOINTS
        .iter()
        .map(|j| log.col(&format!("q_{j}_rad")))
        .collect();
    for (t, value) in channel.iter().enumerate() {
        let expected = q.iter().map(|qj| (qj[t] - qj[0]).abs()).fold(0.0, f64::max);
        assert!(
            (value - expected).abs() < 1e-12,
            "tick {t}: {value} vs {expected}"
        );
    }
    let manifest: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("out/manifest.json")).expect("manifest"),
    )
    .expect("manifest JSON");
    assert_eq!(manifest["plugin_name"], "cpp_joint_pd");

    // Without g(q) the arm sags: j2 (the shoulder, carrying the whole arm) ends far outside
    // its stick band.
    let (_dir, sag) = run("cpp_no_gravity", "gravity_compensation = false");
    let sag = final_errors(&sag.unwrap_or_else(|e| panic!("no gravity: {e}")));
    println!("cpp_joint_pd without gravity compensation (rad): {sag:.5?}");
    assert!(sag[1] > 3.0 * friction[1] / kp[1], "j2 sag {} rad", sag[1]);
}

#[test]
fn an_exception_thrown_in_step_ends_the_run_with_its_what() {
    let (dir, result) = run("cpp_throw", "fail_at_tick = 30");
    let error = result.expect_err("the run must fail at tick 30");
    assert!(
        error.contains("fail_at_tick: the test hook threw at tick 30")
            && error.contains("in step at tick 30"),
        "{error}"
    );
    let summary = read_summary(&dir.join("out"));
    assert_eq!(summary["status"], "error");
    assert!(
        summary["error"]
            .as_str()
            .is_some_and(|e| e.contains("the test hook threw at tick 30")),
        "{summary}"
    );
    // Ticks 0..29 ran and were logged; tick 30 stopped the run.
    let log = Csv::log(&dir.join("out"));
    assert_eq!(log.rows.len(), 30, "rows logged before the exception");
}
