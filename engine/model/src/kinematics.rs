//! Forward kinematics helpers: joint transforms, motion axes and link poses.

use crate::robot::{Joint, JointKind, RobotModel};
use crate::spatial::Motion;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

/// Joint position of `joint` taken from `q` (rad or m); 0 for a fixed joint, `multiplier ·
/// q[leader] + offset` for a `<mimic>` follower.
pub fn joint_position(joint: &Joint, q: &[f64]) -> f64 {
    let offset = joint.mimic.map_or(0.0, |m| m.offset);
    joint.coordinate().map_or(0.0, |(d, s)| s * q[d] + offset)
}

/// Joint rate (or acceleration) of `joint` from the coordinate rates `qd`: like
/// [`joint_position`] without a follower's offset.
pub fn joint_rate(joint: &Joint, qd: &[f64]) -> f64 {
    joint.coordinate().map_or(0.0, |(d, s)| s * qd[d])
}

/// Pose of the joint's child link frame in its parent link frame at joint position `q` (rad or m).
pub fn joint_transform(joint: &Joint, q: f64) -> Isometry3<f64> {
    match joint.kind {
        JointKind::Revolute | JointKind::Continuous => {
            joint.origin * UnitQuaternion::from_axis_angle(&joint.axis, q)
        }
        JointKind::Prismatic => joint.origin * Translation3::from(joint.axis.into_inner() * q),
        JointKind::Fixed => joint.origin,
    }
}

/// The joint's motion subspace S (unit joint rate) in the child frame: (axis, 0) for revolute,
/// (0, axis) for prismatic, zero for fixed.
pub(crate) fn motion_axis(joint: &Joint) -> Motion {
    let a = joint.axis.into_inner();
    match joint.kind {
        JointKind::Revolute | JointKind::Continuous => Motion {
            w: a,
            v: Vector3::zeros(),
        },
        JointKind::Prismatic => Motion {
            w: Vector3::zeros(),
            v: a,
        },
        JointKind::Fixed => Motion::default(),
    }
}

/// Writes every link's pose in its parent (`local`) and in the root frame (`world`) at `q`.
///
/// Both slices have one entry per link; the root's entries are the identity. Allocation-free.
pub fn forward_kinematics(
    model: &RobotModel,
    q: &[f64],
    local: &mut [Isometry3<f64>],
    world: &mut [Isometry3<f64>],
) {
    local[0] = Isometry3::identity();
    world[0] = Isometry3::identity();
    for joint in &model.joints {
        let x = joint_transform(joint, joint_position(joint, q));
        local[joint.child] = x;
        world[joint.child] = world[joint.parent] * x;
    }
}
