//! `[timing] substeps` reaches Rapier: the beam rig's kicked hold under the C joint PD,
//! run at 1, 2, 4 and 16 substeps, converges at first order towards the 16-substep run (the
//! integration error goes with dt / substeps), and `manifest.json` records the count.
//! `[timing] solver_iterations` reaches Rapier too: the arm press solves its contact and joint
//! friction differently with 8 iterations per substep, holds the same force to within the
//! solver's tolerance, and `manifest.json` records the count.

use forcelab_tests::{beam_scene, forcelab_run, read_manifest, repo_path, toml_path, Csv, TempDir};

/// The kicked hold at `substeps` (None: the default); returns the true joint velocity column.
fn run(dir: &TempDir, substeps: Option<u32>) -> Vec<f64> {
    let mut text = beam_scene(
        "substeps",
        0.5,
        -0.3,
        "[controller]\nplugin = \"c_joint_pd\"\n\n[controller.params]\nkp = 20.0\nkd = 1.0",
    )
    .replace(
        "[robot.initial_q]",
        "[robot.initial_qd]\nbeam_joint = 2.0\n\n[robot.initial_q]",
    );
    if let Some(n) = substeps {
        text = text.replace(
            "control_rate_hz = 1000.0",
            &format!("control_rate_hz = 1000.0\nsubsteps = {n}"),
        );
    }
    let name = format!("n{}", substeps.map_or("default".into(), |n| n.to_string()));
    let log = run_recorded(dir, &name, &text, ("substeps", substeps.unwrap_or(4)));
    let q = log.index("true_qd_beam_joint_rad_s");
    log.rows.iter().map(|r| r[q]).collect()
}

/// Runs scene `text` as `name`, checks that `manifest.json` records `key = value`; the log.
fn run_recorded(dir: &TempDir, name: &str, text: &str, (key, value): (&str, u32)) -> Csv {
    let scene = dir.write(&format!("{name}.toml"), text);
    let out = dir.join(&format!("out_{name}"));
    let (code, _, stderr) = forcelab_run(&scene, &out);
    assert_eq!(code, Some(0), "{stderr}");
    assert_eq!(read_manifest(&out)[key], value, "manifest.json `{key}`");
    Csv::log(&out)
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

#[test]
fn the_motion_converges_in_substeps_at_first_order() {
    let dir = TempDir::new("substeps");
    let fine = run(&dir, Some(16));
    let default = run(&dir, None);
    let errors: Vec<f64> = [1, 2, 4]
        .iter()
        .map(|&n| max_diff(&run(&dir, Some(n)), &fine))
        .collect();
    assert_eq!(max_diff(&default, &run(&dir, Some(4))), 0.0, "default = 4");
    // First order: halving the substep about halves the error (to 16 substeps' solution,
    // itself 1/16 of the way from exact: the ratio of e(n) and e(2n) is (1/n − 1/16) /
    // (1/2n − 1/16), 2.14 for n = 1, 2.33 for n = 2).
    for (i, pair) in errors.windows(2).enumerate() {
        let ratio = pair[0] / pair[1];
        assert!(
            (1.6..3.2).contains(&ratio),
            "e({}) / e({}) = {ratio} (errors {errors:?})",
            1 << i,
            2 << i
        );
    }
    eprintln!("max |Δq̇| from 16 substeps at 1, 2, 4: {errors:?} rad/s");
    assert!(errors[2] > 0.0, "{errors:?}");
}

/// `scenes/demo/arm_press.toml` with `solver_iterations` (None: the default); returns the mean
/// true contact force over the last 0.5 s of the hold, N, and the whole contact-force column.
fn press(dir: &TempDir, iterations: Option<u32>) -> (f64, Vec<f64>) {
    let bundled = std::fs::read_to_string(repo_path("scenes/demo/arm_press.toml"))
        .expect("scenes/demo/arm_press.toml");
    // The opening quote and the path of the TOML string `toml_path` makes, without its close.
    let robots = toml_path(&repo_path("robots"));
    let mut text = bundled.replace("\"../../robots", robots.trim_end_matches('"'));
    if let Some(n) = iterations {
        text = text.replace(
            "control_rate_hz = 300.0",
            &format!("control_rate_hz = 300.0\nsolver_iterations = {n}"),
        );
    }
    let name = format!(
        "press_i{}",
        iterations.map_or("default".into(), |n| n.to_string())
    );
    let log = run_recorded(
        dir,
        &name,
        &text,
        ("solver_iterations", iterations.unwrap_or(1)),
    );
    let (t, f) = (log.index("time_s"), log.index("true_contact_force_n"));
    let held: Vec<f64> = log
        .rows
        .iter()
        .filter(|r| r[t] >= 2.0)
        .map(|r| r[f])
        .collect();
    assert!(!held.is_empty(), "no hold in the log");
    let mean = held.iter().sum::<f64>() / held.len() as f64;
    (mean, log.rows.iter().map(|r| r[f]).collect())
}

#[test]
fn solver_iterations_reach_the_contact_and_friction_solve() {
    let dir = TempDir::new("solver_iterations");
    let (default_held, default_force) = press(&dir, None);
    let (one_held, one_force) = press(&dir, Some(1));
    assert_eq!(max_diff(&default_force, &one_force), 0.0, "default = 1");
    let (eight_held, eight_force) = press(&dir, Some(8));
    let moved = max_diff(&one_force, &eight_force);
    eprintln!(
        "held force {one_held:.4} N at 1 iteration, {eight_held:.4} N at 8; largest contact-force \
         difference {moved:.3e} N"
    );
    assert!(
        moved > 1e-6,
        "the iterations do not reach the solver: {moved}"
    );
    // The held force is set by the substep (BENCHMARKS.md, "Substeps": 29.64 N at the
    // default, 28.50 N converged), not by the solver's iterations: within 1 N of each other.
    assert!(
        (default_held - eight_held).abs() < 1.0 && (25.0..35.0).contains(&eight_held),
        "held {default_held} N at 1 iteration, {eight_held} N at 8"
    );
}
