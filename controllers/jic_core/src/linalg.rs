//! Dense linear-algebra kernels written on nalgebra: coupled Lyapunov equations (Kronecker
//! form), the matrix-sign-function CARE start, and the PBH stabilisability test.

use nalgebra::{Complex, DMatrix, DVector};

use crate::JicError;

/// Returns an error if any entry of `m` is NaN or infinite.
pub(crate) fn check_finite(what: &str, m: &DMatrix<f64>) -> Result<(), JicError> {
    if m.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(JicError::Invalid {
            what: what.into(),
            why: "contains NaN or infinity".into(),
        })
    }
}

/// Returns an error unless `m` is `rows × cols`.
pub(crate) fn check_shape(
    what: &str,
    m: &DMatrix<f64>,
    rows: usize,
    cols: usize,
) -> Result<(), JicError> {
    if m.nrows() == rows && m.ncols() == cols {
        return check_finite(what, m);
    }
    Err(JicError::Dimension {
        what: what.into(),
        expected: format!("{rows}×{cols}"),
        got: format!("{}×{}", m.nrows(), m.ncols()),
    })
}

/// The linear operator 𝓛(X)ᵢ = Āᵢᵀ Xᵢ + Xᵢ Āᵢ + Σⱼ qᵢⱼ Xⱼ on column-major vec(X₁ … X_N),
/// as an (N n²) × (N n²) matrix: block (i,i) = I⊗Āᵢᵀ + Āᵢᵀ⊗I + qᵢᵢ I, block (i,j) = qᵢⱼ I.
pub(crate) fn coupled_lyapunov_operator(
    abar: &[DMatrix<f64>],
    rates: &DMatrix<f64>,
) -> DMatrix<f64> {
    let n = abar[0].nrows();
    let n2 = n * n;
    let big = abar.len() * n2;
    let eye = DMatrix::<f64>::identity(n, n);
    let mut op = DMatrix::<f64>::zeros(big, big);
    for (i, ai) in abar.iter().enumerate() {
        let at = ai.transpose();
        let diag = eye.kronecker(&at) + at.kronecker(&eye);
        op.view_mut((i * n2, i * n2), (n2, n2)).copy_from(&diag);
        for j in 0..abar.len() {
            for k in 0..n2 {
                op[(i * n2 + k, j * n2 + k)] += rates[(i, j)];
            }
        }
    }
    op
}

/// Solves the coupled Lyapunov equations Āᵢᵀ Xᵢ + Xᵢ Āᵢ + Σⱼ qᵢⱼ Xⱼ + Mᵢ = 0 (the linear
/// step of the coupled Newton–Kleinman iteration) by LU on the Kronecker form; the result is
/// symmetrised.
pub(crate) fn solve_coupled_lyapunov(
    abar: &[DMatrix<f64>],
    rates: &DMatrix<f64>,
    m: &[DMatrix<f64>],
) -> Result<Vec<DMatrix<f64>>, JicError> {
    let n = abar[0].nrows();
    let n2 = n * n;
    let op = coupled_lyapunov_operator(abar, rates);
    let mut rhs = DVector::<f64>::zeros(op.nrows());
    for (i, mi) in m.iter().enumerate() {
        rhs.rows_mut(i * n2, n2).copy_from_slice((-mi).as_slice());
    }
    let sol = op
        .full_piv_lu()
        .solve(&rhs)
        .ok_or_else(|| JicError::Singular("coupled Lyapunov operator".into()))?;
    Ok((0..m.len())
        .map(|i| {
            let x = DMatrix::from_column_slice(n, n, sol.rows(i * n2, n2).as_slice());
            (&x + x.transpose()) * 0.5
        })
        .collect())
}

/// True when every eigenvalue of `m` has a real part below `-margin`.
pub(crate) fn is_hurwitz(m: &DMatrix<f64>, margin: f64) -> bool {
    m.complex_eigenvalues().iter().all(|l| l.re < -margin)
}

/// ln |det m| from an LU factorisation (no overflow for badly scaled matrices).
fn log_abs_det(m: &DMatrix<f64>) -> f64 {
    let lu = m.clone().lu();
    lu.u().diagonal().iter().map(|d| d.abs().ln()).sum()
}

/// Stabilising solution of the CARE Aᵀ P + P A − P S P + Q = 0 (S = B R⁻¹ Bᵀ) by the matrix
/// sign function of the Hamiltonian H = [[A, −S], [−Q, −Aᵀ]] with determinantal scaling:
/// Z ← (Z/c + c Z⁻¹)/2, c = |det Z|^{1/2n}; then P solves [W₁₂; W₂₂ + I] P = −[W₁₁ + I; W₂₁]
/// in the least-squares sense. Returns a text reason on failure (eigenvalues of H on the
/// imaginary axis make the iteration stall or Z singular).
pub(crate) fn care_sign(
    a: &DMatrix<f64>,
    s: &DMatrix<f64>,
    q: &DMatrix<f64>,
) -> Result<DMatrix<f64>, String> {
    let n = a.nrows();
    let mut z = DMatrix::<f64>::zeros(2 * n, 2 * n);
    z.view_mut((0, 0), (n, n)).copy_from(a);
    z.view_mut((0, n), (n, n)).copy_from(&(-s));
    z.view_mut((n, 0), (n, n)).copy_from(&(-q));
    z.view_mut((n, n), (n, n)).copy_from(&(-a.transpose()));
    let mut converged = false;
    for _ in 0..200 {
        let inv = z
            .clone()
            .try_inverse()
            .ok_or("Hamiltonian sign iteration hit a singular matrix")?;
        let c = (log_abs_det(&z) / (2 * n) as f64).exp();
        let next = (&z / c + inv * c) * 0.5;
        let change = (&next - &z).norm() / next.norm().max(1.0);
        z = next;
        if !z.iter().all(|x| x.is_finite()) {
            return Err("Hamiltonian sign iteration diverged".into());
        }
        if change < 1e-13 {
            converged = true;
            break;
        }
    }
    if !converged {
        return Err("Hamiltonian has eigenvalues on or near the imaginary axis".into());
    }
    let eye = DMatrix::<f64>::identity(n, n);
    let mut lhs = DMatrix::<f64>::zeros(2 * n, n);
    lhs.view_mut((0, 0), (n, n))
        .copy_from(&z.view((0, n), (n, n)));
    lhs.view_mut((n, 0), (n, n))
        .copy_from(&(z.view((n, n), (n, n)) + &eye));
    let mut rhs = DMatrix::<f64>::zeros(2 * n, n);
    rhs.view_mut((0, 0), (n, n))
        .copy_from(&(-(z.view((0, 0), (n, n)) + &eye)));
    rhs.view_mut((n, 0), (n, n))
        .copy_from(&(-z.view((n, 0), (n, n))));
    let p = lhs
        .svd(true, true)
        .solve(&rhs, 1e-14)
        .map_err(|e| e.to_string())?;
    Ok((&p + p.transpose()) * 0.5)
}

/// PBH test: every eigenvalue λ of `a` with Re λ ≥ −`margin` must satisfy
/// rank [A − λI, B] = n. Returns the first uncontrollable such λ.
pub(crate) fn uncontrollable_unstable_mode(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    margin: f64,
) -> Option<Complex<f64>> {
    let n = a.nrows();
    let scale = a.norm().max(b.norm()).max(1e-300);
    for lam in a.complex_eigenvalues().iter().filter(|l| l.re >= -margin) {
        let mut m = DMatrix::<Complex<f64>>::zeros(n, n + b.ncols());
        for r in 0..n {
            for c in 0..n {
                m[(r, c)] = Complex::new(a[(r, c)], 0.0);
            }
            m[(r, r)] -= lam;
            for c in 0..b.ncols() {
                m[(r, n + c)] = Complex::new(b[(r, c)], 0.0);
            }
        }
        let smin = m.singular_values().min();
        if smin < 1e-10 * scale {
            return Some(*lam);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coupled_lyapunov_single_scalar() {
        // 2·(−1)·x + 3 = 0 → x = 1.5
        let a = [DMatrix::from_element(1, 1, -1.0)];
        let q = DMatrix::zeros(1, 1);
        let x = solve_coupled_lyapunov(&a, &q, &[DMatrix::from_element(1, 1, 3.0)]).unwrap();
        assert!((x[0][(0, 0)] - 1.5).abs() < 1e-14);
    }

    #[test]
    fn sign_care_scalar() {
        // 2aP − P²s + q = 0 with a = 1, s = 1, q = 3 → P = 1 + 2 = 3
        let one = DMatrix::from_element(1, 1, 1.0);
        let p = care_sign(&one, &one, &DMatrix::from_element(1, 1, 3.0)).unwrap();
        assert!((p[(0, 0)] - 3.0).abs() < 1e-12, "{p}");
    }

    #[test]
    fn pbh_detects_uncontrollable_unstable_mode() {
        let a = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, -1.0]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        assert!(uncontrollable_unstable_mode(&a, &b, 0.0).is_some());
        let b2 = DMatrix::from_row_slice(2, 1, &[1.0, 0.0]);
        assert!(uncontrollable_unstable_mode(&a, &b2, 0.0).is_none());
    }
}
