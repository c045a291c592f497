//! The beam-rig collision model of Fig. 1 (README §1, eqs. (1)–(5)) as a two-regime jump
//! linear system in the state x = [x_r, x_s, ẋ_r, ẋ_s, x_e, ẋ_e, z, ξ] (the seed's x₁…x₇
//! plus the integral state ξ = ∫(α̂ − f_ref) dt as x₈).

use nalgebra::{DMatrix, DVector};

use crate::jlq::JlqProblem;
use crate::profile::two_regime_rates;
use crate::JicError;

/// State dimension of the full model.
pub const N_STATES: usize = 8;
/// Indices into the state vector.
pub mod idx {
    /// Manipulator position x_r.
    pub const XR: usize = 0;
    /// Sensor (tip) position x_s.
    pub const XS: usize = 1;
    /// Manipulator velocity.
    pub const VR: usize = 2;
    /// Sensor velocity.
    pub const VS: usize = 3;
    /// Environment mass position x_e.
    pub const XE: usize = 4;
    /// Environment velocity.
    pub const VE: usize = 5;
    /// Surface position z.
    pub const Z: usize = 6;
    /// Integral state ξ.
    pub const XI: usize = 7;
}

/// Lumped parameters of Fig. 1 in the seed's identified (rad-based) units: masses in kg
/// (the seed's "kg" for an angular rig), stiffness N/rad, damping N·s/rad.
#[derive(Debug, Clone, Copy)]
pub struct BeamRig {
    /// Manipulator mass m_r (seed: 0.0028).
    pub m_r: f64,
    /// Manipulator damping b_r (seed: 0.154).
    pub b_r: f64,
    /// Sensor mass m_s (seed: 0.00181).
    pub m_s: f64,
    /// Sensor stiffness k_s (seed: 135).
    pub k_s: f64,
    /// Sensor damping b_s (seed: 0.0002).
    pub b_s: f64,
    /// Environment mass m_e (seed: 9e-3).
    pub m_e: f64,
    /// Environment damping b_e (seed: 4.62).
    pub b_e: f64,
    /// Environment stiffness k_e (seed: 2.4e5).
    pub k_e: f64,
    /// Contact stiffness k₁ of α (seed: = k_s).
    pub k_1: f64,
    /// Contact damping b₀ of α (seed: = b_s).
    pub b_0: f64,
    /// Relaxation time of the surface state z (reconstruction, README §1.2).
    pub tau_z: f64,
}

impl BeamRig {
    /// The seed's identified values (System Identification section), k₁ = k_s, b₀ = b_s,
    /// τ_z = 10 ms.
    pub fn seed() -> Self {
        Self {
            m_r: 0.0028,
            b_r: 0.154,
            m_s: 0.00181,
            k_s: 135.0,
            b_s: 0.0002,
            m_e: 9e-3,
            b_e: 4.62,
            k_e: 2.4e5,
            k_1: 135.0,
            b_0: 0.0002,
            tau_z: 0.01,
        }
    }

    /// The forcelab beam rig (parameter sheet §3.2–3.5) in SI coordinates along the tip arc
    /// (x = L·θ in m, forces in N at the tip): m_r = 0.188 kg, m_s = 0.062 kg,
    /// k_s = 2.8e4 N/m, b_s = 0.83 N·s/m, the clamped aluminium block of the scenes
    /// (m_e = 0.05 kg, k_e = 2e6 N/m, b_e = 20 N·s/m), k₁ = k_s, b₀ = b_s as in the seed's
    /// identification, and b_r the rate servo seen as a damper (eq. (16)):
    /// b_r = K_t·N·η·K_p / L² = `servo_gain_nm_s_rad` / `lever_m`².
    pub fn sheet(servo_gain_nm_s_rad: f64, lever_m: f64) -> Self {
        Self {
            m_r: 0.188,
            b_r: servo_gain_nm_s_rad / (lever_m * lever_m),
            m_s: 0.062,
            k_s: 2.8e4,
            b_s: 0.83,
            m_e: 0.05,
            b_e: 20.0,
            k_e: 2.0e6,
            k_1: 2.8e4,
            b_0: 0.83,
            tau_z: 0.01,
        }
    }

    /// The same rig with the manipulator mass taken from the total mass at the tip,
    /// m_r = m_total − m_s (m_total = J/L² from the nominal model's joint inertia J).
    pub fn with_total_mass(self, m_total_kg: f64) -> Result<Self, JicError> {
        let m_r = m_total_kg - self.m_s;
        if !(m_r.is_finite() && m_r > 0.0) {
            return Err(JicError::Invalid {
                what: "total tip mass".into(),
                why: format!(
                    "{m_total_kg} kg leaves no manipulator mass beside the sensor's {} kg",
                    self.m_s
                ),
            });
        }
        Ok(Self { m_r, ..self })
    }

    fn check(&self) -> Result<(), JicError> {
        let pos = [
            self.m_r, self.m_s, self.m_e, self.k_s, self.k_e, self.k_1, self.tau_z,
        ];
        let nonneg = [self.b_r, self.b_s, self.b_e, self.b_0];
        if pos.iter().all(|v| v.is_finite() && *v > 0.0)
            && nonneg.iter().all(|v| v.is_finite() && *v >= 0.0)
        {
            Ok(())
        } else {
            Err(JicError::Invalid {
                what: "BeamRig".into(),
                why: "masses, stiffnesses, τ_z > 0 and dampings ≥ 0".into(),
            })
        }
    }

    /// Row of the linear contact indicator, eq. (5): α = C_α x + k₁ d₀,
    /// C_α x = k₁(x_s − x_e) + b₀(ẋ_s − ẋ_e).
    pub fn alpha_row(&self) -> DVector<f64> {
        let mut c = DVector::zeros(N_STATES);
        c[idx::XS] = self.k_1;
        c[idx::XE] = -self.k_1;
        c[idx::VS] = self.b_0;
        c[idx::VE] = -self.b_0;
        c
    }

    /// A₁ (free, f = 0) or A₂ (contact, f = α), eqs. (1)–(5).
    pub fn a(&self, contact: bool) -> DMatrix<f64> {
        use idx::*;
        let mut a = DMatrix::zeros(N_STATES, N_STATES);
        a[(XR, VR)] = 1.0;
        a[(XS, VS)] = 1.0;
        a[(XE, VE)] = 1.0;
        // (1) m_r ẍ_r = u − b_r ẋ_r − k_s(x_r − x_s) − b_s(ẋ_r − ẋ_s)
        a[(VR, XR)] = -self.k_s / self.m_r;
        a[(VR, XS)] = self.k_s / self.m_r;
        a[(VR, VR)] = -(self.b_r + self.b_s) / self.m_r;
        a[(VR, VS)] = self.b_s / self.m_r;
        // (2) m_s ẍ_s = k_s(x_r − x_s) + b_s(ẋ_r − ẋ_s) − f
        a[(VS, XR)] = self.k_s / self.m_s;
        a[(VS, XS)] = -self.k_s / self.m_s;
        a[(VS, VR)] = self.b_s / self.m_s;
        a[(VS, VS)] = -self.b_s / self.m_s;
        // (3) m_e ẍ_e = −k_e x_e − b_e ẋ_e + f
        a[(VE, XE)] = -self.k_e / self.m_e;
        a[(VE, VE)] = -self.b_e / self.m_e;
        let ca = self.alpha_row();
        if contact {
            for k in 0..N_STATES {
                a[(VS, k)] -= ca[k] / self.m_s;
                a[(VE, k)] += ca[k] / self.m_e;
            }
        }
        // z: follows the tip in contact, relaxes to the block when free (README §1.2)
        let target = if contact { XS } else { XE };
        a[(Z, target)] = 1.0 / self.tau_z;
        a[(Z, Z)] = -1.0 / self.tau_z;
        // (4') ξ̇ = α̂ − f_ref
        for k in 0..N_STATES {
            a[(XI, k)] = ca[k];
        }
        a
    }

    /// B (same in both regimes): u enters eq. (1) as a force on m_r.
    pub fn b(&self) -> DMatrix<f64> {
        let mut b = DMatrix::zeros(N_STATES, 1);
        b[(idx::VR, 0)] = 1.0 / self.m_r;
        b
    }

    /// Affine term cᵢ: with d̂₀ the expected offset, f = α adds k₁d̂₀ in contact; ξ̇ gets
    /// k₁d̂₀ − f_ref, f_ref = f_d in contact and f_push in free mode (README §5.3).
    pub fn c(&self, contact: bool, design: &Design) -> DVector<f64> {
        let f_ref = if contact { design.f_d } else { design.f_push };
        self.c_with_reference(contact, f_ref, design.d0_hat)
    }

    /// Affine term for α-regime `contact` with an explicit reference f_ref (N) in ξ̇ and the
    /// expected offset `d0_hat` (README §1, c₁ and c₂).
    pub fn c_with_reference(&self, contact: bool, f_ref: f64, d0_hat: f64) -> DVector<f64> {
        let mut c = DVector::zeros(N_STATES);
        let f0 = self.k_1 * d0_hat;
        if contact {
            c[idx::VS] = -f0 / self.m_s;
            c[idx::VE] = f0 / self.m_e;
        }
        c[idx::XI] = f0 - f_ref;
        c
    }

    /// The two-regime JLQ problem (regime 0 free, 1 contact) for a design, the reference of
    /// ξ̇ following the regime (f_push free, f_d in contact).
    pub fn problem(&self, design: &Design) -> Result<JlqProblem, JicError> {
        let c = vec![self.c(false, design), self.c(true, design)];
        self.two_regime(design, c)
    }

    /// The α-regimes (free, contact) inside one θ-group of the seed's four regimes (README
    /// §2): the measured group fixes the reference, f_d when θ > ν (`group_contact`) and
    /// f_push otherwise, for both α-regimes. `four_regime_rates` has no rate between the
    /// groups, so the four-regime (R) splits into these two problems.
    pub fn group_problem(
        &self,
        design: &Design,
        group_contact: bool,
    ) -> Result<JlqProblem, JicError> {
        let f_ref = if group_contact {
            design.f_d
        } else {
            design.f_push
        };
        let c = vec![
            self.c_with_reference(false, f_ref, design.d0_hat),
            self.c_with_reference(true, f_ref, design.d0_hat),
        ];
        self.two_regime(design, c)
    }

    fn two_regime(&self, design: &Design, c: Vec<DVector<f64>>) -> Result<JlqProblem, JicError> {
        self.check()?;
        design.check()?;
        let q = DMatrix::from_diagonal(&DVector::from_column_slice(&design.q_diag));
        Ok(JlqProblem {
            a: vec![self.a(false), self.a(true)],
            b: vec![self.b(), self.b()],
            q: vec![q.clone(), q],
            r: DMatrix::from_element(1, 1, design.r),
            rates: two_regime_rates(design.sigma, design.alpha_hat_rate)?,
            c,
        })
    }
}

/// Design choices of README §5: weights, σ, the frozen α̂̇ of (T), f_d, d̂₀, push.
#[derive(Debug, Clone, Copy)]
pub struct Design {
    /// diag(Q), same in both regimes (the seed: "small Q").
    pub q_diag: [f64; N_STATES],
    /// R (scalar input).
    pub r: f64,
    /// Steepness σ of (P) (1/N); the seed used 1e-11.
    pub sigma: f64,
    /// Nominal α̂̇ (N/s) used to freeze the rates (T).
    pub alpha_hat_rate: f64,
    /// Desired contact force f_d (N); the seed: 4.
    pub f_d: f64,
    /// Expected offset d̂₀ (rad); the seed's frames put the expected surface at 0.
    pub d0_hat: f64,
    /// Explicit free-mode push f_push (N), README §5.3; 0 is the paper's structure.
    pub f_push: f64,
}

/// σ of the seed design, 1/N.
pub const SEED_SIGMA: f64 = 1e-11;
/// α̂̇ of the seed design, N/s.
pub const SEED_ALPHA_HAT_RATE_N_S: f64 = 100.0;
/// f_d of the seed design, N.
pub const SEED_F_D_N: f64 = 4.0;

impl Design {
    /// Seed-like design: small Q, σ = 1e-11, f_d = 4, no push.
    pub fn seed() -> Self {
        Self {
            q_diag: [1.0, 1.0, 1e-3, 1e-3, 1e-6, 1e-9, 1e-6, 1.0],
            r: 1.0,
            sigma: SEED_SIGMA,
            alpha_hat_rate: SEED_ALPHA_HAT_RATE_N_S,
            f_d: SEED_F_D_N,
            d0_hat: 0.0,
            f_push: 0.0,
        }
    }

    fn check(&self) -> Result<(), JicError> {
        let ok = self.q_diag.iter().all(|q| q.is_finite() && *q >= 0.0)
            && self.r.is_finite()
            && self.r > 0.0
            && [self.f_d, self.d0_hat, self.f_push]
                .iter()
                .all(|v| v.is_finite());
        if ok {
            Ok(())
        } else {
            Err(JicError::Invalid {
                what: "Design".into(),
                why: "Q ⪰ 0, R > 0, finite forces".into(),
            })
        }
    }
}
