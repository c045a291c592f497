//! The Rapier form of one model piece: the integration parameters, a body's mass properties,
//! a revolute, prismatic or free joint, a contact shape.

use crate::assembly::BodyMass;
use crate::config::PlantConfig;
use crate::convert::{pose_to_glam, vec_from_glam, vec_to_glam};
use crate::environment::frame_with_x_along;
use crate::error::PlantError;
use crate::objects::ObjectShape;
use forcelab_model::{Geometry, JointKind, Shape};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rapier3d_f64::prelude::*;

/// Natural frequency of Rapier's contact regularisation, Hz: far above every physical mode, so
/// the contact itself is rigid and all compliance comes from the sensor and environment joints.
/// Rapier's default (30 Hz, 60 Hz against fixed bodies) acts as a hidden ~kN/m spring that lets
/// a pressed tool creep into the surface; results converge from about 30 kHz on (measured on
/// the demo scenes: the beam's final angle and the arm's impact peak stop changing).
const CONTACT_NATURAL_FREQUENCY_HZ: f64 = 1e5;

/// The step, substeps, solver iterations, contact softness and penetration slop of `config`.
pub(super) fn configure_integration(params: &mut IntegrationParameters, config: &PlantConfig) {
    params.dt = config.dt_s;
    params.num_solver_iterations = config.substeps.max(1);
    params.num_internal_pgs_iterations = config.solver_iterations.max(1);
    params.contact_softness.natural_frequency = CONTACT_NATURAL_FREQUENCY_HZ;
    params.static_contact_softness.natural_frequency = CONTACT_NATURAL_FREQUENCY_HZ;
    // Penetration slop: the default (1 mm) is three orders of magnitude above a stiff sensor's
    // deflection; keep the allowed error well below the contact deflections we measure.
    params.normalized_allowed_linear_error = 1e-6;
    // No contact recycling: Rapier keeps a pair's contact points while its relative pose drifts
    // less than 5 cm (its default, for quasi-static scenes), so a tool sliding along a surface
    // or an edge keeps the contact found where it started and feels a phantom surface there.
    params.contact_recycling = false;
}

/// Rapier mass properties with the principal axes computed by nalgebra's symmetric eigen
/// solver (parry's glam-based one mismatches eigenvalues and eigenvectors when two principal
/// moments are equal, the usual case of a rod or a disc, swapping Ixx and Iyy).
pub(super) fn mass_properties(mass: &BodyMass) -> MassProperties {
    let eigen = nalgebra::SymmetricEigen::new(mass.inertia_kg_m2);
    let mut axes = eigen.eigenvectors;
    let mut moments = eigen.eigenvalues;
    if axes.determinant() < 0.0 {
        axes.swap_columns(1, 2);
        moments.swap_rows(1, 2);
    }
    let frame =
        UnitQuaternion::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(axes));
    let q = frame.quaternion();
    MassProperties::with_principal_inertia_frame(
        vec_to_glam(&mass.com_m),
        mass.mass_kg,
        Vector::new(moments.x.max(0.0), moments.y.max(0.0), moments.z.max(0.0)),
        Rotation::from_xyzw(q.i, q.j, q.k, q.w),
    )
}

/// A revolute or prismatic joint whose free axis (Rapier's x) is the URDF axis.
pub(super) fn axis_joint(
    kind: JointKind,
    frame1: &Isometry3<f64>,
    joint: &forcelab_model::Joint,
) -> (GenericJoint, UnitQuaternion<f64>) {
    let axis_rot = frame_with_x_along(&joint.axis);
    let (mask, axis) = match kind {
        JointKind::Prismatic => (JointAxesMask::LOCKED_PRISMATIC_AXES, JointAxis::LinX),
        _ => (JointAxesMask::LOCKED_REVOLUTE_AXES, JointAxis::AngX),
    };
    let f1 = frame1 * Isometry3::from_parts(Translation3::identity(), axis_rot);
    let f2 = Isometry3::from_parts(Translation3::identity(), axis_rot);
    let mut builder = GenericJointBuilder::new(mask)
        .local_frame1(pose_to_glam(&f1))
        .local_frame2(pose_to_glam(&f2));
    if kind != JointKind::Continuous && joint.lower.is_finite() && joint.upper.is_finite() {
        builder = builder.limits(axis, [joint.lower, joint.upper]);
    }
    (builder.build(), axis_rot)
}

/// A joint with all six axes free (the sensor); springs are set once the multibody exists.
pub(super) fn free_joint(frame1: &Isometry3<f64>) -> GenericJoint {
    GenericJointBuilder::new(JointAxesMask::empty())
        .local_frame1(pose_to_glam(frame1))
        .local_frame2(Pose::IDENTITY)
        .build()
}

/// A Rapier collider for a URDF collision shape, with the extra rotation that maps Rapier's
/// y-axis cylinder onto URDF's z-axis cylinder.
pub(super) fn contact_shape(
    link: &str,
    geom: &Geometry,
) -> Result<(ColliderBuilder, Isometry3<f64>), PlantError> {
    let identity = Isometry3::identity();
    match &geom.shape {
        Shape::Sphere { radius_m } => Ok((ColliderBuilder::ball(*radius_m), identity)),
        Shape::Box { size_m } => Ok((
            ColliderBuilder::cuboid(size_m.x * 0.5, size_m.y * 0.5, size_m.z * 0.5),
            identity,
        )),
        Shape::Cylinder { radius_m, length_m } => Ok((
            ColliderBuilder::cylinder(length_m * 0.5, *radius_m),
            Isometry3::rotation(Vector3::x() * std::f64::consts::FRAC_PI_2),
        )),
        Shape::Mesh { path, .. } => Err(PlantError::UnsupportedContactShape(
            link.to_string(),
            format!(
                "mesh {} cannot be used for contact; give the link a box, cylinder or sphere collision",
                path.display()
            ),
        )),
    }
}

/// Rapier mass properties of an object: a diagonal inertia keeps its axes as given (the
/// `[environment]` surface's), any other goes through [`mass_properties`].
pub(super) fn object_mass_properties(mass: &BodyMass) -> MassProperties {
    let i = &mass.inertia_kg_m2;
    let off_diagonal = [
        i[(0, 1)],
        i[(0, 2)],
        i[(1, 2)],
        i[(1, 0)],
        i[(2, 0)],
        i[(2, 1)],
    ];
    if off_diagonal.iter().all(|v| *v == 0.0) {
        MassProperties::new(
            vec_to_glam(&mass.com_m),
            mass.mass_kg,
            Vector::new(i[(0, 0)], i[(1, 1)], i[(2, 2)]),
        )
    } else {
        mass_properties(mass)
    }
}

/// The Rapier collider of an object's shape: primitives as they are (cylinders and capsules
/// along z, as URDF's), a mesh as its triangles when the object is fixed and as their convex
/// hull when it moves.
pub(super) fn object_shape(
    name: &str,
    shape: &ObjectShape,
    moves: bool,
) -> Result<ColliderBuilder, PlantError> {
    let bad = |why: String| PlantError::InvalidValue(format!("object `{name}`: {why}"));
    let along_z = Pose::from_rotation(Rotation::from_rotation_x(std::f64::consts::FRAC_PI_2));
    let builder = match shape {
        ObjectShape::Box { half_extents_m: h } => ColliderBuilder::cuboid(h.x, h.y, h.z),
        ObjectShape::Sphere { radius_m } => ColliderBuilder::ball(*radius_m),
        ObjectShape::Cylinder { radius_m, length_m } => {
            let shape = SharedShape::compound(vec![(
                along_z,
                SharedShape::cylinder(length_m * 0.5, *radius_m),
            )]);
            ColliderBuilder::new(shape)
        }
        ObjectShape::Capsule { radius_m, length_m } => {
            ColliderBuilder::capsule_z(length_m * 0.5, *radius_m)
        }
        ObjectShape::HalfSpace => ColliderBuilder::new(SharedShape::halfspace(Vector::Z)),
        ObjectShape::Mesh {
            vertices_m,
            triangles,
        } => {
            let points: Vec<Vector> = vertices_m.iter().map(vec_to_glam).collect();
            if moves {
                ColliderBuilder::convex_hull(&points).ok_or_else(|| {
                    bad("the mesh's convex hull is degenerate (flat or a line)".into())
                })?
            } else {
                let flags = TriMeshFlags::MERGE_DUPLICATE_VERTICES
                    | TriMeshFlags::DELETE_DEGENERATE_TRIANGLES;
                ColliderBuilder::trimesh_with_flags(points, triangles.clone(), flags)
                    .map_err(|e| bad(format!("not a usable triangle mesh: {e}")))?
            }
        }
    };
    Ok(builder)
}

/// The collider of an object or an attachment: massless (the body's mass is given apart), at
/// `pose` on its body, with its friction and restitution (a pair takes the larger of its two)
/// and the collision groups of the pairs it may touch.
pub(super) fn contact_collider(
    shape: ColliderBuilder,
    pose: &Isometry3<f64>,
    friction: f64,
    restitution: f64,
    groups: InteractionGroups,
) -> Collider {
    shape
        .position(pose_to_glam(pose))
        .density(0.0)
        .friction(friction)
        .friction_combine_rule(CoefficientCombineRule::Max)
        .restitution(restitution)
        .restitution_combine_rule(CoefficientCombineRule::Max)
        .collision_groups(groups)
        .build()
}

/// Mass properties of `shape` filled with `density_kg_m3`, about its centre of mass, object axes
/// (a mesh as its convex hull): for objects whose mass the scene gives as a density.
pub fn shape_mass(shape: &ObjectShape, density_kg_m3: f64) -> Result<BodyMass, PlantError> {
    let collider = object_shape("", shape, true)?
        .density(density_kg_m3)
        .build();
    let m = collider.mass_properties();
    let inertia = m.reconstruct_inertia_matrix();
    let cols = inertia.to_cols_array_2d();
    Ok(BodyMass {
        mass_kg: m.mass(),
        com_m: vec_from_glam(m.local_com),
        inertia_kg_m2: nalgebra::Matrix3::from_fn(|r, c| cols[c][r]),
    })
}
