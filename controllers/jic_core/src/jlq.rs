//! The jump-linear-quadratic (JLQ) problem and its coupled Riccati solution
//! (README §4, equations (R) and (Bias); the seed's 12a–d).

use nalgebra::{DMatrix, DVector};

use crate::linalg::{
    care_sign, check_finite, check_shape, coupled_lyapunov_operator, is_hurwitz,
    solve_coupled_lyapunov, uncontrollable_unstable_mode,
};
use crate::JicError;

/// A jump linear system ẋ = Aᵢ x + Bᵢ u + cᵢ in regime i, with a Markov regime process of
/// generator `rates` (qᵢⱼ ≥ 0 for i ≠ j, rows summing to 0), and the cost
/// E ∫ (xᵀ Qᵢ x + uᵀ R u) dt (README eq. (9)).
#[derive(Debug, Clone)]
pub struct JlqProblem {
    /// Aᵢ, one n×n matrix per regime.
    pub a: Vec<DMatrix<f64>>,
    /// Bᵢ, one n×m matrix per regime.
    pub b: Vec<DMatrix<f64>>,
    /// Qᵢ ⪰ 0, one n×n state weight per regime.
    pub q: Vec<DMatrix<f64>>,
    /// R ≻ 0, m×m, common to all regimes.
    pub r: DMatrix<f64>,
    /// Regime generator Λ = (qᵢⱼ), N×N (README eq. (T)).
    pub rates: DMatrix<f64>,
    /// Affine terms cᵢ (desired force f_d, offset d̂₀, free-mode push), one n-vector per regime.
    pub c: Vec<DVector<f64>>,
}

/// Options of [`solve`].
#[derive(Debug, Clone, Copy)]
pub struct SolveOptions {
    /// Stop when every relative residual (see [`JlqSolution::residuals`]) is below this.
    pub tolerance: f64,
    /// Maximum coupled Newton–Kleinman iterations.
    pub max_iterations: usize,
}

impl Default for SolveOptions {
    fn default() -> Self {
        Self {
            tolerance: 1e-12,
            max_iterations: 60,
        }
    }
}

/// Solution of the coupled equations (R) and (Bias).
#[derive(Debug, Clone)]
pub struct JlqSolution {
    /// Pᵢ, the stabilising solutions of (R).
    pub p: Vec<DMatrix<f64>>,
    /// Kᵢ = R⁻¹ Bᵢᵀ Pᵢ (the law is uᵢ = −Kᵢ x̂ − kᵢ, eq. (U)).
    pub gains: Vec<DMatrix<f64>>,
    /// bᵢ, the solutions of (Bias).
    pub bias: Vec<DVector<f64>>,
    /// Feed-forward kᵢ = R⁻¹ Bᵢᵀ bᵢ.
    pub feedforward: Vec<DVector<f64>>,
    /// Relative residual of (R) per regime: ‖Resᵢ‖_F divided by
    /// ‖AᵢᵀPᵢ‖_F + ‖PᵢAᵢ‖_F + ‖PᵢSᵢPᵢ‖_F + ‖Qᵢ‖_F + Σⱼ|qᵢⱼ|‖Pⱼ‖_F (a backward error).
    pub residuals: Vec<f64>,
    /// Absolute residual ‖Resᵢ‖_F per regime.
    pub abs_residuals: Vec<f64>,
    /// Coupled Newton–Kleinman iterations used.
    pub iterations: usize,
}

impl JlqSolution {
    /// The regime-uncertain JIC law (README eq. (U)): u = −Σᵢ φᵢ (Kᵢ x̂ + kᵢ), φ the regime
    /// probabilities (one entry per regime, e.g. [`crate::profile::regime_weights`]).
    pub fn control(&self, x_hat: &DVector<f64>, phi: &[f64]) -> Result<DVector<f64>, JicError> {
        let n = self.p[0].nrows();
        if x_hat.len() != n || phi.len() != self.gains.len() {
            return Err(JicError::Dimension {
                what: "control(x_hat, phi)".into(),
                expected: format!("{n} states, {} weights", self.gains.len()),
                got: format!("{} states, {} weights", x_hat.len(), phi.len()),
            });
        }
        let mut u = DVector::zeros(self.gains[0].nrows());
        for ((k, kf), w) in self.gains.iter().zip(&self.feedforward).zip(phi) {
            u -= (k * x_hat + kf) * *w;
        }
        Ok(u)
    }
}

impl JlqProblem {
    /// A single-regime (standard LQR) problem with no affine term.
    pub fn lqr(a: DMatrix<f64>, b: DMatrix<f64>, q: DMatrix<f64>, r: DMatrix<f64>) -> Self {
        let n = a.nrows();
        Self {
            a: vec![a],
            b: vec![b],
            q: vec![q],
            r,
            rates: DMatrix::zeros(1, 1),
            c: vec![DVector::zeros(n)],
        }
    }

    /// Number of regimes N.
    pub fn regimes(&self) -> usize {
        self.a.len()
    }

    /// The regime-averaged single-regime problem Ā = Σ φᵢAᵢ, B̄ = Σ φᵢBᵢ, Q̄ = Σ φᵢQᵢ,
    /// c̄ = Σ φᵢcᵢ: the expected-Hamiltonian reduction of README §5.1 (seed A12–A15), which is
    /// what the JIC reduces to when σ → 0 (φ = ½, ½).
    pub fn averaged(&self, phi: &[f64]) -> Result<Self, JicError> {
        if phi.len() != self.regimes() || phi.iter().any(|w| !w.is_finite() || *w < 0.0) {
            return Err(JicError::Invalid {
                what: "phi".into(),
                why: "one weight ≥ 0 per regime".into(),
            });
        }
        let wsum =
            |ms: &[DMatrix<f64>]| ms.iter().zip(phi).map(|(m, w)| m * *w).reduce(|x, y| x + y);
        let csum = self
            .c
            .iter()
            .zip(phi)
            .map(|(c, w)| c * *w)
            .reduce(|x, y| x + y);
        let (Some(a), Some(b), Some(q), Some(c)) =
            (wsum(&self.a), wsum(&self.b), wsum(&self.q), csum)
        else {
            return Err(JicError::Invalid {
                what: "problem".into(),
                why: "no regimes".into(),
            });
        };
        let mut avg = Self::lqr(a, b, q, self.r.clone());
        avg.c = vec![c];
        Ok(avg)
    }

    /// Checks shapes, finiteness, R ≻ 0 and that `rates` is a generator.
    pub fn validate(&self) -> Result<(), JicError> {
        let nreg = self.regimes();
        if nreg == 0 {
            return Err(JicError::Invalid {
                what: "a".into(),
                why: "no regimes".into(),
            });
        }
        let (n, m) = (self.a[0].nrows(), self.b[0].ncols());
        for (name, len) in [
            ("b", self.b.len()),
            ("q", self.q.len()),
            ("c", self.c.len()),
        ] {
            if len != nreg {
                return Err(JicError::Dimension {
                    what: name.into(),
                    expected: format!("{nreg} regimes"),
                    got: format!("{len}"),
                });
            }
        }
        for i in 0..nreg {
            check_shape(&format!("a[{i}]"), &self.a[i], n, n)?;
            check_shape(&format!("b[{i}]"), &self.b[i], n, m)?;
            check_shape(&format!("q[{i}]"), &self.q[i], n, n)?;
            check_shape(
                &format!("c[{i}]"),
                &DMatrix::from_column_slice(self.c[i].len(), 1, self.c[i].as_slice()),
                n,
                1,
            )?;
        }
        check_shape("r", &self.r, m, m)?;
        if self.r.clone().cholesky().is_none() {
            return Err(JicError::Invalid {
                what: "r".into(),
                why: "must be symmetric positive definite".into(),
            });
        }
        self.validate_rates()
    }

    fn validate_rates(&self) -> Result<(), JicError> {
        let nreg = self.regimes();
        check_shape("rates", &self.rates, nreg, nreg)?;
        for i in 0..nreg {
            let row = self.rates.row(i);
            let off_negative = (0..nreg).any(|j| j != i && row[j] < 0.0);
            let scale = row.iter().map(|x| x.abs()).sum::<f64>().max(1.0);
            if off_negative || row.sum().abs() > 1e-12 * scale {
                return Err(JicError::Invalid {
                    what: format!("rates row {i}"),
                    why: "off-diagonal rates must be ≥ 0 and each row must sum to 0".into(),
                });
            }
        }
        Ok(())
    }

    fn s(&self, i: usize) -> DMatrix<f64> {
        // validate() has checked R ≻ 0, so the inverse exists.
        let rinv = self
            .r
            .clone()
            .cholesky()
            .map(|c| c.inverse())
            .unwrap_or_else(|| self.r.clone());
        &self.b[i] * rinv * self.b[i].transpose()
    }

    fn gain(&self, i: usize, p: &DMatrix<f64>) -> DMatrix<f64> {
        let rinv = self
            .r
            .clone()
            .cholesky()
            .map(|c| c.inverse())
            .unwrap_or_else(|| self.r.clone());
        rinv * self.b[i].transpose() * p
    }

    /// Ãᵢ = Aᵢ + ½ qᵢᵢ I, the shifted matrix of the decoupled form (R′).
    fn shifted(&self, i: usize) -> DMatrix<f64> {
        let n = self.a[i].nrows();
        &self.a[i] + DMatrix::<f64>::identity(n, n) * (0.5 * self.rates[(i, i)])
    }
}

/// Residual of (R) for regime i: AᵢᵀPᵢ + PᵢAᵢ − PᵢSᵢPᵢ + Qᵢ + Σⱼ qᵢⱼPⱼ; returns (relative,
/// absolute) Frobenius norms as documented on [`JlqSolution::residuals`].
pub fn riccati_residual(problem: &JlqProblem, p: &[DMatrix<f64>], i: usize) -> (f64, f64) {
    let a = &problem.a[i];
    let atp = a.transpose() * &p[i];
    let pa = &p[i] * a;
    let psp = &p[i] * problem.s(i) * &p[i];
    let mut res = &atp + &pa - &psp + &problem.q[i];
    let mut scale = atp.norm() + pa.norm() + psp.norm() + problem.q[i].norm();
    for (j, pj) in p.iter().enumerate() {
        res += pj * problem.rates[(i, j)];
        scale += problem.rates[(i, j)].abs() * pj.norm();
    }
    let abs = res.norm();
    (abs / scale.max(f64::MIN_POSITIVE), abs)
}

/// Solves the coupled Riccati equations (R) and the bias equations (Bias) of README §4.
///
/// Method: PBH check of each (Ãᵢ, Bᵢ); a stabilising start (decoupled CAREs of (R′) by the
/// Hamiltonian sign function, or, failing mean-square stability, the common gain of the
/// stationary-averaged problem); then coupled Newton–Kleinman: with Āᵢ = Aᵢ − BᵢKᵢ solve
/// Āᵢᵀ Pᵢ + Pᵢ Āᵢ + Σⱼ qᵢⱼ Pⱼ + Qᵢ + Kᵢᵀ R Kᵢ = 0 (Kronecker form) and update Kᵢ = R⁻¹BᵢᵀPᵢ.
pub fn solve(problem: &JlqProblem, opts: &SolveOptions) -> Result<JlqSolution, JicError> {
    problem.validate()?;
    check_stabilisable(problem)?;
    let mut gains = initial_gains(problem)?;
    let mut previous = f64::INFINITY;
    for it in 1..=opts.max_iterations {
        let p = newton_step(problem, &gains)?;
        gains = (0..problem.regimes())
            .map(|i| problem.gain(i, &p[i]))
            .collect();
        let (rel, abs): (Vec<f64>, Vec<f64>) = (0..problem.regimes())
            .map(|i| riccati_residual(problem, &p, i))
            .unzip();
        let worst = rel.iter().cloned().fold(0.0, f64::max);
        // Converged, or stalled at rounding level (Newton no longer halves the residual).
        if worst < opts.tolerance || (worst < 1e-9 && worst > 0.5 * previous) {
            return finish(problem, p, gains, rel, abs, it, opts);
        }
        previous = worst;
    }
    Err(JicError::NotConverged {
        iterations: opts.max_iterations,
        residual: previous,
    })
}

fn finish(
    problem: &JlqProblem,
    p: Vec<DMatrix<f64>>,
    gains: Vec<DMatrix<f64>>,
    residuals: Vec<f64>,
    abs_residuals: Vec<f64>,
    iterations: usize,
    opts: &SolveOptions,
) -> Result<JlqSolution, JicError> {
    let worst = residuals.iter().cloned().fold(0.0, f64::max);
    if worst >= opts.tolerance.max(1e-9) {
        return Err(JicError::NotConverged {
            iterations,
            residual: worst,
        });
    }
    let bias = solve_bias(problem, &p)?;
    let rinv = problem
        .r
        .clone()
        .cholesky()
        .map(|c| c.inverse())
        .unwrap_or_else(|| problem.r.clone());
    let feedforward = bias
        .iter()
        .enumerate()
        .map(|(i, b)| &rinv * problem.b[i].transpose() * b)
        .collect();
    Ok(JlqSolution {
        p,
        gains,
        bias,
        feedforward,
        residuals,
        abs_residuals,
        iterations,
    })
}

fn check_stabilisable(problem: &JlqProblem) -> Result<(), JicError> {
    for i in 0..problem.regimes() {
        let at = problem.shifted(i);
        if let Some(l) = uncontrollable_unstable_mode(&at, &problem.b[i], 0.0) {
            return Err(JicError::NotStabilisable {
                regime: i,
                eigenvalue: format!("{:.6e}{:+.6e}i", l.re, l.im),
            });
        }
    }
    Ok(())
}

fn closed_loops(problem: &JlqProblem, gains: &[DMatrix<f64>]) -> Vec<DMatrix<f64>> {
    gains
        .iter()
        .enumerate()
        .map(|(i, k)| &problem.a[i] - &problem.b[i] * k)
        .collect()
}

fn mean_square_stable(problem: &JlqProblem, gains: &[DMatrix<f64>]) -> bool {
    is_hurwitz(
        &coupled_lyapunov_operator(&closed_loops(problem, gains), &problem.rates),
        0.0,
    )
}

/// Decoupled CARE gains of (R′) (off-diagonal coupling ignored), else the common gain of the
/// stationary-averaged problem.
fn initial_gains(problem: &JlqProblem) -> Result<Vec<DMatrix<f64>>, JicError> {
    let mut decoupled = Vec::with_capacity(problem.regimes());
    for i in 0..problem.regimes() {
        let p = care_sign(&problem.shifted(i), &problem.s(i), &problem.q[i])
            .map_err(|why| JicError::NoSolution { regime: i, why })?;
        decoupled.push(problem.gain(i, &p));
    }
    if mean_square_stable(problem, &decoupled) {
        return Ok(decoupled);
    }
    let pi = stationary_distribution(&problem.rates);
    let avg = problem.averaged(&pi)?;
    let p = care_sign(&avg.a[0], &avg.s(0), &avg.q[0])
        .map_err(|why| JicError::NoSolution { regime: 0, why })?;
    let common = (0..problem.regimes())
        .map(|i| problem.gain(i, &p))
        .collect::<Vec<_>>();
    if mean_square_stable(problem, &common) {
        return Ok(common);
    }
    Err(JicError::NoSolution {
        regime: 0,
        why: "no mean-square stabilising initial gain found".into(),
    })
}

/// π with πΛ = 0, Σπ = 1 (uniform when Λ = 0), from the SVD null space of Λᵀ.
pub fn stationary_distribution(rates: &DMatrix<f64>) -> Vec<f64> {
    let n = rates.nrows();
    if rates.iter().all(|x| *x == 0.0) {
        return vec![1.0 / n as f64; n];
    }
    let svd = rates.transpose().svd(false, true);
    let v_t = svd.v_t.unwrap_or_else(|| DMatrix::identity(n, n));
    let k = svd.singular_values.imin();
    let row = v_t.row(k);
    let sum: f64 = row.iter().sum();
    row.iter().map(|x| (x / sum).max(0.0)).collect()
}

fn newton_step(
    problem: &JlqProblem,
    gains: &[DMatrix<f64>],
) -> Result<Vec<DMatrix<f64>>, JicError> {
    let abar = closed_loops(problem, gains);
    let m: Vec<DMatrix<f64>> = gains
        .iter()
        .enumerate()
        .map(|(i, k)| &problem.q[i] + k.transpose() * &problem.r * k)
        .collect();
    let p = solve_coupled_lyapunov(&abar, &problem.rates, &m)?;
    for (i, pi) in p.iter().enumerate() {
        check_finite(&format!("P[{i}]"), pi)?;
    }
    Ok(p)
}

/// (Bias): (Aᵢ − SᵢPᵢ)ᵀ bᵢ + Σⱼ qᵢⱼ bⱼ + Pᵢ cᵢ = 0, one block linear system.
fn solve_bias(problem: &JlqProblem, p: &[DMatrix<f64>]) -> Result<Vec<DVector<f64>>, JicError> {
    let (nreg, n) = (problem.regimes(), problem.a[0].nrows());
    let mut op = DMatrix::<f64>::zeros(nreg * n, nreg * n);
    let mut rhs = DVector::<f64>::zeros(nreg * n);
    for i in 0..nreg {
        let acl = (&problem.a[i] - problem.s(i) * &p[i]).transpose();
        op.view_mut((i * n, i * n), (n, n)).copy_from(&acl);
        for j in 0..nreg {
            for k in 0..n {
                op[(i * n + k, j * n + k)] += problem.rates[(i, j)];
            }
        }
        rhs.rows_mut(i * n, n)
            .copy_from(&(-(&p[i] * &problem.c[i])));
    }
    let x = op
        .full_piv_lu()
        .solve(&rhs)
        .ok_or_else(|| JicError::Singular("bias equations".into()))?;
    Ok((0..nreg).map(|i| x.rows(i * n, n).into_owned()).collect())
}
