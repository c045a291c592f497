//! The robot description: a tree of links and joints with inertias exactly as written in the URDF.

use nalgebra::{Isometry3, Matrix3, Unit, Vector3};
use std::path::PathBuf;

/// A kinematic tree of rigid links connected by joints, loaded from a URDF.
///
/// Invariants (established by the loader): `links[0]` is the root; every other link has exactly
/// one parent joint; `joints` are in topological order (a joint's parent link is reached by an
/// earlier joint or is the root); moving joints that are not `<mimic>` followers have
/// consecutive `dof` indices in that order. A follower has no coordinate of its own: its
/// position is `multiplier · q[leader] + offset` ([`Mimic`]), so `q` is the vector of
/// independent coordinates and every [`crate::Dynamics`] service is the reduced (constrained)
/// one.
#[derive(Debug, Clone)]
pub struct RobotModel {
    /// Robot name from the URDF.
    pub name: String,
    /// The URDF file this model was loaded from.
    pub source: PathBuf,
    /// Links; index 0 is the root (fixed to the world).
    pub links: Vec<Link>,
    /// Joints in topological order.
    pub joints: Vec<Joint>,
    /// Number of independent coordinates: moving (revolute, continuous, prismatic) joints that
    /// are not `<mimic>` followers.
    pub dof: usize,
    /// Gravity in the root frame, m/s².
    pub gravity_m_s2: Vector3<f64>,
}

/// A rigid link.
#[derive(Debug, Clone)]
pub struct Link {
    /// Link name.
    pub name: String,
    /// Mass properties; `None` for a massless frame.
    pub inertial: Option<Inertial>,
    /// Visual geometry, in the link frame.
    pub visuals: Vec<Geometry>,
    /// Collision geometry, in the link frame.
    pub collisions: Vec<Geometry>,
    /// Index of the joint whose child this link is (`None` for the root).
    pub parent_joint: Option<usize>,
}

/// Mass properties of a link, exactly as the URDF states them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inertial {
    /// Mass, kg.
    pub mass_kg: f64,
    /// Centre of mass in the link frame, m.
    pub com_m: Vector3<f64>,
    /// Inertia tensor about the centre of mass, expressed in the link frame's axes, kg·m²
    /// (the URDF `<inertial><origin rpy>` rotation already applied).
    pub inertia_kg_m2: Matrix3<f64>,
}

/// Joint types supported for a fixed-base robot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum JointKind {
    /// Revolute joint with position limits, rad.
    Revolute,
    /// Revolute joint without position limits.
    Continuous,
    /// Prismatic joint with position limits, m.
    Prismatic,
    /// Rigid connection (no degree of freedom).
    Fixed,
}

/// A joint between a parent and a child link.
#[derive(Debug, Clone)]
pub struct Joint {
    /// Joint name.
    pub name: String,
    /// Joint type.
    pub kind: JointKind,
    /// Parent link index.
    pub parent: usize,
    /// Child link index.
    pub child: usize,
    /// Pose of the joint (= child link) frame in the parent link frame at q = 0.
    pub origin: Isometry3<f64>,
    /// Joint axis in the joint frame (unit).
    pub axis: Unit<Vector3<f64>>,
    /// Lower position limit, rad or m (−∞ if unlimited).
    pub lower: f64,
    /// Upper position limit, rad or m (+∞ if unlimited).
    pub upper: f64,
    /// Effort limit, N·m or N (+∞ if the URDF gives none).
    pub effort_limit: f64,
    /// Velocity limit, rad/s or m/s (+∞ if the URDF gives none).
    pub velocity_limit: f64,
    /// Viscous damping from `<dynamics damping>`, N·m·s/rad or N·s/m.
    pub damping: f64,
    /// Coulomb friction from `<dynamics friction>`, N·m or N.
    pub friction: f64,
    /// Index of this joint's degree of freedom in q (`None` for fixed joints and for `<mimic>`
    /// followers, whose position follows from their leader's).
    pub dof: Option<usize>,
    /// The coupling of a `<mimic>` follower to its leader (`None` for every other joint).
    pub mimic: Option<Mimic>,
}

/// A URDF `<mimic>`: this joint's position is `multiplier · q_leader + offset` (rad or m),
/// enforced as a rigid coupling in the plant. Chains of mimics are resolved to the first joint
/// that is not a follower.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mimic {
    /// Index (in [`RobotModel::joints`]) of the leader joint, never itself a follower.
    pub leader: usize,
    /// The leader's dof index in q.
    pub leader_dof: usize,
    /// Follower position per unit leader position (rad/rad, m/m).
    pub multiplier: f64,
    /// Follower position at leader position 0, rad or m.
    pub offset: f64,
}

impl Joint {
    /// The coordinate that drives this joint and its rate per unit rate of that coordinate:
    /// `(dof, 1)` for an independent joint, `(leader_dof, multiplier)` for a follower, `None`
    /// for a fixed joint.
    pub fn coordinate(&self) -> Option<(usize, f64)> {
        match (self.dof, self.mimic) {
            (Some(d), _) => Some((d, 1.0)),
            (None, Some(m)) => Some((m.leader_dof, m.multiplier)),
            (None, None) => None,
        }
    }
}

/// A piece of visual or collision geometry placed in a link frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Geometry {
    /// Pose of the shape in the link frame.
    pub origin: Isometry3<f64>,
    /// The shape.
    pub shape: Shape,
    /// RGBA colour in 0..1 from the URDF material, if any.
    pub rgba: Option<[f64; 4]>,
}

/// A URDF shape.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// Box with full side lengths, m.
    Box {
        /// Side lengths along x, y, z, m.
        size_m: Vector3<f64>,
    },
    /// Cylinder along the local z axis.
    Cylinder {
        /// Radius, m.
        radius_m: f64,
        /// Length, m.
        length_m: f64,
    },
    /// Sphere.
    Sphere {
        /// Radius, m.
        radius_m: f64,
    },
    /// Triangle mesh file (STL, OBJ, DAE), resolved to an absolute path at load time.
    Mesh {
        /// Resolved file path.
        path: PathBuf,
        /// Scale per axis.
        scale: Vector3<f64>,
    },
}

impl RobotModel {
    /// Index of the link called `name`.
    pub fn link_index(&self, name: &str) -> Option<usize> {
        self.links.iter().position(|l| l.name == name)
    }

    /// Index of the joint called `name`.
    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }

    /// The joints that own a coordinate, in dof order: the moving joints less the `<mimic>`
    /// followers (the controller's joints).
    pub fn moving_joints(&self) -> impl Iterator<Item = &Joint> {
        self.joints.iter().filter(|j| j.dof.is_some())
    }

    /// The start pose when a scene gives none: per coordinate, 0 clamped into its joint's
    /// limits (rad or m).
    pub fn zero_clamped_q(&self) -> Vec<f64> {
        let mut q = vec![0.0; self.dof];
        for joint in self.moving_joints() {
            if let Some(v) = joint.dof.and_then(|d| q.get_mut(d)) {
                // max/min rather than clamp: no panic on a hand-made joint with lower > upper.
                *v = 0.0_f64.max(joint.lower).min(joint.upper);
            }
        }
        q
    }

    /// The `<mimic>` followers, in joint order.
    pub fn mimic_followers(&self) -> impl Iterator<Item = &Joint> {
        self.joints.iter().filter(|j| j.mimic.is_some())
    }
}
