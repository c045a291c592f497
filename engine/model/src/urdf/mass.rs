//! Mass properties, as Pinocchio and MuJoCo load published files:
//!
//! - **Each link's `<inertial>`** is taken as written, with these exceptions. Principal moments
//!   negative by no more than [`NOISE_RELATIVE`] of the largest (or [`NOISE_ABSOLUTE_KG_M2`])
//!   are rounding noise: set to zero, with a warning. A link moved by a moving joint whose
//!   moments are all noise (iCub's `r_upper_leg`: 2.175 kg with 0, 4.5e-34, 4.1e-18 kg·m²) is a
//!   point mass; the physics engine inverts each link's rotational inertia, so it is given that
//!   of its mass at [`POINT_MASS_RADIUS_M`] about each axis, with a warning (for iCub's thigh,
//!   4e-5 of what its mass at its 0.16 m lever adds about the hip). Moments that break the
//!   triangle inequality (no rigid body has them: Allegro's finger links, Romeo's) are used as
//!   written, as Pinocchio uses them, with a warning giving by how much and, beyond
//!   [`TRIANGLE_TOLERANCE`], the scene key that repairs them (`balance_inertia`, as MuJoCo's
//!   `balanceinertia`); the dynamics stay well posed, as the inertia is positive definite. A
//!   link welded by fixed joints (or the root) with a clearly negative moment is judged with
//!   the body it is welded into, as MuJoCo's `fusestatic` does. The same on a link moved by a
//!   moving joint is an error naming the link and its line.
//! - **Each body** (a moving link with what is welded to it, or the world's) is checked merged:
//!   a welded link's negative moment is a warning naming it when the merged body is physical
//!   (positive semi-definite; positive definite for a moving body with mass), an error naming
//!   it when the merged body is not.
//! - **A moving body without mass** (no `<inertial>`, or zero mass: the intermediate link of a
//!   ball-like hip between two revolute joints) is accepted, with a warning, when the
//!   joint-space mass matrix at the start pose (0 clamped into each joint's limits) is positive
//!   definite: the links it moves carry mass about every axis. Otherwise it is an error naming
//!   the joint. The physics engine needs a mass on every moving body (forcelab-plant refuses a
//!   massless one, and Rapier inverts each link's rotational inertia), so an accepted massless
//!   body is given a placeholder: [`PLACEHOLDER_FRACTION`] of the mass it moves (at least
//!   [`MIN_PLACEHOLDER_KG`]) at its link origin (or its `<inertial>` origin), with the inertia
//!   of that mass at [`PLACEHOLDER_RADIUS_M`] about each axis; the warning gives both. It changes
//!   the dynamics by about that fraction, below what a comparison with Pinocchio resolves.

use super::bodies::{self, Body};
use super::{pose_is_finite, rpy, Builder, Order, MAX_INERTIA_KG_M2, MAX_MASS_KG};
use crate::dynamics::Dynamics;
use crate::error::ModelError;
use crate::robot::{Inertial, Link, RobotModel};
use nalgebra::{DMatrix, Matrix3, Vector3};

/// How much (relative to the sum of the two smaller ones) the largest principal moment of a
/// link may exceed the sum of the other two as CAD rounding: beyond it, the warning names
/// `balance_inertia`, the scene key that repairs it.
pub const TRIANGLE_TOLERANCE: f64 = 1e-3;

/// A negative principal moment of at most this fraction of the largest one is rounding noise:
/// taken as zero, with a warning.
pub const NOISE_RELATIVE: f64 = 1e-9;

/// A negative principal moment of at most this magnitude is rounding noise whatever the largest
/// one, kg·m²: taken as zero, with a warning.
pub const NOISE_ABSOLUTE_KG_M2: f64 = 1e-12;

/// The radius of gyration given to a moving point mass (moments all rounding noise) about each
/// axis, m.
pub const POINT_MASS_RADIUS_M: f64 = 1e-3;

/// The placeholder mass of an accepted massless moving body, as a fraction of the mass it moves.
pub const PLACEHOLDER_FRACTION: f64 = 1e-9;

/// The smallest placeholder mass, kg.
pub const MIN_PLACEHOLDER_KG: f64 = 1e-12;

/// The placeholder's radius of gyration about each axis, m.
pub const PLACEHOLDER_RADIUS_M: f64 = 0.01;

/// The joint-space mass matrix is taken as singular when the smallest eigenvalue of its
/// unit-diagonal form (D^-1/2 M D^-1/2, D its diagonal) is at most this.
pub const MASS_MATRIX_TOLERANCE: f64 = 1e-10;

/// A joint coordinate whose mass-matrix diagonal is at most this fraction of the largest one
/// moves no mass (rounding of an exact zero).
const DIAGONAL_TOLERANCE: f64 = 1e-13;

/// The unphysical own inertia of a welded link (old index), left to its merged body.
pub(super) struct Deferred {
    /// The link, as urdf-rs numbers it.
    pub link: usize,
    /// What is wrong with its own inertia.
    pub reason: String,
}

/// A moving body without mass: its head link (new index) and whether any of its links has an
/// `<inertial>` (of zero mass).
pub(super) struct Massless {
    link: usize,
    has_inertial: bool,
}

/// Checks that `i` is a moving rigid body's inertia: finite and positive definite (the triangle
/// inequality is each link's warning, see [`TRIANGLE_TOLERANCE`]).
fn check_inertia(i: &Matrix3<f64>) -> Result<(), String> {
    check_entries(i)?;
    let e = moments(i);
    if e[0] <= 0.0 {
        return Err(format!(
            "{} are not all positive (not positive definite)",
            describe(&e)
        ));
    }
    Ok(())
}

/// Checks that `i` is the inertia of a body that need not rotate (the world's): finite and
/// positive semi-definite within rounding.
fn check_semi_definite(i: &Matrix3<f64>) -> Result<(), String> {
    check_entries(i)?;
    let e = moments(i);
    if e[0] < -noise(&e) {
        return Err(negative(&e));
    }
    Ok(())
}

/// The largest negative moment that is rounding noise, for moments `e`.
fn noise(e: &[f64; 3]) -> f64 {
    (NOISE_RELATIVE * e[2].abs()).max(NOISE_ABSOLUTE_KG_M2)
}

fn negative(e: &[f64; 3]) -> String {
    format!(
        "{} include a negative one (not positive definite, nor semi-definite)",
        describe(e)
    )
}

/// The principal moments of `i`, ascending, kg·m².
fn moments(i: &Matrix3<f64>) -> [f64; 3] {
    let mut e: Vec<f64> = i.symmetric_eigen().eigenvalues.iter().copied().collect();
    e.sort_by(f64::total_cmp);
    [e[0], e[1], e[2]]
}

/// `principal moments a, b, c kg·m²`.
fn describe(e: &[f64; 3]) -> String {
    format!(
        "principal moments {:.4e}, {:.4e}, {:.4e} kg·m²",
        e[0], e[1], e[2]
    )
}

/// Finite entries within [`MAX_INERTIA_KG_M2`].
fn check_entries(i: &Matrix3<f64>) -> Result<(), String> {
    if i.iter().any(|v| !v.is_finite()) {
        return Err("it has non-finite entries".to_owned());
    }
    if i.iter().any(|v| v.abs() > MAX_INERTIA_KG_M2) {
        return Err(format!(
            "an entry exceeds {MAX_INERTIA_KG_M2:e} kg·m² in magnitude"
        ));
    }
    Ok(())
}

/// By how much the largest principal moment of `e` exceeds the sum of the other two, relative
/// to that sum (≤ 0 when the triangle inequality holds; 0 for an all-zero inertia).
fn triangle_excess(e: &[f64; 3]) -> f64 {
    let sum = e[0] + e[1];
    if sum > 0.0 {
        (e[2] - sum) / sum
    } else {
        0.0
    }
}

/// Where a joint-space mass matrix is singular.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Singular {
    /// Coordinate `k` moves no mass at all (a zero diagonal entry).
    Alone(usize),
    /// A combination of coordinates moves no mass; `k` is the largest part of it (one of the
    /// preferred coordinates when it is among the large parts).
    Combined(usize),
}

/// Where `m` (a joint-space mass matrix) is singular, preferring one of `preferred` among the
/// large components of the null direction; `None` when it is positive definite.
fn singular_coordinate(m: &DMatrix<f64>, preferred: &[usize]) -> Option<Singular> {
    let n = m.nrows();
    let diagonal: Vec<f64> = (0..n).map(|k| m[(k, k)]).collect();
    let largest = diagonal.iter().fold(0.0_f64, |a, &d| a.max(d));
    if let Some(k) =
        (0..n).find(|&k| diagonal[k].is_nan() || diagonal[k] <= DIAGONAL_TOLERANCE * largest)
    {
        return Some(Singular::Alone(k));
    }
    let scaled = DMatrix::from_fn(n, n, |r, c| m[(r, c)] / (diagonal[r] * diagonal[c]).sqrt());
    let eigen = scaled.symmetric_eigen();
    let (smallest, value) = eigen
        .eigenvalues
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(b.1))?;
    if *value > MASS_MATRIX_TOLERANCE {
        return None;
    }
    let direction = eigen.eigenvectors.column(smallest);
    let peak = direction.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
    let large = |k: usize| direction[k].abs() >= 0.5 * peak;
    preferred
        .iter()
        .copied()
        .find(|&k| k < n && large(k))
        .or_else(|| (0..n).find(|&k| direction[k].abs() == peak))
        .map(Singular::Combined)
}

impl Builder<'_> {
    /// The `<inertial>` of link `i`, validated; a zero-mass, zero-inertia block is taken as a
    /// massless frame (with a warning on a link that no moving joint moves). `moving`: the link
    /// is moved by a moving joint (else welded to its parent, or the root).
    pub(super) fn inertial(
        &mut self,
        i: usize,
        moving: bool,
    ) -> Result<Option<Inertial>, ModelError> {
        let src = &self.robot.links[i];
        let (line, name) = (self.link_line(i), src.name.clone());
        let (m, t) = (src.inertial.mass.value, &src.inertial.inertia);
        let tensor = Matrix3::new(
            t.ixx, t.ixy, t.ixz, t.ixy, t.iyy, t.iyz, t.ixz, t.iyz, t.izz,
        );
        if m == 0.0 && tensor == Matrix3::zeros() {
            if !moving {
                self.warn(
                    line,
                    format!(
                        "link \"{name}\" has a zero-mass <inertial>; taken as a massless frame"
                    ),
                );
            }
            return Ok(None);
        }
        if m > MAX_MASS_KG && m.is_finite() {
            let what = format!("its mass {m:e} kg exceeds {MAX_MASS_KG:e} kg");
            return Err(self.invalid("link", &name, line, &what));
        }
        // Zero is fine for a link: the mass is checked on the body it is welded into.
        if !(m >= 0.0 && m.is_finite()) {
            return Err(ModelError::NonPositiveMass {
                loc: self.loc(line),
                link: name,
                mass_kg: m,
            });
        }
        let origin = &src.inertial.origin;
        let loc = self.loc(line);
        let invalid = |reason: String| ModelError::InvalidInertia {
            loc: loc.clone(),
            link: name.clone(),
            reason,
        };
        if !pose_is_finite(origin) {
            return Err(invalid("the <inertial><origin> is not finite".to_owned()));
        }
        let (rpy_in, xyz) = (origin.rpy, origin.xyz);
        check_entries(&tensor).map_err(invalid)?;
        let tensor = match self.without_noise(i, tensor) {
            Ok(clean) if moving && m > 0.0 && moments(&clean)[2] <= NOISE_ABSOLUTE_KG_M2 => {
                self.point_mass(i, m, &clean)
            }
            Ok(clean) => self.triangle(i, clean),
            Err(reason) if !moving => {
                self.deferred.push(Deferred { link: i, reason });
                tensor
            }
            Err(reason) => return Err(invalid(reason)),
        };
        let r = rpy(&rpy_in).to_rotation_matrix();
        Ok(Some(Inertial {
            mass_kg: m,
            com_m: Vector3::new(xyz[0], xyz[1], xyz[2]),
            inertia_kg_m2: r * tensor * r.transpose(),
        }))
    }

    /// The inertia given to link `i`, a moving point mass of `m` kg whose `tensor` is rounding
    /// noise: `m`·[`POINT_MASS_RADIUS_M`]² about each axis, with a warning.
    fn point_mass(&mut self, i: usize, m: f64, tensor: &Matrix3<f64>) -> Matrix3<f64> {
        let given = m * POINT_MASS_RADIUS_M * POINT_MASS_RADIUS_M;
        let name = &self.robot.links[i].name;
        let message = format!(
            "link \"{name}\": {} are rounding noise on a {m} kg point mass moved by a joint; given {given:.3e} kg·m² about each axis (its mass at {POINT_MASS_RADIUS_M} m), as the physics engine needs a rotational inertia",
            describe(&moments(tensor))
        );
        self.warn(self.link_line(i), message);
        Matrix3::identity() * given
    }

    /// `tensor` of link `i` with principal moments negative by rounding noise set to zero (with
    /// a warning); what is wrong when one is clearly negative.
    fn without_noise(&mut self, i: usize, tensor: Matrix3<f64>) -> Result<Matrix3<f64>, String> {
        let e = moments(&tensor);
        // Below 1e-12 of the largest: the eigen solver's own rounding, silently as written.
        if e[0] >= -1e-12 * e[2].abs().max(f64::MIN_POSITIVE) {
            return Ok(tensor);
        }
        if e[0] < -noise(&e) {
            return Err(negative(&e));
        }
        let eigen = tensor.symmetric_eigen();
        let clamped = eigen.eigenvalues.map(|v| v.max(0.0));
        let axes = eigen.eigenvectors;
        let name = &self.robot.links[i].name;
        let message = format!(
            "link \"{name}\": {} include negative ones within rounding (at most {NOISE_RELATIVE:e} of the largest, or {NOISE_ABSOLUTE_KG_M2:e} kg·m²); taken as zero",
            describe(&e)
        );
        self.warn(self.link_line(i), message);
        Ok(axes * Matrix3::from_diagonal(&clamped) * axes.transpose())
    }

    /// `tensor` of link `i` if it satisfies the triangle inequality; otherwise as written with a
    /// warning (within [`TRIANGLE_TOLERANCE`], CAD rounding; beyond it, naming the scene key
    /// that repairs it), or repaired with `balance_inertia` and a warning saying by how much.
    fn triangle(&mut self, i: usize, tensor: Matrix3<f64>) -> Matrix3<f64> {
        let eigen = tensor.symmetric_eigen();
        let e = moments(&tensor);
        let excess = triangle_excess(&e);
        if excess <= 1e-9 {
            return tensor;
        }
        let (line, name) = (self.link_line(i), self.robot.links[i].name.clone());
        let violation = format!(
            "{} violate the triangle inequality: the largest exceeds the sum of the other two by {excess:.3e} of it",
            describe(&e)
        );
        if excess <= TRIANGLE_TOLERANCE {
            self.warn(
                line,
                format!("link \"{name}\": {violation}, within the {TRIANGLE_TOLERANCE:e} tolerated; used as written"),
            );
            return tensor;
        }
        if !self.opts.balance_inertia {
            self.warn(
                line,
                format!("link \"{name}\": {violation}, more than the {TRIANGLE_TOLERANCE:e} tolerated: no rigid body has these moments; used as written, as Pinocchio does (set `robot.balance_inertia = true` in the scene to repair it, as MuJoCo's `balanceinertia` does)"),
            );
            return tensor;
        }
        // Raise the two smaller moments by half the deficit each, along their own axes.
        let deficit = e[2] - (e[0] + e[1]);
        let mut order: Vec<usize> = (0..3).collect();
        order.sort_by(|&a, &b| eigen.eigenvalues[a].total_cmp(&eigen.eigenvalues[b]));
        let raise = order[..2].iter().fold(Matrix3::zeros(), |acc, &k| {
            let v = eigen.eigenvectors.column(k);
            acc + v * v.transpose() * (deficit / 2.0)
        });
        self.warn(
            line,
            format!("link \"{name}\": {violation}; repaired (robot.balance_inertia): the two smaller principal moments raised by {:.4e} kg·m² each", deficit / 2.0),
        );
        tensor + raise
    }

    /// Checks every body merged (see the module docs) and returns the moving bodies without
    /// mass, left to [`Self::check_massless`]. Errors name the link at fault and its line.
    pub(super) fn check_bodies(
        &mut self,
        order: &Order,
        links: &[Link],
        joints: &[crate::robot::Joint],
    ) -> Result<Vec<Massless>, ModelError> {
        let mut massless = Vec::new();
        for body in bodies::bodies(links, joints) {
            let deferred: Vec<(usize, String)> = body
                .members
                .iter()
                .filter_map(|&l| {
                    let old = order.links[l];
                    let d = self.deferred.iter().find(|d| d.link == old)?;
                    Some((l, d.reason.clone()))
                })
                .collect();
            let verdict = match body.joint {
                None if deferred.is_empty() => continue,
                None => check_semi_definite(&body.inertia_kg_m2),
                Some(_) if body.mass_kg > 0.0 => check_inertia(&body.inertia_kg_m2),
                Some(_) => {
                    massless.push(Massless {
                        link: body.link,
                        has_inertial: body.members.iter().any(|&l| links[l].inertial.is_some()),
                    });
                    check_semi_definite(&body.inertia_kg_m2)
                }
            };
            self.judge(order, links, &body, &deferred, verdict)?;
        }
        Ok(massless)
    }

    /// The outcome for `body` whose merged inertia got `verdict`, with its welded links whose
    /// own inertia was `deferred`: a warning for each of those when the body is physical, else
    /// an error naming the first of them (or the head link).
    fn judge(
        &mut self,
        order: &Order,
        links: &[Link],
        body: &Body,
        deferred: &[(usize, String)],
        verdict: Result<(), String>,
    ) -> Result<(), ModelError> {
        let head = &links[body.link].name;
        let world = match body.joint {
            None => " (welded to the world)",
            Some(_) => "",
        };
        let merged = describe(&moments(&body.inertia_kg_m2));
        let Some((first, own)) = deferred.first() else {
            let welded: Vec<&str> = body.members[1..]
                .iter()
                .map(|&l| links[l].name.as_str())
                .collect();
            let with = match welded.is_empty() {
                true => String::new(),
                false => format!(" (with the links welded to it: {})", welded.join(", ")),
            };
            return verdict.map_err(|reason| ModelError::InvalidInertia {
                loc: self.loc(self.link_line(order.links[body.link])),
                link: head.clone(),
                reason: format!("{reason}{with}"),
            });
        };
        if let Err(reason) = verdict {
            return Err(ModelError::InvalidInertia {
                loc: self.loc(self.link_line(order.links[*first])),
                link: links[*first].name.clone(),
                reason: format!(
                    "{own}; it is welded by fixed joints into the body of \"{head}\"{world}, whose merged inertia is not physical either: {reason}"
                ),
            });
        }
        for (l, own) in deferred {
            let message = format!(
                "link \"{}\": its own inertia is not physical ({own}); it is welded by fixed joints into the body of \"{head}\"{world}, whose merged inertia is physical ({merged}): loaded as part of it",
                links[*l].name
            );
            self.warn(self.link_line(order.links[*l]), message);
        }
        Ok(())
    }

    /// Accepts the moving bodies without mass when the joint-space mass matrix at the start
    /// pose (0 clamped into the limits) is positive definite, giving each a placeholder mass
    /// (see the module docs) and a warning; otherwise the error names the joint.
    pub(super) fn check_massless(
        &mut self,
        order: &Order,
        model: &mut RobotModel,
        massless: &[Massless],
    ) -> Result<(), ModelError> {
        if massless.is_empty() {
            return Ok(());
        }
        let coordinate_of = |model: &RobotModel, link: usize| {
            let j = model.links[link].parent_joint?;
            model.joints[j].coordinate().map(|(d, _)| d)
        };
        let q = model.zero_clamped_q();
        let mut m = DMatrix::zeros(model.dof, model.dof);
        Dynamics::new(model).mass_matrix(model, &q, &mut m);
        let preferred: Vec<usize> = massless
            .iter()
            .filter_map(|b| coordinate_of(model, b.link))
            .collect();
        match singular_coordinate(&m, &preferred) {
            None => {}
            Some(Singular::Alone(k)) => {
                let culprit = massless
                    .iter()
                    .find(|b| coordinate_of(model, b.link) == Some(k));
                return Err(self.singular(order, model, culprit, massless, k));
            }
            Some(Singular::Combined(k)) => {
                return Err(self.singular(order, model, None, massless, k));
            }
        }
        let moved = bodies::subtree_masses(&model.links, &model.joints);
        for body in massless {
            let mass_kg = (PLACEHOLDER_FRACTION * moved[body.link]).max(MIN_PLACEHOLDER_KG);
            let spin_kg_m2 = mass_kg * PLACEHOLDER_RADIUS_M * PLACEHOLDER_RADIUS_M;
            let link = &mut model.links[body.link];
            let (com_m, own) = link
                .inertial
                .map_or((Vector3::zeros(), Matrix3::zeros()), |i| {
                    (i.com_m, i.inertia_kg_m2)
                });
            link.inertial = Some(Inertial {
                mass_kg,
                com_m,
                inertia_kg_m2: own + Matrix3::identity() * spin_kg_m2,
            });
            let joint = link
                .parent_joint
                .map_or("", |j| model.joints[j].name.as_str());
            let what = match body.has_inertial {
                true => "has zero mass",
                false => "has no <inertial>",
            };
            let message = format!(
                "link \"{}\" {what} and is moved by joint \"{joint}\": accepted, as the {:.4} kg it moves makes the joint-space mass matrix positive definite at the start pose (0 clamped into the joint limits); given a placeholder mass of {mass_kg:.3e} kg ({PLACEHOLDER_FRACTION:e} of that) with {spin_kg_m2:.3e} kg·m² about each axis, which the physics engine needs",
                link.name, moved[body.link]
            );
            self.warn(self.link_line(order.links[body.link]), message);
        }
        Ok(())
    }

    /// The error for a mass matrix singular along coordinate `k`: the massless body moved by
    /// it (`culprit`, when `k` moves no mass at all) lacks mass, or else the joint of `k` moves
    /// no mass in some direction.
    fn singular(
        &self,
        order: &Order,
        model: &RobotModel,
        culprit: Option<&Massless>,
        massless: &[Massless],
        k: usize,
    ) -> ModelError {
        if let Some(body) = culprit {
            let link = &model.links[body.link];
            let loc = self.loc(self.link_line(order.links[body.link]));
            if body.has_inertial {
                return ModelError::NonPositiveMass {
                    loc,
                    link: link.name.clone(),
                    mass_kg: 0.0,
                };
            }
            let joint = link
                .parent_joint
                .map_or_else(String::new, |j| model.joints[j].name.clone());
            return ModelError::MissingInertial {
                loc,
                link: link.name.clone(),
                joint,
            };
        }
        let j = model
            .joints
            .iter()
            .position(|j| j.dof == Some(k))
            .unwrap_or_default();
        let names: Vec<String> = massless
            .iter()
            .map(|b| format!("\"{}\"", model.links[b.link].name))
            .collect();
        ModelError::SingularMassMatrix {
            loc: self.loc(order.joints.get(j).and_then(|&old| self.joint_line(old))),
            joint: model
                .joints
                .get(j)
                .map_or_else(String::new, |j| j.name.clone()),
            massless: names.join(", "),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_mass_matrix_is_singular_where_no_mass_moves() {
        // Positive definite, however differently the coordinates are scaled.
        let m = DMatrix::from_row_slice(2, 2, &[1e-6, 1e-7, 1e-7, 10.0]);
        assert_eq!(singular_coordinate(&m, &[]), None);
        // A coordinate moving nothing.
        let m = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 0.0]);
        assert_eq!(singular_coordinate(&m, &[]), Some(Singular::Alone(1)));
        // Two collinear axes: q0 − q1 moves nothing; the preferred coordinate is named.
        let m = DMatrix::from_row_slice(3, 3, &[2.0, 2.0, 0.0, 2.0, 2.0, 0.0, 0.0, 0.0, 1.0]);
        assert_eq!(singular_coordinate(&m, &[1]), Some(Singular::Combined(1)));
        assert_eq!(singular_coordinate(&m, &[2]), Some(Singular::Combined(0)));
    }

    #[test]
    fn noise_is_relative_to_the_largest_moment_or_absolute() {
        assert_eq!(noise(&[0.0, 0.0, 1.0]), 1e-9);
        assert_eq!(noise(&[0.0, 0.0, 1e-6]), NOISE_ABSOLUTE_KG_M2);
        assert!(
            check_semi_definite(&Matrix3::from_diagonal(&Vector3::new(-1e-13, 1.0, 1.0))).is_ok()
        );
        assert!(
            check_semi_definite(&Matrix3::from_diagonal(&Vector3::new(-1e-6, 1.0, 1.0))).is_err()
        );
    }
}
