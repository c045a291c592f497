//! The world's objects in Rapier: one body per object (fixed, on a compliant multibody joint,
//! free, or kinematic), its collider with the collision groups of the pairs that may touch, the
//! kinematic objects' next poses, and each object's contact with the robot.

use super::rapier_parts::{contact_collider, object_mass_properties, object_shape};
use super::{ObjectBody, ObjectJoint, Plant};
use crate::convert::{pose_from_glam, pose_to_glam, vec_from_glam, vec_to_glam};
use crate::error::PlantError;
use crate::objects::{CompliantMount, Mount, ObjectConfig, Touches, Trajectory};
use nalgebra::{Isometry3, Vector3};
use rapier3d_f64::prelude::*;

/// The least depth [`Plant::initial_overlaps`] reports, m: a block set on a table touches it
/// within rounding.
const MIN_OVERLAP_M: f64 = 1e-9;

/// The robot's contact links' collision-group bit; object `k` has bit `k + 1`.
pub(super) const ROBOT_BIT: u32 = 1;

/// The collision-group bit of object `k`.
pub(super) fn object_bit(k: usize) -> u32 {
    1 << (k + 1)
}

/// The objects' bits that `touches` lets in, out of `names`.
fn object_filter(touches: &Touches, names: &[&str]) -> u32 {
    names
        .iter()
        .enumerate()
        .filter(|(_, n)| {
            touches
                .objects
                .as_ref()
                .is_none_or(|list| list.iter().any(|l| l == *n))
        })
        .fold(0, |bits, (k, _)| bits | object_bit(k))
}

/// Contact with the robot, per object, after the last step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ObjectContact {
    /// Whether any contact point between the robot's contact links and the object carried a
    /// positive normal impulse in the last step.
    pub in_contact: bool,
    /// Normal contact force between them, N (contact impulse / dt).
    pub normal_force_n: f64,
}

impl Plant {
    /// Inserts every object, in order, with the collision groups of the pairs that may touch.
    pub(super) fn insert_objects(&mut self, objects: &[ObjectConfig]) -> Result<(), PlantError> {
        let names: Vec<&str> = objects.iter().map(|o| o.name.as_str()).collect();
        for (k, object) in objects.iter().enumerate() {
            let filter = object_filter(&object.touches, &names)
                | if object.touches.robot { ROBOT_BIT } else { 0 };
            let groups = InteractionGroups::new(
                Group::from_bits_truncate(object_bit(k)),
                Group::from_bits_truncate(filter),
                InteractionTestMode::And,
            );
            let body = self.insert_object(object, groups)?;
            self.objects.push(body);
        }
        Ok(())
    }

    /// One object: its body, its collider, its joint.
    fn insert_object(
        &mut self,
        object: &ObjectConfig,
        groups: InteractionGroups,
    ) -> Result<ObjectBody, PlantError> {
        let parent = self.parent_of(object)?;
        let pose = pose_to_glam(&object.pose);
        let anchor = match (&object.mount, parent) {
            (Mount::Compliant(_), None) => Some(
                self.world
                    .bodies
                    .insert(RigidBodyBuilder::fixed().pose(pose)),
            ),
            (Mount::Compliant(_), Some((body, _))) => Some(body),
            _ => None,
        };
        let builder = match &object.mount {
            Mount::Fixed => RigidBodyBuilder::fixed(),
            Mount::Moving(_) => RigidBodyBuilder::kinematic_position_based(),
            Mount::Free(mass) => RigidBodyBuilder::dynamic()
                .additional_mass_properties(object_mass_properties(mass))
                .can_sleep(false),
            Mount::Compliant(m) => RigidBodyBuilder::dynamic()
                .additional_mass_properties(object_mass_properties(&m.mass))
                .can_sleep(false),
        };
        let body = self.world.bodies.insert(builder.pose(pose));
        let moves = !matches!(object.mount, Mount::Fixed);
        let shape = object_shape(&object.name, &object.shape, moves)?;
        let collider = contact_collider(
            shape,
            &object.shape_origin,
            object.friction,
            object.restitution,
            groups,
        );
        let collider =
            self.world
                .colliders
                .insert_with_parent(collider, body, &mut self.world.bodies);
        let joint = match (&object.mount, anchor) {
            (Mount::Compliant(mount), Some(anchor)) => {
                let frame1 =
                    parent.map_or(Isometry3::identity(), |(_, p)| p.inverse() * object.pose);
                Some(self.insert_compliant_joint(object, mount, anchor, body, &frame1)?)
            }
            _ => None,
        };
        Ok(ObjectBody {
            config: object.clone(),
            body,
            collider,
            joint,
            path_start_s: 0.0,
        })
    }

    /// The body and world pose of a compliant object's parent (`None`: the world).
    fn parent_of(
        &self,
        object: &ObjectConfig,
    ) -> Result<Option<(RigidBodyHandle, Isometry3<f64>)>, PlantError> {
        let Some(name) = &object.parent else {
            return Ok(None);
        };
        let parent = self
            .objects
            .iter()
            .find(|o| &o.config.name == name)
            .ok_or_else(|| {
                PlantError::InvalidValue(format!(
                    "object `{}`: its parent `{name}` is not an object listed before it",
                    object.name
                ))
            })?;
        Ok(Some((parent.body, parent.config.pose)))
    }

    /// The spring-damper joint of a compliant object: the free axes of `mount`, springs preloaded
    /// by the weight along each linear axis.
    fn insert_compliant_joint(
        &mut self,
        object: &ObjectConfig,
        mount: &CompliantMount,
        anchor: RigidBodyHandle,
        body: RigidBodyHandle,
        frame1: &Isometry3<f64>,
    ) -> Result<ObjectJoint, PlantError> {
        let mut locked = JointAxesMask::empty();
        let all = [
            JointAxesMask::LIN_X,
            JointAxesMask::LIN_Y,
            JointAxesMask::LIN_Z,
            JointAxesMask::ANG_X,
            JointAxesMask::ANG_Y,
            JointAxesMask::ANG_Z,
        ];
        for (axis, free) in all.iter().zip(mount.free_axes) {
            if !free {
                locked |= *axis;
            }
        }
        let joint = GenericJointBuilder::new(locked)
            .local_frame1(pose_to_glam(frame1))
            .local_frame2(Pose::IDENTITY)
            .build();
        let rejected = || PlantError::MultibodyRejected(format!("object `{}`", object.name));
        let handle = self
            .world
            .multibody_joints
            .insert(anchor, body, joint, true)
            .ok_or_else(rejected)?;
        let gravity = self.gravity();
        let rest = weight_rest(mount, &object.pose, &gravity);
        let (mb, link_id) = self
            .world
            .multibody_joints
            .get_mut(handle)
            .ok_or_else(rejected)?;
        mb.forward_kinematics(&self.world.bodies, true);
        let first_dof = mb.link(link_id).map_or(0, |l| l.assembly_id());
        let free = (0..6).filter(|a| mount.free_axes[*a]);
        for (dof, axis) in (first_dof..).zip(free) {
            if let Some(link) = mb.link_mut(link_id) {
                link.joint
                    .set_spring(axis, mount.stiffness[axis], rest[axis]);
            }
            if let Some(d) = mb.damping_mut().get_mut(dof) {
                *d = mount.damping[axis];
            }
        }
        Ok(ObjectJoint {
            handle,
            link_id,
            first_dof,
            rest,
        })
    }

    /// Moves each kinematic object to its trajectory's pose at the end of the coming step.
    pub(super) fn drive_moving_objects(&mut self) {
        let t_next_s = (self.steps + 1) as f64 * self.dt_s();
        for object in &self.objects {
            let Mount::Moving(path) = &object.config.mount else {
                continue;
            };
            let start = object.config.pose.translation.vector;
            let position = path.position_at(&start, t_next_s - object.path_start_s);
            if let Some(rb) = self.world.bodies.get_mut(object.body) {
                let rotation = pose_to_glam(&object.config.pose).rotation;
                rb.set_next_kinematic_position(Pose::from_parts(vec_to_glam(&position), rotation));
            }
        }
    }

    /// Gives the moving object `name` a new path from where it is now: the path's times count
    /// from now, its displacements from its present position. An error for an object that is
    /// not `moving`.
    pub fn set_object_motion(&mut self, name: &str, path: Trajectory) -> Result<(), PlantError> {
        let now_s = self.steps as f64 * self.dt_s();
        let k = self
            .objects
            .iter()
            .position(|o| o.config.name == name && matches!(o.config.mount, Mount::Moving(_)))
            .ok_or_else(|| PlantError::InvalidValue(format!("no moving object `{name}`")))?;
        let pose = self.object_pose(k);
        let object = &mut self.objects[k];
        if let Some(pose) = pose {
            object.config.pose = pose;
        }
        object.config.mount = Mount::Moving(path);
        object.path_start_s = now_s;
        Ok(())
    }

    /// Number of objects in the world (`[environment]`'s first, if any).
    pub fn object_count(&self) -> usize {
        self.objects.len()
    }

    /// The configuration of object `k`.
    pub fn object(&self, k: usize) -> Option<&ObjectConfig> {
        self.objects.get(k).map(|o| &o.config)
    }

    /// World pose of object `k`'s frame (ground truth).
    pub fn object_pose(&self, k: usize) -> Option<Isometry3<f64>> {
        let rb = self.world.bodies.get(self.objects.get(k)?.body)?;
        Some(pose_from_glam(rb.position()))
    }

    /// Contact of each object with the robot's contact links in the last step, into `out`
    /// (object order; no allocation).
    pub fn object_contacts(&self, out: &mut [ObjectContact]) {
        for (object, slot) in self.objects.iter().zip(out.iter_mut()) {
            let impulse = self.robot_impulse(object.collider);
            *slot = ObjectContact {
                in_contact: impulse > 0.0,
                normal_force_n: impulse / self.dt_s(),
            };
        }
    }

    /// The force the robot's contact links put on object `k` in the last step, N (world
    /// frame), and the point it acts at (the impulse-weighted centre of the contact points,
    /// world frame, m); `None` without contact. For drawing: the log's figures are the normal
    /// forces of [`Plant::object_contacts`].
    pub fn object_contact_force(&self, k: usize) -> Option<(Vector3<f64>, Vector3<f64>)> {
        let object = self.objects.get(k)?;
        let (mut force, mut moment_arm, mut weight) = (Vector3::zeros(), Vector3::zeros(), 0.0);
        for tool in &self.tool_colliders {
            let Some(pair) = self.world.narrow_phase.contact_pair(*tool, object.collider) else {
                continue;
            };
            let sign = if pair.collider2 == object.collider {
                1.0
            } else {
                -1.0
            };
            force += vec_from_glam(pair.total_impulse()) * sign;
            let Some(c1) = self.world.colliders.get(pair.collider1) else {
                continue;
            };
            for m in pair.manifolds() {
                for p in &m.points {
                    let impulse = p.data.impulse;
                    if impulse > 0.0 {
                        let at = vec_from_glam(c1.position().transform_point(p.local_p1));
                        moment_arm += at * impulse;
                        weight += impulse;
                    }
                }
            }
        }
        (weight > 0.0).then(|| (moment_arm / weight, force / self.dt_s()))
    }

    /// Total normal impulse between the robot's contact links and `collider` in the last step.
    pub(super) fn robot_impulse(&self, collider: ColliderHandle) -> f64 {
        let mut impulse = 0.0;
        for tool in &self.tool_colliders {
            if let Some(pair) = self.world.narrow_phase.contact_pair(*tool, collider) {
                impulse += pair.total_impulse_magnitude();
            }
        }
        impulse
    }

    /// Objects whose shapes overlap the robot's contact links or each other at the start by more
    /// than a nanometre, with the depth (m): `(first, second, depth)`, the robot named `robot`.
    pub fn initial_overlaps(&self) -> Vec<(String, String, f64)> {
        let mut found = Vec::new();
        let colliders = &self.world.colliders;
        let bodies = &self.world.bodies;
        // The pose from the parent body: before the first step a collider's own pose is still
        // the one it was inserted at (the robot's zero configuration).
        let shape_of = |h: ColliderHandle| {
            let c = colliders.get(h)?;
            let pose = match (c.parent(), c.position_wrt_parent()) {
                (Some(parent), Some(local)) => *bodies.get(parent)?.position() * *local,
                _ => *c.position(),
            };
            Some((pose, c.shape()))
        };
        let mut check = |a: ColliderHandle, b: ColliderHandle, names: (&str, &str)| {
            let (Some((pa, sa)), Some((pb, sb))) = (shape_of(a), shape_of(b)) else {
                return;
            };
            if let Ok(Some(c)) = rapier3d_f64::parry::query::contact(&pa, sa, &pb, sb, 0.0) {
                if c.dist < -MIN_OVERLAP_M {
                    found.push((names.0.to_string(), names.1.to_string(), -c.dist));
                }
            }
        };
        for (k, object) in self.objects.iter().enumerate() {
            if object.config.touches.robot {
                for tool in &self.tool_colliders {
                    check(*tool, object.collider, ("robot", &object.config.name));
                }
            }
            for other in &self.objects[k + 1..] {
                let both_move = !matches!(object.config.mount, Mount::Fixed)
                    || !matches!(other.config.mount, Mount::Fixed);
                if both_move && object.config.parent.as_deref() != Some(&other.config.name) {
                    check(
                        object.collider,
                        other.collider,
                        (&object.config.name, &other.config.name),
                    );
                }
            }
        }
        found.sort_by(|a, b| b.2.total_cmp(&a.2));
        found.dedup_by(|a, b| a.0 == b.0 && a.1 == b.1);
        found
    }
}

/// The rest coordinate of each linear spring that cancels the object's weight along its axis
/// (world axis `R·eᵢ`): `−k(q − rest) + m g·eᵢ = 0` at `q = 0`.
fn weight_rest(mount: &CompliantMount, pose: &Isometry3<f64>, gravity: &Vector3<f64>) -> [f64; 6] {
    let mut rest = [0.0; 6];
    for (axis, r) in rest.iter_mut().enumerate().take(3) {
        let k = mount.stiffness[axis];
        if mount.free_axes[axis] && k > 0.0 {
            let e = pose.rotation * Vector3::ith(axis, 1.0);
            *r = -mount.mass.mass_kg * gravity.dot(&e) / k;
        }
    }
    rest
}
