//! The beam rig's strain-gauge electronics (`[sensors.strain_gauge]`, parameter sheet §3.3: a
//! 20 Hz low-pass and a 12-bit ADC over ±10 N) end to end, on the rate-driven press of
//! `scenes/jic/rate_tap.toml`: `torque_playback` commands 0.5 rad/s, the beam swings freely,
//! hits the aluminium block at 0.51 s and presses with F = K_t·N·η·K_p·ω_c / L = 6.28 N.
//!
//! The command is open loop, so the electronics change only what the controller reads (and
//! the log's `ft_*` columns, which show it), never the plant.

use forcelab_tests::{beam_scene, mean_std, repo_path, run_scene_text, toml_path, Csv, TempDir};

/// The calibrated standstill force of the scene's servo: K_t·N·η·K_p·ω_c / L, N.
const PRESS_N: f64 = 0.06 * 30.0 * 0.75 * 3.7234 * 0.5 / 0.40;
/// One count of the sheet's ADC: 10 N / 2^11, N.
const COUNT_N: f64 = 10.0 / 2048.0;
/// The ADC's top code, 2047 counts, N.
const TOP_N: f64 = 2047.0 * COUNT_N;

/// The rate-tap scene (as `scenes/jic/rate_tap.toml`, on `beam_scene`) with `sensors` after it.
fn rate_press(name: &str, sensors: &str) -> String {
    let rest = format!(
        r#"[robot.sensor]
joint = "gauge"
stiffness_n_m = [1.0e6, 2.8e4, 1.0e6]
stiffness_nm_rad = [50.0, 50.0, 50.0]
damping_n_s_m = [20.0, 0.83, 20.0]
damping_nm_s_rad = [0.001, 0.001, 0.001]

[environment]
preset = "aluminium"
stiffness_n_m = 2.0e6
damping_n_s_m = 20.0
mass_kg = 0.05
surface_point_m = [0.4, 0.0, 0.0]
surface_normal = [0.0, -1.0, 0.0]
size_m = [0.1, 0.05, 0.05]

[actuators.rate_servo]

[controller]
plugin = "torque_playback"
command = "rate"

[controller.params]
table_path = {table}

{sensors}"#,
        table = toml_path(&repo_path("scenes/jic/rate_table.csv")),
    );
    beam_scene(name, 1.0, -0.25, &rest).replace(
        "[robot.initial_q]",
        "contact_links = [\"tip\"]\n\n[robot.initial_q]",
    )
}

/// Runs `rate_press(name, sensors)` in `dir`: the log and the summary's
/// `force_sensor_saturations`.
fn run(dir: &TempDir, name: &str, sensors: &str) -> (Csv, Option<u64>) {
    let report = run_scene_text(
        dir,
        name,
        &rate_press(name, sensors),
        &mut forcelab_runtime::Quiet,
    )
    .unwrap_or_else(|e| panic!("{name}: {e}"));
    assert_eq!(report.summary.status, "ok");
    (
        Csv::log(&dir.join(name)),
        report.summary.force_sensor_saturations,
    )
}

/// Index of the first row in true contact.
fn contact_row(log: &Csv) -> usize {
    log.col("true_in_contact")
        .iter()
        .position(|&c| c > 0.5)
        .expect("the beam reaches the block")
}

/// Amplitude of the component at `f_hz` of `x` sampled at times `t` (2/N·|Σ x·e^{−jωt}|).
fn amplitude(x: &[f64], t: &[f64], f_hz: f64) -> f64 {
    let w = std::f64::consts::TAU * f_hz;
    let (re, im) = x.iter().zip(t).fold((0.0, 0.0), |(re, im), (v, tt)| {
        (re + v * (w * tt).cos(), im - v * (w * tt).sin())
    });
    2.0 * re.hypot(im) / x.len() as f64
}

/// Attenuation 1/|H(f)| of the Butterworth low-pass of `order` at 20 Hz.
fn predicted_attenuation(order: i32, f_hz: f64) -> f64 {
    (1.0 + (f_hz / 20.0).powi(2 * order)).sqrt()
}

/// The steady press reads the calibrated 6.28 N within one ADC count (measured 6.2793 N =
/// 1286 counts against 6.2832 N; the ideal joint wrench reads 6.2793 N), always a whole number
/// of counts; the other five components read 0 and the sample age is 0.
///
/// Before contact the ideal reading has a std of 0.23 N, but most of it is the beam's
/// acceleration at t = 0 (m_s·L·ω_c/τ ≈ 1.6 N decaying with the servo's τ = 8 ms), which the
/// 20 Hz filter passes (std 0.098 N with the electronics). The ringing is the gauge joint's
/// mode, at 123.5 Hz in free swing (the tip on k_s = 2.8e4 N/m against the servo-damped beam;
/// 107 Hz with the beam held): its amplitude at the periodogram peak of the ideal reading falls
/// by 40.5× through the order-2 filter (predicted 1/|H| = 38.1 at 123.5 Hz, 28.6 at 107 Hz)
/// and by 6.32× through the order-1 filter (predicted 6.26). The filtered impact peaks at
/// 6.83 N (ideal: 15.2 N): no saturation. The plant's ground truth is the same in every run.
#[test]
fn the_gauge_reads_the_press_within_a_count_and_filters_the_ringing() {
    let dir = TempDir::new("strain_gauge");
    let (ideal, none) = run(&dir, "ideal", "");
    let (order2, sat2) = run(&dir, "order2", "[sensors.strain_gauge]\n");
    let (order1, sat1) = run(
        &dir,
        "order1",
        "[sensors.strain_gauge]\nlowpass_order = 1\n",
    );
    assert_eq!(none, None, "no force-sensor saturation key without a model");
    assert_eq!((sat2, sat1), (Some(0), Some(0)));

    // The electronics never touch the plant (the rate command is open loop).
    for log in [&order2, &order1] {
        for col in [
            "true_contact_force_n",
            "true_qd_beam_joint_rad_s",
            "q_beam_joint_rad",
        ] {
            assert_eq!(log.col(col), ideal.col(col), "{col}");
        }
    }

    // The steady press: the last 0.3 s.
    let t = ideal.col("time_s");
    let steady = t.iter().position(|&x| x >= 0.7).expect("1 s run");
    let (ideal_f, _) = mean_std(&ideal.col("ft_fy_n")[steady..]);
    let fy = order2.col("ft_fy_n");
    let (gauge_f, gauge_std) = mean_std(&fy[steady..]);
    println!(
        "steady press: gauge {gauge_f:.5} N ({:.2} counts, std {gauge_std:.2e} N), ideal {ideal_f:.5} N, calibrated {PRESS_N:.5} N",
        gauge_f / COUNT_N
    );
    assert!(
        (gauge_f - PRESS_N).abs() <= COUNT_N + 0.002 * PRESS_N,
        "steady reading {gauge_f} vs {PRESS_N}"
    );
    assert!(
        (gauge_f - ideal_f).abs() <= COUNT_N,
        "{gauge_f} vs {ideal_f}"
    );
    assert!(gauge_std <= COUNT_N, "steady std {gauge_std}");
    for v in &fy {
        assert_eq!(
            (v / COUNT_N).round() * COUNT_N,
            *v,
            "{v} is not a whole count"
        );
    }
    for col in [
        "ft_fx_n",
        "ft_fz_n",
        "ft_tx_nm",
        "ft_ty_nm",
        "ft_tz_nm",
        "ft_sample_age_s",
    ] {
        assert!(order2.col(col).iter().all(|&v| v == 0.0), "{col}");
    }

    // The ringing before contact (to 5 ms before it).
    let k_contact = contact_row(&ideal);
    assert!(
        (0.3..0.8).contains(&t[k_contact]),
        "contact at {}",
        t[k_contact]
    );
    let free = ..k_contact - 5;
    let ideal_fy = &ideal.col("ft_fy_n")[free];
    let times = &t[free];
    let (f_ring, a_ideal) = (120..=600)
        .map(|i| f64::from(i) * 0.5)
        .map(|f| (f, amplitude(ideal_fy, times, f)))
        .fold((0.0, 0.0), |best, c| if c.1 > best.1 { c } else { best });
    let (_, std_ideal) = mean_std(ideal_fy);
    println!(
        "free swing: ideal std {std_ideal:.4} N, ringing at {f_ring} Hz with amplitude {a_ideal:.4} N"
    );
    assert!((100.0..140.0).contains(&f_ring), "ring frequency {f_ring}");
    for (order, log) in [(2, &order2), (1, &order1)] {
        let fy = &log.col("ft_fy_n")[free];
        let ratio = a_ideal / amplitude(fy, times, f_ring);
        let predicted = predicted_attenuation(order, f_ring);
        let at_107 = predicted_attenuation(order, 107.0);
        let (_, std) = mean_std(fy);
        println!(
            "order {order}: std {std:.4} N, ringing attenuated {ratio:.2}× (predicted {predicted:.2}× at {f_ring} Hz, {at_107:.2}× at 107 Hz)"
        );
        assert!(ratio >= at_107, "order {order}: {ratio} < {at_107}");
        assert!(
            (ratio / predicted - 1.0).abs() < 0.2,
            "order {order}: {ratio} vs {predicted}"
        );
    }

    // The filtered impact stays inside the ADC's range; the ideal one does not.
    let peak = |log: &Csv| log.col("ft_fy_n").iter().copied().fold(f64::MIN, f64::max);
    println!(
        "impact peak: ideal {:.3} N, order 2 {:.3} N",
        peak(&ideal),
        peak(&order2)
    );
    assert!(peak(&ideal) > 10.0);
    assert!(peak(&order2) < TOP_N);
}

/// With a 200 Hz low-pass the impact spike (15.2 N in the ideal reading) reaches the ADC and is
/// clipped at its top code, 2047 counts = 9.995 N (measured: 6 ticks), each clip counted in
/// `summary.json` → `force_sensor_saturations`; the steady press still reads 6.28 N.
#[test]
fn an_impact_spike_beyond_the_range_is_clipped_and_counted() {
    let dir = TempDir::new("strain_gauge_clip");
    let (log, saturations) = run(&dir, "wide", "[sensors.strain_gauge]\nlowpass_hz = 200.0\n");
    let fy = log.col("ft_fy_n");
    let top = fy.iter().filter(|&&v| v == TOP_N).count() as u64;
    let peak = fy.iter().copied().fold(f64::MIN, f64::max);
    println!("200 Hz: peak {peak} N, {top} ticks at the top code, saturations {saturations:?}");
    assert_eq!(peak, TOP_N, "clipped at 2047 counts");
    assert!(top > 0);
    assert_eq!(saturations, Some(top));
    // The clipped ticks are the impact, right after first contact.
    let k_contact = contact_row(&log);
    let first_top = fy.iter().position(|&v| v == TOP_N).expect("clipped");
    assert!(
        first_top >= k_contact && first_top < k_contact + 20,
        "{first_top}"
    );
    let (steady, _) = mean_std(&fy[fy.len() - 300..]);
    assert!(
        (steady - PRESS_N).abs() <= COUNT_N + 0.002 * PRESS_N,
        "{steady}"
    );
}

/// Noise before the ADC comes from the run's seed: the same seed gives the same readings, and
/// another seed other readings; the steady press then scatters with the configured std
/// (0.02 N; measured within 20 % over 300 ticks) around 6.28 N.
#[test]
fn gauge_noise_is_seeded_and_has_the_configured_std() {
    let dir = TempDir::new("strain_gauge_noise");
    let noisy = "[sensors.strain_gauge]\nnoise_n = 0.02\n";
    let (a, _) = run(&dir, "a", noisy);
    let (b, _) = run(&dir, "b", noisy);
    assert_eq!(
        a.col("ft_fy_n"),
        b.col("ft_fy_n"),
        "same seed, same readings"
    );
    let other = rate_press("c", noisy).replace("seed = 3", "seed = 4");
    run_scene_text(&dir, "c", &other, &mut forcelab_runtime::Quiet)
        .unwrap_or_else(|e| panic!("c: {e}"));
    let c = Csv::log(&dir.join("c"));
    assert_ne!(
        a.col("ft_fy_n"),
        c.col("ft_fy_n"),
        "another seed, other noise"
    );
    let fy = a.col("ft_fy_n");
    let (mean, std) = mean_std(&fy[fy.len() - 300..]);
    println!("noisy steady press: mean {mean:.4} N, std {std:.4} N");
    assert!((mean - PRESS_N).abs() < 0.01, "{mean}");
    assert!((std / 0.02 - 1.0).abs() < 0.2, "{std}");
}

/// A scene cannot have both the Lord sensor and the gauge electronics: the error names the
/// file, the line of `[sensors.strain_gauge]` and the key.
#[test]
fn the_lord_sensor_and_the_gauge_exclude_each_other() {
    let text = rate_press(
        "both",
        "[sensors.force_torque]\n\n[sensors.strain_gauge]\nlowpass_hz = 20.0\n",
    );
    let line = text
        .lines()
        .position(|l| l == "[sensors.strain_gauge]")
        .expect("table")
        + 1;
    let e = forcelab_scene::parse_scene(&text, std::path::Path::new("both.toml"))
        .expect_err("both sensor models");
    let shown = e.to_string();
    println!("{shown}");
    assert_eq!(
        (e.line, e.key_path.as_str()),
        (line, "sensors.strain_gauge")
    );
    assert!(shown.starts_with(&format!("both.toml:{line}:1: `sensors.strain_gauge`")));
    assert!(shown.contains("at most one of"), "{shown}");
}
