//! State estimation for the law (README §6 and §11, seed eqs. (7)–(8)): the full-order
//! observer with gains L_f / L_c switched by the measured θ-group, the experiment's reduced
//! 4th-order observer, or plain differencing. The observers are sampled: the model of the
//! θ-group propagated exactly over one control period with the control force held
//! (`jic_core::discrete::zoh`), then corrected by the measured position with the steady
//! discrete Kalman gain (`sampled_observer_gain`, W·T on the velocity rows, V/T on the
//! position) — a continuous (O) observer as fast as this one would settle on each held sample
//! and lose the velocity.

use forcelab_sdk::ControllerError;
use jic_core::discrete::{sampled_observer_gain, zoh};
use jic_core::observer::physical_model;
use jic_core::rig::{idx, BeamRig};
use nalgebra::{DMatrix, DVector, SMatrix, SVector};

use crate::config::ObserverKind;

/// Physical states x₁…x₇ = [x_r, x_s, ẋ_r, ẋ_s, x_e, ẋ_e, z].
pub const N_PHYS: usize = idx::XI;

type Phys = SVector<f64, N_PHYS>;

/// One θ-group's sampled observer: x̂⁻ = Φ x̂ + Γ u + γ, x̂ = x̂⁻ + L (y − x̂⁻_r).
#[derive(Debug, Clone)]
struct Update {
    phi: SMatrix<f64, N_PHYS, N_PHYS>,
    gamma: Phys,
    offset: Phys,
    gain: Phys,
}

/// The plugin's state estimator.
#[derive(Debug, Clone)]
pub struct Observer {
    updates: Option<[Update; 2]>,
    initial_m: Option<f64>,
    x: Phys,
    last_y: Option<f64>,
    z_pole: f64,
    period_s: f64,
}

fn err(e: jic_core::JicError) -> ControllerError {
    ControllerError::new(format!("observer design: {e}"))
}

/// The model the observer of `kind` runs in θ-group `contact`, and the number of leading
/// states its Kalman gain covers (7, or 4 for the reduced observer, whose environment states
/// stay at 0 and whose z follows ż = (x_s − z)/τ_z in contact, −z/τ_z when free).
fn model(kind: ObserverKind, rig: &BeamRig, contact: bool) -> (DMatrix<f64>, usize) {
    if kind == ObserverKind::Full {
        return (physical_model(rig, contact), N_PHYS);
    }
    let mut a = DMatrix::zeros(N_PHYS, N_PHYS);
    a.view_mut((0, 0), (4, 4))
        .copy_from(&rig.a(false).view((0, 0), (4, 4)));
    if contact {
        a[(idx::Z, idx::XS)] = 1.0 / rig.tau_z;
    }
    a[(idx::Z, idx::Z)] = -1.0 / rig.tau_z;
    (a, 4)
}

fn update(
    kind: ObserverKind,
    rig: &BeamRig,
    contact: bool,
    noise: (f64, f64),
    period_s: f64,
) -> Result<Update, ControllerError> {
    let (a, observed) = model(kind, rig, contact);
    let mut b = DMatrix::zeros(N_PHYS, 1);
    b[(idx::VR, 0)] = 1.0 / rig.m_r;
    let d = zoh(&a, &b, &DVector::zeros(N_PHYS), period_s).map_err(err)?;
    let mut w = DMatrix::<f64>::identity(observed, observed) * 1e-12;
    for r in [idx::VR, idx::VS, idx::VE]
        .into_iter()
        .filter(|r| *r < observed)
    {
        w[(r, r)] = noise.0 * period_s;
    }
    let mut c = DMatrix::zeros(1, observed);
    c[(0, idx::XR)] = 1.0;
    let v = DMatrix::from_element(1, 1, noise.1 / period_s);
    let phi_obs = d.phi.view((0, 0), (observed, observed)).into_owned();
    let l = sampled_observer_gain(&phi_obs, &c, &w, &v).map_err(err)?;
    let mut gain = Phys::zeros();
    gain.rows_mut(0, observed).copy_from(&l.column(0));
    Ok(Update {
        phi: SMatrix::from_iterator(d.phi.iter().copied()),
        gamma: Phys::from_iterator(d.gamma.iter().copied()),
        offset: Phys::from_iterator(d.offset.iter().copied()),
        gain,
    })
}

impl Observer {
    /// Designs the observer of `kind` for `rig` (W = `w` on the velocity rows, V = `v`),
    /// sampled at `period_s`; the estimate starts at tip position `initial_m` (m), or at the
    /// first measurement when `None`.
    pub fn new(
        kind: ObserverKind,
        rig: &BeamRig,
        (w, v): (f64, f64),
        initial_m: Option<f64>,
        period_s: f64,
    ) -> Result<Self, ControllerError> {
        let updates = match kind {
            ObserverKind::Differencing => None,
            _ => Some([
                update(kind, rig, false, (w, v), period_s)?,
                update(kind, rig, true, (w, v), period_s)?,
            ]),
        };
        Ok(Self {
            updates,
            initial_m,
            x: Phys::zeros(),
            last_y: None,
            z_pole: (-period_s / rig.tau_z).exp(),
            period_s,
        })
    }

    /// The estimate x̂₁…x̂₇ for this tick from the measured tip position `y_m` and the force
    /// `u_prev_n` held over the last period, in θ-group `contact`.
    pub fn estimate(&mut self, y_m: f64, u_prev_n: f64, contact: bool) -> &Phys {
        let Some(last_y) = self.last_y.replace(y_m) else {
            let start = match (&self.updates, self.initial_m) {
                (Some(_), Some(x0)) => x0,
                _ => y_m,
            };
            self.x = Phys::zeros();
            self.x[idx::XR] = start;
            self.x[idx::XS] = start;
            return &self.x;
        };
        match &self.updates {
            Some(u) => {
                let u = &u[usize::from(contact)];
                let prior = u.phi * self.x + u.gamma * u_prev_n + u.offset;
                self.x = prior + u.gain * (y_m - prior[idx::XR]);
            }
            None => self.difference(y_m, last_y, contact),
        }
        &self.x
    }

    fn difference(&mut self, y_m: f64, last_y: f64, contact: bool) {
        let v = (y_m - last_y) / self.period_s;
        let target = if contact { y_m } else { 0.0 };
        let z = target + (self.x[idx::Z] - target) * self.z_pole;
        self.x = Phys::zeros();
        self.x[idx::XR] = y_m;
        self.x[idx::XS] = y_m;
        self.x[idx::VR] = v;
        self.x[idx::VS] = v;
        self.x[idx::Z] = z;
    }

    /// Forgets the estimate (a new run).
    pub fn reset(&mut self) {
        self.x = Phys::zeros();
        self.last_y = None;
    }
}
