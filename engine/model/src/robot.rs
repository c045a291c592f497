//! The robot description: a tree of links and joints with inertias exactly as written in the URDF.

use nalgebra::{Isometry3, Matrix3, Unit, Vector3};
use std::path::PathBuf;

/// A kinematic tree of rigid links connected by joints, loaded from a URDF.
///
/// Invariants (established by the loader): `links[0]` is the root; every other link has exactly
/// one parent joint; `joints` are in topological order (a joint's parent link is reached by an
/// earlier joint or is the root); moving joints have consecutive `dof` indices in that order.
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
    /// Number of moving (revolute, continuous, prismatic) joints.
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
    /// Index of this joint's degree of freedom in q (`None` for fixed joints).
    pub dof: Option<usize>,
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

    /// The moving joints in dof order.
    pub fn moving_joints(&self) -> impl Iterator<Item = &Joint> {
        self.joints.iter().filter(|j| j.dof.is_some())
    }
}
