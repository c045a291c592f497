//! The `impedance` and `position_control` plugins on the DD Arm II, loaded from disk:
//! - with `use_force = false` both impedance modes are position controllers (Volpe & Khosla
//!   §4): `dynamics` (eq. 20) commands exactly the torques of `resolved_acceleration` (eq. 26
//!   without feedforward) with M = I, C = K_v, K = K_p, and `steady_state` (eq. 22) those of
//!   `cartesian_pd` (eq. 25) with Λ = M, C = K_v, K = K_p; compared on every logged
//!   `tau_cmd_*` column of a 0.5 s free-space run;
//! - on the bundled free-space sine (`scenes/volpe/impedance_*.toml`) the dynamics version
//!   tracks better than the steady-state approximation (§3.3): RMS error ratio ≤ 0.6
//!   (measured about 0.41: 3.2 mm against 7.9 mm);
//! - at the sheet's tool-down pose (j5 = 0, j4 ∥ j6) the dynamics version stops with an error
//!   that says the Jacobian is singular.

use forcelab_tests::{
    max_abs_diff, plugin_file, profile_dir, repo_path, run_scene_file, toml_path, Csv, TempDir,
    BUILD_COMMAND,
};

const PLUGINS: [&str; 2] = ["impedance", "position_control"];

fn require_my_plugins() {
    for p in PLUGINS {
        let path = profile_dir().join(plugin_file(p));
        assert!(
            path.is_file(),
            "missing {}: run `{BUILD_COMMAND}`",
            path.display()
        );
    }
}

/// The robot, sensors and timing of a bundled scene (everything before `[controller]`), made
/// loadable from a temporary directory, renamed and shortened to `duration_s`.
fn arm_prefix(name: &str, duration_s: f64) -> String {
    let text = std::fs::read_to_string(repo_path("scenes/volpe/impedance_dynamics.toml"))
        .unwrap_or_else(|e| panic!("cannot read the impedance scene: {e}"));
    let head = text.split("[controller]").next().unwrap_or_default();
    let urdf = toml_path(&repo_path("robots/dd_arm_ii/dd_arm_ii.urdf"));
    head.lines()
        .map(|l| match l {
            l if l.starts_with("name =") => format!("name = \"{name}\""),
            l if l.starts_with("duration_s =") => format!("duration_s = {duration_s:?}"),
            l if l.starts_with("urdf =") => format!("urdf = {urdf}"),
            l => l.to_owned(),
        })
        .collect::<Vec<_>>()
        .join("\n")
}

const X_REFERENCE: &str = r#"
[references.x_m]
profile = "sine"
offset = 0.6942220573878046
amplitude = 0.1
frequency_hz = 0.5
phase_rad = 1.5707963267948966
"#;

/// Runs `params` of `plugin` on the arm for `duration_s` with the x sine; returns the log.
fn run(dir: &TempDir, label: &str, plugin: &str, params: &str, duration_s: f64) -> Csv {
    let scene = format!(
        "{}\n[controller]\nplugin = \"{plugin}\"\n\n[controller.params]\n{params}\n{X_REFERENCE}",
        arm_prefix(label, duration_s)
    );
    let path = dir.write(&format!("{label}.toml"), &scene);
    let out = dir.join(label);
    let report = run_scene_file(&path, &out).unwrap_or_else(|e| panic!("{label}: {e}"));
    assert_eq!(
        report.summary.status, "ok",
        "{label}: {:?}",
        report.summary.error
    );
    Csv::log(&out)
}

/// Largest |Δτ| over every `tau_cmd_*` column of two runs, N·m.
fn torque_difference(a: &Csv, b: &Csv) -> f64 {
    let columns = a.names_with_prefix("tau_cmd_");
    assert_eq!(columns.len(), 6, "six commanded torques");
    columns
        .iter()
        .map(|c| max_abs_diff(&a.col(c), &b.col(c)))
        .fold(0.0, f64::max)
}

/// Largest |τ| over every `tau_cmd_*` column, N·m.
fn torque_scale(a: &Csv) -> f64 {
    a.names_with_prefix("tau_cmd_")
        .iter()
        .flat_map(|c| a.col(c))
        .fold(0.0, |m, t| m.max(t.abs()))
}

#[test]
fn impedance_without_force_commands_the_position_controllers_torques() {
    require_my_plugins();
    let dir = TempDir::new("impedance_equivalence");
    let pairs = [
        (
            "dynamics",
            "mode = \"dynamics\"\nuse_force = false\nm_kg = 1.0\nm_rot_kg_m2 = 1.0\nc_n_s_m = 60.0\nk_n_m = 900.0\nc_rot_nm_s_rad = 60.0\nk_rot_nm_rad = 900.0",
            "mode = \"resolved_acceleration\"\nacceleration_feedforward = false\nkp_1_s2 = 900.0\nkv_1_s = 60.0\nkp_rot_1_s2 = 900.0\nkv_rot_1_s = 60.0",
        ),
        (
            "steady_state",
            "mode = \"steady_state\"\nuse_force = false\nm_kg = 1.0\nm_rot_kg_m2 = 1.0\nc_n_s_m = 180.0\nk_n_m = 2700.0\nc_rot_nm_s_rad = 0.6\nk_rot_nm_rad = 9.0",
            "mode = \"cartesian_pd\"\nkp_n_m = 2700.0\nkv_n_s_m = 180.0\nkp_rot_nm_rad = 9.0\nkv_rot_nm_s_rad = 0.6",
        ),
    ];
    for (mode, impedance, position) in pairs {
        let a = run(&dir, &format!("imp_{mode}"), "impedance", impedance, 0.5);
        let b = run(
            &dir,
            &format!("pos_{mode}"),
            "position_control",
            position,
            0.5,
        );
        assert_eq!(a.rows.len(), 150, "{mode}: 0.5 s at 300 Hz");
        let (diff, scale) = (torque_difference(&a, &b), torque_scale(&a));
        // The same arithmetic on the same measurements: equal to rounding.
        assert!(
            diff <= 1e-9 * scale,
            "{mode}: impedance and position torques differ by {diff} N·m (scale {scale} N·m)"
        );
        assert!(scale > 100.0, "{mode}: the arm is driven ({scale} N·m)");
    }
}

/// RMS of the tool position error |x_c − x_m| over the run, from the logged tool positions;
/// checks that the commanded x is the scene's reference.
fn rms_tracking_error(log: &Csv) -> f64 {
    let axes = ["x", "y", "z"];
    let measured: Vec<Vec<f64>> = axes
        .iter()
        .map(|a| log.col(&format!("ctl_MezP_tool_{a}_m")))
        .collect();
    let commanded: Vec<Vec<f64>> = axes
        .iter()
        .map(|a| log.col(&format!("ctl_RefP_tool_{a}_m")))
        .collect();
    assert!(max_abs_diff(&commanded[0], &log.col("ref_x_m")) < 1e-12);
    let n = log.rows.len();
    let sum: f64 = (0..n)
        .map(|i| {
            (0..3)
                .map(|a| (measured[a][i] - commanded[a][i]).powi(2))
                .sum::<f64>()
        })
        .sum();
    (sum / n as f64).sqrt()
}

fn run_bundled(dir: &TempDir, scene: &str) -> f64 {
    let out = dir.join(scene);
    let path = repo_path(&format!("scenes/volpe/{scene}.toml"));
    let report = run_scene_file(&path, &out).unwrap_or_else(|e| panic!("{scene}: {e}"));
    assert_eq!(
        report.summary.status, "ok",
        "{scene}: {:?}",
        report.summary.error
    );
    assert_eq!(
        report.summary.torque_saturations, 0,
        "{scene}: sensible gains"
    );
    rms_tracking_error(&Csv::log(&out))
}

#[test]
fn impedance_with_dynamics_tracks_the_free_space_sine_better_than_steady_state() {
    require_my_plugins();
    let dir = TempDir::new("impedance_tracking");
    let dynamics = run_bundled(&dir, "impedance_dynamics");
    let steady = run_bundled(&dir, "impedance_steady_state");
    let ratio = dynamics / steady;
    eprintln!(
        "RMS tracking error: dynamics {:.2} mm, steady state {:.2} mm, ratio {ratio:.2}",
        dynamics * 1e3,
        steady * 1e3
    );
    assert!(dynamics < 0.005, "dynamics: {dynamics} m RMS");
    assert!(
        ratio <= 0.6,
        "ratio {ratio}: dynamics {dynamics} m, steady state {steady} m"
    );
}

#[test]
fn dynamics_mode_reports_the_singular_jacobian_of_the_tool_down_pose() {
    require_my_plugins();
    let dir = TempDir::new("impedance_singular");
    let scene = arm_prefix("singular", 0.1)
        .replace("j5 = -0.5", "j5 = 0.0")
        .replace("j3 = -1.42", "j3 = -1.92");
    let text = format!(
        "{scene}\n[controller]\nplugin = \"impedance\"\n[controller.params]\nmode = \"dynamics\"\n"
    );
    let path = dir.write("singular.toml", &text);
    let message = match run_scene_file(&path, &dir.join("out")) {
        Ok(report) => report.summary.error.unwrap_or_default(),
        Err(e) => e.to_string(),
    };
    assert!(message.contains("tool Jacobian is singular"), "{message}");
}
