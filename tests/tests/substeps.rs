//! `[timing] substeps` reaches Rapier: the beam rig's kicked hold under the C joint PD,
//! run at 1, 2, 4 and 16 substeps, converges at first order towards the 16-substep run (the
//! integration error goes with dt / substeps), and `manifest.json` records the count.

use forcelab_tests::{beam_scene, forcelab_run, read_manifest, Csv, TempDir};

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
    let scene = dir.write(&format!("{name}.toml"), &text);
    let out = dir.join(&format!("out_{name}"));
    let (code, _, stderr) = forcelab_run(&scene, &out);
    assert_eq!(code, Some(0), "{stderr}");
    let manifest = read_manifest(&out);
    assert_eq!(manifest["substeps"], substeps.unwrap_or(4));
    let log = Csv::log(&out);
    let q = log.index("true_qd_beam_joint_rad_s");
    log.rows.iter().map(|r| r[q]).collect()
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
