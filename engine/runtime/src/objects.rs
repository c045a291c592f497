//! The scene's `[[objects]]` as the plant's: poses resolved through their parents (parents
//! first), mesh files read and scaled, masses computed from densities, `collides_with` as the
//! pairs that may touch. Every error is at the object's key in the scene.

use crate::error::mismatch;
use crate::error::RunError;
use forcelab_model::RobotModel;
use forcelab_plant::assembly::BodyMass;
use forcelab_plant::{
    shape_mass, Attachment, CompliantMount, Mount, ObjectConfig, ObjectShape, Touches,
};
use forcelab_scene::{GeometrySpec, MassSpec, MountSpec, ObjectSpec, Scene};
use nalgebra::{Isometry3, Translation3, Vector3};

/// The scene's attached objects: shapes on robot links (pose in the link frame).
pub(crate) fn plant_attachments(
    scene: &Scene,
    model: &RobotModel,
) -> Result<Vec<Attachment>, RunError> {
    let mut out = Vec::new();
    for (k, spec) in scene.objects.iter().enumerate() {
        let MountSpec::Attached { link } = &spec.mount else {
            continue;
        };
        if model.link_index(link).is_none() {
            return Err(mismatch(
                scene,
                &format!("objects[{k}].mount.link"),
                format!("the robot has no link `{link}`"),
            ));
        }
        out.push(Attachment {
            name: spec.name.clone(),
            link: link.clone(),
            pose: local_pose(spec),
            shape: object_shape(scene, k, &spec.geometry)?,
            friction: spec.friction,
            restitution: spec.restitution,
        });
    }
    Ok(out)
}

/// The object's pose as written (in its parent's, link's or the world frame).
fn local_pose(spec: &ObjectSpec) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::from(Vector3::from(spec.pose.position_m)),
        spec.pose.rotation,
    )
}

/// The scene's objects for the plant (attached ones aside), each parent before its children.
pub(crate) fn plant_objects(scene: &Scene) -> Result<Vec<ObjectConfig>, RunError> {
    let order = parents_first(&scene.objects);
    let mut world_poses: Vec<Option<Isometry3<f64>>> = vec![None; scene.objects.len()];
    let mut out = Vec::with_capacity(order.len());
    for k in order {
        let spec = &scene.objects[k];
        if matches!(spec.mount, MountSpec::Attached { .. }) {
            continue;
        }
        let local = local_pose(spec);
        let parent_pose = spec
            .parent
            .as_deref()
            .and_then(|p| scene.objects.iter().position(|o| o.name == p))
            .and_then(|p| world_poses[p]);
        let pose = parent_pose.map_or(local, |p| p * local);
        world_poses[k] = Some(pose);
        out.push(plant_object(scene, k, spec, pose)?);
    }
    Ok(out)
}

/// Object indices with every parent before its children (scene order otherwise); the scene
/// reader has refused unknown parents and loops.
fn parents_first(objects: &[ObjectSpec]) -> Vec<usize> {
    let mut order: Vec<usize> = Vec::with_capacity(objects.len());
    while order.len() < objects.len() {
        let before = order.len();
        for (k, o) in objects.iter().enumerate() {
            if order.contains(&k) {
                continue;
            }
            let placed = o.parent.as_deref().is_none_or(|p| {
                objects
                    .iter()
                    .position(|q| q.name == p)
                    .is_none_or(|i| order.contains(&i))
            });
            if placed {
                order.push(k);
            }
        }
        if order.len() == before {
            // A loop (refused by the reader): keep the rest in scene order.
            let rest: Vec<usize> = (0..objects.len()).filter(|k| !order.contains(k)).collect();
            order.extend(rest);
        }
    }
    order
}

/// One object at its world pose.
fn plant_object(
    scene: &Scene,
    k: usize,
    spec: &ObjectSpec,
    pose: Isometry3<f64>,
) -> Result<ObjectConfig, RunError> {
    let shape = object_shape(scene, k, &spec.geometry)?;
    let mass = match &spec.mass {
        None => None,
        Some(m) => Some(object_mass(scene, k, &shape, m)?),
    };
    let mount = match (&spec.mount, mass) {
        (MountSpec::Fixed | MountSpec::Attached { .. }, _) => Mount::Fixed,
        (MountSpec::Moving(path), _) => Mount::Moving(path.clone()),
        (MountSpec::Free, Some(mass)) => Mount::Free(mass),
        (MountSpec::Compliant(c), Some(mass)) => Mount::Compliant(CompliantMount {
            free_axes: c.free_axes,
            stiffness: c.stiffness,
            damping: c.damping,
            mass,
            hardening: c.hardening,
        }),
        (MountSpec::Free | MountSpec::Compliant(_), None) => {
            return Err(mismatch(
                scene,
                &format!("objects[{k}].mount"),
                "an object that moves needs a mass",
            ))
        }
    };
    let compliant = matches!(mount, Mount::Compliant(_));
    Ok(ObjectConfig {
        name: spec.name.clone(),
        pose,
        parent: spec.parent.clone().filter(|_| compliant),
        shape,
        shape_origin: Isometry3::identity(),
        mount,
        friction: spec.friction,
        restitution: spec.restitution,
        touches: touches(spec.collides_with.as_deref()),
    })
}

/// `collides_with` as the plant's [`Touches`] (`robot` names the contact links).
fn touches(list: Option<&[String]>) -> Touches {
    match list {
        None => Touches::all(),
        Some(names) => Touches {
            robot: names.iter().any(|n| n == "robot"),
            objects: Some(names.iter().filter(|n| *n != "robot").cloned().collect()),
        },
    }
}

/// The plant shape of a geometry; a mesh file read (size-capped) and scaled.
fn object_shape(scene: &Scene, k: usize, geometry: &GeometrySpec) -> Result<ObjectShape, RunError> {
    Ok(match geometry {
        GeometrySpec::Box { size_m } => ObjectShape::Box {
            half_extents_m: Vector3::from(*size_m) * 0.5,
        },
        GeometrySpec::Sphere { radius_m } => ObjectShape::Sphere {
            radius_m: *radius_m,
        },
        GeometrySpec::Cylinder { radius_m, length_m } => ObjectShape::Cylinder {
            radius_m: *radius_m,
            length_m: *length_m,
        },
        GeometrySpec::Capsule { radius_m, length_m } => ObjectShape::Capsule {
            radius_m: *radius_m,
            length_m: *length_m,
        },
        GeometrySpec::HalfSpace => ObjectShape::HalfSpace,
        GeometrySpec::Mesh { file, scale } => {
            let key = format!("objects[{k}].geometry.file");
            let mesh = forcelab_meshes::read_mesh(file)
                .map_err(|e| mismatch(scene, &key, e.to_string()))?;
            let scale = Vector3::from(*scale);
            let vertices_m: Vec<Vector3<f64>> = mesh
                .corners
                .iter()
                .map(|c| Vector3::from(*c).component_mul(&scale))
                .collect();
            check_mesh_extent(&vertices_m)
                .map_err(|why| mismatch(scene, &key, format!("{}: {why}", file.display())))?;
            let triangles = (0..mesh.triangle_count() as u32)
                .map(|t| [3 * t, 3 * t + 1, 3 * t + 2])
                .collect();
            ObjectShape::Mesh {
                vertices_m,
                triangles,
            }
        }
    })
}

/// A mesh must span a volume: not all its points on a plane or a line (no triangle of area).
fn check_mesh_extent(vertices: &[Vector3<f64>]) -> Result<(), String> {
    let area: f64 = vertices
        .chunks_exact(3)
        .map(|t| (t[1] - t[0]).cross(&(t[2] - t[0])).norm())
        .fold(0.0, f64::max);
    if area > 0.0 {
        Ok(())
    } else {
        Err("every triangle is degenerate (zero area)".into())
    }
}

/// The object's mass: as given, or its shape filled at a density (or at the preset's lumped
/// mass).
fn object_mass(
    scene: &Scene,
    k: usize,
    shape: &ObjectShape,
    spec: &MassSpec,
) -> Result<BodyMass, RunError> {
    let fill = |density: f64, key: &str| {
        let at = || format!("objects[{k}].{key}");
        let mass = shape_mass(shape, density).map_err(|e| mismatch(scene, &at(), e.to_string()))?;
        if mass.mass_kg > 0.0 && mass.mass_kg.is_finite() {
            Ok(mass)
        } else {
            Err(mismatch(
                scene,
                &at(),
                "the shape has no volume to fill: give `mass_kg` and `inertia_kg_m2`",
            ))
        }
    };
    match spec {
        MassSpec::Given(mass) => Ok(*mass),
        MassSpec::Density(density) => fill(*density, "density_kg_m3"),
        MassSpec::Lumped(mass_kg) => {
            let unit = fill(1.0, "mount.preset")?;
            let density = mass_kg / unit.mass_kg;
            fill(density, "mount.preset")
        }
    }
}
