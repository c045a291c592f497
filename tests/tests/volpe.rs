//! Volpe & Khosla §6.3–6.5 and §7 end to end: the `scenes/volpe/` explicit force scenes run
//! through the library, judged on the force-tracking keys of `summary.json` and on the log.
//! Scenes are run as written or with text substitutions (as `velocity_lag.rs` does).

use forcelab_runtime::Summary;
use forcelab_tests::{mean_std, repo_path, run_scene_file, toml_path, Csv, TempDir};
use std::path::PathBuf;

/// Runs `scenes/volpe/<scene>.toml` with each `(from, to)` substitution applied (each must
/// match); returns the summary and the run directory (kept alive by the `TempDir`).
fn run_volpe(scene: &str, label: &str, subs: &[(&str, &str)]) -> (Summary, PathBuf, TempDir) {
    let path = repo_path(&format!("scenes/volpe/{scene}.toml"));
    let mut text = std::fs::read_to_string(&path).expect("scene");
    let urdf = toml_path(&repo_path("robots/dd_arm_ii/dd_arm_ii.urdf"));
    text = text.replace("\"../../robots/dd_arm_ii/dd_arm_ii.urdf\"", &urdf);
    for (from, to) in subs {
        assert!(text.contains(from), "{scene}: no `{from}` to replace");
        text = text.replace(from, to);
    }
    let dir = TempDir::new(label);
    let file = dir.write("scene.toml", &text);
    let out = dir.join("out");
    let report = run_scene_file(&file, &out).unwrap_or_else(|e| panic!("{label}: {e}"));
    assert_eq!(report.summary.status, "ok", "{label}");
    println!(
        "{label}: losses {}, rise {:?}, overshoot {:?}, sse {:?}, rms {:?}, settle {:?}, final {:?}",
        report.summary.contact_losses,
        report.summary.force.rise_time_s,
        report.summary.force.overshoot_rel,
        report.summary.force.steady_state_error_rel,
        report.summary.force.rms_force_error_n,
        report.summary.force.settle_time_s,
        report.summary.force.final_force_n
    );
    (report.summary, out, dir)
}

fn sse(s: &Summary) -> f64 {
    s.force
        .steady_state_error_rel
        .expect("steady_state_error_rel")
}

/// Standard deviation of `force_measured_n` over `from_s ≤ t < to_s`.
fn force_std(log: &Csv, from_s: f64, to_s: f64) -> f64 {
    let (t, f) = (log.col("time_s"), log.col("force_measured_n"));
    let window: Vec<f64> = t
        .iter()
        .zip(&f)
        .filter(|(t, _)| (from_s..to_s).contains(*t))
        .map(|(_, f)| *f)
        .collect();
    mean_std(&window).1
}

/// Fig. 13 against Fig. 14 (§7): integral control (K_fi = 22.5) tracks the 20 N step within
/// 2 % (measured 0.1 %) without losing contact; proportional control (K_fp = 0.5) keeps a large
/// error against the joints' Coulomb friction (measured 43 %; required ≥ 10 % and ≥ 5× the
/// integral's). Raising K_fp from 0.5 to 1.0 raises the overshoot of the 10 N step (measured
/// 0 → 0.94; required an increase of ≥ 0.2). Not asserted: at K_fp = 1.5 and 2.0 the overshoot
/// falls again (0.09, 0) as the arm sticks and slips on that friction.
#[test]
fn integral_tracks_and_proportional_keeps_an_error_and_overshoots_with_gain() {
    let (integral, _, _i) = run_volpe("integral_force", "volpe_integral", &[]);
    assert!(
        sse(&integral).abs() < 0.02,
        "integral sse {}",
        sse(&integral)
    );
    assert_eq!(integral.contact_losses, 0);
    let (p05, _, _a) = run_volpe("proportional_force", "volpe_p05", &[]);
    let (p10, _, _b) = run_volpe(
        "proportional_force",
        "volpe_p10",
        &[("kfp = 0.5", "kfp = 1.0")],
    );
    assert!(
        sse(&p05).abs() > 0.1 && sse(&p05).abs() > 5.0 * sse(&integral).abs(),
        "proportional sse {} vs integral {}",
        sse(&p05),
        sse(&integral)
    );
    let (o05, o10) = (
        p05.force.overshoot_rel.expect("o"),
        p10.force.overshoot_rel.expect("o"),
    );
    assert!(o10 > o05 + 0.2, "overshoot {o05} at K_fp 0.5, {o10} at 1.0");
}

/// Fig. 11 / §6.3: PD control on the a/(s+a)-filtered force with K_fp = 0.5, K_fd = 0.01,
/// K_v = 10, a = 10 rad/s and the sensor noise does not settle. At the contact oscillation
/// (~13 Hz here) the filter lags the force by nearly a quarter cycle, so the filtered force is
/// 180° out of phase with the ideal derivative: the proportional gain acts as a destabilising
/// negative derivative gain. The derivative of the filtered force leads it by a quarter cycle,
/// so it is in phase with the measured force and the derivative gain acts as a proportional
/// gain: more oscillation exactly where the damping was taken away.
///
/// Checked: the force's standard deviation in 1.5–2.0 s and 2.0–2.5 s (after the 20 N step) is
/// above 2 N in both windows and the later one is not smaller than 80 % of the earlier
/// (measured 14.1 N and 14.3 N: not decaying). With the same gains and a = 1000 rad/s (the
/// filter lag gone) the same windows hold under 0.5 N (measured 0.09 N and 0.10 N).
#[test]
fn pd_on_the_lagging_filtered_force_oscillates_without_decaying() {
    let (_, out, _d) = run_volpe("pd_force", "volpe_pd", &[]);
    let log = Csv::log(&out);
    let (early, late) = (force_std(&log, 1.5, 2.0), force_std(&log, 2.0, 2.5));
    println!("a = 10: force std {early:.3} N then {late:.3} N");
    assert!(early > 2.0 && late > 2.0, "{early} {late}");
    assert!(late > 0.8 * early, "decaying: {early} then {late}");
    let fast = [("filter_a_rad_s = 10.0", "filter_a_rad_s = 1000.0")];
    let (_, out, _f) = run_volpe("pd_force", "volpe_pd_fast", &fast);
    let log = Csv::log(&out);
    let (early, late) = (force_std(&log, 1.5, 2.0), force_std(&log, 2.0, 2.5));
    println!("a = 1000: force std {early:.3} N then {late:.3} N");
    assert!(early < 0.5 && late < 0.5, "{early} {late}");
}

/// §6.5 / Fig. 15: at the same 6 mm/s approach, proportional (K_fp = 0.5) and integral
/// (K_fi = 22.5) control bounce off the block (measured 2 contact losses each; required ≥ 1),
/// impact control (negative gain −0.5 for 0.15 s, blend, integral) keeps contact (required 0)
/// and then tracks 10 N (required |sse| < 5 %, measured 1.3 %).
#[test]
fn impact_control_keeps_contact_where_proportional_and_integral_bounce() {
    let (impact, _, _a) = run_volpe("impact_control", "volpe_impact", &[]);
    let (integral, _, _b) = run_volpe("impact_integral", "volpe_impact_integral", &[]);
    let (proportional, _, _c) = run_volpe("impact_proportional", "volpe_impact_p", &[]);
    assert_eq!(impact.contact_losses, 0);
    assert!(integral.contact_losses >= 1, "{}", integral.contact_losses);
    assert!(
        proportional.contact_losses >= 1,
        "{}",
        proportional.contact_losses
    );
    assert!(sse(&impact).abs() < 0.05, "{}", sse(&impact));
}

/// Times (s) at which `ctl_SHybrid` changes, after `from_s`.
fn switch_times(log: &Csv, from_s: f64) -> Vec<f64> {
    let (t, s) = (log.col("time_s"), log.col("ctl_SHybrid"));
    (1..s.len())
        .filter(|&k| s[k] != s[k - 1] && t[k] >= from_s)
        .map(|k| t[k])
        .collect()
}

/// §6.4: with a 1.5 N reference and 0.1 N noise, the 2 N on / 1 N off band switches only on
/// real events, while a single 1.5 N threshold chatters. Counted from `ctl_SHybrid` after
/// 1.0 s (past the first impact at 0.925 s and its bounce, which both cases share): band at
/// most 3 switches (measured 2: the re-contact at 1.38 s and a drift below 1 N at 2.3 s);
/// single threshold at least 8 (measured 14), two of them less than 4 switch periods (27 ms)
/// apart (measured 7 ms).
#[test]
fn hysteresis_band_prevents_chattering_that_a_single_threshold_shows() {
    let (_, out, _a) = run_volpe("hybrid_switching", "volpe_band", &[]);
    let band = switch_times(&Csv::log(&out), 1.0);
    let single = [
        ("switch_on_n = 2.0", "switch_on_n = 1.5"),
        ("switch_off_n = 1.0", "switch_off_n = 1.5"),
    ];
    let (_, out, _b) = run_volpe("hybrid_switching", "volpe_single", &single);
    let single = switch_times(&Csv::log(&out), 1.0);
    println!("band switches {band:?}; single threshold {single:?}");
    assert!(band.len() <= 3, "band chatters: {band:?}");
    assert!(single.len() >= 8, "single threshold: {single:?}");
    let closest = single
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::INFINITY, f64::min);
    assert!(closest < 4.0 / 150.0, "closest switches {closest} s apart");
}
