//! Controller ABI versions and declarations, end to end with the real binary:
//! - the C joint PD as built against ABI 1.0, 1.1 and 1.2 (frozen sources and headers in
//!   `tests/fixtures/abi_1_0`, `abi_1_1`, `abi_1_2`) still loads on today's host and gives the
//!   same `log.csv`, byte for byte, as today's 1.3 build of the same law;
//! - a 1.2 C plugin's declared parameters are enforced before create (typo, wrong kind, out of
//!   range: a scene error at the key's line) and their defaults applied;
//! - `forcelab plugin info` and `forcelab plugin check` report what a plugin declares and how it
//!   fares, for good plugins and a crashing one.

use forcelab_tests::{beam_scene, forcelab, forcelab_run, read_manifest, read_summary, TempDir};

/// The frozen plugins' libraries, built by tests/build.rs.
const ABI_1_0: &str = env!("FORCELAB_TEST_ABI_1_0_SO");
const ABI_1_1: &str = env!("FORCELAB_TEST_ABI_1_1_SO");
const ABI_1_2: &str = env!("FORCELAB_TEST_ABI_1_2_SO");

/// A beam-rig hold with a kick under the C joint PD at `plugin` (a path or a name).
fn hold_scene(plugin: &str, params: &str) -> String {
    let text = beam_scene(
        "c_hold",
        0.5,
        -0.3,
        &format!("[controller]\nplugin = {plugin:?}\n\n[controller.params]\n{params}"),
    );
    text.replace(
        "[robot.initial_q]",
        "[robot.initial_qd]\nbeam_joint = 0.5\n\n[robot.initial_q]",
    )
}

/// Runs a scene text; returns (exit code, stderr, output dir).
fn run(dir: &TempDir, name: &str, text: &str) -> (Option<i32>, String, std::path::PathBuf) {
    let scene = dir.write(&format!("{name}.toml"), text);
    let out = dir.join(&format!("out_{name}"));
    let (code, _, stderr) = forcelab_run(&scene, &out);
    (code, stderr, out)
}

#[test]
fn plugins_built_against_abi_1_0_1_1_and_1_2_run_as_today_s_build_does() {
    let dir = TempDir::new("abi_versions");
    let params = "kp = 20.0\nkd = 1.0";
    let (code, stderr, today) = run(&dir, "v1_3", &hold_scene("c_joint_pd", params));
    assert_eq!(code, Some(0), "{stderr}");
    let expected = std::fs::read(today.join("log.csv")).expect("log.csv");
    for (version, lib) in [("1.0", ABI_1_0), ("1.1", ABI_1_1), ("1.2", ABI_1_2)] {
        let name = format!("v{}", version.replace('.', "_"));
        let (code, stderr, out) = run(&dir, &name, &hold_scene(lib, params));
        assert_eq!(code, Some(0), "ABI {version}: {stderr}");
        let m = read_manifest(&out);
        assert_eq!(m["plugin"]["abi"], version, "{m}");
        // 1.0 and 1.1 declare nothing; 1.2 declares its table.
        assert_eq!(m["plugin"]["params"].is_null(), version != "1.2", "{m}");
        let log = std::fs::read(out.join("log.csv")).expect("log.csv");
        assert!(
            log == expected,
            "ABI {version}: log.csv differs from the 1.3 build's"
        );
    }
    // The hold itself: the kick is undone.
    let summary = read_summary(&today);
    assert_eq!(summary["status"], "ok");
    let m = read_manifest(&today);
    assert_eq!(m["plugin"]["abi"], "1.3");
    assert_eq!(m["plugin"]["params_used"]["kp"], 20.0);
}

#[test]
fn declared_parameters_of_a_c_plugin_are_checked_at_their_line_and_defaulted() {
    let dir = TempDir::new("c_declared");
    let cases = [
        (
            "typo",
            "kp = 20.0\nkdd = 1.0",
            "unknown parameter `kdd` for c_joint_pd (did you mean `kd`?",
        ),
        (
            "kind",
            "kp = true",
            "parameter `kp` of c_joint_pd: expected a number, found a boolean",
        ),
        (
            "range",
            "kd = -1.0",
            "parameter `kd` of c_joint_pd: expected a value >= 0, found -1",
        ),
    ];
    for (name, params, words) in cases {
        let text = hold_scene("c_joint_pd", params);
        let line = 1 + text
            .lines()
            .position(|l| l == params.lines().last().unwrap_or(""))
            .expect("the key's line");
        let (code, stderr, _) = run(&dir, name, &text);
        assert_eq!(code, Some(2), "{name}: {stderr}");
        assert!(stderr.contains(words), "{name}: {stderr}");
        let at = format!("{name}.toml:{line}:");
        assert!(stderr.contains(&at), "{name}: no `{at}` in {stderr}");
    }
    // Left out, kp and kd take their declared defaults (200 and 20), handed to create.
    let (code, stderr, out) = run(&dir, "defaults", &hold_scene("c_joint_pd", ""));
    assert_eq!(code, Some(0), "{stderr}");
    let used = &read_manifest(&out)["plugin"]["params_used"];
    assert_eq!(
        (used["kp"].as_f64(), used["kd"].as_f64()),
        (Some(200.0), Some(20.0))
    );
}

#[test]
fn plugin_info_prints_declarations_channels_and_roles() {
    let out = forcelab(&["plugin".as_ref(), "info".as_ref(), "c_joint_pd".as_ref()]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{text}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for words in [
        "c_joint_pd 0.1.0  (controller ABI 1.3",
        "parameters (fixed for the run: no set_param):",
        "kp [N*m/rad]  number (default 200.0, >= 0)",
        "joint stiffness",
        "q_err_0 [rad]",
    ] {
        assert!(text.contains(words), "no `{words}` in:\n{text}");
    }
    let out = forcelab(&[
        "plugin".as_ref(),
        "info".as_ref(),
        "explicit_force".as_ref(),
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    for words in [
        "SHybrid []  role regime",
        "MezXVel [m/s]  role axis_velocity",
        "routines: xfg",
    ] {
        assert!(text.contains(words), "no `{words}` in:\n{text}");
    }
    let out = forcelab(&[
        "plugin".as_ref(),
        "info".as_ref(),
        ABI_1_0.as_ref(),
        "--json".as_ref(),
    ]);
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).expect("--json is JSON");
    assert_eq!(json["abi"], "1.0");
    assert!(json["params"].is_null());
}

#[test]
fn plugin_check_passes_a_good_plugin_and_reports_a_crash() {
    let out = forcelab(&[
        "plugin".as_ref(),
        "check".as_ref(),
        "c_joint_pd".as_ref(),
        "--ticks".as_ref(),
        "200".as_ref(),
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{text}");
    assert!(text.contains("ran 200 of 200 ticks, status ok"), "{text}");
    assert!(text.contains("step time: mean"), "{text}");
    assert!(text.contains("result: no problem found"), "{text}");

    // test_faults segfaults at tick 20 when asked to.
    let dir = TempDir::new("plugin_check_crash");
    let scene = dir.write(
        "crash.toml",
        &beam_scene(
            "crash",
            0.5,
            -0.3,
            "[controller]\nplugin = \"test_faults\"\n\n[controller.params]\nmode = \"segfault\"\nat_tick = 20",
        ),
    );
    let out = forcelab(&[
        "plugin".as_ref(),
        "check".as_ref(),
        "test_faults".as_ref(),
        scene.as_os_str(),
        "--ticks".as_ref(),
        "100".as_ref(),
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{text}");
    assert!(text.contains("PROBLEM: status crashed"), "{text}");
    assert!(text.contains("SIGSEGV"), "{text}");
    // The crash is after tick 19: the 20 rows before it are the log's.
    assert!(text.contains("after tick 19"), "{text}");
}

#[test]
fn plugin_check_cites_the_users_scene_at_the_parameters_line() {
    let dir = TempDir::new("plugin_check_located");
    let text = beam_scene(
        "typo",
        0.5,
        -0.3,
        "[controller]\nplugin = \"joint_pd\"\n\n[controller.params]\nkpp_nm_rad = 20.0\n",
    );
    let line = text
        .lines()
        .position(|l| l.starts_with("kpp_nm_rad"))
        .expect("the typo's line")
        + 1;
    let scene = dir.write("typo.toml", &text);
    let out = forcelab(&[
        "plugin".as_ref(),
        "check".as_ref(),
        "joint_pd".as_ref(),
        scene.as_os_str(),
    ]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{stdout}");
    let at = format!("{}:{line}:", scene.display());
    assert!(
        stdout.contains(&at) && stdout.contains("did you mean `kp_nm_rad`"),
        "not located at {at}:\n{stdout}"
    );
    assert!(
        !stdout.contains("forcelab-plugin-"),
        "a temporary file: {stdout}"
    );
}

#[test]
fn run_takes_another_plugin_and_a_tick_count_from_the_command_line() {
    let dir = TempDir::new("run_overrides");
    let scene = dir.write(
        "hold.toml",
        &hold_scene("c_joint_pd", "kp = 20.0\nkd = 1.0"),
    );
    let out = dir.join("out");
    let ran = forcelab(&[
        "run".as_ref(),
        scene.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
        "--quiet".as_ref(),
        "--plugin".as_ref(),
        ABI_1_2.as_ref(),
        "--ticks".as_ref(),
        "30".as_ref(),
    ]);
    assert!(
        ran.status.success(),
        "{}",
        String::from_utf8_lossy(&ran.stderr)
    );
    let m = read_manifest(&out);
    assert_eq!(
        m["plugin"]["abi"], "1.2",
        "the plugin given on the command line ran"
    );
    assert_eq!(read_summary(&out)["control_ticks"], 30);
}
