//! `[timing] springs` (issue 28, item 2), differential: the bundled press and beam scenes run
//! with the springs of their compliant joints explicit where the substep resolves them
//! (`"auto"`, the default) and implicit everywhere (`"implicit"`, Rapier's own treatment, kept as
//! the reference path). Both converge to the same physics; the explicit springs converge faster,
//! and the choice each multibody got is in `manifest.json`.

use forcelab_tests::{held_force_n, read_manifest, run_bundled_variant, Csv, TempDir};

/// Runs the bundled scene `scene` (relative to the repository) with `[timing]` given `substeps`
/// and `springs`, in `dir`; returns the output directory.
fn run_variant(dir: &TempDir, scene: &str, substeps: usize, springs: &str) -> std::path::PathBuf {
    let timing = format!("substeps = {substeps}\nsprings = \"{springs}\"");
    run_bundled_variant(dir, scene, &format!("{substeps}_{springs}"), &timing)
}

fn summary_number(out: &std::path::Path, key: &str) -> f64 {
    forcelab_tests::read_summary(out)[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key} in {}", out.display()))
}

#[test]
fn the_press_holds_its_converged_force_at_the_default_substeps_with_explicit_springs() {
    let dir = TempDir::new("springs_press");
    let scene = "scenes/demo/arm_press.toml";
    let auto4 = held_force_n(&run_variant(&dir, scene, 4, "auto"));
    let auto16 = held_force_n(&run_variant(&dir, scene, 16, "auto"));
    let implicit4 = held_force_n(&run_variant(&dir, scene, 4, "implicit"));
    let implicit16 = held_force_n(&run_variant(&dir, scene, 16, "implicit"));
    println!("held force: auto {auto4:.4} / {auto16:.4} N, implicit {implicit4:.4} / {implicit16:.4} N at 4 / 16 substeps");
    // Measured: 28.816 / 28.832 N (auto), 29.997 / 29.131 N (implicit), 28.829 N at 64 (auto).
    assert!(
        (auto4 - auto16).abs() < 0.05,
        "explicit springs at 4 substeps: {auto4} N against {auto16} N at 16"
    );
    // The implicit springs converge to the same force, first order: their error falls about
    // fourfold from 4 to 16 substeps.
    let (e4, e16) = (implicit4 - auto16, implicit16 - auto16);
    assert!(e4 > 0.5 && e16 > 0.0, "implicit errors {e4} N, {e16} N");
    assert!(
        (3.0..5.0).contains(&(e4 / e16)),
        "implicit springs' error ratio 4→16 substeps: {}",
        e4 / e16
    );
    let manifest = read_manifest(&dir.join("4_auto"));
    let treatments: Vec<(&str, &str)> = manifest["spring_treatment"]
        .as_array()
        .expect("spring_treatment")
        .iter()
        .map(|t| {
            (
                t["name"].as_str().unwrap_or(""),
                t["treatment"].as_str().unwrap_or(""),
            )
        })
        .collect();
    assert_eq!(
        treatments,
        [("robot", "explicit"), ("environment", "explicit")]
    );
    assert_eq!(
        read_manifest(&dir.join("4_implicit"))["spring_treatment"][0]["treatment"],
        "implicit"
    );
}

#[test]
fn the_beam_s_impact_peak_converges_faster_with_explicit_springs() {
    let dir = TempDir::new("springs_beam");
    let scene = "scenes/jic/rate_tap.toml";
    let peak = |substeps, springs| {
        summary_number(
            &run_variant(&dir, scene, substeps, springs),
            "peak_contact_force_n",
        )
    };
    let reference = peak(32, "auto");
    let auto4 = peak(4, "auto");
    let implicit4 = peak(4, "implicit");
    let implicit32 = peak(32, "implicit");
    println!("peak: auto {auto4:.3} / {reference:.3} N, implicit {implicit4:.3} / {implicit32:.3} N at 4 / 32 substeps");
    // Measured: 57.085 / 56.99 N (auto), 58.70 / 57.1 N (implicit).
    assert!(
        (auto4 - reference).abs() < 0.005 * reference,
        "auto at 4 substeps: {auto4} N against {reference} N"
    );
    assert!(
        (implicit32 - reference).abs() < 0.01 * reference,
        "the two treatments converge to one peak: {implicit32} N against {reference} N"
    );
    assert!(
        (implicit4 - reference).abs() > 3.0 * (auto4 - reference).abs(),
        "implicit at 4 substeps: {implicit4} N, auto {auto4} N, reference {reference} N"
    );
}

#[test]
fn the_free_fall_has_no_springs_and_is_unchanged() {
    // No sensor joint, no environment: no multibody with springs, nothing to choose.
    let dir = TempDir::new("springs_free");
    let out = run_variant(&dir, "bench/plant_speed/free_motion.toml", 4, "auto");
    let reference = run_variant(&dir, "bench/plant_speed/free_motion.toml", 4, "implicit");
    assert_eq!(
        read_manifest(&out)["spring_treatment"],
        serde_json::json!([])
    );
    let (a, b) = (Csv::log(&out), Csv::log(&reference));
    for name in a.names_with_prefix("q_") {
        assert_eq!(a.col(&name), b.col(&name), "{name}");
    }
}
