//! The sample plugins, loaded from disk by name, on real scenes, with physical checks:
//! - `joint_pd` on the demo scenes: `arm_press` (touchdown with at most two bounces, a contact force
//!   inside the band the PD torque and the joint and contact friction allow) and `beam_tap`
//!   (presses the block with kp·(q_ref − q_contact)/L and stays there);
//! - `torque_playback` replaying the `tau_applied` columns of a `joint_pd` run (the way to
//!   replay recorded torques) reproduces the trajectory;
//! - `c_joint_pd` (plain C) holds the beam rig at its initial pose after a velocity kick.

use forcelab_model::{load_urdf, Dynamics, LoadOptions};
use forcelab_tests::{
    beam_scene, max_abs_diff, read_manifest, read_summary, repo_path, run_scene_file, Csv, TempDir,
};

/// Mean of the last `fraction` of a series.
fn tail_mean(values: &[f64], fraction: f64) -> f64 {
    let start = values.len() - ((values.len() as f64 * fraction) as usize).max(1);
    let tail = &values[start..];
    tail.iter().sum::<f64>() / tail.len() as f64
}

fn assert_loaded_from_disk(out: &std::path::Path, plugin: &str) {
    let m = read_manifest(out);
    let path = m["plugin_path"].as_str().expect("plugin_path");
    assert!(
        path.ends_with(&forcelab_tests::plugin_file(plugin)),
        "manifest plugin_path {path} is not {plugin}'s library"
    );
    assert_eq!(m["plugin_name"], plugin, "descriptor name");
}

#[test]
fn joint_pd_arm_press_touches_down_and_presses_within_the_friction_band() {
    let dir = TempDir::new("arm_press");
    let report = run_scene_file(&repo_path("scenes/demo/arm_press.toml"), dir.path())
        .unwrap_or_else(|e| panic!("arm_press: {e}"));
    assert_loaded_from_disk(dir.path(), "joint_pd");
    let s = &report.summary;
    assert_eq!(s.status, "ok");
    // Joint PD is no impact controller: a ~40 kg apparent mass at ~1 cm/s on a 3.9e6 N/m
    // series stiffness (sensor + block) with little damping rebounds once or twice (the
    // problem Volpe & Khosla's impact controller addresses), then stays in contact.
    assert!(
        s.contact_losses <= 2,
        "at most a couple of touchdown bounces, got {}",
        s.contact_losses
    );
    let first = s
        .first_contact_time_s
        .expect("the tool must reach the block");
    // The setpoint ramp (0.1 s → 1.5 s) brings the tool 10 mm down; contact comes during it.
    assert!((0.1..=1.6).contains(&first), "first contact at {first} s");
    // Bounded impact: v·sqrt(k·M) ≈ 0.01 m/s · sqrt(3.9e6 N/m · 40 kg) ≈ 125 N; allow 2.5×.
    assert!(
        s.peak_contact_force_n > 0.0 && s.peak_contact_force_n < 300.0,
        "peak {} N",
        s.peak_contact_force_n
    );

    let log = Csv::log(dir.path());
    let force = tail_mean(&log.col("true_contact_force_n"), 0.2);
    let in_contact = log.col("true_in_contact");
    let n = in_contact.len();
    assert!(
        in_contact[n - n / 5..].iter().all(|c| *c == 1.0),
        "contact must hold to the end"
    );

    // The band. Gravity compensation uses the true model, so about the j2 axis the distal arm
    // balances τ2 = kp2·(q_ref2 − q2) against joint friction |f2| ≤ 8 N·m (URDF) and the
    // moment of the contact force (Fx, 0, Fz) at the tool, |Fx| ≤ μ·Fz (μ = 0.3):
    // |τ2| ∓ f2 = Fz·(r_x ± μ·|r_z|), r = contact point − j2 axis. So
    // Fz ∈ [(|τ2| − f2)/(r_x + μ|r_z|), (|τ2| + f2)/(r_x − μ|r_z|)], with 10 % margin for the
    // tool's tilt and the other joints' small errors.
    let q2 = tail_mean(&log.col("q_j2_rad"), 0.2);
    let q_ref2 = 0.3265;
    let tau2 = (4000.0 * (q_ref2 - q2)).abs();
    let model = load_urdf(
        &repo_path("robots/dd_arm_ii/dd_arm_ii.urdf"),
        &LoadOptions::default(),
    )
    .expect("URDF")
    .model;
    let q: Vec<f64> = ["j1", "j2", "j3", "j4", "j5", "j6"]
        .iter()
        .map(|j| tail_mean(&log.col(&format!("q_{j}_rad")), 0.2))
        .collect();
    let mut dynamics = Dynamics::new(&model);
    let poses = dynamics.link_poses(&model, &q).to_vec();
    let tcp = poses[model.link_index("tcp").expect("tcp")]
        .translation
        .vector;
    let j2 = poses[model.link_index("link2").expect("link2")]
        .translation
        .vector;
    let (rx, rz) = (tcp.x - j2.x, (tcp.z - j2.z).abs());
    let (mu, f2) = (0.3, 8.0);
    let low = (tau2 - f2) / (rx + mu * rz) * 0.9;
    let high = (tau2 + f2) / (rx - mu * rz) * 1.1;
    println!("arm_press: final contact force {force:.3} N, band [{low:.3}, {high:.3}] N (τ2 = {tau2:.3} N·m, r = ({rx:.3}, {rz:.3}) m), first contact {first:.4} s, peak {:.2} N", s.peak_contact_force_n);
    assert!(
        force > 0.0 && (low..=high).contains(&force),
        "final contact force {force} N outside [{low}, {high}] N"
    );
}

#[test]
fn joint_pd_beam_tap_presses_with_the_pd_force_and_stays() {
    let dir = TempDir::new("beam_tap");
    let report = run_scene_file(&repo_path("scenes/demo/beam_tap.toml"), dir.path())
        .unwrap_or_else(|e| panic!("beam_tap: {e}"));
    assert_loaded_from_disk(dir.path(), "joint_pd");
    assert!(
        report.summary.first_contact_time_s.is_some(),
        "the beam must reach the block"
    );
    let log = Csv::log(dir.path());
    let t = log.col("time_s");
    let last = |name: &str| -> Vec<f64> {
        log.col(name)
            .iter()
            .zip(&t)
            .filter(|(_, t)| **t >= 1.5)
            .map(|(v, _)| *v)
            .collect()
    };
    // Static balance about the pivot: the tip force on the face is kp·(q_ref − q)/L. With the
    // tip touching at q_contact = 0 (URDF), kp = 20 N·m/rad, q_ref = 0.05 rad, L = 0.40 m:
    // 2.5 N. The beam can only go past q_contact by the series compliance of the gauge
    // (2.8e4 N/m) and the block (2e6 N/m): 2.5 N / 2.76e4 N/m / 0.4 m = 2.3e-4 rad.
    let (kp, q_ref, l) = (20.0, 0.05, 0.40);
    let nominal = kp * q_ref / l;
    let compliance_rad = nominal / (1.0 / (1.0 / 2.8e4 + 1.0 / 2.0e6)) / l;
    let force = last("true_contact_force_n");
    let measured = last("force_measured_n");
    let q = last("q_beam_joint_rad");
    let mean_force = force.iter().sum::<f64>() / force.len() as f64;
    let q_max = q.iter().fold(f64::MIN, |m, v| m.max(*v));
    println!(
        "beam_tap, t ≥ 1.5 s: contact force mean {mean_force:.4} N (nominal {nominal} N), sensor {:.4} N, q max {q_max:.5} rad (compliance allows {compliance_rad:.2e})",
        tail_mean(&measured, 1.0)
    );
    // Stays: the beam must not sink into the block beyond 3× the series compliance.
    assert!(q_max < 3.0 * compliance_rad, "the beam goes {q_max:.5} rad past the face (allowed {:.2e} rad): the tip sinks into the block", 3.0 * compliance_rad);
    // Force band: from kp·(q_ref − q_max_allowed)/L to the nominal, 5 % margin each way.
    let low = kp * (q_ref - 3.0 * compliance_rad) / l * 0.95;
    let high = nominal * 1.05;
    assert!(
        force.iter().all(|f| (low..=high).contains(f)),
        "contact force leaves [{low:.3}, {high:.3}] N: {:.4}..{:.4}",
        force.iter().fold(f64::MAX, |m, v| m.min(*v)),
        force.iter().fold(f64::MIN, |m, v| m.max(*v))
    );
    // The F/T sensor reads the same force (the tip mass is at rest): 2 %.
    assert!(
        (tail_mean(&measured, 1.0) - mean_force).abs() < 0.02 * nominal,
        "sensor vs contact force"
    );
}

#[test]
fn torque_playback_replays_the_torques_of_a_joint_pd_run() {
    let dir = TempDir::new("playback");
    // A pendulum-like swing of the beam rig in free space under joint PD.
    let record = dir.write(
        "record.toml",
        &beam_scene(
            "record",
            0.8,
            -0.5,
            r#"[controller]
plugin = "joint_pd"

[controller.params]
kp_nm_rad = 20.0
kd_nm_s_rad = 0.5

[references.q_beam_joint]
profile = "sine"
offset = -0.5
amplitude = 0.4
frequency_hz = 2.0"#,
        ),
    );
    let out1 = dir.join("out_pd");
    run_scene_file(&record, &out1).unwrap_or_else(|e| panic!("record: {e}"));
    let pd = Csv::log(&out1);
    // The recorded applied torques become the table: header time_s,<joint>.
    let mut table = String::from("time_s,beam_joint\n");
    for (t, tau) in pd
        .col("time_s")
        .iter()
        .zip(pd.col("tau_applied_beam_joint_nm"))
    {
        table.push_str(&format!("{t},{tau}\n"));
    }
    dir.write("torques.csv", &table);
    let replay = dir.write(
        "replay.toml",
        &beam_scene(
            "replay",
            0.8,
            -0.5,
            r#"[controller]
plugin = "torque_playback"

[controller.params]
table_path = "torques.csv"
interpolation = "zoh""#,
        ),
    );
    let out2 = dir.join("out_replay");
    run_scene_file(&replay, &out2).unwrap_or_else(|e| panic!("replay: {e}"));
    assert_loaded_from_disk(&out2, "torque_playback");
    let tp = Csv::log(&out2);
    let swing = max_abs_diff(&pd.col("q_beam_joint_rad"), &vec![-0.5; pd.rows.len()]);
    assert!(
        swing > 0.1,
        "the recorded motion must be a real swing: {swing} rad"
    );
    let dq = max_abs_diff(&pd.col("q_beam_joint_rad"), &tp.col("q_beam_joint_rad"));
    let dqd = max_abs_diff(
        &pd.col("true_qd_beam_joint_rad_s"),
        &tp.col("true_qd_beam_joint_rad_s"),
    );
    let dtau = max_abs_diff(
        &pd.col("tau_applied_beam_joint_nm"),
        &tp.col("tau_applied_beam_joint_nm"),
    );
    println!("playback: swing {swing:.3} rad, max |Δq| {dq:.3e} rad, max |Δq̇| {dqd:.3e} rad/s, max |Δτ| {dtau:.3e} N·m");
    // Tolerance: the table holds the shortest round-trip decimals of the torques and the
    // zero-order hold samples row k at tick k, so the replay applies the same torques to the
    // same deterministic plant: expected exactly 0; 1e-12 rad allows for nothing but rounding.
    assert!(dtau <= 1e-12, "replayed torques differ by {dtau} N·m");
    assert!(
        dq <= 1e-12 && dqd <= 1e-9,
        "trajectories differ: {dq} rad, {dqd} rad/s"
    );
}

#[test]
fn c_joint_pd_holds_the_beam_rig_at_its_initial_pose() {
    let dir = TempDir::new("c_joint_pd");
    let q0 = -0.3;
    let mut text = beam_scene(
        "c_hold",
        1.0,
        q0,
        r#"[controller]
plugin = "c_joint_pd"

[controller.params]
kp = 20.0
kd = 1.0"#,
    );
    // A kick: 0.5 rad/s at t = 0, which the PD must absorb and undo.
    text = text.replace(
        "[robot.initial_q]",
        "[robot.initial_qd]\nbeam_joint = 0.5\n\n[robot.initial_q]",
    );
    let scene = dir.write("c_hold.toml", &text);
    run_scene_file(&scene, &dir.join("out")).unwrap_or_else(|e| panic!("c_joint_pd: {e}"));
    assert_loaded_from_disk(&dir.join("out"), "c_joint_pd");
    let log = Csv::log(&dir.join("out"));
    let q = log.col("q_beam_joint_rad");
    let excursion = q.iter().map(|v| (v - q0).abs()).fold(0.0, f64::max);
    let final_error = (q[q.len() - 1] - q0).abs();
    println!("c_joint_pd: max excursion {excursion:.4} rad, final error {final_error:.2e} rad");
    // J = 0.04 kg·m², kp = 20, kd = 1: ωn = 22.4 rad/s, ζ = 0.56; the kick of 0.5 rad/s gives
    // an excursion of about 0.5/ωn·e^(−ζ·…) ≈ 0.015 rad; 0.03 rad bound. After 1 s (≈ 12
    // time constants 1/(ζωn)) the error is below 1e-4 rad; 1e-3 rad bound.
    assert!(
        excursion > 1e-3 && excursion < 0.03,
        "excursion {excursion} rad"
    );
    assert!(
        final_error < 1e-3,
        "not back at the initial pose: {final_error} rad"
    );
    assert_eq!(
        log.col("ctl_q_err_0_rad").len(),
        q.len(),
        "the C plugin's channel is logged"
    );
    let s = read_summary(&dir.join("out"));
    assert_eq!(s["status"], "ok");
}
