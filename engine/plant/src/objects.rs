//! The world's objects beside the robot: what each is (a shape), how it is held (a mount), and
//! how it touches (friction, restitution, the objects it may touch).
//!
//! Every pose is in the world frame: the scene resolves parents before the plant sees them.
//! `[environment]` is one of these: a box on a compliant mount along its outward normal
//! ([`crate::environment::environment_object`]).

use crate::assembly::BodyMass;
use crate::springs::SpringHardening;
use nalgebra::{Isometry3, Vector3};

/// The name `[environment]`'s object goes by (in `summary.json`'s `contacts` table).
pub const ENVIRONMENT_OBJECT: &str = "environment";

/// The most objects a world holds: each has a collision-group bit of its own, the robot one.
pub const MAX_OBJECTS: usize = 31;

/// One body of the world beside the robot.
#[derive(Debug, Clone, PartialEq)]
pub struct ObjectConfig {
    /// Unique name (`[A-Za-z0-9_.-]+`).
    pub name: String,
    /// World pose of the object frame at the start, m and rad.
    pub pose: Isometry3<f64>,
    /// The object its compliant mount is attached to, listed before it (`None`: the world).
    pub parent: Option<String>,
    /// The shape, in the object frame.
    pub shape: ObjectShape,
    /// Pose of the shape in the object frame (identity for a scene object; the environment's
    /// box lies behind its surface frame).
    pub shape_origin: Isometry3<f64>,
    /// How the object is held.
    pub mount: Mount,
    /// Coulomb friction coefficient; a pair uses the larger of its two (as MuJoCo does).
    pub friction: f64,
    /// Restitution coefficient (0: plastic); a pair uses the larger of its two.
    pub restitution: f64,
    /// What the object may touch: the robot's contact links, and objects by index.
    pub touches: Touches,
}

/// Which bodies an object's contacts are computed with. A pair is tested only when each side
/// lets the other in.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Touches {
    /// The robot's `contact_links`.
    pub robot: bool,
    /// Other objects, by name (`None`: all of them).
    pub objects: Option<Vec<String>>,
}

impl Touches {
    /// Everything: the robot and every object.
    pub fn all() -> Self {
        Self {
            robot: true,
            objects: None,
        }
    }
}

/// A collision shape in the object frame.
#[derive(Debug, Clone, PartialEq)]
pub enum ObjectShape {
    /// A box of these half extents along x, y, z, m.
    Box {
        /// Half extents, m.
        half_extents_m: Vector3<f64>,
    },
    /// A sphere, m.
    Sphere {
        /// Radius, m.
        radius_m: f64,
    },
    /// A cylinder along the object's z axis (as URDF's), m.
    Cylinder {
        /// Radius, m.
        radius_m: f64,
        /// Length along z, m.
        length_m: f64,
    },
    /// A capsule along the object's z axis: a cylinder of `length_m` with hemispherical caps.
    Capsule {
        /// Radius, m.
        radius_m: f64,
        /// Length of the cylindrical part along z, m.
        length_m: f64,
    },
    /// The half-space below the object's x-y plane (outward normal +z): a floor.
    HalfSpace,
    /// A triangle mesh (scaled, in the object frame): the mesh itself for a fixed object, its
    /// convex hull for one that moves (Rapier computes no contact between two triangle meshes,
    /// and a hull gives a moving body a closed volume).
    Mesh {
        /// Vertex positions, m.
        vertices_m: Vec<Vector3<f64>>,
        /// Triangles, indices into `vertices_m`.
        triangles: Vec<[u32; 3]>,
    },
}

/// A shape carried by a robot link beside its URDF collisions: a tool the URDF lacks (a peg on
/// the end effector). It has no mass (the link's inertia stays the URDF's) and touches the
/// objects as the robot's contact links do.
#[derive(Debug, Clone, PartialEq)]
pub struct Attachment {
    /// Its name.
    pub name: String,
    /// The robot link carrying it.
    pub link: String,
    /// Its pose in the link frame, m and rad.
    pub pose: Isometry3<f64>,
    /// The shape, in its own frame.
    pub shape: ObjectShape,
    /// Coulomb friction coefficient (a pair uses the larger of its two).
    pub friction: f64,
    /// Restitution coefficient.
    pub restitution: f64,
}

/// How an object is held in the world.
#[derive(Debug, Clone, PartialEq)]
pub enum Mount {
    /// Welded to the world: never moves, any mass.
    Fixed,
    /// On a spring-damper joint to the world (or its parent) along some of the object frame's
    /// axes, the others locked.
    Compliant(CompliantMount),
    /// A free 6-DOF body under gravity and contact.
    Free(BodyMass),
    /// Driven kinematically along a trajectory (infinite mass: contacts do not slow it).
    Moving(Trajectory),
}

/// A spring-damper mount on some of the object frame's six axes (x y z, then rotations about
/// them), the others locked. Linear springs are preloaded by the object's weight, so the object
/// rests at its pose.
#[derive(Debug, Clone, PartialEq)]
pub struct CompliantMount {
    /// Which axes are compliant (the rest locked): at most one rotation, or all three.
    pub free_axes: [bool; 6],
    /// Stiffness per axis, N/m then N·m/rad.
    pub stiffness: [f64; 6],
    /// Damping per axis, N·s/m then N·m·s/rad.
    pub damping: [f64; 6],
    /// Mass properties of the moving object.
    pub mass: BodyMass,
    /// Hardening of one linear axis's spring against compression (along −axis), `(axis, law)`.
    pub hardening: Option<(usize, SpringHardening)>,
}

/// A kinematic object's path.
#[derive(Debug, Clone, PartialEq)]
pub enum Trajectory {
    /// Displacements from the start pose (world axes, m) at times (s), interpolated linearly,
    /// held outside them.
    Points {
        /// Times, s (increasing).
        times_s: Vec<f64>,
        /// Displacements at those times, m.
        positions_m: Vec<Vector3<f64>>,
    },
    /// `p(t) = p₀ + a·sin(2π f t + φ)`.
    Periodic {
        /// Amplitude vector, m.
        amplitude_m: Vector3<f64>,
        /// Frequency, Hz.
        frequency_hz: f64,
        /// Phase, rad.
        phase_rad: f64,
    },
}

impl Trajectory {
    /// The position at time `t_s` of an object that starts at `start_m`.
    pub fn position_at(&self, start_m: &Vector3<f64>, t_s: f64) -> Vector3<f64> {
        match self {
            Self::Points {
                times_s,
                positions_m,
            } => start_m + interpolate(times_s, positions_m, t_s).unwrap_or_default(),
            Self::Periodic {
                amplitude_m,
                frequency_hz,
                phase_rad,
            } => {
                let arg = std::f64::consts::TAU * frequency_hz * t_s + phase_rad;
                start_m + amplitude_m * (arg.sin() - phase_rad.sin())
            }
        }
    }
}

/// Linear interpolation of `values` at `t` over increasing `times`, held outside them.
fn interpolate(times: &[f64], values: &[Vector3<f64>], t: f64) -> Option<Vector3<f64>> {
    let first = *values.first()?;
    let last = *values.last()?;
    if times.first().is_none_or(|t0| t <= *t0) {
        return Some(first);
    }
    let Some(k) = times.iter().position(|tk| *tk > t) else {
        return Some(last);
    };
    let (t0, t1) = (times[k - 1], times[k]);
    let (v0, v1) = (values.get(k - 1)?, values.get(k)?);
    Some(v0 + (v1 - v0) * ((t - t0) / (t1 - t0)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn points_interpolate_and_hold() {
        let path = Trajectory::Points {
            times_s: vec![1.0, 3.0],
            positions_m: vec![Vector3::new(0.0, 0.0, 0.0), Vector3::new(2.0, 0.0, 0.0)],
        };
        let start = Vector3::new(5.0, 5.0, 5.0);
        let x = |t| path.position_at(&start, t).x - 5.0;
        assert_eq!(x(0.0), 0.0);
        assert_eq!(x(1.0), 0.0);
        assert!((x(2.0) - 1.0).abs() < 1e-15);
        assert!((x(2.5) - 1.5).abs() < 1e-15);
        assert_eq!(x(3.0), 2.0);
        assert_eq!(x(9.0), 2.0);
    }

    #[test]
    fn periodic_starts_at_the_pose() {
        let path = Trajectory::Periodic {
            amplitude_m: Vector3::new(0.0, 0.1, 0.0),
            frequency_hz: 0.5,
            phase_rad: 0.3,
        };
        let start = Vector3::new(1.0, 2.0, 3.0);
        assert!((path.position_at(&start, 0.0) - start).norm() < 1e-15);
        let quarter = path.position_at(&start, 0.5);
        let expected = 2.0 + 0.1 * ((std::f64::consts::PI / 2.0 + 0.3).sin() - 0.3f64.sin());
        assert!((quarter.y - expected).abs() < 1e-14);
    }
}
