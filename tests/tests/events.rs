//! Timed scene events take effect in the plant and the references at their time: the beam of
//! `scenes/demo/beam_tap.toml` pressing the block with a PD force F = kp·(q_ref − q)/L, then the
//! surface moved towards it (F grows by kp·(Δ/L)/L) and a new reference (F follows it).

use forcelab_tests::{repo_path, run_scene_file, toml_path, Csv, TempDir};

const KP_NM_RAD: f64 = 20.0;
const L_M: f64 = 0.4;

/// Mean of `col` over rows with `t0 <= time < t1`.
fn mean_between(log: &Csv, col: &str, t0: f64, t1: f64) -> f64 {
    let (t, v) = (log.col("time_s"), log.col(col));
    let picked: Vec<f64> = t
        .iter()
        .zip(&v)
        .filter(|(t, _)| (t0..t1).contains(*t))
        .map(|(_, v)| *v)
        .collect();
    picked.iter().sum::<f64>() / picked.len().max(1) as f64
}

#[test]
fn move_surface_and_set_reference_events_change_the_press_force() {
    let text = std::fs::read_to_string(repo_path("scenes/demo/beam_tap.toml")).expect("beam_tap");
    let urdf = toml_path(&repo_path("robots/beam_rig/beam_rig.urdf"));
    let text = text.replace("\"../../robots/beam_rig/beam_rig.urdf\"", &urdf)
        + r#"
[[events]]
at_s = 1.2
action = "move_surface"
delta_m = 0.002

[[events]]
at_s = 1.5
action = "set_reference"
reference = "q_beam_joint"
profile = "constant"
value = 0.1
"#;
    let dir = TempDir::new("events");
    let scene = dir.write(
        "scene.toml",
        &text.replace("duration_s = 2.0", "duration_s = 1.9"),
    );
    let report = run_scene_file(&scene, &dir.join("out")).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(report.summary.status, "ok");
    let log = Csv::log(&dir.join("out"));
    let before = mean_between(&log, "true_contact_force_n", 1.1, 1.2);
    let moved = mean_between(&log, "true_contact_force_n", 1.4, 1.5);
    let new_ref = mean_between(&log, "true_contact_force_n", 1.8, 1.9);
    let q_before = mean_between(&log, "q_beam_joint_rad", 1.1, 1.2);
    println!("force before {before:.4} N, after the move {moved:.4} N, after the new reference {new_ref:.4} N");
    // Before: the ramp has ended at 0.05 rad (t = 1 s).
    let expected_before = KP_NM_RAD * (0.05 - q_before) / L_M;
    assert!(
        (before - expected_before).abs() < 0.05 * expected_before,
        "before {before} vs {expected_before}"
    );
    // The surface 2 mm closer: the contact angle drops by 2 mm / L, the force rises by kp·Δq/L
    // (tolerance 20 % of that rise: the block and gauge springs take a little of it).
    let rise = KP_NM_RAD * (0.002 / L_M) / L_M;
    assert!(
        (moved - before - rise).abs() < 0.2 * rise,
        "rise {} vs {rise}",
        moved - before
    );
    // The new reference 0.1 rad: F = kp·(0.1 − q_contact)/L with the moved contact angle.
    let expected_new = KP_NM_RAD * (0.1 - (q_before - 0.002 / L_M)) / L_M;
    assert!(
        (new_ref - expected_new).abs() < 0.05 * expected_new,
        "new {new_ref} vs {expected_new}"
    );
}
