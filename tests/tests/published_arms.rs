//! The published arms of `tests/fixtures/published/` (UR5, Franka Panda, KUKA iiwa, URDFs as
//! their makers publish them) run end to end: 0.5 s under zero joint torque (`joint_pd` with
//! zero gains, no gravity compensation) from a bent pose inside the limits, each from the
//! `zero_torque.toml` beside its URDF. The run must end `ok` with every joint position and
//! velocity of `log.csv` finite, the arm must fall (its potential energy drops by more than
//! `MIN_FALL_J`, and some joint moves by more than 0.05 rad) and stay more than
//! `LIMIT_MARGIN_RAD` inside the limits of every revolute joint (a limit stop is inelastic and
//! would take energy; the Panda's light prismatic fingers may slide to their stops), and energy
//! must balance: the total E = kinetic (`true_kinetic_energy_j`) + potential
//! (`Dynamics::potential_energy` of the logged q) at the end equals E at the start less the work
//! of the URDF's joint damping, Σ ∫ b·q̇² dt (trapezoid over the 1 ms ticks), within
//! `ENERGY_TOL` of the potential energy released. Observed: imbalances of 0.013 to 0.020 J
//! against 54 to 84 J released (at most 0.04 %).

use forcelab_model::{load_urdf, Dynamics, LoadOptions, RobotModel};
use forcelab_tests::{repo_path, run_scene_file, Csv, TempDir};
use std::path::Path;

/// The potential energy the fall must release in 0.5 s, J (each arm releases several J).
const MIN_FALL_J: f64 = 0.5;
/// Allowed energy imbalance, relative to the potential energy released.
const ENERGY_TOL: f64 = 0.01;
/// How far inside its limits every revolute joint must stay during the fall, rad.
const LIMIT_MARGIN_RAD: f64 = 0.1;

fn model(dir: &Path, urdf: &str) -> RobotModel {
    let opts = LoadOptions {
        package_paths: vec![dir.to_path_buf()],
        ..LoadOptions::default()
    };
    load_urdf(&dir.join(urdf), &opts)
        .unwrap_or_else(|e| panic!("{e}"))
        .model
}

/// Logged joint positions (one row per tick, in dof order) and true joint velocities.
fn joint_series(log: &Csv, model: &RobotModel) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let (mut q, mut qd) = (Vec::new(), Vec::new());
    for joint in model.moving_joints() {
        let prismatic = joint.kind == forcelab_model::JointKind::Prismatic;
        let (pos, vel) = if prismatic {
            ("m", "m_s")
        } else {
            ("rad", "rad_s")
        };
        q.push(log.col(&format!("q_{}_{pos}", joint.name)));
        qd.push(log.col(&format!("true_qd_{}_{vel}", joint.name)));
    }
    let rows = |cols: &[Vec<f64>]| -> Vec<Vec<f64>> {
        (0..cols[0].len())
            .map(|r| cols.iter().map(|c| c[r]).collect())
            .collect()
    };
    (rows(&q), rows(&qd))
}

/// Runs one robot's scene and checks it; returns (E start, E end, damping work, PE released), J.
fn zero_torque_run(robot: &str, urdf: &str) -> [f64; 4] {
    let dir = repo_path(&format!("tests/fixtures/published/{robot}"));
    let out = TempDir::new(&format!("published_{robot}"));
    let report = run_scene_file(&dir.join("zero_torque.toml"), out.path())
        .unwrap_or_else(|e| panic!("{robot}: {e}"));
    assert_eq!(
        report.summary.status, "ok",
        "{robot}: {:?}",
        report.summary.error
    );
    let model = model(&dir, urdf);
    let log = Csv::log(out.path());
    let (q, qd) = joint_series(&log, &model);
    assert_eq!(q.len(), 500, "{robot}: one row per 1 ms tick");
    for (t, (qr, qdr)) in q.iter().zip(&qd).enumerate() {
        assert!(
            qr.iter().chain(qdr).all(|v| v.is_finite()),
            "{robot}: non-finite joint state at tick {t}: q {qr:?}, qd {qdr:?}"
        );
    }
    for (k, joint) in model.moving_joints().enumerate() {
        if joint.kind != forcelab_model::JointKind::Revolute {
            continue;
        }
        let (lo, hi) = q
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), r| {
                (lo.min(r[k]), hi.max(r[k]))
            });
        let margin = (lo - joint.lower).min(joint.upper - hi);
        assert!(
            margin > LIMIT_MARGIN_RAD,
            "{robot}: {} moves over [{lo}, {hi}] rad, within {LIMIT_MARGIN_RAD} rad of its limits [{}, {}]: choose a start pose whose 0.5 s fall stays clear of them",
            joint.name,
            joint.lower,
            joint.upper
        );
    }
    let moved = q[0]
        .iter()
        .zip(q.last().expect("rows"))
        .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(
        moved > 0.05,
        "{robot}: the arm falls (largest joint motion {moved} rad)"
    );

    let mut dynamics = Dynamics::new(&model);
    let kinetic = log.col("true_kinetic_energy_j");
    let energy: Vec<f64> = q
        .iter()
        .zip(&kinetic)
        .map(|(q, k)| k + dynamics.potential_energy(&model, q))
        .collect();
    let released = dynamics.potential_energy(&model, &q[0])
        - dynamics.potential_energy(&model, q.last().expect("rows"));
    assert!(
        released > MIN_FALL_J,
        "{robot}: potential energy released {released} J"
    );

    let time = log.col("time_s");
    let damping: Vec<f64> = model.moving_joints().map(|j| j.damping).collect();
    let power = |r: usize| -> f64 { damping.iter().zip(&qd[r]).map(|(b, v)| b * v * v).sum() };
    let work: f64 = (1..time.len())
        .map(|r| 0.5 * (power(r) + power(r - 1)) * (time[r] - time[r - 1]))
        .sum();
    let (start, end) = (energy[0], *energy.last().expect("rows"));
    let imbalance = end - (start - work);
    assert!(
        imbalance.abs() <= ENERGY_TOL * released,
        "{robot}: energy {start} J → {end} J with {work} J damped: imbalance {imbalance} J, more than {ENERGY_TOL} of the {released} J released"
    );
    [start, end, work, released]
}

#[test]
fn published_ur5_falls_under_zero_torque_conserving_energy() {
    let [start, end, work, released] = zero_torque_run("ur5", "ur5_robot.urdf");
    assert_eq!(work, 0.0, "the UR5 URDF has no damping");
    println!("ur5: E {start} → {end} J, {released} J released");
}

#[test]
fn published_panda_falls_under_zero_torque_conserving_energy() {
    let [start, end, work, released] = zero_torque_run("panda", "panda.urdf");
    assert_eq!(work, 0.0, "the Panda URDF has no damping");
    println!("panda: E {start} → {end} J, {released} J released");
}

#[test]
fn published_kuka_iiwa_falls_under_zero_torque_losing_its_damping_work() {
    let [start, end, work, released] = zero_torque_run("kuka_iiwa", "model.urdf");
    assert!(work > 0.0, "the iiwa URDF damps every joint");
    println!("kuka_iiwa: E {start} → {end} J, {work} J damped, {released} J released");
}
