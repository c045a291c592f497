//! `[timing] coriolis` reaches Rapier: the DD Arm II swinging under joint PD (velocities large
//! enough for the Coriolis and gyroscopic forces to matter) runs differently with
//! `"explicit"` (the default), `"midpoint"` and `"semi_implicit"`; they converge towards each
//! other as the substeps shrink; `manifest.json` records the treatment; an unknown value is a
//! scene error at its line.

use forcelab_tests::{
    dd_arm_hold_scene, forcelab_check, forcelab_run, max_abs_diff, read_manifest, Csv, TempDir,
};

const SWING: &str = "[robot.initial_qd]\nj1 = 1.5\nj4 = 4.0\nj6 = 6.0\n";

/// Runs the swing with `coriolis` (None: the default) at `substeps`; returns every true joint
/// velocity of the log, row after row.
fn run(dir: &TempDir, coriolis: Option<&str>, substeps: u32) -> Vec<f64> {
    let name = format!("{}_{substeps}", coriolis.unwrap_or("default"));
    let timing = match coriolis {
        Some(c) => format!("control_rate_hz = 300.0\nsubsteps = {substeps}\ncoriolis = \"{c}\""),
        None => format!("control_rate_hz = 300.0\nsubsteps = {substeps}"),
    };
    let text = dd_arm_hold_scene(&name, 0.3, 300.0, &[("j2", 0.35), ("j3", -1.92)], SWING)
        .replace("control_rate_hz = 300.0", &timing);
    let scene = dir.write(&format!("{name}.toml"), &text);
    let out = dir.join(&format!("out_{name}"));
    let (code, _, stderr) = forcelab_run(&scene, &out);
    assert_eq!(code, Some(0), "{stderr}");
    let manifest = read_manifest(&out);
    assert_eq!(manifest["coriolis"], coriolis.unwrap_or("explicit"));
    let log = Csv::log(&out);
    let columns: Vec<usize> = (1..=6)
        .map(|j| log.index(&format!("true_qd_j{j}_rad_s")))
        .collect();
    log.rows
        .iter()
        .flat_map(|r| columns.iter().map(|&c| r[c]).collect::<Vec<_>>())
        .collect()
}

#[test]
fn the_treatments_differ_and_converge_to_each_other() {
    let dir = TempDir::new("coriolis");
    let default = run(&dir, None, 4);
    let explicit_4 = run(&dir, Some("explicit"), 4);
    assert_eq!(
        max_abs_diff(&default, &explicit_4),
        0.0,
        "the default is explicit"
    );
    let midpoint_4 = run(&dir, Some("midpoint"), 4);
    let semi_4 = run(&dir, Some("semi_implicit"), 4);
    let explicit_16 = run(&dir, Some("explicit"), 16);
    let semi_16 = run(&dir, Some("semi_implicit"), 16);
    let gap_4 = max_abs_diff(&explicit_4, &semi_4);
    let gap_16 = max_abs_diff(&explicit_16, &semi_16);
    eprintln!(
        "max |Δq̇| explicit − semi-implicit: {gap_4:.3e} rad/s at 4 substeps, {gap_16:.3e} at 16"
    );
    assert!(
        gap_4 > 1e-9,
        "the treatment does not reach the plant: {gap_4}"
    );
    // First order in the substep: a quarter of the substep, about a quarter of the gap.
    assert!(
        gap_16 < 0.5 * gap_4,
        "no convergence: {gap_4:.3e} at 4 substeps, {gap_16:.3e} at 16"
    );
    // Midpoint against explicit: the staggering of the logged velocities (h/2·q̈) and the
    // explicit step's first-order error, both shrinking with the substep.
    let midpoint_16 = run(&dir, Some("midpoint"), 16);
    let staggered_4 = max_abs_diff(&midpoint_4, &explicit_4);
    let staggered_16 = max_abs_diff(&midpoint_16, &explicit_16);
    eprintln!("max |Δq̇| midpoint − explicit: {staggered_4:.3e} rad/s at 4 substeps, {staggered_16:.3e} at 16");
    assert!(
        staggered_4 > 1e-9 && staggered_16 < 0.5 * staggered_4,
        "midpoint against explicit: {staggered_4:.3e} at 4 substeps, {staggered_16:.3e} at 16"
    );
}

#[test]
fn an_unknown_treatment_is_a_scene_error_at_its_line() {
    let dir = TempDir::new("coriolis_bad");
    let text = dd_arm_hold_scene("bad", 0.1, 300.0, &[("j2", 0.35)], "").replace(
        "control_rate_hz = 300.0",
        "control_rate_hz = 300.0\ncoriolis = \"implicit\"",
    );
    let line = text
        .lines()
        .position(|l| l.starts_with("coriolis"))
        .expect("coriolis line")
        + 1;
    let scene = dir.write("bad.toml", &text);
    let (code, _, stderr) = forcelab_check(&scene);
    assert_ne!(code, Some(0), "{stderr}");
    assert!(stderr.contains(&format!("bad.toml:{line}")), "{stderr}");
    assert!(stderr.contains("timing.coriolis"), "{stderr}");
    assert!(stderr.contains("semi_implicit"), "{stderr}");
}
