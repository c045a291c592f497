//! `forcelab new-controller`: the projects it writes build and run as generated, and the
//! bundled example plugins are what it writes plus a law of their own.
//!
//! - For each language the real binary writes a project in a temporary directory, built with
//!   the project's own tools (Rust: `cargo build` and `cargo test`, the template's unit test;
//!   C and C++: make, then CMake). `forcelab plugin check` finds no problem, and `forcelab run
//!   .../scene.toml` from another working directory ends `ok` and
//!   - holds the DD Arm II at its start pose (every joint within 0.01 rad);
//!   - is the run of the bundled C++ example `cpp_joint_pd` on the same scene, every log value
//!     within 1e-9 (the three templates are one law in three languages);
//!   - with `gravity_compensation = false` lets the shoulder j2 sag until the PD spring carries
//!     the arm: at rest, `kp_j2 · sag` is the gravity torque g_j2(q0) the compensated run
//!     commanded at tick 0 within 10 % (0.054 rad, 27 times the hold's tolerance).
//! - The example plugins `controllers/joint_pd` (Rust) and `controllers/c_joint_pd` (C) are the
//!   templates rendered with their names, outside the code between `<law>` and `</law>`
//!   comments, line for line; `controllers/cpp_joint_pd` is the C++ template itself. The C and
//!   C++ examples are compiled with the flags of the templates' Makefiles
//!   (`c_plugin_build::C_PLUGIN_FLAGS`, `CXX_FLAGS`).
//!
//! About 15 s on 2 cores, most of it the generated Rust crate's own cargo builds.

use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::Command;

use forcelab_tests::{
    binary_path, plugin_file, profile_dir, read_manifest, read_summary, repo_path, require_plugins,
    toml_path, Csv, TempDir,
};

/// Largest |q − q(0)| of any joint over the run, rad.
const HOLD_TOLERANCE_RAD: f64 = 0.01;
/// Largest difference of any log value from the `cpp_joint_pd` run (rad, N·m, ...).
const SAME_LAW_TOLERANCE: f64 = 1e-9;
/// The generated scene's j2 stiffness, N·m/rad (`kp_nm_rad[1]` of `templates/.../scene.toml`).
const KP_J2_NM_RAD: f64 = 4000.0;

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

/// Generates a project for `lang` in a fresh temporary directory; returns (dir, project).
fn generate(name: &str, lang: &str) -> (TempDir, PathBuf) {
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

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()))
}

/// `forcelab run SCENE --out OUT` from `cwd`; panics unless it ends with status ok.
fn run_scene(scene: &Path, out: &Path, cwd: &Path) -> Csv {
    let output = Command::new(binary_path())
        .arg("run")
        .arg(scene)
        .arg("--out")
        .arg(out)
        .arg("--quiet")
        .current_dir(cwd)
        .env_remove("FORCELAB_PLUGIN_PATH")
        .output()
        .expect("run forcelab");
    assert_eq!(
        output.status.code(),
        Some(0),
        "{}: {}",
        scene.display(),
        String::from_utf8_lossy(&output.stderr)
    );
    let summary = read_summary(out);
    assert_eq!(summary["status"], "ok");
    assert_eq!(summary["sim_time_s"], 1.0);
    assert_eq!(summary["control_ticks"], 300);
    Csv::log(out)
}

/// Writes `scene.toml` of `project` with `from` replaced by `to` as `file` beside it.
fn scene_variant(project: &Path, file: &str, from: &str, to: &str) -> PathBuf {
    let text = read(&project.join("scene.toml"));
    assert!(text.contains(from), "the generated scene has no `{from}`");
    let path = project.join(file);
    std::fs::write(&path, text.replace(from, to)).expect("write scene");
    path
}

/// Largest |q − q(0)| of any joint over the run, rad.
fn largest_excursion_rad(log: &Csv) -> f64 {
    let joints = log.names_with_prefix("q_j");
    assert_eq!(joints.len(), 6, "the DD Arm II's six joints");
    joints.iter().fold(0.0, |worst, column| {
        let q = log.col(column);
        q.iter().map(|v| (v - q[0]).abs()).fold(worst, f64::max)
    })
}

/// Panics unless `a` and `b` have the same columns and rows, every value within `tolerance`
/// (NaN where both are NaN).
fn assert_same_run(a: &Csv, b: &Csv, tolerance: f64) {
    assert_eq!(a.header, b.header, "columns");
    assert_eq!(a.rows.len(), b.rows.len(), "rows");
    for (i, (ra, rb)) in a.rows.iter().zip(&b.rows).enumerate() {
        for (column, (x, y)) in a.header.iter().zip(ra.iter().zip(rb)) {
            let same = (x.is_nan() && y.is_nan()) || (x - y).abs() <= tolerance;
            assert!(
                same,
                "row {i}, `{column}`: {x} in {} but {y} in {}",
                a.path.display(),
                b.path.display()
            );
        }
    }
}

/// Checks the project's library (in `project/lib_dir`) with `forcelab plugin check`, runs its
/// scene from `elsewhere` and checks the physics: the hold, the run of the bundled C++ example,
/// and the sag without gravity compensation.
fn check_and_run(project: &Path, name: &str, lib_dir: &str, elsewhere: &Path, out: &Path) {
    let library = project.join(lib_dir).join(plugin_file(name));
    let check = Command::new(binary_path())
        .args(["plugin", "check"])
        .arg(&library)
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

    let log = run_scene(&project.join("scene.toml"), &out.join("hold"), elsewhere);
    let manifest = read_manifest(&out.join("hold"));
    assert_eq!(manifest["plugin_name"], name);
    let plugin_path = manifest["plugin_path"].as_str().expect("plugin_path");
    assert!(
        Path::new(plugin_path).starts_with(project) && plugin_path.ends_with(&plugin_file(name)),
        "{name}: loaded {plugin_path}, not the project's library"
    );
    let worst = largest_excursion_rad(&log);
    println!("{name}: max joint error {worst:.3e} rad");
    assert!(
        worst < HOLD_TOLERANCE_RAD,
        "{name}: the arm moved {worst} rad"
    );
    let channel_max = log.col("ctl_q_err_max_rad").into_iter().fold(0.0, f64::max);
    assert!(
        (channel_max - worst).abs() < 1e-12,
        "{name}: channel {channel_max} vs {worst}"
    );

    // One law in three languages: the bundled C++ example computes the same run.
    let example = profile_dir().join(plugin_file("cpp_joint_pd"));
    let plugin_line = format!("plugin = \"{lib_dir}/{}\"", plugin_file(name));
    let example_line = format!("plugin = {}", toml_path(&example));
    let scene = scene_variant(project, "example.toml", &plugin_line, &example_line);
    let reference = run_scene(&scene, &out.join("example"), elsewhere);
    assert_same_run(&log, &reference, SAME_LAW_TOLERANCE);

    // Without g(q) the shoulder sags until the PD spring carries the arm's weight.
    let scene = scene_variant(
        project,
        "no_gravity_compensation.toml",
        "gravity_compensation = true",
        "gravity_compensation = false",
    );
    let sagged = run_scene(&scene, &out.join("sag"), elsewhere);
    let q_j2 = sagged.col("q_j2_rad");
    let sag_rad = q_j2[0] - q_j2[q_j2.len() - 1];
    let gravity_j2_nm = log.col("tau_cmd_j2_nm")[0];
    let carried_nm = KP_J2_NM_RAD * sag_rad;
    println!(
        "{name}: sag {sag_rad:.4} rad, kp·sag {carried_nm:.1} N·m, g_j2(q0) {gravity_j2_nm:.1} N·m"
    );
    assert!(
        sag_rad > 5.0 * HOLD_TOLERANCE_RAD,
        "{name}: j2 sagged only {sag_rad} rad without gravity compensation"
    );
    assert!(
        (carried_nm - gravity_j2_nm).abs() < 0.1 * gravity_j2_nm,
        "{name}: kp·sag = {carried_nm} N·m does not carry g_j2 = {gravity_j2_nm} N·m"
    );
    let qd_end = sagged.rows[sagged.rows.len() - 1][sagged.index("true_qd_j2_rad_s")];
    assert!(
        qd_end.abs() < 1e-3,
        "{name}: j2 still moves at {qd_end} rad/s"
    );
}

#[test]
fn a_generated_rust_project_builds_with_cargo_and_holds_the_arm() {
    let (dir, project) = generate("hold_rs", "rust");
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_owned());
    // Its own target directory (the cargo running this test holds the workspace's); the SDK
    // has no dependencies, so nothing is downloaded. Warnings fail.
    let target = project.join("target");
    let env = [
        ("CARGO_TARGET_DIR", target.as_os_str()),
        ("RUSTFLAGS", OsStr::new("-D warnings")),
    ];
    run_in(&project, &cargo, &["build", "--release", "--quiet"], &env);
    run_in(&project, &cargo, &["test", "--release", "--quiet"], &env);
    check_and_run(
        &project,
        "hold_rs",
        "target/release",
        &dir.join("elsewhere"),
        &dir.join("out"),
    );
}

/// Builds a C or C++ project with make and checks it, then with CMake and checks it again.
fn make_and_cmake(name: &str, lang: &str) {
    let (dir, project) = generate(name, lang);
    run_in(&project, "make", &[], &[]);
    check_and_run(
        &project,
        name,
        "build",
        &dir.join("elsewhere"),
        &dir.join("out_make"),
    );
    run_in(&project, "make", &["clean"], &[]);
    run_in(&project, "cmake", &["-S", ".", "-B", "build"], &[]);
    run_in(&project, "cmake", &["--build", "build"], &[]);
    check_and_run(
        &project,
        name,
        "build",
        &dir.join("elsewhere"),
        &dir.join("out_cmake"),
    );
}

#[test]
fn a_generated_c_project_builds_with_make_and_cmake_and_holds_the_arm() {
    make_and_cmake("hold_c", "c");
}

#[test]
fn a_generated_cpp_project_builds_with_make_and_cmake_and_holds_the_arm() {
    make_and_cmake("hold_cpp", "cpp");
}

/// The bundled example plugins: (name, `--lang`, the source in the generated project, the
/// example's source in the checkout).
const EXAMPLES: [(&str, &str, &str, &str); 3] = [
    (
        "joint_pd",
        "rust",
        "src/lib.rs",
        "controllers/joint_pd/src/lib.rs",
    ),
    (
        "c_joint_pd",
        "c",
        "c_joint_pd.c",
        "controllers/c_joint_pd/c_joint_pd.c",
    ),
    (
        "cpp_joint_pd",
        "cpp",
        "cpp_joint_pd.cpp",
        "controllers/cpp_joint_pd/cpp_joint_pd.cpp",
    ),
];

/// Whether `line` is the comment `tag` alone (`// <law>`, `/* <law> */`, ` * </law>`).
fn is_marker(line: &str, tag: &str) -> bool {
    line.trim()
        .trim_matches(|c: char| c == '/' || c == '*' || c.is_whitespace())
        == tag
}

/// The lines of `text` outside its law regions, as (line number, line), each region (from its
/// `<law>` line to its `</law>` line) one `<law>` entry; panics at a marker out of place.
fn frame(text: &str, file: &str) -> Vec<(usize, String)> {
    let mut lines = Vec::new();
    let mut in_law = false;
    for (i, line) in text.lines().enumerate() {
        let number = i + 1;
        if is_marker(line, "<law>") {
            assert!(!in_law, "{file}:{number}: <law> inside a law region");
            lines.push((number, "<law>".to_owned()));
            in_law = true;
        } else if is_marker(line, "</law>") {
            assert!(in_law, "{file}:{number}: </law> outside a law region");
            in_law = false;
        } else if !in_law {
            lines.push((number, line.to_owned()));
        }
    }
    assert!(!in_law, "{file}: a <law> region is not closed");
    lines
}

#[test]
fn the_bundled_examples_are_the_templates_with_their_own_law() {
    for (name, lang, source, example) in EXAMPLES {
        let (_dir, project) = generate(name, lang);
        let template = format!("`forcelab new-controller {name} --lang {lang}`'s {source}");
        let generated = frame(&read(&project.join(source)), &template);
        let bundled = frame(&read(&repo_path(example)), example);
        let regions = bundled.iter().filter(|(_, l)| l == "<law>").count();
        if lang != "cpp" {
            assert!(regions >= 5, "{example}: {regions} law regions");
        }
        for ((g_line, g), (b_line, b)) in generated.iter().zip(&bundled) {
            assert!(
                g == b,
                "outside the <law> regions an example plugin is the template: {example}:{b_line} is\n    {b}\nwhere {template}:{g_line} is\n    {g}"
            );
        }
        assert_eq!(
            generated.len(),
            bundled.len(),
            "{example} and {template}: one ends before the other"
        );
        println!("{example}: {template} with {regions} law regions of its own");
    }
}

#[test]
fn the_examples_are_built_with_the_flags_of_the_templates_makefiles() {
    let languages = [
        ("c", &c_plugin_build::C_PLUGIN_FLAGS[..]),
        ("cpp", &c_plugin_build::CXX_FLAGS[..]),
    ];
    for (lang, flags) in languages {
        let (_dir, project) = generate("flags", lang);
        let makefile = read(&project.join("Makefile"));
        let line = makefile
            .lines()
            .find_map(|l| l.strip_prefix("FLAGS := "))
            .expect("the Makefile's FLAGS");
        let make: Vec<&str> = line
            .split_whitespace()
            .filter(|f| *f != "-Iinclude")
            .collect();
        assert_eq!(
            make, flags,
            "{lang}: the Makefile's flags and the examples'"
        );
        let cmake = read(&project.join("CMakeLists.txt"));
        for warning in flags
            .iter()
            .filter(|f| f.starts_with("-W") || **f == "-pedantic")
        {
            assert!(
                cmake.contains(warning),
                "{lang}: CMakeLists.txt lacks {warning}"
            );
        }
    }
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
