//! End-to-end tests of the implementation-realism chain (Volpe & Khosla §5–6) on real scenes
//! with the `joint_pd` plugin: the Lord 15/50 model's noise, sample age and weight
//! compensation (with and without the paper's 1° error in α₁), resolver quantisation, compute
//! latency at physics-step resolution, and the processor budget of §5.5.

use forcelab_runtime::{Quiet, RunObserver, StepView};
use forcelab_tests::{dd_arm_hold_scene, mean_std, read_summary, run_scene_text, Csv, TempDir};

/// Tool-down pose of the parameter sheet (tcp pointing −z).
const TOOL_DOWN: [(&str, f64); 2] = [("j2", 0.35), ("j3", -1.92)];
/// Arm stretched out, tool pointing +x (horizontal).
const HORIZONTAL: [(&str, f64); 0] = [];
/// Tool down, then tilted 45° by the wrist pitch j5.
const TILTED_45: [(&str, f64); 3] = [("j2", 0.35), ("j3", -1.92), ("j5", 0.785)];

/// Ticks of the first 0.5 s left out of the statistics (the sensor joint's ring-in).
const SETTLE_S: f64 = 0.5;

const G: f64 = 9.81;
/// The end effector beyond the gauges (URDF `end_effector`, the compensation's `tool_mass_kg`).
const TOOL_KG: f64 = 0.57;

fn ft_section(noise_n: f64) -> String {
    format!("[sensors.force_torque]\nforce_noise_n = {noise_n:?}\nweight_compensation = true\n")
}

/// Runs the hold scene; returns its log.
fn hold(dir: &TempDir, name: &str, q: &[(&str, f64)], extra: &str) -> Csv {
    let text = dd_arm_hold_scene(name, 2.5, 300.0, q, extra);
    run_scene_text(dir, name, &text, &mut Quiet).unwrap_or_else(|e| panic!("{name}: {e}"));
    Csv::log(&dir.join(name))
}

/// The values of `column` after [`SETTLE_S`].
fn settled(log: &Csv, column: &str) -> Vec<f64> {
    let t = log.col("time_s");
    log.col(column)
        .into_iter()
        .zip(t)
        .filter(|(_, t)| *t >= SETTLE_S)
        .map(|(v, _)| v)
        .collect()
}

/// Mean compensated force (fx, fy, fz) after settling, and the sample count.
fn mean_force(log: &Csv) -> ([f64; 3], usize) {
    let axes = ["ft_fx_n", "ft_fy_n", "ft_fz_n"].map(|c| settled(log, c));
    (axes.clone().map(|a| mean_std(&a).0), axes[0].len())
}

#[test]
fn sensor_noise_has_the_configured_level_and_the_weight_is_compensated() {
    // Still arm, free space, 0.1 N noise per axis: the std of each measured force axis is
    // within 10 % of 0.1 N, and its mean within 3σ/√N of zero (σ = 0.1 N, N ≈ 600 samples).
    let dir = TempDir::new("realism-noise");
    let log = hold(&dir, "noise", &TOOL_DOWN, &ft_section(0.1));
    for axis in ["ft_fx_n", "ft_fy_n", "ft_fz_n"] {
        let x = settled(&log, axis);
        let (mean, std) = mean_std(&x);
        let bound = 3.0 * 0.1 / (x.len() as f64).sqrt();
        eprintln!(
            "{axis}: mean {mean:.5} N, std {std:.5} N over {} samples",
            x.len()
        );
        assert!((std - 0.1).abs() < 0.01, "{axis}: std {std} N");
        assert!(mean.abs() < bound, "{axis}: mean {mean} N, bound {bound} N");
    }
}

#[test]
fn streamed_samples_are_never_older_than_one_sensor_period() {
    // 416 Hz sensor clock, stream delivery, 300 Hz control: every delivered sample is at most
    // 1/416 s old (to 1e-12 s).
    let dir = TempDir::new("realism-age");
    let log = hold(&dir, "age", &TOOL_DOWN, &ft_section(0.1));
    let ages = log.col("ft_sample_age_s");
    let max = ages.iter().copied().fold(0.0, f64::max);
    eprintln!(
        "max ft_sample_age_s = {max:.6} s (1/416 = {:.6} s)",
        1.0 / 416.0
    );
    assert!(ages.iter().all(|a| a.is_finite() && *a >= 0.0));
    assert!(max <= 1.0 / 416.0 + 1e-12, "max age {max} s");
    assert!(
        max > 0.5 / 416.0,
        "the ages should span the sensor period: max {max} s"
    );
}

#[test]
fn resolver_angles_are_whole_counts() {
    // 16-bit resolvers: every q_* value is a multiple of 2π/65536 (to 1e-12 rad).
    let dir = TempDir::new("realism-resolver");
    let log = hold(
        &dir,
        "resolver",
        &TILTED_45,
        "[sensors.resolvers]\nbits = 16\n",
    );
    let step = std::f64::consts::TAU / 65536.0;
    for name in log.names_with_prefix("q_") {
        for q in log.col(&name) {
            let counts = q / step;
            assert!(
                (counts - counts.round()).abs() * step < 1e-12,
                "{name} = {q} is not a whole count"
            );
        }
    }
}

#[test]
fn weight_compensation_holds_in_three_orientations_and_shows_the_alpha_1_error() {
    // Exact nominal model: mean compensated force within 3σ/√N (σ = 0.1 N) of zero per axis
    // in each pose. With the paper's 1° error in α₁ (a roll of j2's origin, see
    // engine/runtime/src/nominal.rs) the gravity the host subtracts is 1° off: a residual of
    // m·g·sin 1° = 0.0976 N appears, here in every pose (the error axis is horizontal), within
    // 3σ/√N·√3 + 5 % of it.
    let dir = TempDir::new("realism-weight");
    let poses: [(&str, &[(&str, f64)]); 3] = [
        ("down", &TOOL_DOWN),
        ("horizontal", &HORIZONTAL),
        ("tilted", &TILTED_45),
    ];
    let alpha = "[model_error]\njoint_origin_rpy_rad = { j2 = [0.01745, 0.0, 0.0] }\n";
    let expected = TOOL_KG * G * 0.01745f64.sin();
    for (name, q) in poses {
        let (mean, n) = mean_force(&hold(&dir, name, q, &ft_section(0.1)));
        let bound = 3.0 * 0.1 / (n as f64).sqrt();
        eprintln!("{name}: mean compensated force {mean:?} N (bound {bound:.4} N)");
        assert!(mean.iter().all(|m| m.abs() < bound), "{name}: {mean:?}");
        let extra = format!("{}{alpha}", ft_section(0.1));
        let (mean, _) = mean_force(&hold(&dir, &format!("{name}_alpha"), q, &extra));
        let residual = mean.iter().map(|m| m * m).sum::<f64>().sqrt();
        eprintln!(
            "{name} with 1° α₁ error: residual {residual:.4} N (m g sin 1° = {expected:.4} N)"
        );
        assert!(
            (residual - expected).abs() < bound * 3f64.sqrt() + 0.05 * expected,
            "{name}: residual {residual} N, expected {expected} N"
        );
    }
}

/// Records the beam joint's true velocity after every physics step.
#[derive(Default)]
struct StepVelocities {
    after_step: Vec<(u64, f64)>,
}

impl RunObserver for StepVelocities {
    fn after_step(&mut self, view: &StepView<'_>) {
        let mut qd = [0.0];
        view.plant.joint_velocities(&mut qd);
        self.after_step.push((view.plant.steps(), qd[0]));
    }
}

/// The beam rig under joint_pd at 400 Hz (25 steps of 0.1 ms per tick), reference stepping by
/// `step_rad` at 0.05 s (tick 20, physics step 500), with `latency`.
fn beam_run(dir: &TempDir, name: &str, step_rad: f64, latency: &str) -> StepVelocities {
    let text = format!(
        r#"name = "{name}"
duration_s = 0.1
seed = 3

[timing]
control_rate_hz = 400.0
physics_dt_s = 0.0001
{latency}

[robot]
urdf = {urdf}

[controller]
plugin = "joint_pd"

[controller.params]
kp_nm_rad = 20.0
kd_nm_s_rad = 0.5
gravity_compensation = false

[references.q_beam_joint]
profile = "step"
before = 0.0
after = {step_rad:?}
at_s = 0.05
"#,
        urdf =
            forcelab_tests::toml_path(&forcelab_tests::repo_path("robots/beam_rig/beam_rig.urdf")),
    );
    let mut observer = StepVelocities::default();
    run_scene_text(dir, name, &text, &mut observer).unwrap_or_else(|e| panic!("{name}: {e}"));
    observer
}

/// The plant step count after the first step whose velocity differs between two runs.
fn first_divergence(a: &StepVelocities, b: &StepVelocities) -> Option<u64> {
    a.after_step
        .iter()
        .zip(&b.after_step)
        .find(|(x, y)| x.1 != y.1)
        .map(|(x, _)| x.0)
}

#[test]
fn latency_delays_the_applied_command_by_whole_physics_steps() {
    // The command computed at tick 20 (step 500) reaches the plant at step 500 without latency
    // and at step 520 with latency_s = 0.002 (20 steps of 0.1 ms): the first step after which
    // the stepped run's true velocity differs from the unstepped run's is step 500 (the plant
    // then counts 501) or step 520 (521), exactly.
    let dir = TempDir::new("realism-latency");
    let mut first = Vec::new();
    for (label, latency) in [("none", ""), ("2ms", "latency_s = 0.002")] {
        let stepped = beam_run(&dir, &format!("{label}_step"), 0.1, latency);
        let flat = beam_run(&dir, &format!("{label}_flat"), 0.0, latency);
        let d = first_divergence(&stepped, &flat).expect("the step changes the motion");
        eprintln!(
            "latency {label}: first step with the new command = {}",
            d - 1
        );
        first.push(d);
    }
    assert_eq!(first, [501, 521]);
    assert_eq!(first[1] - first[0], 20);
}

/// Runs a 0.05 s hold with a `[processor]` table; returns `summary.json` → `processor`.
fn budget(dir: &TempDir, name: &str, rate_hz: f64, routine: &str, ft: bool) -> serde_json::Value {
    let mut extra = format!("[processor]\nroutines = [\"{routine}\"]\n");
    if ft {
        extra.push_str(&ft_section(0.1));
    }
    let text = dd_arm_hold_scene(name, 0.05, rate_hz, &TOOL_DOWN, &extra);
    run_scene_text(dir, name, &text, &mut Quiet).unwrap_or_else(|e| panic!("{name}: {e}"));
    let summary = read_summary(&dir.join(name));
    summary["processor"].clone()
}

#[test]
fn first_order_impedance_fits_400_hz_without_force_sensing_but_300_hz_with_it() {
    // §5.5: xg (eq. 25 + 9) without the F/T interrupts is feasible at 400 Hz; xfg with the
    // Lord sensor modelled (its 26.6 % interrupt load on the M68020) is not, but is at 300 Hz.
    let dir = TempDir::new("realism-budget");
    let xg = budget(&dir, "xg_400", 400.0, "xg", false);
    let xfg_400 = budget(&dir, "xfg_400", 400.0, "xfg", true);
    let xfg_300 = budget(&dir, "xfg_300", 300.0, "xfg", true);
    for (name, p) in [
        ("xg 400", &xg),
        ("xfg 400", &xfg_400),
        ("xfg 300", &xfg_300),
    ] {
        eprintln!(
            "{name} Hz: feasible {}, max feasible rate {:.1} Hz, force sensing {}",
            p["feasible"], p["max_feasible_rate_hz"], p["force_sensing"]
        );
    }
    assert_eq!(xg["force_sensing"], false);
    assert_eq!(xg["feasible"], true);
    assert_eq!(xfg_400["force_sensing"], true);
    assert_eq!(xfg_400["feasible"], false);
    assert_eq!(xfg_300["feasible"], true);
    let rate = |p: &serde_json::Value| p["max_feasible_rate_hz"].as_f64().expect("a number");
    assert!(rate(&xg) >= 400.0, "{xg}");
    assert!((300.0..400.0).contains(&rate(&xfg_300)), "{xfg_300}");
}
