//! `[timing] impact_substeps` (issue 28): the bundled press (`arm_press`, the DD Arm II pressing
//! the aluminium block through its sensor joint under joint PD, real plugin) at 1 substep, with
//! and without 4 substeps around the impact. The impact and the stick after it then come out as
//! with 4 substeps everywhere, at a fraction of the steps refined; `manifest.json` and
//! `summary.json` say so; without the key nothing changes.

use forcelab_tests::{
    forcelab_run, held_force_n, read_manifest, read_summary, run_bundled_variant, TempDir,
};

const PRESS: &str = "scenes/demo/arm_press.toml";

/// The number at `key` of `json` (a run's summary or manifest).
fn number(json: &serde_json::Value, key: &str) -> f64 {
    json[key]
        .as_f64()
        .unwrap_or_else(|| panic!("no number `{key}`"))
}

fn peak_n(out: &std::path::Path) -> f64 {
    number(&read_summary(out), "peak_contact_force_n")
}

#[test]
fn the_press_at_one_substep_with_four_around_the_impact_holds_the_four_substep_force() {
    let dir = TempDir::new("impact_substeps");
    let coarse = run_bundled_variant(&dir, PRESS, "coarse", "substeps = 1");
    let refined = run_bundled_variant(&dir, PRESS, "refined", "substeps = 1\nimpact_substeps = 4");
    let fine = run_bundled_variant(&dir, PRESS, "fine", "substeps = 4");
    let (f1, fr, f4) = (
        held_force_n(&coarse),
        held_force_n(&refined),
        held_force_n(&fine),
    );
    let (p1, pr, p4) = (peak_n(&coarse), peak_n(&refined), peak_n(&fine));
    println!("held force: {f1:.4} N at 1 substep, {fr:.4} N with 4 around the impact, {f4:.4} N at 4; peaks {p1:.4} / {pr:.4} / {p4:.4} N");
    // Measured: 28.324, 28.885 and 28.816 N (28.832 N at 32 substeps); peaks 118.301,
    // 118.203 and 118.203 N.
    assert!(
        (fr - f4).abs() < 0.1 && (f1 - f4).abs() > 0.3,
        "held force {fr} N with impact substeps, {f1} N without, {f4} N at 4 substeps"
    );
    assert!(
        (pr - p4).abs() < 0.005 && (p1 - p4).abs() > 0.05,
        "peak {pr} N with impact substeps, {p1} N without, {p4} N at 4 substeps"
    );
    // The refined steps: the step before each onset and the 0.1 s window after it; the press
    // bounces once (an onset at step 14205, the contact lost at 14321, a new onset at 14517),
    // so the two windows overlap: 1 + 312 + 1 + 1020 = 1334 steps at most.
    let summary = read_summary(&refined);
    assert_eq!(summary["contact_losses"], 1);
    let refined_steps = summary["impact_refined_steps"].as_u64().expect("count");
    let window_steps = (0.1 / number(&read_manifest(&refined), "physics_dt_s")).round() as u64;
    assert!(
        (window_steps..2 * window_steps + 2).contains(&refined_steps),
        "{refined_steps} refined steps for two onsets with a {window_steps}-step window"
    );
    // The CLI says so, and its log is the library's.
    let cli = dir.join("refined_cli");
    let (code, stdout, stderr) = forcelab_run(&dir.join("refined.toml"), &cli);
    assert_eq!(code, Some(0), "{stderr}");
    let line = format!("impact substeps: {refined_steps} of 25500 physics steps refined");
    assert!(
        stdout.contains(&line) || stderr.contains(&line),
        "{stdout}{stderr}"
    );
    let log = |out: &std::path::Path| std::fs::read(out.join("log.csv")).expect("log.csv");
    assert!(log(&cli) == log(&refined), "CLI and library logs differ");
    let manifest = read_manifest(&refined);
    assert_eq!(manifest["impact_substeps"], 4);
    assert_eq!(manifest["impact_window_s"], 0.1);
    let off = read_manifest(&coarse);
    assert!(off["impact_substeps"].is_null() && off["impact_window_s"].is_null());
    assert!(read_summary(&coarse)["impact_refined_steps"].is_null());
}

#[test]
fn impact_substeps_no_more_than_the_substeps_change_nothing() {
    let dir = TempDir::new("impact_substeps_noop");
    let plain = run_bundled_variant(&dir, PRESS, "plain", "substeps = 2");
    let same = run_bundled_variant(
        &dir,
        PRESS,
        "same",
        "substeps = 2\nimpact_substeps = 2\nimpact_window_s = 0.5",
    );
    let log = |out: &std::path::Path| std::fs::read(out.join("log.csv")).expect("log.csv");
    assert!(log(&plain) == log(&same), "the logs differ");
}
