//! `forcelab new-controller` generates projects that build and run as generated: for each
//! language the real binary writes a project in a temporary directory, the project is built
//! with its own tools (cargo for Rust, make for C and C++, and CMake for C++ too), and
//! `forcelab run .../scene.toml` from another working directory holds the DD Arm II at its
//! start pose (every joint within 0.01 rad; without gravity compensation the shoulder sags
//! about 0.05 rad, see `cpp_plugin.rs`), after `forcelab plugin check` found no problem.

use std::ffi::OsStr;
use std::path::Path;
use std::process::Command;

use forcelab_tests::{
    binary_path, plugin_file, read_manifest, read_summary, require_plugins, Csv, TempDir,
};

/// Largest |q − q(0)| of any joint over the run, rad.
const HOLD_TOLERANCE_RAD: f64 = 0.01;

/// Runs `program args` in `dir`; panics with its output unless it succeeds.
fn run_in(dir: &Path, program: &str, args: &[&str], env: &[(&str, &OsStr)]) {
    let mut command = Command::new(program);
    command.args(args).current_dir(dir);
    for (key, value) in env {
        command.env(key, value);
    }
    let output = command
        .output()
        .unwrap_or_else(|e| panic!("cannot run {program} (is it installed?): {e}"));
    assert!(
        output.status.success(),
        "`{program} {}` in {} failed ({}):\n{}\n{}",
        args.join(" "),
        dir.display(),
        output.status,
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    );
}

/// `forcelab new-controller NAME --lang LANG --dir DIR` run in `cwd`.
fn new_controller(cwd: &Path, name: &str, lang: &str, dir: &Path) -> std::process::Output {
    require_plugins();
    Command::new(binary_path())
        .args(["new-controller", name, "--lang", lang, "--dir"])
        .arg(dir)
        .current_dir(cwd)
        .output()
        .expect("run forcelab new-controller")
}

/// `forcelab plugin check` on the project's library (in `project/lib_dir`) and its scene, then
/// runs the scene from `elsewhere` and checks that the arm held its pose.
fn check_and_run(project: &Path, name: &str, lib_dir: &str, elsewhere: &Path, out: &Path) {
    let library = project.join(lib_dir);
    let check = Command::new(binary_path())
        .args(["plugin", "check"])
        .arg(library.join(plugin_file(name)))
        .arg(project.join("scene.toml"))
        .current_dir(elsewhere)
        .output()
        .expect("run forcelab plugin check");
    assert_eq!(
        check.status.code(),
        Some(0),
        "{name}: plugin check found a problem:\n{}{}",
        String::from_utf8_lossy(&check.stdout),
        String::from_utf8_lossy(&check.stderr)
    );
    let output = Command::new(binary_path())
        .arg("run")
        .arg(project.join("scene.toml"))
        .arg("--out")
        .arg(out)
        .arg("--quiet")
        .current_dir(elsewhere)
        .env_remove("FORCELAB_PLUGIN_PATH")
        .output()
        .expect("run forcelab");
    assert_eq!(
        output.status.code(),
        Some(0),
        "{name}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    assert_eq!(read_summary(out)["status"], "ok");
    let manifest = read_manifest(out);
    assert_eq!(manifest["plugin_name"], name);
    let plugin_path = manifest["plugin_path"].as_str().expect("plugin_path");
    assert!(
        Path::new(plugin_path).starts_with(project) && plugin_path.ends_with(&plugin_file(name)),
        "{name}: loaded {plugin_path}, not the project's library"
    );
    let log = Csv::log(out);
    let mut worst: f64 = 0.0;
    for column in log.names_with_prefix("q_j") {
        let q = log.col(&column);
        worst = q.iter().map(|v| (v - q[0]).abs()).fold(worst, f64::max);
    }
    let channel = log.col("ctl_q_err_max_rad");
    println!("{name}: max joint error {worst:.3e} rad");
    assert!(
        worst < HOLD_TOLERANCE_RAD,
        "{name}: the arm moved {worst} rad"
    );
    assert_eq!(
        log.names_with_prefix("q_j").len(),
        6,
        "the DD Arm II's six joints"
    );
    let channel_max = channel.iter().copied().fold(0.0, f64::max);
    assert!(
        (channel_max - worst).abs() < 1e-12,
        "{name}: channel {channel_max} vs {worst}"
    );
}

/// Generates a project for `lang` in a fresh temporary directory; returns (dir, project).
fn generate(name: &str, lang: &str) -> (TempDir, std::path::PathBuf) {
    let dir = TempDir::new(&format!("new-{lang}"));
    let project = dir.join(name);
    let output = new_controller(dir.path(), name, lang, &project);
    assert!(
        output.status.success(),
        "new-controller {lang}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    std::fs::create_dir_all(dir.join("elsewhere")).expect("elsewhere");
    (dir, project)
}

#[test]
fn a_generated_rust_project_builds_with_cargo_and_holds_the_arm() {
    let (dir, project) = generate("hold_rs", "rust");
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_owned());
    // Its own target directory, not the one of the cargo running this test; warnings fail.
    let target = project.join("target");
    run_in(
        &project,
        &cargo,
        &["build", "--release", "--quiet"],
        &[
            ("CARGO_TARGET_DIR", target.as_os_str()),
            ("RUSTFLAGS", OsStr::new("-D warnings")),
        ],
    );
    check_and_run(
        &project,
        "hold_rs",
        "target/release",
        &dir.join("elsewhere"),
        &dir.join("out"),
    );
}

#[test]
fn a_generated_c_project_builds_with_make_and_holds_the_arm() {
    let (dir, project) = generate("hold_c", "c");
    run_in(&project, "make", &[], &[]);
    check_and_run(
        &project,
        "hold_c",
        "build",
        &dir.join("elsewhere"),
        &dir.join("out"),
    );
}

#[test]
fn a_generated_cpp_project_builds_with_make_and_cmake_and_holds_the_arm() {
    let (dir, project) = generate("hold_cpp", "cpp");
    run_in(&project, "make", &[], &[]);
    check_and_run(
        &project,
        "hold_cpp",
        "build",
        &dir.join("elsewhere"),
        &dir.join("out_make"),
    );
    run_in(&project, "make", &["clean"], &[]);
    run_in(&project, "cmake", &["-S", ".", "-B", "build"], &[]);
    run_in(&project, "cmake", &["--build", "build"], &[]);
    check_and_run(
        &project,
        "hold_cpp",
        "build",
        &dir.join("elsewhere"),
        &dir.join("out_cmake"),
    );
}

#[test]
fn a_bad_name_or_a_non_empty_directory_is_refused_with_exit_status_2() {
    let dir = TempDir::new("new-refused");
    let output = new_controller(dir.path(), "My-PD", "c", &dir.join("p"));
    assert_eq!(output.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&output.stderr).contains("[a-z][a-z0-9_]*"));
    assert!(!dir.join("p").exists(), "nothing is written for a bad name");

    let kept = dir.write("notes.txt", "mine");
    let output = new_controller(dir.path(), "pd", "cpp", dir.path());
    assert_eq!(output.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        stderr.contains("is not empty: refusing to overwrite it"),
        "{stderr}"
    );
    assert_eq!(std::fs::read_to_string(kept).expect("notes"), "mine");
    assert!(
        !dir.join("scene.toml").exists(),
        "nothing is written into it"
    );
}
