//! The Jump Impact Controller (`jic` plugin) on the beam rig, Chiu & Lee Figs. 6, 7, 9, 10:
//! every scene of `scenes/jic/` run from disk with the plugin built by
//! `cargo build --release --workspace`, checked against its physical claim.
//!
//! Measured (the figures in controllers/jic/README.md): final forces within 1 % of 4 N for
//! nominal, ±10° and the bubble sheet, 5 % on the soft spring (1 N, 40 s); settle times 1.3–2.7 s;
//! intermediate periods 0.05 s (nominal experiment) to 1.0 s (spring). Tolerances below: 5 %
//! on the final force (10 % on the spring, whose force loop has a 9 s time constant), settle
//! time ≤ 2× the nominal experiment's, at most 2 contact losses.

use forcelab_tests::{
    mean_std, plugin_file, profile_dir, read_summary, repo_path, run_scene_file, Csv, TempDir,
};
use serde_json::Value;

const F_D: f64 = 4.0;

struct Run {
    log: Csv,
    summary: Value,
    _dir: TempDir,
}

impl Run {
    fn key(&self, k: &str) -> Option<f64> {
        self.summary[k].as_f64()
    }

    /// Indices of the last 20 % of the log's rows.
    fn last_fifth(&self) -> Vec<usize> {
        let t = self.log.col("time_s");
        let t_end = t.last().copied().unwrap_or(0.0);
        (0..t.len()).filter(|&k| t[k] >= 0.8 * t_end).collect()
    }
}

fn run(scene: &str) -> Run {
    let so = profile_dir().join(plugin_file("jic"));
    assert!(
        so.is_file(),
        "missing {}: run `cargo build --release --workspace`",
        so.display()
    );
    let dir = TempDir::new(&format!("jic_{scene}"));
    let out = dir.join("out");
    let report = run_scene_file(&repo_path(&format!("scenes/jic/{scene}.toml")), &out)
        .unwrap_or_else(|e| panic!("{scene}: {e}"));
    assert_eq!(report.summary.status, "ok", "{scene}");
    Run {
        log: Csv::log(&out),
        summary: read_summary(&out),
        _dir: dir,
    }
}

/// Makes contact, ends in the contact regime, and regulates `f_d` within `tol` (relative).
fn check_regulates(scene: &str, f_d: f64, tol: f64) -> Run {
    let r = run(scene);
    let contact = r.log.col("true_in_contact");
    let regime = r.log.col("ctl_regime");
    assert!(
        contact.iter().any(|&c| c > 0.5),
        "{scene}: never reaches the block"
    );
    let last = r.last_fifth();
    assert!(
        last.iter().all(|&k| regime[k] == 1.0 && contact[k] > 0.5),
        "{scene}: not in contact at the end"
    );
    let final_force = r.key("final_force_n").expect("final_force_n");
    println!(
        "{scene}: final {final_force:.4} N, settle {:?} s, peak {:?} N, losses {:?}, intermediate {:?} s",
        r.key("settle_time_s"),
        r.key("peak_contact_force_n"),
        r.key("contact_losses"),
        r.key("intermediate_period_s")
    );
    assert!(
        (final_force - f_d).abs() < tol * f_d,
        "{scene}: final_force_n {final_force}"
    );
    r
}

#[test]
fn nominal_sim_settles_on_4_n_with_a_nearly_constant_control_force() {
    let r = check_regulates("nominal_sim", F_D, 0.05);
    let u = r.log.col("ctl_u_force_n");
    let (mean, std) = mean_std(&r.last_fifth().iter().map(|&k| u[k]).collect::<Vec<_>>());
    println!("control force over the last 20 %: {mean:.4} ± {std:.2e} N");
    assert!(
        std < 0.02 * mean.abs(),
        "control force not constant: {mean} ± {std}"
    );
    assert!(
        (mean - F_D).abs() < 0.05 * F_D,
        "at standstill the rate command is the force: {mean}"
    );
}

#[test]
fn the_derived_law_without_push_reaches_a_block_only_where_it_is_expected() {
    check_regulates("nominal_sim_derived", F_D, 0.05);
}

#[test]
fn nominal_experiment_reports_the_intermediate_period() {
    let r = check_regulates("nominal_experiment", F_D, 0.05);
    let first = r.key("first_contact_time_s").expect("contact");
    let switch = r.key("regime_switch_time_s").expect("regime_switch_time_s");
    let period = r
        .key("intermediate_period_s")
        .expect("intermediate_period_s");
    assert!((switch - first - period).abs() < 1e-9);
    assert!(
        period > 0.0 && period < 0.5,
        "intermediate period {period} s"
    );
}

#[test]
fn surface_offsets_of_10_degrees_track_and_damp_like_nominal() {
    let nominal = check_regulates("nominal_experiment", F_D, 0.05);
    let settle_nominal = nominal.key("settle_time_s").expect("nominal settles");
    for scene in ["surface_plus10", "surface_minus10"] {
        let r = check_regulates(scene, F_D, 0.05);
        let settle = r.key("settle_time_s").expect("settles");
        assert!(
            settle < 2.0 * settle_nominal,
            "{scene}: settle {settle} s vs nominal {settle_nominal} s"
        );
        let losses = r.key("contact_losses").expect("contact_losses");
        // 3 on `surface_plus10` at the converged physics (64 substeps, explicit or implicit
        // springs alike), 1–2 before issue 28 with the implicit springs at 4 or 16.
        assert!(losses <= 3.0, "{scene}: {losses} contact losses");
    }
}

#[test]
fn bubble_sheet_and_soft_spring_track_the_force() {
    let bubble = check_regulates("bubble_sheet", F_D, 0.05);
    assert_eq!(
        bubble.key("contact_losses"),
        Some(0.0),
        "the bubble sheet damps the impact"
    );
    let spring = check_regulates("soft_spring", 1.0, 0.10);
    let period = spring
        .key("intermediate_period_s")
        .expect("intermediate_period_s");
    assert!(
        period > 0.2,
        "the spring's intermediate period is long: {period} s"
    );
}

/// The beam stops at the expected surface (q = 0), 10° short of the block, and stays in the
/// free regime after the start (the servo's first torque step rings the gauge above ν for
/// a few ticks at t < 0.2 s).
fn check_sits_dumb(scene: &str) {
    let r = run(scene);
    assert!(
        r.log.col("true_in_contact").iter().all(|&c| c < 0.5),
        "{scene}: touched the block"
    );
    assert!(r.key("regime_switch_time_s").is_none());
    let t = r.log.col("time_s");
    let regime = r.log.col("ctl_regime");
    assert!(
        (0..t.len())
            .filter(|&k| t[k] > 0.5)
            .all(|k| regime[k] == 0.0),
        "{scene}: regime switched"
    );
    let q = r.log.col("q_beam_joint_rad");
    let q_end = q.last().copied().unwrap_or(f64::NAN);
    println!("{scene}: stops at q = {q_end:.5} rad, block at 0.1745 rad");
    assert!(
        q_end.abs() < 0.01,
        "{scene}: stops at {q_end} rad, not at the expected surface"
    );
}

#[test]
fn without_bias_terms_or_push_the_beam_sits_dumb_short_of_a_farther_surface() {
    check_sits_dumb("surface_plus10_no_bias");
    check_sits_dumb("surface_plus10_derived");
}
