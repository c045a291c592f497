//! Declared parameters (ABI 1.2) end to end, through the built `forcelab` binary and the
//! `joint_pd` plugin on disk: the host checks `[controller.params]` against the plugin's table
//! before create, so a typo, a wrong kind or an out-of-range value is a scene error at the
//! key's line (and nothing runs), and a parameter the scene leaves out gets its declared default.

use forcelab_tests::{
    beam_scene, forcelab_check, forcelab_run, max_abs_diff, run_scene_file, Csv, TempDir,
};

/// joint_pd's declared default of `kp_nm_rad`, N·m/rad (`controllers/README.md`).
const DEFAULT_KP_NM_RAD: f64 = 200.0;

/// The beam rig under `joint_pd` with `params`, tracking a 2 Hz sine of 0.4 rad amplitude.
fn joint_pd_scene(params: &str) -> String {
    beam_scene(
        "declared",
        0.5,
        -0.5,
        &format!(
            r#"[controller]
plugin = "joint_pd"

[controller.params]
{params}

[references.q_beam_joint]
profile = "sine"
offset = -0.5
amplitude = 0.4
frequency_hz = 2.0"#
        ),
    )
}

/// The 1-based line of the first line of `text` that sets `key`.
fn line_of(text: &str, key: &str) -> usize {
    text.lines()
        .position(|l| l.trim_start().starts_with(&format!("{key} =")))
        .map(|i| i + 1)
        .unwrap_or_else(|| panic!("`{key}` is not in the scene"))
}

/// Writes the scene with the parameter line `bad` (`key = value`) and asserts that both
/// `forcelab check` and `forcelab run` refuse it, naming `scene.toml`, the line of the key,
/// the key and each of `needles`, and that the run wrote no log.
fn assert_refused(label: &str, bad: &str, needles: &[&str]) {
    let dir = TempDir::new(label);
    let text = joint_pd_scene(&format!("kd_nm_s_rad = 0.5\n{bad}"));
    let path = dir.write("scene.toml", &text);
    let key = bad.split('=').next().unwrap_or(bad).trim();
    let at = format!("scene.toml:{}:", line_of(&text, key));
    let named = format!("`{key}`");
    let out = dir.join("out");
    for (command, (code, _, stderr)) in [
        ("check", forcelab_check(&path)),
        ("run", forcelab_run(&path, &out)),
    ] {
        assert!(
            matches!(code, Some(c) if c != 0),
            "{label}: forcelab {command} exited {code:?}: {stderr}"
        );
        for needle in [at.as_str(), named.as_str()].iter().chain(needles) {
            assert!(
                stderr.contains(needle),
                "{label}: forcelab {command}: `{needle}` missing from:\n{stderr}"
            );
        }
    }
    assert!(
        !out.join("log.csv").exists(),
        "{label}: the plugin must not run"
    );
}

#[test]
fn a_typo_is_refused_at_its_line_with_the_nearest_name() {
    assert_refused(
        "typo",
        "kpp_nm_rad = 20.0",
        &["unknown parameter", "joint_pd", "did you mean `kp_nm_rad`?"],
    );
}

#[test]
fn a_wrong_kind_is_refused_at_its_line() {
    assert_refused(
        "kind",
        "gravity_compensation = 1.0",
        &["expected a boolean, found a number"],
    );
}

#[test]
fn an_out_of_range_value_is_refused_at_its_line() {
    assert_refused(
        "range",
        "kp_nm_rad = -20.0",
        &["expected a value >= 0, found -20"],
    );
    assert_refused(
        "window",
        "velocity_window = 0",
        &["expected a value in [1, 10000], found 0"],
    );
}

#[test]
fn an_omitted_parameter_runs_with_its_declared_default() {
    let dir = TempDir::new("declared_default");
    let run = |name: &str, params: &str| {
        let path = dir.write(&format!("{name}.toml"), &joint_pd_scene(params));
        let out = dir.join(name);
        run_scene_file(&path, &out).unwrap_or_else(|e| panic!("{name}: {e}"));
        Csv::log(&out).col("q_beam_joint_rad")
    };
    let omitted = run("omitted", "kd_nm_s_rad = 0.5");
    let explicit = run(
        "explicit",
        &format!("kd_nm_s_rad = 0.5\nkp_nm_rad = {DEFAULT_KP_NM_RAD:?}"),
    );
    let softer = run(
        "softer",
        &format!(
            "kd_nm_s_rad = 0.5\nkp_nm_rad = {:?}",
            DEFAULT_KP_NM_RAD / 2.0
        ),
    );
    let same = max_abs_diff(&omitted, &explicit);
    let apart = max_abs_diff(&omitted, &softer);
    println!("omitted vs explicit default: {same:.3e} rad; vs half the stiffness: {apart:.3e} rad");
    // The same deterministic run: exactly equal. Half the stiffness tracks the 0.4 rad sine
    // visibly worse (the test can tell the default from another value).
    assert_eq!(
        same, 0.0,
        "the omitted kp_nm_rad must be the declared default"
    );
    assert!(apart > 1e-3, "kp_nm_rad must matter here: {apart} rad");
}
