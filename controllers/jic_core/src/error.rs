//! Errors of the JIC core.

use thiserror::Error;

/// Everything that can go wrong while building or solving a jump-linear-quadratic problem.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum JicError {
    /// A matrix or vector has the wrong shape.
    #[error("dimension mismatch in {what}: expected {expected}, got {got}")]
    Dimension {
        /// Which argument (e.g. `b[1]`).
        what: String,
        /// Expected shape.
        expected: String,
        /// Actual shape.
        got: String,
    },
    /// A value is NaN or infinite, or a parameter is out of its domain.
    #[error("invalid input {what}: {why}")]
    Invalid {
        /// Which argument.
        what: String,
        /// Why it is rejected.
        why: String,
    },
    /// The (shifted) pair (Ãᵢ, Bᵢ) of a regime has an unstable mode that the input cannot
    /// reach (PBH test), so no stabilising solution exists.
    #[error("regime {regime}: (A, B) is not stabilisable (mode {eigenvalue} is uncontrollable)")]
    NotStabilisable {
        /// Regime index (0-based).
        regime: usize,
        /// The offending eigenvalue, as text `re±im i`.
        eigenvalue: String,
    },
    /// The pair is stabilisable but the Hamiltonian has eigenvalues on the imaginary axis
    /// (Q does not detect an undamped mode), or an iteration did not converge.
    #[error("regime {regime}: {why}")]
    NoSolution {
        /// Regime index (0-based); for observer problems the regime of the plant model.
        regime: usize,
        /// What failed.
        why: String,
    },
    /// The coupled Newton–Kleinman iteration did not reach the tolerance.
    #[error("coupled Riccati iteration stopped after {iterations} iterations with residual {residual:e}")]
    NotConverged {
        /// Iterations done.
        iterations: usize,
        /// Largest relative residual reached.
        residual: f64,
    },
    /// A linear system that must be regular is singular.
    #[error("singular linear system: {0}")]
    Singular(String),
}
