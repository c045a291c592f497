//! Volpe & Khosla §6.1 / Fig. 7: the n-cycle differenced velocity (eq. 27) lags the true
//! velocity by its group delay n·T/2, so the lag grows with n. `scenes/volpe/velocity_lag.toml`
//! run with n = 3, 5 and 10: the lag the summary measures at the contact oscillation frequency
//! must grow with n and match n·T/2 within 20 % (the tolerance; measured within 8 %).

use forcelab_tests::{repo_path, run_scene_file, TempDir};

fn lag_for_window(n: usize) -> (f64, f64, f64) {
    let text = std::fs::read_to_string(repo_path("scenes/volpe/velocity_lag.toml")).expect("scene");
    let urdf = forcelab_tests::toml_path(&repo_path("robots/dd_arm_ii/dd_arm_ii.urdf"));
    let text = text
        .replace("\"../../robots/dd_arm_ii/dd_arm_ii.urdf\"", &urdf)
        // n on the arm joints that carry the force axis's velocity; the wrist keeps 3: its
        // rotational damping on a 10-cycle difference makes the tool's roll unstable (j6 past
        // 50 rad/s at 2.4 s, at 4 and at 64 substeps alike), which before issue 28 only the
        // implicit springs' numerical damping of the sensor joint had hidden.
        .replace("window = 3", &format!("window = [{n}, {n}, {n}, 3]"));
    let dir = TempDir::new(&format!("velocity_lag_{n}"));
    let scene = dir.write("scene.toml", &text);
    let report =
        run_scene_file(&scene, &dir.join("out")).unwrap_or_else(|e| panic!("n = {n}: {e}"));
    let s = &report.summary;
    let lag = s.velocity_lag_s.expect("velocity_lag_s");
    let expected = s.velocity_lag_expected_s.expect("velocity_lag_expected_s");
    let f = s.oscillation_hz.expect("oscillation_hz");
    println!(
        "n = {n}: lag {:.2} ms (n·T/2 = {:.2} ms) at {f:.2} Hz, phase {:.1}°",
        lag * 1e3,
        expected * 1e3,
        360.0 * lag * f
    );
    (lag, expected, f)
}

#[test]
fn differenced_velocity_lag_grows_with_n_and_matches_the_group_delay() {
    let period = 1.0 / 300.0;
    let mut previous = 0.0;
    for n in [3, 5, 10] {
        let (lag, expected, f) = lag_for_window(n);
        // The effective window weighs each joint's share of the axis velocity: the wrist's
        // (window 3) is about 1e-8 of it here.
        assert!((expected - n as f64 * period / 2.0).abs() < 1e-6 * expected);
        assert!(
            (lag - expected).abs() < 0.2 * expected,
            "n = {n}: lag {lag} vs {expected}"
        );
        assert!(
            lag > previous,
            "the lag must grow with n: {lag} after {previous}"
        );
        assert!(f > 3.0 && f < 30.0, "contact oscillation {f} Hz");
        previous = lag;
    }
}
