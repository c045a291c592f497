//! (D): zero-order-hold discretisation for the sampled controller (T = 18 ms in the seed).

use nalgebra::{DMatrix, DVector};

use crate::linalg::check_finite;
use crate::JicError;

/// The seed's controller period, 18 ms (55.6 Hz).
pub const SEED_PERIOD_S: f64 = 0.018;

/// Zero-order-hold model x_{k+1} = Φ x_k + Γ u_k + γ.
#[derive(Debug, Clone)]
pub struct Discrete {
    /// Φ = e^{AT}.
    pub phi: DMatrix<f64>,
    /// Γ = ∫₀ᵀ e^{As} ds B.
    pub gamma: DMatrix<f64>,
    /// γ = ∫₀ᵀ e^{As} ds c.
    pub offset: DVector<f64>,
}

/// (D): exp([[A, B, c], [0, 0, 0]] T) = [[Φ, Γ, γ], [0, I, 0]] (Van Loan), exact for a
/// piecewise-constant input.
pub fn zoh(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    c: &DVector<f64>,
    period_s: f64,
) -> Result<Discrete, JicError> {
    let (n, m) = (a.nrows(), b.ncols());
    if a.ncols() != n || b.nrows() != n || c.len() != n {
        return Err(JicError::Dimension {
            what: "zoh(a, b, c)".into(),
            expected: format!("{n}×{n}, {n}×m, {n}"),
            got: format!(
                "{}×{}, {}×{}, {}",
                a.nrows(),
                a.ncols(),
                b.nrows(),
                m,
                c.len()
            ),
        });
    }
    if !(period_s.is_finite() && period_s > 0.0) {
        return Err(JicError::Invalid {
            what: "period_s".into(),
            why: "must be > 0".into(),
        });
    }
    let mut big = DMatrix::<f64>::zeros(n + m + 1, n + m + 1);
    big.view_mut((0, 0), (n, n)).copy_from(&(a * period_s));
    big.view_mut((0, n), (n, m)).copy_from(&(b * period_s));
    big.view_mut((0, n + m), (n, 1)).copy_from(&(c * period_s));
    check_finite("zoh input", &big)?;
    let e = big.exp();
    check_finite("zoh exponential", &e)?;
    Ok(Discrete {
        phi: e.view((0, 0), (n, n)).into_owned(),
        gamma: e.view((0, n), (n, m)).into_owned(),
        offset: e.view((0, n + m), (n, 1)).column(0).into_owned(),
    })
}

/// (D′): the steady-state gain of the sampled observer (a discrete Kalman filter) for
/// x_{k+1} = Φx_k + w_k, y_k = Cx_k + v_k, cov(w) = W_d, cov(v) = V_d: the Riccati recursion
/// P⁻ = ΦPΦᵀ + W_d, L = P⁻Cᵀ(CP⁻Cᵀ + V_d)⁻¹, P = (I − LC)P⁻ iterated from P = W_d until L
/// changes by less than 1e-12 (relative). The corrected estimate is x̂ = x̂⁻ + L(y − Cx̂⁻).
/// This is the sampled counterpart of (O): a continuous observer faster than 1/T, propagated
/// with the measurement held, settles on the held sample and loses the velocity.
pub fn sampled_observer_gain(
    phi: &DMatrix<f64>,
    c: &DMatrix<f64>,
    w_d: &DMatrix<f64>,
    v_d: &DMatrix<f64>,
) -> Result<DMatrix<f64>, JicError> {
    const MAX_ITERATIONS: usize = 200_000;
    let n = phi.nrows();
    let mut p = w_d.clone();
    let mut gain = DMatrix::zeros(n, c.nrows());
    let mut change = f64::INFINITY;
    for iteration in 0..MAX_ITERATIONS {
        let prior = phi * &p * phi.transpose() + w_d;
        let innovation = c * &prior * c.transpose() + v_d;
        let inv = innovation
            .try_inverse()
            .ok_or_else(|| JicError::Singular("innovation covariance".into()))?;
        let next = &prior * c.transpose() * inv;
        p = (DMatrix::identity(n, n) - &next * c) * prior;
        check_finite("observer Riccati", &p)?;
        change = (&next - &gain).norm() / next.norm().max(f64::MIN_POSITIVE);
        gain = next;
        if change < 1e-12 && iteration > 0 {
            return Ok(gain);
        }
    }
    Err(JicError::NotConverged {
        iterations: MAX_ITERATIONS,
        residual: change,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn double_integrator_zoh() {
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        let d = zoh(&a, &b, &DVector::zeros(2), 0.5).unwrap();
        assert!((d.phi[(0, 1)] - 0.5).abs() < 1e-14);
        assert!((d.gamma[(0, 0)] - 0.125).abs() < 1e-14);
        assert!((d.gamma[(1, 0)] - 0.5).abs() < 1e-14);
        assert!(zoh(&a, &b, &DVector::zeros(3), 0.5).is_err());
    }

    #[test]
    fn sampled_gain_of_a_random_walk_is_the_scalar_kalman_gain() {
        // x⁺ = x + w, y = x + v, q = 1, r = 1: P⁻ = (1 + √5)/2 and L = P⁻/(P⁻ + 1).
        let one = DMatrix::from_element(1, 1, 1.0);
        let l = sampled_observer_gain(&one, &one, &one, &one).unwrap();
        let p = (1.0 + 5f64.sqrt()) / 2.0;
        assert!((l[(0, 0)] - p / (p + 1.0)).abs() < 1e-12);
    }

    #[test]
    fn sampled_gain_makes_the_error_dynamics_stable() {
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        let d = zoh(&a, &DMatrix::zeros(2, 1), &DVector::zeros(2), 0.018).unwrap();
        let c = DMatrix::from_row_slice(1, 2, &[1.0, 0.0]);
        let w = DMatrix::from_diagonal(&DVector::from_column_slice(&[1e-12, 1e-2]));
        let l = sampled_observer_gain(&d.phi, &c, &w, &DMatrix::from_element(1, 1, 1e-8)).unwrap();
        let err = (DMatrix::identity(2, 2) - &l * &c) * &d.phi;
        assert!(err.complex_eigenvalues().iter().all(|e| e.norm() < 1.0));
    }
}
