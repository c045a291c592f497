//! Work–precision benchmark, forcelab side (issue 15, item 1): the DD Arm II in a 1 s free fall
//! (gravity, zero torque, no friction or damping, no contact) at several physics steps.
//!
//! Writes a JSON file with
//! - the initial state and the reference final state: RK4 on `forcelab-model`'s own dynamics
//!   (q̈ = M(q)⁻¹·(τ − C(q, q̇) − g(q)) from its CRBA and RNEA, independent of Rapier) at a tenth
//!   of the default step, plus the same at half that step (how accurate the reference is);
//! - for each plant step: the max abs joint error of the final positions against the reference
//!   (rad), the wall time of the stepping loop per simulated second (s/s, best of the repeats;
//!   every case runs once per round, the rounds in turn) and the relative energy drift.
//!
//! The joint limits are removed (the fall swings past them; the reference has none), and the
//! plant has no sensor joint, no environment and no contact links.
//!
//! Usage: `work_precision <urdf> <out.json> [repeats]`. Built and run by
//! `bench/work_precision/run.sh`; not part of CI.

use forcelab_model::{load_urdf, Dynamics, LoadOptions, RobotModel};
use forcelab_plant::{Coriolis, Plant, PlantConfig};
use nalgebra::{DMatrix, DVector, Vector3};
use std::path::PathBuf;
use std::time::Instant;

/// Simulated duration, s (every step below divides it exactly).
const DURATION_S: f64 = 1.0;
/// Steps per simulated second of the plant: 10 200 is the scenes' default 98.04 µs step.
const PLANT_STEPS: [u32; 5] = [2550, 5100, 10200, 20400, 40800];
/// Rapier substeps per step and Coriolis treatment of the convergence study
/// (`timing.substeps`, `timing.coriolis`; 4 substeps, midpoint, is the default).
const CONFIGS: [(usize, Coriolis); 9] = [
    (1, Coriolis::Midpoint),
    (2, Coriolis::Midpoint),
    (4, Coriolis::Midpoint),
    (8, Coriolis::Midpoint),
    (1, Coriolis::Explicit),
    (2, Coriolis::Explicit),
    (4, Coriolis::Explicit),
    (8, Coriolis::Explicit),
    (4, Coriolis::SemiImplicit),
];
/// Reference: RK4 at a tenth of the default step.
const REFERENCE_STEPS: u32 = 102_000;
/// Initial joint positions j1…j6, rad: a non-singular pose (elbow bent, wrist off its j5 = 0
/// singularity), the forearm hanging so that the fall stays inside the joint limits.
const Q0_RAD: [f64; 6] = [0.1, 0.35, -1.92, 0.2, 0.3, 0.1];

/// The free-fall ODE on the model's dynamics, with preallocated buffers.
struct Ode<'a> {
    model: &'a RobotModel,
    dynamics: Dynamics,
    mass: DMatrix<f64>,
    bias: Vec<f64>,
}

impl<'a> Ode<'a> {
    /// The ODE of `model` with its buffers.
    fn new(model: &'a RobotModel) -> Self {
        Self {
            model,
            dynamics: Dynamics::new(model),
            mass: DMatrix::zeros(model.dof, model.dof),
            bias: vec![0.0; model.dof],
        }
    }

    /// q̈ = M(q)⁻¹·(0 − h(q, q̇)), h = inverse dynamics at q̈ = 0 (Coriolis + gravity).
    fn qdd(&mut self, q: &[f64], qd: &[f64], out: &mut [f64]) -> Result<(), String> {
        let n = self.model.dof;
        self.dynamics.mass_matrix(self.model, q, &mut self.mass);
        let zero = vec![0.0; n];
        self.dynamics
            .inverse_dynamics(self.model, q, qd, &zero, &mut self.bias);
        let rhs = DVector::from_iterator(n, self.bias.iter().map(|b| -b));
        let chol = self
            .mass
            .clone()
            .cholesky()
            .ok_or("mass matrix not positive definite")?;
        let x = chol.solve(&rhs);
        out.copy_from_slice(x.as_slice());
        Ok(())
    }

    /// Classical RK4 over `DURATION_S` in `steps` equal steps; returns the final (q, q̇).
    fn rk4(&mut self, q0: &[f64], steps: u32) -> Result<(Vec<f64>, Vec<f64>), String> {
        let n = self.model.dof;
        let h = DURATION_S / f64::from(steps);
        let (mut q, mut v) = (q0.to_vec(), vec![0.0; n]);
        let mut k = [vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]];
        let (mut qs, mut vs) = (vec![0.0; n], vec![0.0; n]);
        let mut kv = [vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]];
        let fractions = [0.0, 0.5, 0.5, 1.0];
        for _ in 0..steps {
            for (stage, fraction) in fractions.iter().enumerate() {
                let c = fraction * h;
                for i in 0..n {
                    if stage == 0 {
                        qs[i] = q[i];
                        vs[i] = v[i];
                    } else {
                        qs[i] = q[i] + c * kv[stage - 1][i];
                        vs[i] = v[i] + c * k[stage - 1][i];
                    }
                }
                kv[stage].copy_from_slice(&vs);
                self.qdd(&qs, &vs, &mut k[stage])?;
            }
            for i in 0..n {
                q[i] += h / 6.0 * (kv[0][i] + 2.0 * kv[1][i] + 2.0 * kv[2][i] + kv[3][i]);
                v[i] += h / 6.0 * (k[0][i] + 2.0 * k[1][i] + 2.0 * k[2][i] + k[3][i]);
            }
        }
        Ok((q, v))
    }

    /// Total mechanical energy, J.
    fn energy_j(&mut self, q: &[f64], qd: &[f64]) -> f64 {
        self.dynamics.kinetic_energy(self.model, q, qd)
            + self.dynamics.potential_energy(self.model, q)
    }
}

/// max |aᵢ − bᵢ|.
fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// A JSON array of full-precision numbers.
fn json_list(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|x| format!("{x:.17e}")).collect();
    format!("[{}]", items.join(", "))
}

/// One plant run: (final q, final q̇, wall seconds of the stepping loop).
fn run_plant(
    model: &RobotModel,
    q0: &[f64],
    steps: u32,
    (substeps, coriolis): (usize, Coriolis),
) -> Result<(Vec<f64>, Vec<f64>, f64), String> {
    let config = PlantConfig {
        dt_s: DURATION_S / f64::from(steps),
        substeps,
        solver_iterations: forcelab_plant::DEFAULT_SOLVER_ITERATIONS,
        coriolis,
        springs: forcelab_plant::SpringIntegration::Auto,
        impact: None,
        gravity_m_s2: model.gravity_m_s2,
        initial_q: q0.to_vec(),
        initial_qd: vec![0.0; model.dof],
        joint_dynamics: false,
        damping_scale: 1.0,
        friction_scale: 1.0,
        sensor: None,
        contact_links: Vec::new(),
        environment: None,
        objects: Vec::new(),
        attachments: Vec::new(),
    };
    let n = model.dof;
    let (mut q, mut qd) = (vec![0.0; n], vec![0.0; n]);
    let mut plant = Plant::new(model, &config).map_err(|e| e.to_string())?;
    plant.set_joint_efforts(&vec![0.0; n]);
    let start = Instant::now();
    for _ in 0..steps {
        plant.step();
    }
    let wall_s = start.elapsed().as_secs_f64();
    plant.joint_positions(&mut q);
    plant.joint_velocities(&mut qd);
    Ok((q, qd, wall_s))
}

fn main() -> Result<(), String> {
    let mut args = std::env::args().skip(1);
    let urdf = PathBuf::from(
        args.next()
            .ok_or("usage: work_precision <urdf> <out.json>")?,
    );
    let out = PathBuf::from(
        args.next()
            .ok_or("usage: work_precision <urdf> <out.json>")?,
    );
    let repeats: u32 = match args.next() {
        Some(s) => s.parse().map_err(|e| format!("repeats: {e}"))?,
        None => 3,
    };
    let mut model = load_urdf(&urdf, &LoadOptions::default())
        .map_err(|e| e.to_string())?
        .model;
    model.gravity_m_s2 = Vector3::new(0.0, 0.0, -9.81);
    // A free fall as the reference integrates it: no joint limits (the arm swings past j2's).
    for joint in &mut model.joints {
        joint.lower = f64::NEG_INFINITY;
        joint.upper = f64::INFINITY;
    }
    if model.dof != Q0_RAD.len() {
        return Err(format!("expected a 6-dof arm, got {} dof", model.dof));
    }
    let q0 = Q0_RAD.to_vec();
    let mut ode = Ode::new(&model);
    let e0 = ode.energy_j(&q0, &[0.0; 6]);

    let start = Instant::now();
    let (q_ref, qd_ref) = ode.rk4(&q0, REFERENCE_STEPS)?;
    let ref_wall_s = start.elapsed().as_secs_f64();
    let (q_ref2, _) = ode.rk4(&q0, 2 * REFERENCE_STEPS)?;
    let ref_check = max_abs_diff(&q_ref, &q_ref2);
    let e_ref = ode.energy_j(&q_ref, &qd_ref);
    // Model check for the other engines: q̈ at the initial and at the final reference state.
    let (mut qdd0, mut qdd_end) = (vec![0.0; 6], vec![0.0; 6]);
    ode.qdd(&q0, &[0.0; 6], &mut qdd0)?;
    ode.qdd(&q_ref, &qd_ref, &mut qdd_end)?;
    eprintln!(
        "reference: RK4, {REFERENCE_STEPS} steps/s, {ref_wall_s:.2} s wall; \
         vs half step {ref_check:.1e} rad; energy drift {:.1e} of E0",
        (e_ref - e0) / e0.abs()
    );

    // Every case once per round, the rounds one after another: on a shared machine a slow
    // spell then costs each case one of its repeats, not all of them.
    let cases: Vec<(usize, Coriolis, u32)> = CONFIGS
        .iter()
        .flat_map(|&(substeps, c)| PLANT_STEPS.iter().map(move |&n| (substeps, c, n)))
        .collect();
    let mut results = Vec::with_capacity(cases.len());
    for round in 0..repeats.max(1) {
        for (i, &(substeps, coriolis, steps)) in cases.iter().enumerate() {
            let (q, qd, wall_s) = run_plant(&model, &q0, steps, (substeps, coriolis))?;
            if round == 0 {
                results.push((q, qd, wall_s));
            } else if let Some(best) = results.get_mut(i) {
                best.2 = best.2.min(wall_s);
            }
        }
    }
    let mut runs = Vec::new();
    for (&(substeps, treatment, steps), (q, qd, wall_s)) in cases.iter().zip(results) {
        let coriolis = treatment.name();
        {
            let err = max_abs_diff(&q, &q_ref);
            let drift = (ode.energy_j(&q, &qd) - e0) / e0.abs();
            let dt_us = 1e6 * DURATION_S / f64::from(steps);
            eprintln!(
                "forcelab dt {dt_us:8.2} µs, {substeps} substeps, {coriolis} Coriolis: error {err:.2e} rad, \
                 {:.3} s wall per sim s, energy drift {drift:.1e}",
                wall_s / DURATION_S
            );
            runs.push(format!(
                "    {{\"engine\": \"forcelab\", \"integrator\": \"Rapier ({substeps} substeps, {coriolis}{})\", \
                 \"substeps\": {substeps}, \"coriolis\": \"{coriolis}\", \"dt_s\": {:.9e}, \"steps\": {steps}, \
                 \"max_err_rad\": {err:.6e}, \"wall_s_per_sim_s\": {:.6e}, \
                 \"energy_drift_rel\": {drift:.6e}, \"q_final\": {}}}",
                if substeps == forcelab_plant::DEFAULT_SUBSTEPS && treatment == Coriolis::default() {
                    ", default"
                } else {
                    ""
                },
                DURATION_S / f64::from(steps),
                wall_s / DURATION_S,
                json_list(&q)
            ));
        }
    }
    let rows = runs.join(",\n") + "\n";
    let joints: Vec<String> = model
        .moving_joints()
        .map(|j| format!("\"{}\"", j.name))
        .collect();
    let text = format!(
        "{{\n  \"duration_s\": {DURATION_S},\n  \"gravity_m_s2\": [0.0, 0.0, -9.81],\n  \
         \"joints\": [{}],\n  \"q0_rad\": {},\n  \"energy0_j\": {e0:.17e},\n  \
         \"reference\": {{\"method\": \"RK4 on forcelab-model CRBA/RNEA\", \"steps\": \
         {REFERENCE_STEPS}, \"q_final\": {}, \"qd_final\": {}, \"qdd_initial\": {}, \
         \"qdd_final\": {}, \"half_step_diff_rad\": {ref_check:.3e}}},\n  \"runs\": [\n{rows}  ]\n}}\n",
        joints.join(", "),
        json_list(&q0),
        json_list(&q_ref),
        json_list(&qd_ref),
        json_list(&qdd0),
        json_list(&qdd_end)
    );
    std::fs::write(&out, text).map_err(|e| format!("{}: {e}", out.display()))?;
    Ok(())
}
