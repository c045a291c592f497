//! How each multibody's joint springs are integrated ([`SpringIntegration`]): explicitly
//! (symplectic Euler, no numerical damping) where the substep resolves every spring mode,
//! implicitly (backward Euler, stable at any stiffness) where it does not. BENCHMARKS.md,
//! "Springs: explicit where the substep resolves them", gives the measurements behind it.

use super::Plant;
use crate::config::SpringIntegration;
use crate::objects::Mount;
use rapier3d_f64::prelude::*;

/// The largest `h·ω̂` (the substep times the highest spring mode's angular frequency) at
/// which a multibody's springs are explicit: three quarters of symplectic Euler's stability
/// limit of 2, a margin for the inertia's drift with the configuration (the frequency is
/// found at the start pose) and a frequency error of at most 13 % on that mode.
pub const EXPLICIT_SPRING_LIMIT: f64 = 1.5;

/// The spring treatment chosen for one multibody of the plant.
#[derive(Debug, Clone, PartialEq)]
pub struct SpringChoice {
    /// `robot`, or the name of the compliant object.
    pub name: String,
    /// Whether its springs are explicit (else implicit).
    pub explicit: bool,
    /// `h·ω̂`: the substep times its highest spring mode's angular frequency.
    pub h_omega: f64,
}

/// A multibody with springs: its name, a handle to it, and the axis of its hardening spring
/// with the hardest stiffness (N/m), if any.
type SpringedMultibody = (String, MultibodyJointHandle, Option<(usize, f64)>);

impl Plant {
    /// The spring treatment of each multibody with springs, as last chosen.
    pub fn spring_choices(&self) -> &[SpringChoice] {
        &self.spring_choices
    }

    /// Chooses, for the robot and each compliant object, explicit or implicit springs
    /// (see [`SpringIntegration`]), at the current configuration and stiffnesses.
    pub(super) fn choose_spring_treatment(&mut self) {
        self.settle_mass_properties();
        let h = self.dt_s() / self.world.integration_parameters.num_solver_iterations as f64;
        let mut multibodies: Vec<SpringedMultibody> = Vec::new();
        if let Some(handle) = self.robot_joint {
            multibodies.push(("robot".into(), handle, None));
        }
        for object in &self.objects {
            let (Some(joint), Mount::Compliant(mount)) = (object.joint, &object.config.mount)
            else {
                continue;
            };
            let hardest = mount.hardening.map(|(axis, law)| (axis, law.stiffness_n_m));
            multibodies.push((object.config.name.clone(), joint.handle, hardest));
        }
        self.spring_choices.clear();
        for (name, handle, hardest) in multibodies {
            let bodies = &self.world.bodies;
            let Some((mb, link_id)) = self.world.multibody_joints.get_mut(handle) else {
                continue;
            };
            let omega2 = spring_omega2(mb, bodies, hardest.map(|h| (link_id, h)));
            if omega2 <= 0.0 {
                continue;
            }
            let h_omega = h * omega2.sqrt();
            let explicit = self.spring_integration == SpringIntegration::Auto
                && h_omega <= EXPLICIT_SPRING_LIMIT;
            mb.set_implicit_springs(!explicit);
            self.spring_choices.push(SpringChoice {
                name,
                explicit,
                h_omega,
            });
        }
    }

    /// Computes the bodies' mass properties now (Rapier does it at the first step; before it a
    /// new body's mass is not yet its builder's), so that the mass matrix is the real one.
    fn settle_mass_properties(&mut self) {
        let colliders = &self.world.colliders;
        let objects = self.objects.iter().map(|o| o.body);
        for handle in self.bodies.iter().copied().chain(objects) {
            if let Some(rb) = self.world.bodies.get_mut(handle) {
                rb.recompute_mass_properties_from_colliders(colliders);
            }
        }
    }
}

/// `ω̂²`, rad²/s²: the square of the multibody's highest spring-mode angular frequency with
/// its other dofs free and no contact, the largest eigenvalue of `M⁻¹·K`, i.e. of
/// `K^½·(M⁻¹)ₛₛ·K^½` on its spring axes s (a contact or a stuck joint only adds constraints,
/// which cannot raise it). `hardest`: one link's axis whose spring may harden, with its
/// hardest stiffness.
fn spring_omega2(
    mb: &mut Multibody,
    bodies: &RigidBodySet,
    hardest: Option<(usize, (usize, f64))>,
) -> f64 {
    let mut dofs = Vec::new();
    let mut stiffness = Vec::new();
    for (link_id, link) in mb.links().enumerate() {
        let locked = link.joint().data.locked_axes.bits();
        let mut dof = link.assembly_id();
        for axis in 0..6 {
            if (locked >> axis) & 1 != 0 {
                continue;
            }
            let mut k = link.joint().spring(axis).0;
            if let Some((l, (a, k_hard))) = hardest {
                if l == link_id && a == axis {
                    k = k.max(k_hard);
                }
            }
            if k > 0.0 {
                dofs.push(dof);
                stiffness.push(k.sqrt());
            }
            dof += 1;
        }
    }
    if dofs.is_empty() {
        return 0.0;
    }
    let mut block = mb.inverse_inertia_block(bodies, &dofs);
    for r in 0..dofs.len() {
        for c in 0..dofs.len() {
            block[(r, c)] *= stiffness[r] * stiffness[c];
        }
    }
    nalgebra::SymmetricEigen::new(block)
        .eigenvalues
        .iter()
        .fold(0.0, |max, v| if *v > max { *v } else { max })
}
