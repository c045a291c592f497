//! (O): observer gains L_f (free) and L_c (contact) for eqs. (7)–(8) from the dual Riccati
//! equation A Σ + Σ Aᵀ − Σ Cᵀ V⁻¹ C Σ + W = 0, L = Σ Cᵀ V⁻¹ (a steady Kalman–Bucy gain).

use nalgebra::DMatrix;

use crate::jlq::{solve, JlqProblem, SolveOptions};
use crate::rig::{idx, BeamRig};
use crate::JicError;

/// Observer gain L = Σ Cᵀ V⁻¹ of (O), for an n-state model, p outputs (C is p×n), process
/// covariance W (n×n) and measurement covariance V (p×p). `regime` only labels errors.
pub fn observer_gain(
    a: &DMatrix<f64>,
    c: &DMatrix<f64>,
    w: &DMatrix<f64>,
    v: &DMatrix<f64>,
    regime: usize,
) -> Result<DMatrix<f64>, JicError> {
    let dual = JlqProblem::lqr(a.transpose(), c.transpose(), w.clone(), v.clone());
    let sol = solve(&dual, &SolveOptions::default()).map_err(|e| relabel(e, regime))?;
    // gains[0] = V⁻¹ C Σ, so L = gains[0]ᵀ
    Ok(sol.gains[0].transpose())
}

fn relabel(e: JicError, regime: usize) -> JicError {
    match e {
        JicError::NotStabilisable { eigenvalue, .. } => JicError::NoSolution {
            regime,
            why: format!("(C, A) is not detectable: mode {eigenvalue} is unobservable"),
        },
        JicError::NoSolution { why, .. } => JicError::NoSolution { regime, why },
        other => other,
    }
}

/// The 7 physical states of [`BeamRig`] (ξ is the controller's own integral, computed from
/// α̂, not estimated): A₁/A₂ restricted to x₁…x₇.
pub fn physical_model(rig: &BeamRig, contact: bool) -> DMatrix<f64> {
    rig.a(contact).view((0, 0), (idx::XI, idx::XI)).into_owned()
}

/// Full-order observer gains (L_f, L_c) on x₁…x₇ with the position x_r as the only
/// measurement (the seed's experiment); W = diag(w) on the velocity rows, V = v.
pub fn full_order_gains(
    rig: &BeamRig,
    w_vel: f64,
    v: f64,
) -> Result<(DMatrix<f64>, DMatrix<f64>), JicError> {
    let n = idx::XI;
    let c = position_output(n);
    let w = velocity_noise(n, &[idx::VR, idx::VS, idx::VE], w_vel, 1e-9);
    let vm = DMatrix::from_element(1, 1, v);
    let lf = observer_gain(&physical_model(rig, false), &c, &w, &vm, 0)?;
    let lc = observer_gain(&physical_model(rig, true), &c, &w, &vm, 1)?;
    Ok((lf, lc))
}

/// Reduced 4th-order observer of the seed's experiment: the free-mode model on
/// [x_r, x_s, ẋ_r, ẋ_s] (environment dropped), position-only update; returns L (4×1).
pub fn reduced_order_gain(rig: &BeamRig, w_vel: f64, v: f64) -> Result<DMatrix<f64>, JicError> {
    let a = rig.a(false).view((0, 0), (4, 4)).into_owned();
    let w = velocity_noise(4, &[idx::VR, idx::VS], w_vel, 1e-9);
    observer_gain(
        &a,
        &position_output(4),
        &w,
        &DMatrix::from_element(1, 1, v),
        0,
    )
}

fn position_output(n: usize) -> DMatrix<f64> {
    let mut c = DMatrix::zeros(1, n);
    c[(0, idx::XR)] = 1.0;
    c
}

fn velocity_noise(n: usize, rows: &[usize], w: f64, floor: f64) -> DMatrix<f64> {
    let mut m = DMatrix::<f64>::identity(n, n) * floor;
    for &r in rows {
        m[(r, r)] = w;
    }
    m
}
