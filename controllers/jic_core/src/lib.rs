//! Mathematical core of the Chiu & Lee Jump Impact Controller (JIC).
//!
//! The derivation is in `controllers/jic/README.md` (Part I); every public item names the equation it
//! implements there.
//!
//! - [`jlq`]: [`JlqProblem`], [`solve`] — the coupled Riccati equations (R) (seed 12a–d), the
//!   bias equations (Bias) and the law (U).
//! - [`profile`]: the regime-probability profile φ(α̂; σ) of Fig. 2 and the transition rates (T).
//! - [`rig`]: the beam-rig collision model of Fig. 1 (eqs. (1)–(5)) as a two-regime jump system.
//! - [`observer`]: observer gains L_f, L_c from the dual Riccati equation (O).
//! - [`discrete`]: zero-order-hold discretisation for the 18 ms sampled controller (D).

#![forbid(unsafe_code)]

pub mod discrete;
mod error;
pub mod jlq;
mod linalg;
pub mod observer;
pub mod profile;
pub mod rig;
#[cfg(test)]
mod tests;

pub use error::JicError;
pub use jlq::{solve, JlqProblem, JlqSolution, SolveOptions};
