//! FMI 3.0 co-simulation FMUs as controllers, end to end: the PI force law of
//! `tests/fixtures/fmu/pi_force.c` (Volpe & Khosla eq. 3) is compiled with the system C
//! compiler (`cc`, or `$CC`), packed with `modelDescription.xml` into a `.fmu` (the zip crate)
//! in a temporary directory (`forcelab_tests::fmu`, as the example `fmu_pi_force` does), and
//! run by the `forcelab` binary on the bundled example `scenes/demo/fmu_pi_force.toml`: the
//! beam rig pressing its tip on the aluminium block.
//! - the measured force settles on the reference (2 N, then a step to 4 N) and the FMU's
//!   integral state holds the steady-state force (K_fi ∫e = f_c: eq. 3 has no feedforward);
//! - a mapping to a variable the FMU lacks or of the wrong causality, a joint the robot lacks,
//!   an unknown parameter and one outside the FMU's declared range are scene errors at their
//!   file:line, as is `[controller.fmu]` with a `.so` plugin;
//! - an FMU whose `fmi3DoStep` returns `fmi3Error` or `fmi3Fatal` ends the run with a message
//!   naming the tick and the FMU's logged message, `summary.json` written; `fmi3Warning` is
//!   counted and its message kept, `fmi3Discard` holds the previous commands;
//! - the unpacked FMU is removed (the run's temporary directory is empty afterwards).

use forcelab_tests::fmu::build_pi_force_fmu;
use forcelab_tests::{
    binary_path, mean_std, read_manifest, read_summary, repo_path, require_plugins, toml_path, Csv,
    TempDir,
};
use std::path::{Path, PathBuf};
use std::process::Command;

/// The PI force FMU, built and packed into `dir`.
fn build_fmu(dir: &TempDir) -> PathBuf {
    build_pi_force_fmu(dir.path(), &dir.join("pi_force.fmu"))
}

/// The bundled example `scenes/demo/fmu_pi_force.toml` (the beam rig's tip against the
/// aluminium block, a 2 N → 4 N force reference) with the robot's path made absolute, the
/// plugin `fmu`, and `tables` in place of its `[controller.fmu]` and `[controller.params]`.
fn press_scene(fmu: &Path, tables: &str) -> String {
    let demo = demo_scene();
    let head = &demo[..demo.find("[controller]\n").expect("a [controller] table")];
    let urdf = toml_path(&repo_path("robots/beam_rig/beam_rig.urdf"));
    format!(
        "{}[controller]\nplugin = {}\n\n{tables}",
        head.replace("\"../../robots/beam_rig/beam_rig.urdf\"", &urdf),
        toml_path(fmu)
    )
}

fn demo_scene() -> String {
    std::fs::read_to_string(repo_path("scenes/demo/fmu_pi_force.toml"))
        .expect("the bundled example")
}

/// The bundled example's tables after `[controller]`'s plugin: the mapping the FMU needs
/// beyond the defaults (its reference input is `f_ref`, not `ref_force_n`), and the gains.
fn mapping() -> String {
    let demo = demo_scene();
    let at = demo
        .find("[controller.fmu]")
        .expect("a [controller.fmu] table");
    demo[at..].to_string()
}

/// `forcelab ARGS` with its temporary directory set to `tmp`; (exit code, stderr).
fn forcelab(args: &[&std::ffi::OsStr], tmp: &Path) -> (Option<i32>, String) {
    require_plugins();
    let output = Command::new(binary_path())
        .args(args)
        .env("TMPDIR", tmp)
        .env_remove("FORCELAB_PLUGIN_PATH")
        .output()
        .unwrap_or_else(|e| panic!("cannot run {}: {e}", binary_path().display()));
    (
        output.status.code(),
        String::from_utf8_lossy(&output.stderr).into_owned(),
    )
}

fn run(scene: &Path, out: &Path, tmp: &Path) -> (Option<i32>, String) {
    forcelab(
        &[
            "run".as_ref(),
            scene.as_os_str(),
            "--out".as_ref(),
            out.as_os_str(),
            "--quiet".as_ref(),
        ],
        tmp,
    )
}

/// A fresh, empty directory for the run's temporary files.
fn tmp_dir(dir: &TempDir) -> PathBuf {
    let tmp = dir.join("tmp");
    std::fs::create_dir_all(&tmp).expect("a temporary directory");
    tmp
}

fn assert_empty(tmp: &Path) {
    let left: Vec<_> = std::fs::read_dir(tmp)
        .expect("the temporary directory")
        .filter_map(Result::ok)
        .map(|e| e.path())
        .collect();
    assert!(
        left.is_empty(),
        "the unpacked FMU was left behind: {left:?}"
    );
}

/// Mean and standard deviation of `values` over the rows with `from_s ≤ t < to_s`.
fn window(t: &[f64], values: &[f64], from_s: f64, to_s: f64) -> (f64, f64) {
    let picked: Vec<f64> = t
        .iter()
        .zip(values)
        .filter(|(t, _)| (from_s..to_s).contains(*t))
        .map(|(_, v)| *v)
        .collect();
    assert!(picked.len() > 10, "too few rows in [{from_s}, {to_s})");
    mean_std(&picked)
}

#[test]
fn a_pi_force_fmu_presses_the_beam_on_the_block_at_the_reference() {
    let dir = TempDir::new("fmu_press");
    let fmu = build_fmu(&dir);
    let scene = dir.write("press.toml", &press_scene(&fmu, &mapping()));
    let out = dir.join("out");
    let tmp = tmp_dir(&dir);
    let (code, stderr) = run(&scene, &out, &tmp);
    assert_eq!(code, Some(0), "{stderr}");
    assert_empty(&tmp);
    let summary = read_summary(&out);
    assert_eq!(summary["status"], "ok", "{summary}");
    let manifest = read_manifest(&out);
    assert_eq!(
        (
            manifest["plugin_name"].as_str(),
            manifest["plugin_version"].as_str()
        ),
        (Some("pi_force"), Some("1.0"))
    );
    let log = Csv::log(&out);
    let t = log.col("time_s");
    let force = log.col("force_measured_n");
    let integral = log.col("ctl_force_integral_n_s");
    let error = log.col("ctl_force_error_n");
    // Eq. 3 with K_fp = 0.5, K_fi = 20/s: a first-order approach, time constant about
    // (1 + K_fp)/K_fi = 75 ms: 0.6 s after a change (8 time constants) it is within 2 %.
    for (from_s, to_s, reference) in [(0.6, 1.0, 2.0), (1.6, 2.0, 4.0)] {
        let (mean, std) = window(&t, &force, from_s, to_s);
        assert!(
            (mean - reference).abs() < 0.02 * reference,
            "force {mean} N over [{from_s}, {to_s}) s, reference {reference} N"
        );
        assert!(
            std < 0.01 * reference,
            "force std {std} N over [{from_s}, {to_s}) s"
        );
        let (e, _) = window(&t, &error, from_s, to_s);
        assert!(e.abs() < 0.02 * reference, "the FMU's error output {e} N");
        // At rest (e = 0, v = 0) the push L·K_fi·∫e balances the block: K_fi ∫e = f_c.
        let (held, _) = window(&t, &integral, from_s, to_s);
        assert!(
            (20.0 * held - reference).abs() < 0.02 * reference,
            "K_fi ∫e = {} N",
            20.0 * held
        );
    }
    // The first tick: no force yet, the command is L·K_fp·f_c = 0.4 m · 0.5 · 2 N = 0.4 N·m.
    let tau = log.col("tau_cmd_beam_joint_nm");
    assert!((tau[0] - 0.4).abs() < 1e-9, "first command {} N·m", tau[0]);
    assert!(
        summary["contact_losses"].as_u64().unwrap() <= 1,
        "{summary}"
    );
}

/// The 1-based line and column of `needle` in `text`.
fn line_col(text: &str, needle: &str) -> (usize, usize) {
    let at = text
        .find(needle)
        .unwrap_or_else(|| panic!("`{needle}` not in the scene"));
    let before = &text[..at];
    let line = before.matches('\n').count() + 1;
    let col = at - before.rfind('\n').map_or(0, |i| i + 1) + 1;
    (line, col)
}

/// `forcelab check` of the scene with `tables`: exit 2 with a located error at `needle`
/// (where the value starts) for `key`, whose message holds `words`.
fn assert_scene_error(
    dir: &TempDir,
    fmu: &Path,
    name: &str,
    tables: &str,
    needle: &str,
    key: &str,
    words: &str,
) {
    let text = press_scene(fmu, tables);
    let scene = dir.write(name, &text);
    let tmp = tmp_dir(dir);
    let (code, stderr) = forcelab(&["check".as_ref(), scene.as_os_str()], &tmp);
    assert_eq!(code, Some(2), "{stderr}");
    let (line, col) = line_col(&text, needle);
    let located = format!("{}:{line}:{col}: `{key}`: ", scene.display());
    assert!(
        stderr.contains(&located),
        "expected `{located}` in:\n{stderr}"
    );
    assert!(stderr.contains(words), "expected `{words}` in:\n{stderr}");
    assert_empty(&tmp);
}

#[test]
fn a_bad_mapping_or_parameter_is_a_located_scene_error() {
    let dir = TempDir::new("fmu_bad");
    let fmu = build_fmu(&dir);
    let fmu_name = fmu.display().to_string();
    let bad_q = mapping().replace(
        "references = {",
        "q = { beam_joint = \"q_nope\" }\nreferences = {",
    );
    assert_scene_error(
        &dir,
        &fmu,
        "q.toml",
        &bad_q,
        "\"q_nope\"",
        "controller.fmu.q.beam_joint",
        &format!("FMU {fmu_name} has no variable `q_nope` (the position of joint `beam_joint`)"),
    );
    let output = mapping().replace(
        "references = {",
        "wrench_valid = \"force_error\"\nreferences = {",
    );
    assert_scene_error(
        &dir,
        &fmu,
        "causality.toml",
        &output,
        "\"force_error\"",
        "controller.fmu.wrench_valid",
        "variable `force_error` (the wrench's validity) has causality `output`; it must be `input`",
    );
    let joint = mapping().replace(
        "references = {",
        "commands = { elbow = \"tau_beam_joint\" }\nreferences = {",
    );
    assert_scene_error(
        &dir,
        &fmu,
        "joint.toml",
        &joint,
        "\"tau_beam_joint\"",
        "controller.fmu.commands.elbow",
        "there is no joint `elbow`; the joints are: beam_joint",
    );
    let unknown = format!("{}kfx = 1.25\n", mapping());
    assert_scene_error(&dir, &fmu, "param.toml", &unknown, "1.25", "controller.params.kfx",
        &format!("FMU {fmu_name} has no parameter `kfx`; its parameters are: kfp, kfi_1_s, kv_n_s_m, lever_m, force_sign, fail_after_s, fail_status"));
    let range = mapping().replace("kfp = 0.5", "kfp = -0.5");
    assert_scene_error(
        &dir,
        &fmu,
        "range.toml",
        &range,
        "-0.5",
        "controller.params.kfp",
        &format!("-0.5 is out of range: FMU {fmu_name} declares min = 0, max = 100 for `kfp`"),
    );
    // A `.so` plugin with `[controller.fmu]` is refused by the scene reader, at the table.
    assert_scene_error(&dir, Path::new("libjoint_pd.so"), "so.toml", &mapping(), "[controller.fmu]", "controller.fmu",
        "`[controller.fmu]` maps the variables of an FMU, but `controller.plugin` names no `.fmu` file");
}

/// Runs the example with the FMU answering `status` (1 Warning … 4 Fatal) from `after_s` on;
/// (exit code, stderr, output directory). The unpacked FMU is removed in every case.
fn misbehaving(dir: &TempDir, after_s: f64, status: u8) -> (Option<i32>, String, PathBuf) {
    let fmu = build_fmu(dir);
    let tables = format!(
        "{}fail_after_s = {after_s:?}\nfail_status = {status}\n",
        mapping()
    );
    let scene = dir.write("misbehaving.toml", &press_scene(&fmu, &tables));
    let out = dir.join("out");
    let tmp = tmp_dir(dir);
    let (code, stderr) = run(&scene, &out, &tmp);
    assert_empty(&tmp);
    (code, stderr, out)
}

#[test]
fn an_fmu_returning_error_or_fatal_ends_the_run_at_its_tick_with_the_summary_written() {
    for (status, name) in [(3, "Error"), (4, "Fatal")] {
        let dir = TempDir::new("fmu_error");
        let (code, stderr, out) = misbehaving(&dir, 0.5, status);
        assert_eq!(code, Some(1), "{stderr}");
        let expected = format!(
            "controller `pi_force` returned {name} in fmi3DoStep at tick 500 (t = 0.500000 s): \
             [{name}, logStatus{name}] fail_after_s = 0.5 s reached at t = 0.5 s"
        );
        assert!(
            stderr.contains(&expected),
            "expected `{expected}` in:\n{stderr}"
        );
        let summary = read_summary(&out);
        assert_eq!(summary["status"], "error", "{summary}");
        assert!(
            summary["error"].as_str().unwrap().contains(&expected),
            "{summary}"
        );
        assert_eq!(summary["control_ticks"], 500, "{summary}");
        // The log keeps the 500 ticks before the failing one.
        assert_eq!(Csv::log(&out).rows.len(), 500);
    }
}

#[test]
fn an_fmu_warning_is_noted_and_a_discard_holds_the_commands() {
    let dir = TempDir::new("fmu_warning");
    let (code, stderr, out) = misbehaving(&dir, 1.5, 1);
    assert_eq!(code, Some(0), "{stderr}");
    let summary = read_summary(&out);
    assert_eq!(summary["status"], "ok", "{summary}");
    assert_eq!(summary["controller_warnings"], 500, "{summary}");
    assert_eq!(
        summary["controller_first_warning"],
        "tick 1500: [Warning, logStatusWarning] fail_after_s = 1.5 s reached at t = 1.5 s"
    );
    // A Warning's step is still computed: the force holds its 4 N.
    let log = Csv::log(&out);
    let (mean, _) = window(&log.col("time_s"), &log.col("force_measured_n"), 1.6, 2.0);
    assert!(
        (mean - 4.0).abs() < 0.08,
        "force {mean} N after the warnings"
    );

    let dir = TempDir::new("fmu_discard");
    let (code, stderr, out) = misbehaving(&dir, 1.5, 2);
    assert_eq!(code, Some(0), "{stderr}");
    let summary = read_summary(&out);
    assert_eq!(summary["controller_discards"], 500, "{summary}");
    assert_eq!(
        summary["controller_first_discard"],
        "tick 1500: [Discard, logStatusDiscard] fail_after_s = 1.5 s reached at t = 1.5 s"
    );
    // From tick 1500 on every command is tick 1499's, held.
    let tau = Csv::log(&out).col("tau_cmd_beam_joint_nm");
    assert!(
        tau[1500..].iter().all(|t| *t == tau[1499]),
        "commands not held"
    );
    assert!(
        tau[1499] != tau[1498],
        "the law was still acting before the discards"
    );
}
