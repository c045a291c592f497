//! `<mimic>` joints end to end (issue 14): `tests/fixtures/mimic/arm_gripper.urdf`, a shoulder
//! carrying a two-finger gripper whose `finger_right_joint` mimics `finger_left_joint`, under
//! `joint_pd`. The controller sees the shoulder and the leading finger only; the follower is
//! held on its leader by the plant, logged as ground truth, and warned about once.

use forcelab_tests::{
    fixture, read_manifest, read_summary, run_scene_file, toml_path, Csv, TempDir,
};

/// The scene: the arm held at 0.5 rad, the fingers opened 10 → 30 mm by a ramp on the leader.
fn scene(extra_initial_q: &str) -> String {
    format!(
        r#"name = "mimic_gripper"
duration_s = 1.0
seed = 1

[timing]
control_rate_hz = 1000.0

[robot]
urdf = {urdf}

[robot.initial_q]
shoulder = 0.5
finger_left_joint = 0.01
{extra_initial_q}

[controller]
plugin = "joint_pd"

[controller.params]
kp_nm_rad = [200.0, 400.0]
kd_nm_s_rad = [20.0, 10.0]

[references.q_shoulder]
profile = "constant"
value = 0.5

[references.q_finger_left_joint]
profile = "ramp"
from = 0.01
to = 0.03
start_s = 0.1
end_s = 0.6
"#,
        urdf = toml_path(&fixture("mimic/arm_gripper.urdf")),
    )
}

fn column(log: &Csv, name: &str) -> Vec<f64> {
    let i = log
        .header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name} in {:?}", log.header));
    log.rows.iter().map(|r| r[i]).collect()
}

#[test]
fn the_follower_rides_on_its_leader_and_the_controller_sees_the_leaders_only() {
    let dir = TempDir::new("mimic");
    let path = dir.write("scene.toml", &scene(""));
    let out = dir.join("out");
    run_scene_file(&path, &out).unwrap();
    let summary = read_summary(&out);
    assert_eq!(summary["status"], "ok", "{summary}");
    let warnings: Vec<&str> = summary["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w.as_str().unwrap())
        .collect();
    let mimic: Vec<&&str> = warnings
        .iter()
        .filter(|w| w.contains("finger_right_joint") && w.contains("mimics"))
        .collect();
    assert_eq!(mimic.len(), 1, "one warning per follower: {warnings:?}");
    assert!(mimic[0].contains("arm_gripper.urdf:"), "{}", mimic[0]);

    let log = Csv::read(&out.join("log.csv"));
    for joint_column in [
        "q_shoulder_rad",
        "q_finger_left_joint_m",
        "tau_cmd_finger_left_joint_n",
    ] {
        assert!(
            log.header.iter().any(|h| h == joint_column),
            "{joint_column}"
        );
    }
    let follower_columns: Vec<&String> = log
        .header
        .iter()
        .filter(|h| h.contains("finger_right_joint"))
        .collect();
    assert_eq!(
        follower_columns,
        ["true_q_finger_right_joint_m"],
        "the follower has no command or measured q of its own"
    );
    let manifest = read_manifest(&out);
    assert_eq!(manifest["warnings"], summary["warnings"]);

    let leader = column(&log, "q_finger_left_joint_m");
    let follower = column(&log, "true_q_finger_right_joint_m");
    let coupling = leader
        .iter()
        .zip(&follower)
        .map(|(l, f)| (f - l).abs())
        .fold(0.0, f64::max);
    let (first, last) = (follower[0], follower[follower.len() - 1]);
    let shoulder = column(&log, "q_shoulder_rad");
    let shoulder_error = shoulder.iter().map(|q| (q - 0.5).abs()).fold(0.0, f64::max);
    println!(
        "follower {first:.5} → {last:.5} m, max |q_f − q_l| = {coupling:.3e} m, max |q_shoulder − 0.5| = {shoulder_error:.3e} rad"
    );
    assert!((first - 0.01).abs() < 1e-9, "follower starts at {first}");
    assert!(
        (last - 0.03).abs() < 1e-3,
        "the follower opens with its leader: {last}"
    );
    assert!(coupling < 1e-6, "the coupling opens by {coupling:.3e} m");
    assert!(
        shoulder_error < 0.02,
        "the shoulder is held: {shoulder_error}"
    );
}

#[test]
fn a_scene_key_naming_the_follower_is_an_error_naming_its_leader() {
    let dir = TempDir::new("mimic_key");
    let path = dir.write("scene.toml", &scene("finger_right_joint = 0.02"));
    let err = run_scene_file(&path, &dir.join("out"))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("robot.initial_q.finger_right_joint")
            && err.contains("<mimic> follower of `finger_left_joint`"),
        "{err}"
    );
}
