//! The control force from the estimate (README §4–§5): per measured θ-group a table
//! of gains (K, k) over the regime probability φ, interpolated linearly at φ(α̂; σ), and
//! u = −(K x̂ + k). The three [`Law`]s differ only in how the table is filled at create.

use forcelab_sdk::ControllerError;
use jic_core::profile::contact_probability;
use jic_core::rig::{BeamRig, Design, N_STATES};
use jic_core::{solve, JlqProblem, SolveOptions};
use nalgebra::{DMatrix, DVector, RowSVector, SVector};

use crate::config::Law;

/// The law's state x̂ = [x̂₁…x̂₇, ξ].
pub type State = SVector<f64, N_STATES>;
type Gain = RowSVector<f64, N_STATES>;

/// Nodes of φ at which the expected law is solved (README §5.1 at each node).
const EXPECTED_NODES: usize = 21;

/// One gain node: φ, K, k.
#[derive(Debug, Clone)]
struct Node {
    phi: f64,
    gain: Gain,
    feedforward: f64,
}

/// The law of one θ-group.
#[derive(Debug, Clone)]
struct Table {
    nodes: Vec<Node>,
}

/// The control law of the plugin.
#[derive(Debug, Clone)]
pub struct JicLaw {
    groups: [Table; 2],
    alpha_row: Gain,
    alpha_offset_n: f64,
    sigma: f64,
}

fn err(e: jic_core::JicError) -> ControllerError {
    ControllerError::new(format!("JLQ design: {e}"))
}

fn node(phi: f64, gain: &DMatrix<f64>, feedforward: &DVector<f64>, bias: bool) -> Node {
    Node {
        phi,
        gain: Gain::from_iterator(gain.iter().copied()),
        feedforward: if bias { feedforward[0] } else { 0.0 },
    }
}

fn solve_one(problem: &JlqProblem) -> Result<jic_core::JlqSolution, ControllerError> {
    solve(problem, &SolveOptions::default()).map_err(err)
}

fn table(
    law: Law,
    problem: &JlqProblem,
    group: usize,
    bias: bool,
) -> Result<Table, ControllerError> {
    let nodes = match law {
        Law::Expected => (0..EXPECTED_NODES)
            .map(|k| {
                let phi = k as f64 / (EXPECTED_NODES - 1) as f64;
                let s = solve_one(&problem.averaged(&[1.0 - phi, phi]).map_err(err)?)?;
                Ok(node(phi, &s.gains[0], &s.feedforward[0], bias))
            })
            .collect::<Result<Vec<_>, ControllerError>>()?,
        Law::Weighted => {
            let s = solve_one(problem)?;
            (0..2)
                .map(|i| node(i as f64, &s.gains[i], &s.feedforward[i], bias))
                .collect()
        }
        Law::Regime => {
            let s = solve_one(problem)?;
            vec![node(0.0, &s.gains[group], &s.feedforward[group], bias)]
        }
    };
    Ok(Table { nodes })
}

impl Table {
    /// u = −(K(φ) x̂ + k(φ)), K and k linear between the nodes around φ.
    fn force(&self, x: &State, phi: f64) -> f64 {
        let one = |n: &Node| -((n.gain * x)[0] + n.feedforward);
        if let [only] = self.nodes.as_slice() {
            return one(only);
        }
        let upper = self
            .nodes
            .iter()
            .position(|n| n.phi >= phi)
            .unwrap_or(self.nodes.len() - 1)
            .max(1)
            .min(self.nodes.len() - 1);
        let (a, b) = (&self.nodes[upper - 1], &self.nodes[upper]);
        let w = ((phi - a.phi) / (b.phi - a.phi)).clamp(0.0, 1.0);
        (1.0 - w) * one(a) + w * one(b)
    }
}

impl JicLaw {
    /// Solves the design for both θ-groups (the four regimes of README §2).
    pub fn new(
        law: Law,
        rig: &BeamRig,
        design: &Design,
        bias: bool,
    ) -> Result<Self, ControllerError> {
        let groups = [false, true].map(|g| {
            rig.group_problem(design, g)
                .map_err(err)
                .and_then(|p| table(law, &p, usize::from(g), bias))
        });
        let [free, contact] = groups;
        Ok(Self {
            groups: [free?, contact?],
            alpha_row: Gain::from_iterator(rig.alpha_row().iter().copied()),
            alpha_offset_n: rig.k_1 * design.d0_hat,
            sigma: design.sigma,
        })
    }

    /// The estimated contact indicator α̂ = C_α x̂ + k₁d̂₀ (eq. (5)), N.
    pub fn alpha_hat(&self, x: &State) -> f64 {
        (self.alpha_row * x)[0] + self.alpha_offset_n
    }

    /// The regime probability φ(α̂; σ) of Fig. 2 (eq. (P)).
    pub fn phi(&self, x: &State) -> f64 {
        contact_probability(self.alpha_hat(x), self.sigma)
    }

    /// The control force u (N at the tip) in θ-group `contact`.
    pub fn force(&self, x: &State, contact: bool) -> f64 {
        self.groups[usize::from(contact)].force(x, self.phi(x))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn design(sigma: f64) -> Design {
        Design {
            q_diag: crate::config::DEFAULT_Q,
            sigma,
            f_push: 2.0,
            ..Design::seed()
        }
    }

    fn states() -> Vec<State> {
        (0..6)
            .map(|k| State::from_fn(|i, _| ((k * 7 + i * 3) % 5) as f64 * 1e-3 - 2e-3))
            .collect()
    }

    /// Checks `law` against `reference(group problem, x̂, φ)` in both θ-groups, relative `tol`.
    fn check_against(
        law: Law,
        sigma: f64,
        tol: f64,
        reference: impl Fn(&JlqProblem, &DVector<f64>, f64) -> f64,
    ) {
        let rig = BeamRig::sheet(5.02659, 0.4);
        let d = design(sigma);
        let jic = JicLaw::new(law, &rig, &d, true).unwrap();
        for group in [false, true] {
            let problem = rig.group_problem(&d, group).unwrap();
            for x in states() {
                let xd = DVector::from_column_slice(x.as_slice());
                let expected = reference(&problem, &xd, jic.phi(&x));
                let u = jic.force(&x, group);
                assert!(
                    (u - expected).abs() < tol * (1.0 + expected.abs()),
                    "{law:?}: {u} vs {expected}"
                );
            }
        }
    }

    #[test]
    fn weighted_law_is_the_core_probability_weighted_control() {
        // σ = 0.02 /N: α̂ = ±56 N gives φ between 0.17 and 0.83, so the interpolation is exercised.
        check_against(Law::Weighted, 0.02, 1e-9, |problem, x, phi| {
            let sol = solve(problem, &SolveOptions::default()).unwrap();
            sol.control(x, &[1.0 - phi, phi]).unwrap()[0]
        });
    }

    #[test]
    fn expected_law_at_tiny_sigma_is_the_half_half_averaged_lqr() {
        check_against(Law::Expected, 1e-11, 1e-6, |problem, x, _| {
            let avg = problem.averaged(&[0.5, 0.5]).unwrap();
            let sol = solve(&avg, &SolveOptions::default()).unwrap();
            sol.control(x, &[1.0]).unwrap()[0]
        });
    }

    #[test]
    fn bias_off_removes_the_feedforward_only() {
        let rig = BeamRig::sheet(5.02659, 0.4);
        let d = design(1e-11);
        let on = JicLaw::new(Law::Regime, &rig, &d, true).unwrap();
        let off = JicLaw::new(Law::Regime, &rig, &d, false).unwrap();
        let zero = State::zeros();
        assert!(
            on.force(&zero, true).abs() > 1.0,
            "contact feed-forward drives f_d"
        );
        assert_eq!(off.force(&zero, true), 0.0);
        let x = states()[3];
        let k_on = on.force(&x, true) - on.force(&zero, true);
        assert!((k_on - off.force(&x, true)).abs() < 1e-12);
    }
}
