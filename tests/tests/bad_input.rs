//! Bad inputs and misbehaving plugins: each gives a clear message and a non-zero exit of the
//! `forcelab` binary, and a run that had started keeps its `log.csv` (the rows up to the failing
//! tick) and a `summary.json` with status "error". Covered: malformed URDFs (missing inertial,
//! unknown joint type, missing mesh), bad scenes (unknown key, wrong type, out of range: file,
//! line, column and key path), plugin not found (the searched paths), wrong ABI version, missing
//! descriptor symbol, a bad torque table, the plugin statuses Error and Fatal, a panicking
//! plugin, a NaN command, simulation blow-ups (speed and energy bounds), Warning and Discard
//! (which do not stop the run), and `forcelab check` on good and bad scenes. The faults come
//! from the `test_faults` plugin (`controllers/test_faults`) and the C fixtures of `build.rs`.

use forcelab_runtime::RunError;
use forcelab_tests::{
    fixture, forcelab, forcelab_check, forcelab_run, read_summary, repo_path, run_scene_file,
    toml_path, Csv, TempDir,
};
use std::path::{Path, PathBuf};

/// A scene on `urdf` with `rest` appended (the `[controller]` table and anything else).
fn scene(name: &str, urdf: &Path, rest: &str) -> String {
    format!(
        "name = \"{name}\"\nduration_s = 0.2\n\n[timing]\ncontrol_rate_hz = 1000.0\n\n[robot]\nurdf = {}\n\n{rest}\n",
        toml_path(urdf)
    )
}

fn beam_urdf() -> PathBuf {
    repo_path("robots/beam_rig/beam_rig.urdf")
}

/// Runs `text` through the binary; asserts a non-zero exit and returns stderr.
fn run_fails(dir: &TempDir, text: &str) -> String {
    let scene = dir.write("scene.toml", text);
    let (code, _, stderr) = forcelab_run(&scene, &dir.join("out"));
    assert!(
        matches!(code, Some(c) if c != 0),
        "exit {code:?} for a bad input; stderr: {stderr}"
    );
    // (a panicking plugin also prints the panic hook's report before it)
    assert!(
        stderr.lines().any(|l| l.starts_with("error: ")),
        "stderr: {stderr}"
    );
    stderr
}

/// Runs the beam rig under the plugin library at `lib`; asserts it fails and returns stderr.
fn plugin_fails(dir: &TempDir, lib: &str) -> String {
    let rest = format!("[controller]\nplugin = {}", toml_path(Path::new(lib)));
    run_fails(dir, &scene("s", &beam_urdf(), &rest))
}

fn assert_contains(text: &str, parts: &[&str]) {
    for part in parts {
        assert!(text.contains(part), "message lacks `{part}`:\n{text}");
    }
}

/// The run started and stopped: log.csv has the header and exactly `rows` rows, the last at
/// tick `rows − 1`; summary.json says "error".
fn assert_kept_log(out: &Path, rows: usize, period_s: f64) -> Csv {
    let log = Csv::log(out);
    assert_eq!(
        log.rows.len(),
        rows,
        "log.csv must keep the rows before the failing tick"
    );
    let t = log.col("time_s");
    if rows > 0 {
        assert!(
            (t[rows - 1] - (rows - 1) as f64 * period_s).abs() < 1e-12,
            "last row at t = {}",
            t[rows - 1]
        );
    }
    let summary = read_summary(out);
    assert_eq!(summary["status"], "error");
    assert!(
        summary["error"].as_str().is_some_and(|e| !e.is_empty()),
        "summary.json error: {summary}"
    );
    log
}

fn faults(mode: &str, extra: &str) -> String {
    format!("[controller]\nplugin = \"test_faults\"\n\n[controller.params]\nmode = \"{mode}\"\nat_tick = 10\n{extra}")
}

// ---- malformed URDFs ---------------------------------------------------------------------

#[test]
fn urdf_link_without_inertial_is_named_with_its_line() {
    let dir = TempDir::new("no_inertial");
    let urdf = fixture("missing_inertial.urdf");
    let err = run_fails(
        &dir,
        &scene("s", &urdf, "[controller]\nplugin = \"test_faults\""),
    );
    assert_contains(
        &err,
        &[
            &format!("{}:5:", urdf.display()),
            "link \"arm\" has no <inertial>",
            "joint \"j\"",
        ],
    );
    assert!(!dir.join("out/log.csv").exists(), "no run started, no log");
}

#[test]
fn urdf_unknown_joint_type_lists_the_supported_ones() {
    let dir = TempDir::new("joint_type");
    let urdf = fixture("unknown_joint_type.urdf");
    let err = run_fails(
        &dir,
        &scene("s", &urdf, "[controller]\nplugin = \"test_faults\""),
    );
    assert_contains(
        &err,
        &[
            &format!("{}:11:", urdf.display()),
            "joint \"wobble\" has unsupported type \"ballsocket\"",
            "revolute, continuous, prismatic and fixed",
        ],
    );
}

#[test]
fn urdf_missing_mesh_says_where_it_looked() {
    let dir = TempDir::new("mesh");
    let urdf = fixture("missing_mesh.urdf");
    let err = run_fails(
        &dir,
        &scene("s", &urdf, "[controller]\nplugin = \"test_faults\""),
    );
    assert_contains(
        &err,
        &[
            &urdf.display().to_string(),
            "link \"arm\" uses mesh \"meshes/no_such_arm.stl\", which was not found; tried:",
            "no_such_arm.stl",
        ],
    );
}

// ---- bad scenes --------------------------------------------------------------------------

/// Line and column (1-based) of the first occurrence of `needle` in `text`.
fn position(text: &str, needle: &str) -> (usize, usize) {
    let offset = text
        .find(needle)
        .unwrap_or_else(|| panic!("`{needle}` not in the fixture"));
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let col = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
    (line, col)
}

/// `forcelab run` and `forcelab check` on a bad scene fixture: non-zero, located at the key or
/// at its value, with the key path.
fn bad_scene(name: &str, key: &str, value: &str, key_path: &str, what: &str) {
    let path = fixture(name);
    let text = std::fs::read_to_string(&path).expect("fixture");
    // The key starts its line; its value follows ` = `.
    let (line, key_col) = (position(&text, &format!("\n{key} = {value}")).0 + 1, 1);
    let value_col = key.len() + 4;
    let dir = TempDir::new(name);
    for (label, (code, _, stderr)) in [
        ("run", forcelab_run(&path, &dir.join("out"))),
        ("check", forcelab_check(&path)),
    ] {
        assert!(
            matches!(code, Some(c) if c != 0),
            "{label}: exit {code:?}: {stderr}"
        );
        let located = [key_col, value_col]
            .iter()
            .any(|c| stderr.contains(&format!("{}:{line}:{c}: `{key_path}`: ", path.display())));
        assert!(located, "{label}: expected {}:{line}:{key_col} (key) or :{value_col} (value) and `{key_path}`; got:\n{stderr}", path.display());
        assert_contains(&stderr, &[what]);
    }
    assert!(!dir.join("out/log.csv").exists());
}

#[test]
fn scene_unknown_key_is_located_and_lists_the_allowed_keys() {
    bad_scene(
        "bad_unknown_key.toml",
        "physics_dt",
        "1e-4",
        "timing.physics_dt",
        "physics_dt_s",
    );
}

#[test]
fn scene_wrong_type_is_located() {
    bad_scene(
        "bad_wrong_type.toml",
        "joint_dynamics",
        "\"yes\"",
        "robot.joint_dynamics",
        "boolean",
    );
}

#[test]
fn scene_value_out_of_range_is_located() {
    bad_scene(
        "bad_out_of_range.toml",
        "max_joint_speed_rad_s",
        "-3.0",
        "safety.max_joint_speed_rad_s",
        "-3",
    );
}

// ---- plugin loading ----------------------------------------------------------------------

#[test]
fn plugin_not_found_lists_every_searched_path() {
    let dir = TempDir::new("not_found");
    let err = run_fails(
        &dir,
        &scene(
            "s",
            &beam_urdf(),
            "[controller]\nplugin = \"no_such_plugin\"",
        ),
    );
    let file = forcelab_tests::plugin_file("no_such_plugin");
    assert_contains(
        &err,
        &[
            "plugin `no_such_plugin` not found; searched:",
            &dir.path().join(&file).display().to_string(),
            &forcelab_tests::profile_dir()
                .join(&file)
                .display()
                .to_string(),
        ],
    );
    // Cited at the key that named it, with its line.
    let at = format!("{}:", dir.path().join("scene.toml").display());
    let cited = err
        .split(&at)
        .nth(1)
        .is_some_and(|rest| rest.starts_with(|c: char| c.is_ascii_digit()));
    assert!(cited && err.contains("controller.plugin"), "{err}");
}

#[test]
fn plugin_built_for_another_abi_is_refused() {
    let dir = TempDir::new("abi");
    let lib = env!("FORCELAB_TEST_WRONG_ABI_SO");
    let err = plugin_fails(&dir, lib);
    assert_contains(
        &err,
        &[
            lib,
            &format!(
                "was built for controller ABI 2.0; this forcelab provides ABI 1.{}",
                forcelab_sdk::abi::ABI_MINOR
            ),
        ],
    );
}

#[test]
fn a_null_descriptor_is_named_as_such() {
    let dir = TempDir::new("null_descriptor");
    let lib = env!("FORCELAB_TEST_NULL_DESCRIPTOR_SO");
    let err = plugin_fails(&dir, lib);
    assert_contains(
        &err,
        &[lib, "`forcelab_controller_descriptor()` returned NULL"],
    );
    assert!(!err.contains("struct_size 0"), "{err}");
}

#[test]
fn a_create_that_fails_silently_is_told_apart() {
    let dir = TempDir::new("silent_create");
    let lib = env!("FORCELAB_TEST_SILENT_CREATE_SO");
    let err = plugin_fails(&dir, lib);
    assert_contains(
        &err,
        &["controller `silent_create` failed to create (Error): it gave no message"],
    );
    let rest = format!(
        "[controller]\nplugin = {}\n\n[controller.params]\nok_but_null = true",
        toml_path(Path::new(lib))
    );
    let err = run_fails(&dir, &scene("s2", &beam_urdf(), &rest));
    assert_contains(
        &err,
        &["failed to create (OK): it returned success but left *instance NULL"],
    );
}

#[test]
fn library_without_the_descriptor_symbol_is_refused() {
    let dir = TempDir::new("symbol");
    let lib = env!("FORCELAB_TEST_NO_SYMBOL_SO");
    let err = plugin_fails(&dir, lib);
    assert_contains(
        &err,
        &[
            lib,
            "does not export `forcelab_controller_descriptor`",
            "export_controller!",
        ],
    );
}

#[test]
fn a_cpp_plugin_without_extern_c_is_named_as_such() {
    let dir = TempDir::new("mangled");
    let lib = env!("FORCELAB_TEST_CPP_MANGLED_SO");
    let err = plugin_fails(&dir, lib);
    assert_contains(
        &err,
        &[
            lib,
            "does not export `forcelab_controller_descriptor`",
            "C++-mangled `_Z30forcelab_controller_descriptorv`",
            "FL_EXPORT or `extern \"C\"`",
        ],
    );
}

#[test]
fn log_channels_outside_the_header_rules_are_refused_at_create() {
    // A C plugin: the Rust SDK refuses such channels itself, before the host sees them.
    let dir = TempDir::new("channel-name");
    let lib = env!("FORCELAB_TEST_BAD_CHANNEL_SO");
    let err = plugin_fails(&dir, lib);
    assert_contains(
        &err,
        &[
            "controller `bad_channel` declares log channel 1 `q_err` (unit `rad`): a name declared twice",
            "[A-Za-z0-9_]",
        ],
    );
    let log = dir.join("out/log.csv");
    assert!(!log.exists(), "nothing ran: {}", log.display());
}

#[test]
fn bad_torque_table_fails_at_create_with_its_line() {
    let dir = TempDir::new("table");
    let table = fixture("bad_torque_table.csv");
    let err = run_fails(&dir, &scene("s", &beam_urdf(), &format!("[controller]\nplugin = \"torque_playback\"\n\n[controller.params]\ntable_path = {}", toml_path(&table))));
    assert_contains(
        &err,
        &[
            "controller `torque_playback` failed to create",
            &table.display().to_string(),
            "line 3",
        ],
    );
}

// ---- plugin statuses and faults: the run stops at tick 10 and keeps ticks 0..9 -------------

#[test]
fn plugin_error_status_stops_the_run_and_keeps_the_log() {
    let dir = TempDir::new("error");
    let err = run_fails(&dir, &scene("s", &beam_urdf(), &faults("error", "")));
    assert_contains(
        &err,
        &[
            "controller `test_faults` returned Error in step at tick 10 (t = 0.010000 s)",
            "deliberate error at tick 10",
            "what was written so far is in",
        ],
    );
    assert_kept_log(&dir.join("out"), 10, 1e-3);
}

#[test]
fn plugin_fatal_status_stops_the_run_and_keeps_the_log() {
    // `ControllerError::fatal` is documented (controllers/sdk/src/controller.rs) as `FL_FATAL`;
    // the host reports that status as "returned Fatal".
    let dir = TempDir::new("fatal");
    let err = run_fails(&dir, &scene("s", &beam_urdf(), &faults("fatal", "")));
    assert_contains(
        &err,
        &[
            "controller `test_faults` returned",
            "in step at tick 10",
            "test_faults: deliberate fatal error at tick 10",
            "controller `test_faults` returned Fatal in step at tick 10",
        ],
    );
    assert_kept_log(&dir.join("out"), 10, 1e-3);
}

#[test]
fn plugin_panic_is_caught_and_reported() {
    let dir = TempDir::new("panic");
    let err = run_fails(&dir, &scene("s", &beam_urdf(), &faults("panic", "")));
    assert_contains(
        &err,
        &[
            "returned Error in step at tick 10",
            "panic in step (tick 10)",
            "test_faults: deliberate panic at tick 10",
        ],
    );
    assert_kept_log(&dir.join("out"), 10, 1e-3);
}

#[test]
fn nan_command_names_the_channel_and_the_tick() {
    // The DD Arm II at 300 Hz, NaN on its third joint (j3) at tick 10.
    let dir = TempDir::new("nan");
    let text = scene(
        "s",
        &repo_path("robots/dd_arm_ii/dd_arm_ii.urdf"),
        &faults("nan", "joint = 2"),
    )
    .replace("control_rate_hz = 1000.0", "control_rate_hz = 300.0");
    let err = run_fails(&dir, &text);
    assert_contains(
        &err,
        &["controller command `tau_cmd_j3_nm` is NaN at tick 10 (t = 0.033333 s)"],
    );
    let log = assert_kept_log(&dir.join("out"), 10, 1.0 / 300.0);
    // Before the fault the plugin held the arm with g(q): the rows are finite.
    assert!(log.col("tau_cmd_j3_nm").iter().all(|v| v.is_finite()));
    assert!(log.col("ctl_faulty").iter().all(|v| *v == 0.0));
}

#[test]
fn huge_gain_blows_up_against_the_speed_bound() {
    // A free wheel (no effort limit) under joint PD with kp = 1e9 N·m/rad, 0.5 rad from its
    // setpoint: the first physics step exceeds 50 rad/s.
    let dir = TempDir::new("blowup_gain");
    let rest = "[robot.initial_q]\nspin = 0.5\n\n[controller]\nplugin = \"joint_pd\"\n\n[controller.params]\nkp_nm_rad = 1e9\nkd_nm_s_rad = 0.0\ngravity_compensation = false\n\n[references.q_spin]\nprofile = \"constant\"\nvalue = 0.0";
    let err = run_fails(&dir, &scene("s", &fixture("free_wheel.urdf"), rest));
    assert_contains(
        &err,
        &[
            "simulation blow-up at t = 0.000100 s",
            "joint `spin` velocity",
            "exceeds safety.max_joint_speed_rad_s = 50",
        ],
    );
    // Tick 0 was logged before its physics steps.
    assert_kept_log(&dir.join("out"), 1, 1e-3);
}

#[test]
fn huge_torque_blows_up_against_the_energy_bound() {
    // Through the library: test_faults commands 1e12 N·m at tick 10; with the speed bound out
    // of the way the kinetic-energy bound (1e4 J by default) must catch it.
    let dir = TempDir::new("blowup_energy");
    let text = scene("s", &fixture("free_wheel.urdf"), &faults("blowup", ""))
        + "\n[safety]\nmax_joint_speed_rad_s = 1e12\n";
    let path = dir.write("scene.toml", &text);
    match run_scene_file(&path, &dir.join("out")) {
        Err(RunError::BlowUp { time_s, what }) => {
            assert!((0.010..=0.0111).contains(&time_s), "blow-up at {time_s} s");
            assert!(
                what.contains("kinetic energy")
                    && what.contains("safety.max_kinetic_energy_j = 10000 J"),
                "{what}"
            );
        }
        other => panic!("expected a blow-up, got {other:?}"),
    }
    assert_kept_log(&dir.join("out"), 11, 1e-3);
}

#[test]
fn warning_and_discard_do_not_stop_the_run() {
    let dir = TempDir::new("warn");
    let path = dir.write("warn.toml", &scene("s", &beam_urdf(), &faults("warn", "")));
    let report = run_scene_file(&path, &dir.join("out_warn")).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        report.summary.controller_warnings, 190,
        "ticks 10..199 warn"
    );
    assert_eq!(
        report.summary.controller_messages.len(),
        20,
        "the first 20 messages are kept"
    );
    assert_eq!(
        report.summary.controller_messages[0],
        "tick 10: test_faults: deliberate warning at tick 10"
    );

    // Discard: the plugin scribbles 1e3 over its commands; the host must hold the previous ones.
    let path = dir.write(
        "discard.toml",
        &scene("s", &beam_urdf(), &faults("discard", "")),
    );
    let report = run_scene_file(&path, &dir.join("out_discard")).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(report.summary.controller_discards, 190);
    let tau = Csv::log(&dir.join("out_discard")).col("tau_cmd_beam_joint_nm");
    assert!(
        tau.iter().all(|t| *t == 0.0),
        "discarded commands reached the plant: {:?}",
        tau.iter().find(|t| **t != 0.0)
    );

    // The console says so at the end of the run, with the first message of each kind.
    let out = dir.join("out_console");
    let o = forcelab(&[
        "run".as_ref(),
        path.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
    ]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(0), "{stdout}");
    assert!(
        stdout.contains("controller: 190 ticks answered Discard (the previous command held); first at tick 10: "),
        "{stdout}"
    );
    assert!(!stdout.contains("answered Warning"), "{stdout}");
    let summary = read_summary(&out);
    assert!(summary["controller_first_discard"]
        .as_str()
        .is_some_and(|m| m.starts_with("tick 10: ")));
    assert!(summary["controller_first_warning"].is_null());
}

// ---- forcelab check ----------------------------------------------------------------------

#[test]
fn check_accepts_a_good_scene_and_rejects_a_bad_one() {
    let good = repo_path("scenes/demo/arm_press.toml");
    let (code, stdout, stderr) = forcelab_check(&good);
    assert_eq!(code, Some(0), "check of a good scene: {stderr}");
    assert_contains(&stdout, &["arm_press.toml: ok", "controller joint_pd"]);
    let dir = TempDir::new("check");
    let bad = dir.write(
        "bad.toml",
        &scene("s", &beam_urdf(), &faults("ok", "unknown_param = 1.0")),
    );
    let (code, _, stderr) = forcelab_check(&bad);
    assert!(
        matches!(code, Some(c) if c != 0),
        "check of a bad scene: exit {code:?}"
    );
    assert_contains(
        &stderr,
        &[
            "is not runnable",
            "bad.toml:",
            "`controller.params.unknown_param`",
            "unknown parameter `unknown_param` for test_faults",
        ],
    );
}

// ---- bounded inputs (issue 11): refused before anything runs, with what and where -------------

/// `forcelab ARGS` with a deadline: a command that would block (on a FIFO) fails the test
/// instead of hanging it. Returns (exit code, stdout, stderr).
fn forcelab_within(args: &[&std::ffi::OsStr], seconds: u64) -> (Option<i32>, String, String) {
    use std::io::Read;
    forcelab_tests::require_plugins();
    let mut child = std::process::Command::new(forcelab_tests::binary_path())
        .args(args)
        .current_dir(repo_path(""))
        .env_remove("FORCELAB_PLUGIN_PATH")
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("forcelab starts");
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(seconds);
    let status = loop {
        if let Some(status) = child.try_wait().expect("wait") {
            break status;
        }
        if std::time::Instant::now() > deadline {
            let _ = child.kill();
            panic!("forcelab {args:?} still runs after {seconds} s");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    };
    let (mut out, mut err) = (String::new(), String::new());
    if let Some(mut s) = child.stdout.take() {
        s.read_to_string(&mut out).expect("stdout");
    }
    if let Some(mut s) = child.stderr.take() {
        s.read_to_string(&mut err).expect("stderr");
    }
    (status.code(), out, err)
}

fn os(s: &str) -> &std::ffi::OsStr {
    s.as_ref()
}

/// Asserts a non-zero exit and that stderr has every part, and no line repeats its cause.
fn assert_refused(result: (Option<i32>, String, String), parts: &[&str]) -> String {
    let (code, _, stderr) = result;
    assert!(matches!(code, Some(c) if c != 0), "exit {code:?}: {stderr}");
    assert_contains(&stderr, parts);
    assert!(!stderr.contains("os error 21): Is a directory"), "{stderr}");
    assert!(!stderr.contains("Os {"), "Rust debug text: {stderr}");
    stderr
}

#[test]
fn a_scene_name_that_is_a_path_is_refused_before_any_output() {
    let dir = TempDir::new("name_path");
    let text = scene(
        "../../forcelab_escaped",
        &beam_urdf(),
        "[controller]\nplugin = \"test_faults\"",
    );
    let path = dir.write("scene.toml", &text);
    let shown = path.display().to_string();
    // No --out: the name would have chosen the directory.
    let run = [os("run"), path.as_os_str(), os("--quiet")];
    let check = [os("check"), path.as_os_str()];
    for args in [&run[..], &check[..]] {
        assert_refused(
            forcelab_within(args, 60),
            &[
                &format!("{shown}:1:8: `name`: "),
                "would leave the out/ directory",
            ],
        );
    }
    assert!(!repo_path("../forcelab_escaped").exists());
    assert!(!repo_path("out/../../forcelab_escaped").exists());
}

#[cfg(unix)]
#[test]
fn a_fifo_given_to_plot_is_refused_at_once() {
    let dir = TempDir::new("fifo_plot");
    let fifo = dir.join("log.csv");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    assert!(made.is_ok_and(|s| s.success()), "mkfifo");
    assert_refused(
        forcelab_within(&[os("plot"), fifo.as_os_str()], 20),
        &[&format!(
            "cannot read {}: it is a FIFO (named pipe), not a regular file",
            fifo.display()
        )],
    );
    // The same FIFO as a scene.
    assert_refused(
        forcelab_within(&[os("check"), fifo.as_os_str()], 20),
        &[&format!(
            "{}: cannot read the scene file: it is a FIFO (named pipe)",
            fifo.display()
        )],
    );
}

#[cfg(unix)]
#[test]
fn devices_and_directories_as_inputs_are_refused_at_once() {
    for command in ["check", "run"] {
        assert_refused(
            forcelab_within(&[os(command), os("/dev/zero")], 20),
            &["/dev/zero: cannot read the scene file: it is a character device, not a regular file"],
        );
    }
    assert_refused(
        forcelab_within(&[os("plot"), os("/dev/zero")], 20),
        &["cannot read /dev/zero: it is a character device, not a regular file"],
    );
    let dir = TempDir::new("dir_urdf");
    let path = dir.write(
        "scene.toml",
        &scene("s", dir.path(), "[controller]\nplugin = \"test_faults\""),
    );
    let stderr = assert_refused(
        forcelab_within(&[os("check"), path.as_os_str()], 60),
        &[
            "scene.toml:",
            "`robot.urdf`",
            "cannot read the URDF file: it is a directory, not a regular file",
        ],
    );
    assert_eq!(stderr.matches("directory").count(), 1, "{stderr}");
    // A plugin path that is a directory or a device: refused at `controller.plugin`'s line.
    for plugin in [
        dir.path().to_string_lossy().into_owned(),
        "/dev/zero".into(),
    ] {
        let path = dir.write(
            "plugin_scene.toml",
            &scene(
                "s",
                &beam_urdf(),
                &format!("[controller]\nplugin = {plugin:?}"),
            ),
        );
        assert_refused(
            forcelab_within(&[os("check"), path.as_os_str()], 60),
            &[
                "plugin_scene.toml:",
                "controller.plugin",
                "not a regular file",
            ],
        );
    }
}

#[test]
fn speed_beyond_the_scene_range_is_refused() {
    let dir = TempDir::new("speed");
    let path = dir.write(
        "scene.toml",
        &scene("s", &beam_urdf(), "[controller]\nplugin = \"test_faults\""),
    );
    let frames = dir.join("frames");
    assert_refused(
        forcelab_within(
            &[
                os("run"),
                path.as_os_str(),
                os("--frames"),
                frames.as_os_str(),
                os("--speed"),
                os("1001"),
            ],
            30,
        ),
        &["--speed", "1001: the speed must be ≥ 1e-4 and ≤ 1000"],
    );
    assert!(!frames.exists() || std::fs::read_dir(&frames).map(|d| d.count()).unwrap_or(0) == 0);
}

#[test]
fn check_refuses_what_run_would_refuse_before_its_first_step() {
    let dir = TempDir::new("check_bounds");
    // The beam joint's URDF limits, then a start beyond them.
    let urdf = std::fs::read_to_string(beam_urdf()).expect("urdf");
    assert!(urdf.contains("<limit"), "the beam joint has limits");
    let beyond = scene(
        "s",
        &beam_urdf(),
        "[robot.initial_q]\nbeam_joint = 7.0\n\n[controller]\nplugin = \"test_faults\"",
    );
    let path = dir.write("beyond.toml", &beyond);
    let shown = path.display().to_string();
    for (label, result) in [
        ("check", forcelab_check(&path)),
        ("run", forcelab_run(&path, &dir.join("out"))),
    ] {
        let stderr = assert_refused(
            result,
            &[
                &format!("{shown}:"),
                "`robot.initial_q.beam_joint`",
                "joint `beam_joint` starts at 7 rad, outside its URDF limits [",
            ],
        );
        assert!(!stderr.contains("blow-up"), "{label}: {stderr}");
    }
    assert!(!dir.join("out/log.csv").exists(), "no run started");
    // A 1000 s control period in a 0.2 s scene (it used to run 1e7 physics steps).
    let slow = scene("s", &beam_urdf(), "[controller]\nplugin = \"test_faults\"")
        .replace("control_rate_hz = 1000.0", "control_rate_hz = 0.001");
    let path = dir.write("slow.toml", &slow);
    assert_refused(
        forcelab_check(&path),
        &["`timing.control_rate_hz`: 0.001 is out of range: must be ≥ 1 and ≤ 100000"],
    );
    let short = scene("s", &beam_urdf(), "[controller]\nplugin = \"test_faults\"")
        .replace("duration_s = 0.2", "duration_s = 5e-324");
    let path = dir.write("short.toml", &short);
    assert_refused(
        forcelab_within(
            &[
                os("run"),
                path.as_os_str(),
                os("--out"),
                dir.join("out_short").as_os_str(),
                os("--quiet"),
            ],
            60,
        ),
        &["`duration_s`: 5e-324 s is shorter than one control period"],
    );
    assert!(!dir.join("out_short").exists(), "refused before any output");
}

#[test]
fn a_plugin_path_that_is_no_library_gets_the_loaders_reason() {
    let dir = TempDir::new("not_elf");
    let fake = dir.write("libfake.so", &"not a shared library\n".repeat(100));
    let path = dir.write(
        "scene.toml",
        &scene(
            "s",
            &beam_urdf(),
            &format!("[controller]\nplugin = {}", toml_path(&fake)),
        ),
    );
    let stderr = assert_refused(
        forcelab_check(&path),
        &[
            &format!("cannot load plugin {}: ", fake.display()),
            "invalid ELF header",
        ],
    );
    assert_eq!(
        stderr.matches(&fake.display().to_string()).count(),
        1,
        "{stderr}"
    );
}

#[test]
fn nan_and_inf_in_a_plotted_column_are_warned_about() {
    let dir = TempDir::new("plot_nan");
    let log = dir.write(
        "log.csv",
        "time_s,force_measured_n,q_beam_joint_rad\n0,1,0\n0.001,inf,0.1\n0.002,NaN,0.2\n0.003,2,0.3\n",
    );
    let (code, stdout, stderr) = forcelab_within(&[os("plot"), log.as_os_str()], 60);
    assert_eq!(code, Some(0), "{stderr}");
    assert_contains(
        &stderr,
        &["warning:", "column `force_measured_n`: 2 of 4 values are NaN, empty or infinite; those points are not drawn"],
    );
    assert!(stdout.contains("wrote"), "{stdout}");
}

#[test]
fn check_refuses_an_initial_energy_over_the_bound_and_warns_of_stiff_springs() {
    let dir = TempDir::new("energy");
    // I_zz = 0.01 kg·m² at 40 rad/s: 8 J, under the speed bound, over a 1 J energy bound.
    let text = scene(
        "s",
        &fixture("free_wheel.urdf"),
        "[robot.initial_qd]\nspin = 40.0\n\n[controller]\nplugin = \"test_faults\"\n\n[safety]\nmax_kinetic_energy_j = 1.0",
    );
    let path = dir.write("energy.toml", &text);
    assert_refused(
        forcelab_check(&path),
        &[
            "`robot.initial_qd`: the initial state has 8 J of kinetic energy, more than safety.max_kinetic_energy_j = 1 J",
        ],
    );
    // The beam's aluminium block made 100× stiffer on a 1 g surface: a period of 0.02 ms.
    let stiff = scene(
        "s",
        &beam_urdf(),
        "[controller]\nplugin = \"test_faults\"\n\n[environment]\npreset = \"aluminium\"\nstiffness_n_m = 1e8\nmass_kg = 1e-3\nsurface_point_m = [0.4, 0.0, 0.0]\nsurface_normal = [-1.0, 0.0, 0.0]",
    );
    let path = dir.write("stiff.toml", &stiff);
    let (code, stdout, stderr) = forcelab_check(&path);
    assert_eq!(code, Some(0), "a warning, not an error: {stderr}");
    assert!(stdout.contains(": ok ("), "{stdout}");
    assert_contains(
        &stderr,
        &[
            &format!("warning: {}:", path.display()),
            "`environment.stiffness_n_m`: 1e8 N/m on the surface's 0.001 kg oscillates with a period of",
            "integrating it stably needs at least 4 steps per period: timing.physics_dt_s =",
        ],
    );
}
