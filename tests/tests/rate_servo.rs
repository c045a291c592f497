//! The rate servo of Chiu & Lee (Fig. 4 / Fig. 8) end to end: `scenes/jic/rate_tap.toml` runs
//! the beam rig under a constant rate command ω_c = 0.5 rad/s. In free motion the beam moves
//! at the commanded rate; stopped by the block, the servo's constant current presses with the
//! calibrated force F = K_t·N·η·K_p·ω_c / L; before contact the gauge reading rings from the
//! plant alone (the scene has no sensor noise model).

use forcelab_runtime::prepare;
use forcelab_sdk::CommandKind;
use forcelab_tests::{mean_std, repo_path, run_scene_file, toml_path, Csv, TempDir};

/// The rate command of the scene, rad/s.
const RATE: f64 = 0.5;
/// Lever from the pivot to the contact point, m (beam rig, sheet §3.2).
const LEVER_M: f64 = 0.40;

/// The calibrated standstill force of the scene's servo: K_t·N·η·K_p·ω_c / L, N.
fn calibrated_force() -> f64 {
    0.06 * 30.0 * 0.75 * 3.7234 * RATE / LEVER_M
}

/// Values of `col` for rows with `from_s ≤ t < to_s`.
fn window(log: &Csv, col: &str, from_s: f64, to_s: f64) -> Vec<f64> {
    log.col("time_s")
        .iter()
        .zip(log.col(col))
        .filter(|(t, _)| (from_s..to_s).contains(*t))
        .map(|(_, v)| v)
        .collect()
}

/// Free motion at the commanded rate: from 0.1 s to 10 ms before contact the true joint rate
/// stays within 0.5 % of ω_c (measured 0.12 %), and the mean rate from the logged angles
/// within 0.5 % too. The time to 63 % of ω_c is within 30 % of the servo's continuous
/// τ = J/(G·K_p) = 7.96 ms (20 Hz; measured 8.0 ms at the log's 1 ms resolution).
/// Contact: the last 0.3 s of `ft_fy_n` and of the true contact force average within 10 % of
/// F = 1.35·3.7234·0.5/0.40 = 6.28 N (measured within 0.1 %). Before contact the gauge rings:
/// the standard deviation of `ft_fy_n` over the free swing is > 0.05 N, with no noise model.
#[test]
fn rate_command_tracks_in_free_motion_and_presses_with_the_calibrated_force() {
    let path = repo_path("scenes/jic/rate_tap.toml");
    let text = std::fs::read_to_string(&path).expect("scene");
    assert!(
        !text.contains("[sensors"),
        "the ringing must come from the plant: no sensor model in the scene"
    );
    let dir = TempDir::new("rate_tap");
    let out = dir.join("out");
    let report = run_scene_file(&path, &out).unwrap_or_else(|e| panic!("rate_tap: {e}"));
    assert_eq!(report.summary.status, "ok");
    let log = Csv::log(&out);
    let (t, contact) = (log.col("time_s"), log.col("true_in_contact"));
    let t_contact = contact
        .iter()
        .position(|&c| c > 0.5)
        .map(|k| t[k])
        .expect("the beam reaches the block");
    assert!((0.3..0.8).contains(&t_contact), "contact at {t_contact} s");
    // The logged command is the rate.
    assert!(log
        .col("rate_cmd_beam_joint_rad_s")
        .iter()
        .all(|&c| c == RATE));

    // Free motion.
    let qd = window(&log, "true_qd_beam_joint_rad_s", 0.1, t_contact - 0.01);
    let rate_err = qd
        .iter()
        .map(|w| (w - RATE).abs() / RATE)
        .fold(0.0, f64::max);
    let q = window(&log, "q_beam_joint_rad", 0.1, t_contact - 0.01);
    let span_s = (q.len() - 1) as f64 * 1e-3;
    let mean_rate = (q[q.len() - 1] - q[0]) / span_s;
    let all_qd = log.col("true_qd_beam_joint_rad_s");
    let k63 = all_qd
        .iter()
        .position(|&w| w >= RATE * (1.0 - (-1.0f64).exp()))
        .expect("reaches 63 %");
    let t63 = t[k63];
    let tau = 0.040 / (1.35 * 3.7234);
    println!(
        "free motion: max rate error {:.4} %, mean rate {mean_rate:.5} rad/s, t63 {:.2} ms (τ {:.2} ms), contact at {t_contact:.3} s",
        100.0 * rate_err,
        1e3 * t63,
        1e3 * tau
    );
    assert!(rate_err < 0.005, "rate error {rate_err}");
    assert!(
        (mean_rate - RATE).abs() < 0.005 * RATE,
        "mean rate {mean_rate}"
    );
    assert!((t63 - tau).abs() < 0.3 * tau, "t63 {t63} vs τ {tau}");

    // Contact: the calibrated force.
    let f = calibrated_force();
    let end = t[t.len() - 1] + 1e-9;
    let (fy, _) = mean_std(&window(&log, "ft_fy_n", end - 0.3, end));
    let (fc, _) = mean_std(&window(&log, "true_contact_force_n", end - 0.3, end));
    println!("contact: ft_fy {fy:.4} N, true contact {fc:.4} N, calibrated F {f:.4} N");
    assert!((fy - f).abs() < 0.1 * f, "ft_fy {fy} vs {f}");
    assert!((fc - f).abs() < 0.1 * f, "contact {fc} vs {f}");

    // Ringing before contact, from the gauge joint and the servo alone.
    let (_, ring) = mean_std(&window(&log, "ft_fy_n", 0.0, t_contact - 0.005));
    let (_, late) = mean_std(&window(&log, "ft_fy_n", 0.1, t_contact - 0.005));
    println!("free-motion ft_fy std {ring:.4} N (after 0.1 s: {late:.2e} N)");
    assert!(ring > 0.05, "ft_fy std {ring}");
    assert!(late > 0.0, "ft_fy std after 0.1 s {late}");
}

/// The robot description tells plugins the commands are rates; the rate-servo table is refused
/// with torque commands.
#[test]
fn rate_scenes_describe_rate_commands_and_the_servo_table_needs_them() {
    let path = repo_path("scenes/jic/rate_tap.toml");
    let scene = forcelab_scene::load_scene(&path).expect("scene");
    let prepared = prepare(&scene).expect("prepare");
    assert_eq!(prepared.robot.command_kind, CommandKind::JointRate);

    let text = std::fs::read_to_string(&path)
        .expect("scene")
        .replace("command = \"rate\"", "command = \"torque\"")
        .replace(
            "\"../../robots/beam_rig/beam_rig.urdf\"",
            &toml_path(&repo_path("robots/beam_rig/beam_rig.urdf")),
        );
    let dir = TempDir::new("rate_tap_torque");
    let file = dir.write("scene.toml", &text);
    let scene = forcelab_scene::load_scene(&file).expect("scene");
    let err = prepare(&scene).expect_err("refused").to_string();
    assert!(err.contains("rate_servo"), "{err}");
}
