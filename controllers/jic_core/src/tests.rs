//! Tests of the README's claims on hand-checkable cases and on the beam-rig nominal model.

use nalgebra::{DMatrix, DVector};

use crate::jlq::{riccati_residual, solve, JlqProblem, SolveOptions};
use crate::linalg::is_hurwitz;
use crate::observer::{full_order_gains, physical_model, reduced_order_gain};
use crate::profile::regime_weights;
use crate::rig::{idx, BeamRig, Design};
use crate::JicError;

fn opts() -> SolveOptions {
    SolveOptions::default()
}

fn rel(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    (a - b).norm() / b.norm()
}

#[test]
fn double_integrator_matches_hand_solution() {
    // Aᵀ P + P A − P B Bᵀ P + I = 0 → P = [[√3, 1], [1, √3]], K = [1, √3].
    let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
    let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
    let sol = solve(
        &JlqProblem::lqr(a, b, DMatrix::identity(2, 2), DMatrix::identity(1, 1)),
        &opts(),
    )
    .unwrap();
    let s3 = 3f64.sqrt();
    let want = DMatrix::from_row_slice(2, 2, &[s3, 1.0, 1.0, s3]);
    assert!((&sol.p[0] - want).norm() < 1e-12, "{}", sol.p[0]);
    assert!((sol.gains[0][(0, 1)] - s3).abs() < 1e-12);
    assert!(sol.residuals[0] < 1e-14);
}

#[test]
fn scalar_two_regime_coupled_equations_by_hand() {
    // n = 1: 2aᵢpᵢ − pᵢ² + 1 + Σ qᵢⱼ pⱼ = 0, a = (0, −1), q₁₂ = q₂₁ = 1. Check both residuals
    // directly (no solver code in the check).
    let prob = JlqProblem {
        a: vec![
            DMatrix::from_element(1, 1, 0.0),
            DMatrix::from_element(1, 1, -1.0),
        ],
        b: vec![DMatrix::identity(1, 1); 2],
        q: vec![DMatrix::identity(1, 1); 2],
        r: DMatrix::identity(1, 1),
        rates: DMatrix::from_row_slice(2, 2, &[-1.0, 1.0, 1.0, -1.0]),
        c: vec![DVector::zeros(1); 2],
    };
    let sol = solve(&prob, &opts()).unwrap();
    let (p1, p2) = (sol.p[0][(0, 0)], sol.p[1][(0, 0)]);
    assert!((-p1 * p1 + 1.0 - p1 + p2).abs() < 1e-13);
    assert!((-2.0 * p2 - p2 * p2 + 1.0 + p1 - p2).abs() < 1e-13);
    assert!(p1 > p2 && p2 > 0.0);
}

fn rig_solution(design: &Design) -> (JlqProblem, crate::JlqSolution) {
    let prob = BeamRig::seed().problem(design).unwrap();
    let sol = solve(&prob, &opts()).unwrap();
    (prob, sol)
}

#[test]
fn rig_residuals_below_1e9_and_closed_loops_stable() {
    for sigma in [1e-11, 1e-3, 1e-2] {
        let design = Design {
            sigma,
            ..Design::seed()
        };
        let (prob, sol) = rig_solution(&design);
        for i in 0..2 {
            let (r, abs) = riccati_residual(&prob, &sol.p, i);
            eprintln!("σ = {sigma:e}, regime {i}: relative residual {r:.3e}, absolute {abs:.3e}, ‖Q‖ {:.3e}, iterations {}", prob.q[i].norm(), sol.iterations);
            assert!(r < 1e-9, "regime {i}: {r}");
            assert_eq!(r, sol.residuals[i]);
            let acl = &prob.a[i] - &prob.b[i] * &sol.gains[i];
            assert!(is_hurwitz(&acl, 0.0), "regime {i} closed loop unstable");
            assert!(sol.p[i].clone().symmetric_eigenvalues().min() > -1e-9 * sol.p[i].norm());
        }
    }
}

#[test]
fn sigma_to_zero_gives_constant_gain_of_averaged_system() {
    // (U) with the expected-Hamiltonian reduction (README §5.1): the gain at α̂ uses the
    // φ(α̂; σ)-averaged system; at σ = 1e-11 it equals the (½, ½) LQR for any |α̂| ≤ 1e3 N.
    let rig = BeamRig::seed();
    let prob = rig.problem(&Design::seed()).unwrap();
    let half = solve(&prob.averaged(&[0.5, 0.5]).unwrap(), &opts()).unwrap();
    for alpha_hat in [-1e3, -1.0, 0.0, 4.0, 1e3] {
        let phi = regime_weights(alpha_hat, 1e-11);
        let k = solve(&prob.averaged(&phi).unwrap(), &opts()).unwrap();
        let e = rel(&k.gains[0], &half.gains[0]);
        eprintln!(
            "α̂ = {alpha_hat:e}: φ₂ − ½ = {:.3e}, relative gain change {e:.3e}",
            phi[1] - 0.5
        );
        assert!(e < 1e-6, "α̂ = {alpha_hat}: relative gain change {e:e}");
    }
    // ...and a steep profile does change the gain (the test can fail).
    let steep = solve(&prob.averaged(&regime_weights(4.0, 1.0)).unwrap(), &opts()).unwrap();
    assert!(rel(&steep.gains[0], &half.gains[0]) > 1e-3);
}

#[test]
fn coupled_equations_tend_to_averaged_lqr_under_fast_mixing() {
    // (R) with Λ = ρ[[−½, ½], [½, −½]]: Pᵢ → P̄ of the (½, ½)-averaged CARE as ρ → ∞ (README §5.2).
    let rig = BeamRig::seed();
    let base = rig.problem(&Design::seed()).unwrap();
    let avg = solve(&base.averaged(&[0.5, 0.5]).unwrap(), &opts()).unwrap();
    let mut last = f64::INFINITY;
    for rho in [1e2, 1e4, 1e6] {
        let mut prob = base.clone();
        prob.rates = DMatrix::from_row_slice(2, 2, &[-0.5, 0.5, 0.5, -0.5]) * rho;
        let sol = solve(&prob, &opts()).unwrap();
        let e = (0..2)
            .map(|i| rel(&sol.gains[i], &avg.gains[0]))
            .fold(0.0, f64::max);
        eprintln!(
            "ρ = {rho:e}: max relative gain distance to averaged LQR {e:.3e}, residuals {:?}",
            sol.residuals
        );
        assert!(e < last);
        last = e;
    }
    assert!(last < 1e-3, "{last}");
}

#[test]
fn zero_rates_decouple_into_separate_cares() {
    let rig = BeamRig::seed();
    let mut prob = rig.problem(&Design::seed()).unwrap();
    prob.rates = DMatrix::zeros(2, 2);
    let coupled = solve(&prob, &opts()).unwrap();
    for i in 0..2 {
        let single = JlqProblem::lqr(
            prob.a[i].clone(),
            prob.b[i].clone(),
            prob.q[i].clone(),
            prob.r.clone(),
        );
        let s = solve(&single, &opts()).unwrap();
        assert!(rel(&coupled.gains[i], &s.gains[0]) < 1e-9);
    }
}

#[test]
fn free_mode_bias_vanishes_without_push_at_tiny_sigma() {
    // README §5.3: with f_d only in the contact model, b₁ is O(σ): no push in free mode.
    let (_, sol) = rig_solution(&Design::seed());
    eprintln!(
        "seed design gains: K₁ = {:?}, K₂ = {:?}",
        sol.gains[0].as_slice(),
        sol.gains[1].as_slice()
    );
    let x0 = DVector::zeros(8);
    let u0 = sol.control(&x0, &[1.0, 0.0]).unwrap();
    assert!((u0[0] + sol.feedforward[0][0]).abs() < 1e-15);
    assert!(sol.control(&DVector::zeros(3), &[1.0, 0.0]).is_err());
    let (_, sol_c) = rig_solution(&Design {
        sigma: 1e-2,
        ..Design::seed()
    });
    eprintln!(
        "free-mode feed-forward: σ=1e-11 {:.3e}, σ=1e-2 {:.3e}; contact {:.3e}",
        sol.feedforward[0][0], sol_c.feedforward[0][0], sol.feedforward[1][0]
    );
    assert!(sol.feedforward[0][0].abs() < 1e-8 * sol.feedforward[1][0].abs());
    let (prob, pushed) = rig_solution(&Design {
        f_push: 1.0,
        ..Design::seed()
    });
    assert!(pushed.feedforward[0][0].abs() > 1e-3);
    // Free-mode closed-loop equilibrium with the push: α̂ = f_push (ξ̇ = 0).
    let acl = &prob.a[0] - &prob.b[0] * &pushed.gains[0];
    let rhs = &prob.c[0] - &prob.b[0] * &pushed.feedforward[0];
    let x_eq = acl.full_piv_lu().solve(&(-rhs)).unwrap();
    let alpha = BeamRig::seed().alpha_row().dot(&x_eq);
    assert!((alpha - 1.0).abs() < 1e-6, "α̂* = {alpha}");
    assert!(x_eq[idx::XS] > 0.0);
}

#[test]
fn non_stabilisable_regime_is_named() {
    let mut prob = BeamRig::seed().problem(&Design::seed()).unwrap();
    // negative damping of the block: unstable, and unreachable by u while free (regime 0)
    prob.a[0][(idx::VE, idx::VE)] = 5.0;
    match solve(&prob, &opts()) {
        Err(JicError::NotStabilisable { regime, .. }) => assert_eq!(regime, 0),
        other => panic!("expected NotStabilisable, got {other:?}"),
    }
}

#[test]
fn bad_inputs_are_errors() {
    let mut prob = BeamRig::seed().problem(&Design::seed()).unwrap();
    prob.rates[(0, 1)] = -1.0;
    assert!(matches!(
        solve(&prob, &opts()),
        Err(JicError::Invalid { .. })
    ));
    let mut prob = BeamRig::seed().problem(&Design::seed()).unwrap();
    prob.b[1] = DMatrix::zeros(3, 1);
    assert!(matches!(
        solve(&prob, &opts()),
        Err(JicError::Dimension { .. })
    ));
    let mut prob = BeamRig::seed().problem(&Design::seed()).unwrap();
    prob.q[0][(0, 0)] = f64::NAN;
    assert!(solve(&prob, &opts()).is_err());
    let mut prob = BeamRig::seed().problem(&Design::seed()).unwrap();
    prob.r[(0, 0)] = 0.0;
    assert!(solve(&prob, &opts()).is_err());
    assert!(BeamRig {
        m_r: -1.0,
        ..BeamRig::seed()
    }
    .problem(&Design::seed())
    .is_err());
}

#[test]
fn observers_are_stable() {
    let rig = BeamRig::seed();
    let (lf, lc) = full_order_gains(&rig, 1.0, 1e-6).unwrap();
    let mut c = DMatrix::zeros(1, idx::XI);
    c[(0, idx::XR)] = 1.0;
    for (l, contact) in [(&lf, false), (&lc, true)] {
        let aobs = physical_model(&rig, contact) - l * &c;
        assert!(is_hurwitz(&aobs, 0.0), "contact = {contact}");
    }
    let l4 = reduced_order_gain(&rig, 1.0, 1e-6).unwrap();
    let a4 = rig.a(false).view((0, 0), (4, 4)).into_owned() - &l4 * c.view((0, 0), (1, 4));
    assert!(is_hurwitz(&a4, 0.0));
    assert!(l4[(0, 0)] > 0.0);
}

#[test]
fn four_regime_problem_solves() {
    // The seed's four regimes (α, θ) with α-jumps inside each θ-group (README §2).
    let rig = BeamRig::seed();
    let two = rig
        .problem(&Design {
            sigma: 1e-2,
            ..Design::seed()
        })
        .unwrap();
    let pick = |v: &[DMatrix<f64>]| vec![v[0].clone(), v[1].clone(), v[1].clone(), v[0].clone()];
    let prob = JlqProblem {
        a: pick(&two.a),
        b: pick(&two.b),
        q: pick(&two.q),
        r: two.r.clone(),
        rates: crate::profile::four_regime_rates(1e-2, 100.0).unwrap(),
        c: vec![
            two.c[0].clone(),
            two.c[1].clone(),
            two.c[1].clone(),
            two.c[0].clone(),
        ],
    };
    let sol = solve(&prob, &opts()).unwrap();
    assert!(
        sol.residuals.iter().all(|r| *r < 1e-9),
        "{:?}",
        sol.residuals
    );
    // Regime 1 → 2 jumps (rate 1/s) but regime 4 → 3 too: the group structure is symmetric.
    assert!(rel(&sol.gains[0], &sol.gains[3]) < 1e-9);
}

#[test]
fn total_mass_sets_the_manipulator_mass() {
    let rig = BeamRig::sheet(5.02659, 0.4).with_total_mass(0.25).unwrap();
    assert!((rig.m_r - 0.188).abs() < 1e-12);
    assert!((rig.b_r - 5.02659 / 0.16).abs() < 1e-12);
    assert!(BeamRig::sheet(5.02659, 0.4).with_total_mass(0.05).is_err());
}
