//! Rigid-body dynamics of a fixed-base kinematic tree: Jacobians, the joint-space inertia matrix
//! (CRBA), inverse dynamics (RNEA) and energies.
//!
//! The equation of motion is that of Volpe & Khosla (eq. 7, eq. 13 in the Cartesian form):
//! τ = D(θ)·θ̈ + h(θ, θ̇) + g(θ), with D the mass matrix, h the Coriolis and centripetal torques
//! and g the gravity torques (their eq. 9). Friction and damping are not included here.
//!
//! With `<mimic>` followers every service is the reduced one, in the independent coordinates
//! q (the follower at `m·q_leader + o`): with G the map from q to the full joint coordinates
//! (G = ∂q_full/∂q, a column per coordinate holding 1 at its joint and `m` at each follower),
//! the Jacobian is J·G, the mass matrix Gᵀ·D·G, and the torques Gᵀ·τ, the generalized forces
//! that do the same virtual work. The projection is done inside the recursions (a follower's
//! terms are added, scaled by `m`, to its leader's entries), so it costs nothing extra.
//!
//! [`Dynamics`] is a workspace: it allocates once in [`Dynamics::new`] and every method is
//! allocation-free afterwards; outputs go to caller buffers. Every method takes the model it was
//! created for and joint vectors of length `model.dof`, and panics if they are shorter.

use crate::kinematics::{forward_kinematics, joint_rate, motion_axis};
use crate::robot::RobotModel;
use crate::spatial::{Force, Motion, SpatialInertia};
use nalgebra::{DMatrix, Isometry3, Vector3, Vector6};

/// Preallocated scratch for the dynamics recursions of one [`RobotModel`].
#[derive(Debug, Clone)]
pub struct Dynamics {
    /// Link inertias about their frame origins, constant.
    inertia: Vec<SpatialInertia>,
    /// Composite (subtree) inertias, CRBA scratch.
    composite: Vec<SpatialInertia>,
    /// Link pose in its parent frame.
    local: Vec<Isometry3<f64>>,
    /// Link pose in the root frame.
    world: Vec<Isometry3<f64>>,
    /// Link spatial velocity in its own frame.
    vel: Vec<Motion>,
    /// Link spatial acceleration in its own frame.
    acc: Vec<Motion>,
    /// Force transmitted from the parent joint, in the link frame.
    force: Vec<Force>,
}

impl Dynamics {
    /// Allocates the workspace for `model`.
    pub fn new(model: &RobotModel) -> Self {
        let n = model.links.len();
        Self {
            inertia: model
                .links
                .iter()
                .map(|l| SpatialInertia::from_inertial(l.inertial.as_ref()))
                .collect(),
            composite: vec![SpatialInertia::zero(); n],
            local: vec![Isometry3::identity(); n],
            world: vec![Isometry3::identity(); n],
            vel: vec![Motion::default(); n],
            acc: vec![Motion::default(); n],
            force: vec![Force::default(); n],
        }
    }

    /// World (root-frame) pose of every link frame at `q`; index = link index.
    pub fn link_poses(&mut self, model: &RobotModel, q: &[f64]) -> &[Isometry3<f64>] {
        forward_kinematics(model, q, &mut self.local, &mut self.world);
        &self.world
    }

    /// Geometric Jacobian of the origin of `link`'s frame, written into `jac` (6 × dof).
    ///
    /// Rows are [vx vy vz wx wy wz] in root-frame axes (m/s and rad/s per unit joint rate), so
    /// that (v, ω) = J(θ)·θ̇ (the Jacobian of Volpe & Khosla eq. 13). Panics if `jac` is not 6 × dof.
    pub fn jacobian(&mut self, model: &RobotModel, q: &[f64], link: usize, jac: &mut DMatrix<f64>) {
        assert_eq!(jac.shape(), (6, model.dof), "jacobian: jac must be 6 × dof");
        forward_kinematics(model, q, &mut self.local, &mut self.world);
        jac.fill(0.0);
        let point = self.world[link].translation.vector;
        let mut l = link;
        while let Some(j) = model.links[l].parent_joint {
            let joint = &model.joints[j];
            if let Some((d, scale)) = joint.coordinate() {
                let pose = &self.world[joint.child];
                let s = motion_axis(joint);
                let w = pose.rotation * s.w * scale;
                let v = pose.rotation * s.v * scale + w.cross(&(point - pose.translation.vector));
                let mut col = jac.fixed_view_mut::<3, 1>(0, d);
                col += v;
                let mut col = jac.fixed_view_mut::<3, 1>(3, d);
                col += w;
            }
            l = joint.parent;
        }
    }

    /// J̇(θ, θ̇)·θ̇ for the same point and axes as [`Dynamics::jacobian`]: the acceleration
    /// [ax ay az αx αy αz] (m/s², rad/s²) of the link origin when θ̈ = 0.
    pub fn jdot_qdot(
        &mut self,
        model: &RobotModel,
        q: &[f64],
        qd: &[f64],
        link: usize,
    ) -> Vector6<f64> {
        forward_kinematics(model, q, &mut self.local, &mut self.world);
        self.forward_pass(model, Some(qd), None, &Vector3::zeros());
        let (v, a) = (&self.vel[link], &self.acc[link]);
        // Spatial → classical acceleration of the body point at the origin: a + ω × v.
        let rot = self.world[link].rotation;
        let lin = rot * (a.v + v.w.cross(&v.v));
        let ang = rot * a.w;
        Vector6::new(lin.x, lin.y, lin.z, ang.x, ang.y, ang.z)
    }

    /// Joint-space inertia matrix D(θ) (Volpe & Khosla eq. 7) by the composite-rigid-body
    /// algorithm, written into `m` (dof × dof, kg·m² / kg). Panics if `m` is not dof × dof.
    pub fn mass_matrix(&mut self, model: &RobotModel, q: &[f64], m: &mut DMatrix<f64>) {
        assert_eq!(
            m.shape(),
            (model.dof, model.dof),
            "mass_matrix: m must be dof × dof"
        );
        forward_kinematics(model, q, &mut self.local, &mut self.world);
        self.composite.copy_from_slice(&self.inertia);
        for joint in model.joints.iter().rev() {
            let child = self.composite[joint.child].in_parent(&self.local[joint.child]);
            self.composite[joint.parent] = self.composite[joint.parent].add(&child);
        }
        m.fill(0.0);
        for joint in &model.joints {
            let Some((i, si)) = joint.coordinate() else {
                continue;
            };
            let s = motion_axis(joint);
            let mut f = self.composite[joint.child].apply(&s);
            m[(i, i)] += si * si * s.dot(&f);
            let mut l = joint.child;
            while let Some(lj) = model.links[l].parent_joint {
                f = f.in_parent(&self.local[l]);
                l = model.joints[lj].parent;
                let Some(pj) = model.links[l].parent_joint else {
                    break;
                };
                if let Some((k, sk)) = model.joints[pj].coordinate() {
                    let mk = si * sk * motion_axis(&model.joints[pj]).dot(&f);
                    m[(k, i)] += mk;
                    m[(i, k)] += mk;
                }
            }
        }
    }

    /// Inverse dynamics τ = D(θ)θ̈ + h(θ, θ̇) + g(θ) (Volpe & Khosla eq. 7) by the recursive
    /// Newton–Euler algorithm with gravity `model.gravity_m_s2`; no friction or damping.
    /// Writes `tau` (N·m or N, length dof).
    pub fn inverse_dynamics(
        &mut self,
        model: &RobotModel,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        tau: &mut [f64],
    ) {
        self.rnea(model, q, Some(qd), Some(qdd), &model.gravity_m_s2, tau);
    }

    /// Gravity torques g(θ) (Volpe & Khosla eq. 9): the torques that hold the robot still, N·m or N.
    pub fn gravity_torques(&mut self, model: &RobotModel, q: &[f64], tau: &mut [f64]) {
        self.rnea(model, q, None, None, &model.gravity_m_s2, tau);
    }

    /// Coriolis and centripetal torques h(θ, θ̇) of Volpe & Khosla eq. 7, without gravity, N·m or N.
    pub fn coriolis_torques(&mut self, model: &RobotModel, q: &[f64], qd: &[f64], tau: &mut [f64]) {
        self.rnea(model, q, Some(qd), None, &Vector3::zeros(), tau);
    }

    /// Kinetic energy ½·θ̇ᵀD(θ)θ̇ of all links, J.
    pub fn kinetic_energy(&mut self, model: &RobotModel, q: &[f64], qd: &[f64]) -> f64 {
        forward_kinematics(model, q, &mut self.local, &mut self.world);
        self.forward_pass(model, Some(qd), None, &Vector3::zeros());
        self.inertia
            .iter()
            .zip(&self.vel)
            .map(|(inertia, v)| inertia.kinetic_energy(v))
            .sum()
    }

    /// Gravitational potential energy −Σ mᵢ·g·cᵢ relative to the root frame origin, J
    /// (its gradient is g(θ) of Volpe & Khosla eq. 9).
    pub fn potential_energy(&mut self, model: &RobotModel, q: &[f64]) -> f64 {
        forward_kinematics(model, q, &mut self.local, &mut self.world);
        let first_moment: Vector3<f64> = self
            .inertia
            .iter()
            .zip(&self.world)
            .map(|(b, x)| x.rotation * b.h + x.translation.vector * b.m)
            .sum();
        -model.gravity_m_s2.dot(&first_moment)
    }

    /// RNEA: outward velocities/accelerations, inward forces; `None` rates are zero.
    fn rnea(
        &mut self,
        model: &RobotModel,
        q: &[f64],
        qd: Option<&[f64]>,
        qdd: Option<&[f64]>,
        gravity: &Vector3<f64>,
        tau: &mut [f64],
    ) {
        forward_kinematics(model, q, &mut self.local, &mut self.world);
        self.forward_pass(model, qd, qdd, gravity);
        for l in 0..self.force.len() {
            let (b, v) = (&self.inertia[l], &self.vel[l]);
            self.force[l] = b.apply(&self.acc[l]).add(&v.cross_force(&b.apply(v)));
        }
        tau[..model.dof].fill(0.0);
        for joint in model.joints.iter().rev() {
            let f = self.force[joint.child];
            if let Some((d, scale)) = joint.coordinate() {
                tau[d] += scale * motion_axis(joint).dot(&f);
            }
            let fp = f.in_parent(&self.local[joint.child]);
            self.force[joint.parent] = self.force[joint.parent].add(&fp);
        }
    }

    /// Outward pass: link velocities and spatial accelerations at the current poses; the root
    /// accelerates at −gravity so that gravity loads every link.
    fn forward_pass(
        &mut self,
        model: &RobotModel,
        qd: Option<&[f64]>,
        qdd: Option<&[f64]>,
        gravity: &Vector3<f64>,
    ) {
        self.vel[0] = Motion::default();
        self.acc[0] = Motion {
            w: Vector3::zeros(),
            v: -gravity,
        };
        for joint in &model.joints {
            let x = &self.local[joint.child];
            let s = motion_axis(joint);
            let rate = qd.map_or(0.0, |v| joint_rate(joint, v));
            let accel = qdd.map_or(0.0, |v| joint_rate(joint, v));
            let v = self.vel[joint.parent].in_child(x).add(&s.scale(rate));
            let a = self.acc[joint.parent]
                .in_child(x)
                .add(&s.scale(accel))
                .add(&v.cross_motion(&s.scale(rate)));
            self.vel[joint.child] = v;
            self.acc[joint.child] = a;
        }
    }
}

#[cfg(test)]
#[path = "dynamics_tests.rs"]
mod tests;
