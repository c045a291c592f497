//! The Jump Impact Controller (`jic` plugin) in the nominal simulation of Chiu & Lee Fig. 6:
//! `scenes/jic/nominal_sim.toml` swings the beam from −90° onto the block at 0 under the rate
//! servo, sampled at T = 18 ms, f_d = 4 N.
//!
//! Measured (8 s run): first contact at 1.97 s, impact peak 76.9 N at physics resolution with
//! one contact loss (bounce), then a slow first-order-like decay (time constant ≈ 1 s) onto
//! 4 N: `final_force_n` 4.045 N; the last 20 % of the gauge force averages within 2 % of 4 N.
//! The asserted tolerance is ±10 %.

use forcelab_tests::{
    mean_std, plugin_file, profile_dir, read_summary, repo_path, run_scene_file, Csv, TempDir,
};

const F_D: f64 = 4.0;

#[test]
fn nominal_sim_makes_contact_and_regulates_the_commanded_force() {
    let so = profile_dir().join(plugin_file("jic"));
    assert!(
        so.is_file(),
        "missing {}: run `cargo build --release --workspace`",
        so.display()
    );
    let dir = TempDir::new("jic_nominal");
    let out = dir.join("out");
    let report = run_scene_file(&repo_path("scenes/jic/nominal_sim.toml"), &out)
        .unwrap_or_else(|e| panic!("nominal_sim: {e}"));
    assert_eq!(report.summary.status, "ok");
    let log = Csv::log(&out);
    let t = log.col("time_s");
    let contact = log.col("true_in_contact");
    let regime = log.col("ctl_regime");
    let fy = log.col("ft_fy_n");
    let t_end = *t.last().expect("log rows");
    assert!(
        contact.iter().any(|&c| c > 0.5),
        "the beam never reaches the block"
    );
    // The regime is in contact (1) over the whole last 20 %, and was free (0) at the start.
    assert_eq!(regime[0], 0.0);
    let last: Vec<usize> = (0..t.len()).filter(|&k| t[k] >= 0.8 * t_end).collect();
    assert!(!last.is_empty());
    assert!(last.iter().all(|&k| regime[k] == 1.0 && contact[k] > 0.5));
    let (mean, std) = mean_std(&last.iter().map(|&k| fy[k]).collect::<Vec<_>>());
    println!("last 20 %: ft_fy {mean:.4} ± {std:.4} N (f_d {F_D} N)");
    assert!((mean - F_D).abs() < 0.10 * F_D, "mean force {mean} N");
    let summary = read_summary(&out);
    let final_force = summary["final_force_n"].as_f64().expect("final_force_n");
    assert!(
        (final_force - F_D).abs() < 0.10 * F_D,
        "final_force_n {final_force}"
    );
}
