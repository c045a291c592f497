//! Tests of the sensor, its delivery and the host conversion. Tolerances are stated per test.

use super::*;
use forcelab_model::Wrench;
use nalgebra::{UnitQuaternion, Vector3};

const RATE: f64 = 416.0;
const G: Vector3<f64> = Vector3::new(0.0, 0.0, -9.81);

fn sensor_with(config: FtSensorConfig, name: &str) -> FtSensor {
    FtSensor::new(config, 2024, name).expect("valid config")
}

fn noiseless() -> FtSensorConfig {
    FtSensorConfig {
        force_noise_n: 0.0,
        torque_noise_nm: 0.0,
        phase_s: Some(0.0),
        ..FtSensorConfig::default()
    }
}

/// Host conversion with the sensor's bias configured and the given tool mass.
fn host(sensor: &FtSensor, mass_kg: f64) -> Sgtoft {
    let config = SgtoftConfig {
        tool: ToolLoad {
            mass_kg,
            ..ToolLoad::default()
        },
        bias: sensor.config().gauge_bias,
        ..SgtoftConfig::default()
    };
    Sgtoft::new(sensor.nominal_calibration(), config).expect("invertible")
}

/// The next `n` clock samples of a constant wrench, one update per sensor instant.
fn samples(sensor: &mut FtSensor, wrench: &[f64; 6], n: usize) -> Vec<GaugeSample> {
    let wrench = Wrench::from_array(*wrench);
    let phase = sensor.phase_s();
    let start = sensor.latest().map_or(0, |s| s.index + 1) as usize;
    (start..start + n)
        .map(|i| {
            sensor.update(phase + i as f64 / RATE, &wrench);
            *sensor.latest().expect("a sample")
        })
        .collect()
}

fn mean_std(values: &[[f64; 6]], axis: usize) -> (f64, f64) {
    let n = values.len() as f64;
    let mean = values.iter().map(|v| v[axis]).sum::<f64>() / n;
    let var = values.iter().map(|v| (v[axis] - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, var.sqrt())
}

/// The static wrench of the tool's weight at sensor rotation `r` (what the plant would report).
fn weight_wrench(r: &UnitQuaternion<f64>) -> [f64; 6] {
    let tool = ToolLoad::default();
    let f = -tool.mass_kg * (r.inverse() * G);
    let t = tool.com_m.cross(&f);
    [f.x, f.y, f.z, t.x, t.y, t.z]
}

/// One sample of the sensor `cfg` under `fx_n` along its x axis, converted at the identity
/// rotation: [fx fy fz tx ty tz].
fn pressed_along_x(cfg: FtSensorConfig, fx_n: f64) -> [f64; 6] {
    let mut s = sensor_with(cfg, "ft_sensor");
    let h = host(&s, 0.0);
    s.update(0.0, &Wrench::from_array([fx_n, 0.0, 0.0, 0.0, 0.0, 0.0]));
    let gauges = s.latest().expect("sample").gauges;
    h.convert(&gauges, &UnitQuaternion::identity(), &G)
        .to_array()
}

fn converted(host: &Sgtoft, s: &[GaugeSample], r: &UnitQuaternion<f64>) -> Vec<[f64; 6]> {
    s.iter()
        .map(|x| host.convert(&x.gauges, r, &G).to_array())
        .collect()
}

#[test]
fn noise_std_per_axis_matches_config() {
    // 4000 samples of a constant wrench: std within 10 % of the configured value on all six
    // axes, and the mean within 4σ/√N (+ one count of force) of the truth.
    let cfg = FtSensorConfig::default();
    let (fs, ts) = (cfg.force_noise_n, cfg.torque_noise_nm);
    let mut s = sensor_with(cfg, "ft_sensor");
    let w = [5.0, -3.0, 20.0, 0.1, -0.2, 0.05];
    let out = converted(
        &host(&s, 0.0),
        &samples(&mut s, &w, 4000),
        &UnitQuaternion::identity(),
    );
    for (axis, truth) in w.iter().enumerate() {
        let (mean, std) = mean_std(&out, axis);
        let target = if axis < 3 { fs } else { ts };
        assert!(
            (std / target - 1.0).abs() < 0.10,
            "axis {axis}: std {std} vs {target}"
        );
        let tol = 4.0 * target / 4000f64.sqrt() + if axis < 3 { 0.015 } else { 0.0 };
        assert!(
            (mean - truth).abs() < tol,
            "axis {axis}: mean {mean} vs {truth}"
        );
    }
}

#[test]
fn gauges_are_integer_counts_and_a_ramp_steps_one_count() {
    let mut s = sensor_with(noiseless(), "ft_sensor");
    let mut prev: Option<[f64; 8]> = None;
    let mut steps = 0;
    for i in 0..2000 {
        let w = [0.0, 0.0, 2e-3 * f64::from(i), 0.0, 0.0, 0.0];
        s.update(f64::from(i) / RATE, &Wrench::from_array(w));
        let g = s.latest().expect("sample").gauges;
        assert!(g.iter().all(|x| x.fract() == 0.0), "{g:?}");
        if let Some(p) = prev {
            for (a, b) in g.iter().zip(&p) {
                let d = a - b;
                assert!(d == 0.0 || d.abs() == 1.0, "step of {d} counts at {i}");
                steps += usize::from(d != 0.0);
            }
        }
        prev = Some(g);
    }
    assert!(steps > 100, "only {steps} one-count steps over the ramp");
}

#[test]
fn saturation_beyond_the_rated_range_is_flagged() {
    // Default mounting: plant x is the sensor axis (gauge z, rated 178 N); plant z is gauge −x
    // (rated 66.7 N).
    let mut s = sensor_with(noiseless(), "ft_sensor");
    let mut flag = |t: f64, w: [f64; 6]| {
        s.update(t, &Wrench::from_array(w));
        s.latest().expect("sample").saturated
    };
    assert!(!flag(0.0, [170.0, 0.0, 0.0, 0.0, 0.0, 0.0]));
    assert!(flag(1.0 / RATE, [180.0, 0.0, 0.0, 0.0, 0.0, 0.0]));
    assert!(!flag(2.0 / RATE, [0.0, 0.0, 60.0, 0.0, 0.0, 0.0]));
    assert!(flag(3.0 / RATE, [0.0, 0.0, 70.0, 0.0, 0.0, 0.0]));
    assert!(flag(4.0 / RATE, [0.0, 0.0, 0.0, 0.0, 6.0, 0.0]));
    // Far beyond: the ADC clips and the flag stays set.
    let mut s = sensor_with(noiseless(), "ft_sensor");
    s.update(0.0, &Wrench::from_array([0.0, 0.0, 0.0, 80.0, 0.0, 0.0]));
    let g = s.latest().expect("sample");
    assert!(
        g.saturated && g.gauges.iter().any(|x| x.abs() >= 32767.0),
        "{g:?}"
    );
}

/// Runs physics at 30 kHz for `seconds` with a control tick at 300 Hz; returns what was delivered.
fn run_ticks(mode: Delivery, seconds: f64) -> Vec<Delivered> {
    let mut s = sensor_with(FtSensorConfig::default(), "ft_sensor");
    let mut d = FtDelivery::new(mode).expect("valid");
    let steps = (seconds * 30_000.0) as u64;
    let mut out = Vec::new();
    for k in 1..=steps {
        let t = k as f64 / 30_000.0;
        s.update(t, &Wrench::from_array([0.0; 6]));
        if k % 100 == 0 {
            out.extend(d.at_tick(t, &mut s));
        }
    }
    out
}

#[test]
fn stream_at_300_hz_ages_at_most_one_period_and_skips_one_in_four() {
    let got = run_ticks(Delivery::Stream, 2.0);
    assert!(got.len() >= 590, "{} ticks delivered", got.len());
    let max_age = got.iter().map(|d| d.age_s).fold(0.0, f64::max);
    assert!(max_age <= 1.0 / RATE + 1e-9, "max age {max_age}");
    assert!(got.iter().all(|d| d.age_s >= 0.0));
    let (first, last) = (got[0].sample.index, got[got.len() - 1].sample.index);
    let mut idx: Vec<u64> = got.iter().map(|d| d.sample.index).collect();
    idx.dedup();
    let span = (last - first + 1) as f64;
    let skipped = 1.0 - idx.len() as f64 / span;
    // 1 − 300/416 = 0.279: "ignore one of every four sets".
    assert!(
        (0.25..0.31).contains(&skipped),
        "skipped fraction {skipped}"
    );
}

#[test]
fn on_request_is_limited_to_250_hz() {
    let got = run_ticks(Delivery::OnRequest { max_rate_hz: 250.0 }, 1.0);
    let stale = got.iter().filter(|d| !d.fresh).count();
    assert!(stale > 100, "{stale} ticks got an older sample");
    assert!(got.iter().filter(|d| d.fresh).all(|d| d.age_s == 0.0));
    assert!(got.iter().filter(|d| !d.fresh).all(|d| d.age_s > 0.0));
    let times: Vec<f64> = got
        .iter()
        .filter(|d| d.fresh)
        .map(|d| d.sample.time_s)
        .collect();
    let min_gap = times
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::MAX, f64::min);
    assert!(min_gap >= 1.0 / 250.0 - 1e-9, "samples {min_gap} s apart");
}

fn orientations() -> [(&'static str, UnitQuaternion<f64>); 3] {
    let about_y = |deg: f64| UnitQuaternion::from_axis_angle(&Vector3::y_axis(), deg.to_radians());
    [
        ("tool down", about_y(90.0)),
        ("tool horizontal", UnitQuaternion::identity()),
        ("tool at 45°", about_y(45.0)),
    ]
}

#[test]
fn weight_compensation_cancels_the_tool_in_any_orientation() {
    // 400 samples per pose: every axis of the mean within 3σ/√400 of zero.
    let cfg = FtSensorConfig::default();
    let (fs, ts) = (cfg.force_noise_n, cfg.torque_noise_nm);
    let mut s = sensor_with(cfg, "ft_sensor");
    let h = host(&s, 0.57);
    for (name, r) in orientations() {
        let out = converted(&h, &samples(&mut s, &weight_wrench(&r), 400), &r);
        for axis in 0..6 {
            let tol = 3.0 * if axis < 3 { fs } else { ts } / 20.0;
            let (mean, _) = mean_std(&out, axis);
            assert!(
                mean.abs() < tol,
                "{name}, axis {axis}: residual {mean} > {tol}"
            );
        }
    }
}

#[test]
fn uncompensated_hanging_tool_reads_its_weight_upward() {
    // Sign convention: +m·g up in world axes, within 0.03 N (two counts and the noise mean).
    let mut s = sensor_with(FtSensorConfig::default(), "ft_sensor");
    let h = host(&s, 0.0);
    for (name, r) in orientations() {
        let out = converted(&h, &samples(&mut s, &weight_wrench(&r), 400), &r);
        let f = Vector3::new(
            mean_std(&out, 0).0,
            mean_std(&out, 1).0,
            mean_std(&out, 2).0,
        );
        let up = r * f;
        let expect = Vector3::new(0.0, 0.0, 0.57 * 9.81);
        assert!((up - expect).norm() < 0.03, "{name}: {up:?}");
    }
    // Pressing along the tool's +x reads fx > 0 (noise-free: within the rounding of four gauges,
    // 4 × ½ count = 0.03 N).
    let w = pressed_along_x(noiseless(), 10.0);
    assert!((w[0] - 10.0).abs() < 0.03, "{w:?}");
}

#[test]
fn one_degree_rotation_error_leaves_mg_sin_one_degree() {
    // The paper's α1 discovery: a 1° error in the rotation passed in leaves a force residual of
    // m·g·sin 1° = 0.0976 N; 4000 samples, within 6 % (the mean's noise is 0.0016 N per axis).
    let mut s = sensor_with(FtSensorConfig::default(), "ft_sensor");
    let h = host(&s, 0.57);
    let err = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 1f64.to_radians());
    let expect = 0.57 * 9.81 * 1f64.to_radians().sin();
    for (name, r) in orientations() {
        let out = converted(&h, &samples(&mut s, &weight_wrench(&r), 4000), &(err * r));
        let f = Vector3::new(
            mean_std(&out, 0).0,
            mean_std(&out, 1).0,
            mean_std(&out, 2).0,
        );
        assert!(
            (f.norm() / expect - 1.0).abs() < 0.06,
            "{name}: {} vs {expect}",
            f.norm()
        );
    }
}

#[test]
fn tare_at_rest_zeroes_the_compensated_wrench() {
    // Tare with the tool on at 45°, then read at 45° and tool-down: means within 3σ/√400.
    let cfg = FtSensorConfig::default();
    let fs = cfg.force_noise_n;
    let mut s = sensor_with(cfg, "ft_sensor");
    let mut h = Sgtoft::new(s.nominal_calibration(), SgtoftConfig::default()).expect("ok");
    let [down, _, tilted] = orientations();
    let rest = samples(&mut s, &weight_wrench(&tilted.1), 400);
    h.tare(&rest, &tilted.1, &G).expect("samples");
    for (name, r) in [tilted, down] {
        let out = converted(&h, &samples(&mut s, &weight_wrench(&r), 400), &r);
        for axis in 0..3 {
            let (mean, _) = mean_std(&out, axis);
            assert!(
                mean.abs() < 3.0 * fs / 20.0 * 2f64.sqrt(),
                "{name} axis {axis}: {mean}"
            );
        }
    }
    assert!(h.tare(&[], &tilted.1, &G).is_err());
}

#[test]
fn calibration_error_shows_in_the_reading() {
    // 2 % relative error per entry: a 50 N load reads off by more than 0.05 N but under 5 N.
    let cfg = FtSensorConfig {
        calibration_error: 0.02,
        ..noiseless()
    };
    let w = pressed_along_x(cfg, 50.0);
    let err = (w[0] - 50.0).abs() + w[1].abs() + w[2].abs();
    assert!(err > 0.05 && err < 5.0, "{w:?}");
}

#[test]
fn same_seed_same_samples_other_name_other_stream() {
    let w = [1.0, 2.0, 3.0, 0.01, 0.02, 0.03];
    let run = |name: &str| {
        let mut s = FtSensor::new(FtSensorConfig::default(), 99, name).expect("valid");
        samples(&mut s, &w, 200)
    };
    assert_eq!(run("ft_sensor"), run("ft_sensor"));
    let (a, b) = (run("ft_sensor"), run("ft_sensor_2"));
    assert!(a.iter().zip(&b).any(|(x, y)| x.gauges != y.gauges));
}

#[test]
fn invalid_config_is_rejected_with_the_value() {
    let bad = FtSensorConfig {
        sample_rate_hz: -416.0,
        ..FtSensorConfig::default()
    };
    let msg = FtSensor::new(bad, 0, "s")
        .expect_err("negative")
        .to_string();
    assert!(msg.contains("sample_rate_hz = -416"), "{msg}");
    let low = FtSensorConfig {
        torque_noise_nm: 1e-5,
        ..FtSensorConfig::default()
    };
    let msg = FtSensor::new(low, 0, "s")
        .expect_err("below floor")
        .to_string();
    assert!(msg.contains("torque_noise_nm"), "{msg}");
    let phase = FtSensorConfig {
        phase_s: Some(0.01),
        ..FtSensorConfig::default()
    };
    assert!(FtSensor::new(phase, 0, "s").is_err());
}
