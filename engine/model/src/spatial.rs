//! Spatial (6-D) motion, force and rigid-body inertia, each expressed in one link frame at that
//! frame's origin (Featherstone's notation; used by the recursions of `dynamics`).

use crate::robot::Inertial;
use nalgebra::{Isometry3, Matrix3, Vector3};

/// Skew-symmetric cross-product matrix: `skew(a) * b == a × b`.
fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    a.cross_matrix()
}

/// A spatial motion vector: angular velocity `w` (rad/s) and the linear velocity `v` (m/s) of
/// the body point at the frame origin (or their time derivatives).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct Motion {
    /// Angular part.
    pub w: Vector3<f64>,
    /// Linear part at the frame origin.
    pub v: Vector3<f64>,
}

/// A spatial force: moment `n` about the frame origin (N·m) and force `f` (N).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct Force {
    /// Moment about the frame origin.
    pub n: Vector3<f64>,
    /// Force.
    pub f: Vector3<f64>,
}

/// A rigid-body inertia about a frame origin: mass `m` (kg), first moment `h = m·c` (kg·m) and
/// rotational inertia `i` about the origin (kg·m²). Linear, so massless frames are all zeros and
/// composite bodies are plain sums.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SpatialInertia {
    /// Mass.
    pub m: f64,
    /// First moment of mass.
    pub h: Vector3<f64>,
    /// Rotational inertia about the frame origin.
    pub i: Matrix3<f64>,
}

impl Motion {
    /// Sum of two motions.
    pub fn add(&self, o: &Motion) -> Motion {
        Motion {
            w: self.w + o.w,
            v: self.v + o.v,
        }
    }

    /// This motion times a scalar.
    pub fn scale(&self, s: f64) -> Motion {
        Motion {
            w: self.w * s,
            v: self.v * s,
        }
    }

    /// Re-expresses a motion given in the parent frame in the child frame `x` (child pose in parent).
    pub fn in_child(&self, x: &Isometry3<f64>) -> Motion {
        let p = x.translation.vector;
        Motion {
            w: x.rotation.inverse_transform_vector(&self.w),
            v: x.rotation
                .inverse_transform_vector(&(self.v + self.w.cross(&p))),
        }
    }

    /// Spatial cross product for motions, `self ×ₘ m`.
    pub fn cross_motion(&self, m: &Motion) -> Motion {
        Motion {
            w: self.w.cross(&m.w),
            v: self.w.cross(&m.v) + self.v.cross(&m.w),
        }
    }

    /// Spatial cross product for forces, `self ×f f`.
    pub fn cross_force(&self, f: &Force) -> Force {
        Force {
            n: self.w.cross(&f.n) + self.v.cross(&f.f),
            f: self.w.cross(&f.f),
        }
    }

    /// Power of force `f` on this motion, W (or N·m for a unit motion axis).
    pub fn dot(&self, f: &Force) -> f64 {
        self.w.dot(&f.n) + self.v.dot(&f.f)
    }
}

impl Force {
    /// Sum of two forces.
    pub fn add(&self, o: &Force) -> Force {
        Force {
            n: self.n + o.n,
            f: self.f + o.f,
        }
    }

    /// Re-expresses a force given in the child frame `x` (child pose in parent) in the parent frame.
    pub fn in_parent(&self, x: &Isometry3<f64>) -> Force {
        let f = x.rotation * self.f;
        Force {
            n: x.rotation * self.n + x.translation.vector.cross(&f),
            f,
        }
    }
}

impl SpatialInertia {
    /// The zero inertia of a massless frame.
    pub fn zero() -> Self {
        Self {
            m: 0.0,
            h: Vector3::zeros(),
            i: Matrix3::zeros(),
        }
    }

    /// The inertia of a link about its frame origin, from its COM inertial (parallel-axis theorem).
    pub fn from_inertial(inertial: Option<&Inertial>) -> Self {
        let Some(b) = inertial else {
            return Self::zero();
        };
        let c = b.com_m;
        let s = skew(&c);
        Self {
            m: b.mass_kg,
            h: c * b.mass_kg,
            i: b.inertia_kg_m2 - s * s * b.mass_kg,
        }
    }

    /// Sum of two inertias about the same origin.
    pub fn add(&self, o: &SpatialInertia) -> SpatialInertia {
        SpatialInertia {
            m: self.m + o.m,
            h: self.h + o.h,
            i: self.i + o.i,
        }
    }

    /// Momentum (or force for an acceleration) `I·v`.
    pub fn apply(&self, v: &Motion) -> Force {
        Force {
            n: self.i * v.w + self.h.cross(&v.v),
            f: v.v * self.m - self.h.cross(&v.w),
        }
    }

    /// Re-expresses this inertia (given in child frame `x`) about the parent frame origin.
    pub fn in_parent(&self, x: &Isometry3<f64>) -> SpatialInertia {
        let r = x.rotation.to_rotation_matrix();
        let p = skew(&x.translation.vector);
        let rh = r * self.h;
        let srh = skew(&rh);
        SpatialInertia {
            m: self.m,
            h: rh + x.translation.vector * self.m,
            i: r * self.i * r.transpose() - srh * p - p * srh - p * p * self.m,
        }
    }

    /// Kinetic energy ½·vᵀIv of a body moving with `v`, J.
    pub fn kinetic_energy(&self, v: &Motion) -> f64 {
        0.5 * v.dot(&self.apply(v))
    }
}
