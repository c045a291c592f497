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
}
