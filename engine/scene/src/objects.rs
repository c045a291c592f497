//! `[[objects]]`: the bodies of the world beside the robot, each with a pose, a geometry, a
//! mount, contact coefficients and the bodies it may touch.
//!
//! The reader checks each object on its own (names, numbers, shapes, masses, inertias) and the
//! list as a whole (unique names, parents that exist and form no loop). Mesh files are read by
//! the runtime, which reports their errors at `objects[i].geometry.file`.

use std::path::PathBuf;

use forcelab_plant::assembly::BodyMass;
use forcelab_plant::{SpringHardening, Trajectory};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

use crate::error::quote;
use crate::reader::{Bounds, Field, Result, Table};
use crate::sections::{damping, hardening, preset, stiffness};
use crate::{ranges, SceneError};

/// One `[[objects]]` entry as written (its pose relative to its parent, if any).
#[derive(Debug, Clone, PartialEq)]
pub struct ObjectSpec {
    /// `name`: unique, `[A-Za-z0-9_.-]+` (log columns and the summary's `contacts` use it).
    pub name: String,
    /// `parent`: the object whose frame `pose` is relative to (`None`: the world).
    pub parent: Option<String>,
    /// `pose`: position and orientation in the parent's (or the world) frame.
    pub pose: PoseSpec,
    /// `geometry`: the collision (and drawn) shape.
    pub geometry: GeometrySpec,
    /// `mount`: how the object is held.
    pub mount: MountSpec,
    /// Mass properties of an object that moves (`free`, `compliant`); `None` for others.
    pub mass: Option<MassSpec>,
    /// `friction`: Coulomb coefficient (a pair uses the larger of its two).
    pub friction: f64,
    /// `restitution`: 0 (plastic) … 1 (a pair uses the larger of its two).
    pub restitution: f64,
    /// `collides_with`: names of objects and `robot` (`None`: everything).
    pub collides_with: Option<Vec<String>>,
    /// `color`: linear RGB 0…1 for the renderer (`None`: the renderer's default).
    pub color: Option<[f64; 3]>,
}

/// A pose: position, m, and orientation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseSpec {
    /// `position_m`.
    pub position_m: [f64; 3],
    /// From `rpy_rad` (roll, pitch, yaw about fixed x, y, z, as URDF) or `quaternion_wxyz`.
    pub rotation: UnitQuaternion<f64>,
}

/// `geometry.shape` and its dimensions.
#[derive(Debug, Clone, PartialEq)]
pub enum GeometrySpec {
    /// `box`: `size_m` (full extents along x, y, z).
    Box {
        /// Full extents, m.
        size_m: [f64; 3],
    },
    /// `sphere`: `radius_m`.
    Sphere {
        /// Radius, m.
        radius_m: f64,
    },
    /// `cylinder`: `radius_m`, `length_m` along z.
    Cylinder {
        /// Radius, m.
        radius_m: f64,
        /// Length, m.
        length_m: f64,
    },
    /// `capsule`: `radius_m`, `length_m` of the cylindrical part along z.
    Capsule {
        /// Radius, m.
        radius_m: f64,
        /// Length, m.
        length_m: f64,
    },
    /// `halfspace`: everything below the object's x-y plane (only `fixed`).
    HalfSpace,
    /// `mesh`: an OBJ or STL `file` (resolved against the scene directory) scaled by `scale`.
    Mesh {
        /// The mesh file.
        file: PathBuf,
        /// Scale along x, y, z.
        scale: [f64; 3],
    },
}

/// `mount.type` and its settings.
#[derive(Debug, Clone, PartialEq)]
pub enum MountSpec {
    /// `fixed`: welded to the world.
    Fixed,
    /// `compliant`: spring-dampers on some axes of the object frame.
    Compliant(CompliantSpec),
    /// `free`: a 6-DOF body.
    Free,
    /// `moving`: driven along a path.
    Moving(Trajectory),
    /// `attached`: carried by the robot's `link` (pose in the link frame), massless, touching
    /// the objects as the robot's contact links do (a peg on the tool).
    Attached {
        /// The robot link.
        link: String,
    },
}

/// A compliant mount as read.
#[derive(Debug, Clone, PartialEq)]
pub struct CompliantSpec {
    /// `axes`: which of x, y, z, rx, ry, rz are compliant (default `["z"]`).
    pub free_axes: [bool; 6],
    /// Stiffness per axis, N/m then N·m/rad (0 on locked axes).
    pub stiffness: [f64; 6],
    /// Damping per axis, N·s/m then N·m·s/rad.
    pub damping: [f64; 6],
    /// Hardening of one linear axis, `(axis, law)`.
    pub hardening: Option<(usize, SpringHardening)>,
    /// The `preset`'s lumped mass, kg: the object's mass when none is given.
    pub preset_mass_kg: Option<f64>,
}

/// Mass properties as given.
#[derive(Debug, Clone, PartialEq)]
pub enum MassSpec {
    /// `mass_kg` with `inertia_kg_m2` (and `com_m`).
    Given(BodyMass),
    /// `density_kg_m3`: computed from the geometry by the runtime.
    Density(f64),
    /// A compliant mount's `preset` mass (its lumped surface mass, kg): the geometry filled
    /// uniformly to that mass.
    Lumped(f64),
}

/// The axis names of `mount.axes`, in the plant's order.
const AXES: [&str; 6] = ["x", "y", "z", "rx", "ry", "rz"];
/// The geometry shapes.
const SHAPES: &str = "box, sphere, cylinder, capsule, halfspace or mesh";
/// The mount types.
const MOUNTS: &str = "fixed, compliant, free, moving or attached";

/// Reads `[[objects]]` and checks the list: unique names, known parents, no loop of parents.
pub(crate) fn read_objects(field: &Field<'_>) -> Result<Vec<ObjectSpec>> {
    let items = field.items()?;
    let mut objects = Vec::with_capacity(items.len());
    if items.len() > forcelab_plant::MAX_OBJECTS {
        return Err(field.error(format!(
            "{} objects: a world holds at most {} (with [environment], one fewer)",
            items.len(),
            forcelab_plant::MAX_OBJECTS
        )));
    }
    for item in &items {
        let object = read_object(item)?;
        if objects.iter().any(|o: &ObjectSpec| o.name == object.name) {
            let name = item.table()?.req("name")?;
            return Err(name.error(format!(
                "a second object named `{}`: object names must be unique",
                object.name
            )));
        }
        objects.push(object);
    }
    check_parents(&items, &objects)?;
    check_touch_names(&items, &objects)?;
    Ok(objects)
}

fn read_object(item: &Field<'_>) -> Result<ObjectSpec> {
    let mut t = item.table()?;
    let name_field = t.req("name")?;
    let name = object_name(&name_field)?;
    let parent = t.opt_with("parent", |f| Ok(f.nonempty_text()?.to_string()))?;
    let pose = t
        .opt_with("pose", |f| read_pose(f.table()?))?
        .unwrap_or(PoseSpec {
            position_m: [0.0; 3],
            rotation: UnitQuaternion::identity(),
        });
    let geometry_field = t.req("geometry")?;
    let geometry = read_geometry(geometry_field.table()?)?;
    let mount_field = t.req("mount")?;
    let mount = read_mount(mount_field.table()?)?;
    let moves = matches!(mount, MountSpec::Free | MountSpec::Compliant(_));
    let lumped = match &mount {
        MountSpec::Compliant(c) => c.preset_mass_kg,
        _ => None,
    };
    if geometry == GeometrySpec::HalfSpace && !matches!(mount, MountSpec::Fixed) {
        return Err(mount_field
            .error("a halfspace has no finite mass or volume: its mount must be `fixed`"));
    }
    if let (MountSpec::Attached { .. }, Some(p)) = (&mount, &parent) {
        return Err(mount_field.error(format!(
            "an attached object rides its robot link, not the object `{}`: remove `parent`",
            quote(p)
        )));
    }
    let mass = read_mass(&mut t, moves)?.or(lumped.map(MassSpec::Lumped));
    if moves && mass.is_none() {
        return Err(mount_field.error(
            "an object that moves needs a mass: `mass_kg` with `inertia_kg_m2`, or \
             `density_kg_m3` (on the object; a compliant mount's `preset` gives one)",
        ));
    }
    let object = ObjectSpec {
        name,
        parent,
        pose,
        geometry,
        mount,
        mass,
        friction: t.number_in_or("friction", ranges::FRICTION, 0.3)?,
        restitution: t.number_in_or("restitution", Bounds::UNIT, 0.0)?,
        collides_with: t.opt_with("collides_with", Field::texts)?,
        color: t.opt_with("color", |f| f.fixed(Bounds::UNIT))?,
    };
    t.finish()?;
    Ok(object)
}

/// `name`: `[A-Za-z0-9_.-]+`, and not `robot` (the name `collides_with` gives the robot).
fn object_name(field: &Field<'_>) -> Result<String> {
    let name = field.nonempty_text()?;
    let allowed = |c: char| c.is_ascii_alphanumeric() || matches!(c, '_' | '.' | '-');
    if !name.chars().all(allowed) {
        return Err(field.error(format!(
            "the object name `{}` has characters other than letters, digits, `_`, `.` and `-` \
             (it names log columns)",
            quote(name)
        )));
    }
    if name == "robot" {
        return Err(field.error(
            "`robot` is the name `collides_with` gives the robot's contact links: choose another",
        ));
    }
    Ok(name.to_string())
}

/// `[objects.pose]`: `position_m`, and `rpy_rad` or `quaternion_wxyz` (not both).
fn read_pose(mut t: Table<'_>) -> Result<PoseSpec> {
    let position_m = t
        .opt_with("position_m", |f| f.fixed(ranges::SURFACE_POINT_M))?
        .unwrap_or([0.0; 3]);
    let rpy = t.opt_with("rpy_rad", |f| f.fixed::<3>(Bounds::within(100.0)))?;
    let quaternion = t.opt("quaternion_wxyz");
    let rotation = match (rpy, quaternion) {
        (Some(_), Some(q)) => {
            return Err(q.error("give `rpy_rad` or `quaternion_wxyz`, not both"));
        }
        (Some([r, p, y]), None) => UnitQuaternion::from_euler_angles(r, p, y),
        (None, Some(q)) => unit_quaternion(&q)?,
        (None, None) => UnitQuaternion::identity(),
    };
    t.finish()?;
    Ok(PoseSpec {
        position_m,
        rotation,
    })
}

/// A non-zero quaternion `[w, x, y, z]`, normalised.
fn unit_quaternion(field: &Field<'_>) -> Result<UnitQuaternion<f64>> {
    let [w, x, y, z] = field.fixed::<4>(Bounds::within(1e3))?;
    let q = nalgebra::Quaternion::new(w, x, y, z);
    if q.norm() > 1e-9 {
        Ok(UnitQuaternion::from_quaternion(q))
    } else {
        Err(field.error("a quaternion must be non-zero (it is normalised on reading)"))
    }
}

/// `[objects.geometry]`.
fn read_geometry(mut t: Table<'_>) -> Result<GeometrySpec> {
    let shape_field = t.req("shape")?;
    let size = |t: &mut Table<'_>, key| t.req(key)?.number_in(ranges::SIZE_M);
    let geometry = match shape_field.text()? {
        "box" => GeometrySpec::Box {
            size_m: t.req("size_m")?.fixed(ranges::SIZE_M)?,
        },
        "sphere" => GeometrySpec::Sphere {
            radius_m: size(&mut t, "radius_m")?,
        },
        "cylinder" => GeometrySpec::Cylinder {
            radius_m: size(&mut t, "radius_m")?,
            length_m: size(&mut t, "length_m")?,
        },
        "capsule" => GeometrySpec::Capsule {
            radius_m: size(&mut t, "radius_m")?,
            length_m: size(&mut t, "length_m")?,
        },
        "halfspace" => GeometrySpec::HalfSpace,
        "mesh" => GeometrySpec::Mesh {
            file: t.req("file")?.resolved_path()?,
            scale: t
                .opt_with("scale", |f| f.fixed(Bounds::between(1e-6, 1e6)))?
                .unwrap_or([1.0; 3]),
        },
        other => {
            return Err(shape_field.error(format!(
                "unknown shape `{}`; expected {SHAPES}",
                quote(other)
            )))
        }
    };
    t.finish()?;
    Ok(geometry)
}

/// `[objects.mount]`.
fn read_mount(mut t: Table<'_>) -> Result<MountSpec> {
    let type_field = t.req("type")?;
    let mount = match type_field.text()? {
        "fixed" => MountSpec::Fixed,
        "free" => MountSpec::Free,
        "compliant" => MountSpec::Compliant(read_compliant(&mut t)?),
        "moving" => MountSpec::Moving(read_trajectory(&mut t, &type_field)?),
        "attached" => MountSpec::Attached {
            link: t.req("link")?.nonempty_text()?.to_string(),
        },
        other => {
            return Err(type_field.error(format!(
                "unknown mount `{}`; expected {MOUNTS}",
                quote(other)
            )))
        }
    };
    t.finish()?;
    Ok(mount)
}

/// A compliant mount: `axes`, a `preset` or the stiffness and damping of each kind of axis,
/// and a hardening on one linear axis.
fn read_compliant(t: &mut Table<'_>) -> Result<CompliantSpec> {
    let axes_field = t.opt("axes");
    let free_axes = match &axes_field {
        Some(f) => axis_set(f)?,
        None => [false, false, true, false, false, false],
    };
    let base = t.opt_with("preset", preset)?.map(|p| p.material());
    let mut k_axes = [0.0; 6];
    let mut c_axes = [0.0; 6];
    let linear = free_axes[..3].iter().any(|f| *f);
    let angular = free_axes[3..].iter().any(|f| *f);
    if linear {
        let k = per_axis(t, "stiffness_n_m", stiffness, base.map(|m| m.stiffness_n_m))?;
        let c = per_axis(t, "damping_n_s_m", damping, base.map(|m| m.damping_n_s_m))?;
        k_axes[..3].copy_from_slice(&k);
        c_axes[..3].copy_from_slice(&c);
    }
    if angular {
        let rot_k = |f: &Field<'_>| f.number_in(ranges::SENSOR_STIFFNESS_NM_RAD);
        let rot_c = |f: &Field<'_>| f.number_in(ranges::SENSOR_DAMPING_NM_S_RAD);
        let k = per_axis(t, "stiffness_nm_rad", rot_k, None)?;
        let c = per_axis(t, "damping_nm_s_rad", rot_c, Some(0.0))?;
        k_axes[3..].copy_from_slice(&k);
        c_axes[3..].copy_from_slice(&c);
    }
    for axis in 0..6 {
        if !free_axes[axis] {
            k_axes[axis] = 0.0;
            c_axes[axis] = 0.0;
        }
    }
    let law = hardening(t)?.or(base.and_then(|m| m.hardening));
    let hardening = match law {
        None => None,
        Some(law) => Some((hardening_axis(t, &free_axes)?, law)),
    };
    Ok(CompliantSpec {
        free_axes,
        stiffness: k_axes,
        damping: c_axes,
        hardening,
        preset_mass_kg: base.map(|m| m.mass_kg),
    })
}

/// `axes`: a set of x, y, z, rx, ry, rz with no rotation, one, or all three (Rapier's
/// multibody joints have no two-rotation joint).
fn axis_set(field: &Field<'_>) -> Result<[bool; 6]> {
    let mut set = [false; 6];
    for item in field.items()? {
        let name = item.text()?;
        let Some(k) = AXES.iter().position(|a| *a == name) else {
            return Err(item.error(format!(
                "unknown axis `{}`; expected x, y, z, rx, ry or rz",
                quote(name)
            )));
        };
        set[k] = true;
    }
    let rotations = set[3..].iter().filter(|f| **f).count();
    if rotations == 2 {
        return Err(field.error(
            "two compliant rotations: give none, one, or all three of rx, ry, rz (a joint with \
             two free rotations has no Rapier multibody form)",
        ));
    }
    if !set.iter().any(|f| *f) {
        return Err(field.error("no axis: a compliant mount needs at least one (or use `fixed`)"));
    }
    Ok(set)
}

/// A number for every axis of a kind, or three (x y z), from `key`; else `default`; else
/// missing.
fn per_axis(
    t: &mut Table<'_>,
    key: &'static str,
    read: impl Fn(&Field<'_>) -> Result<f64>,
    default: Option<f64>,
) -> Result<[f64; 3]> {
    match t.opt(key) {
        Some(f) => match f.items() {
            Ok(items) if items.len() == 3 => {
                let mut v = [0.0; 3];
                for (slot, item) in v.iter_mut().zip(&items) {
                    *slot = read(item)?;
                }
                Ok(v)
            }
            Ok(items) => Err(f.error(format!(
                "expected a number or 3 numbers (x y z), found {} element(s)",
                items.len()
            ))),
            Err(_) => Ok([read(&f)?; 3]),
        },
        None => default.map(|d| [d; 3]).ok_or_else(|| {
            t.error(
                key,
                format!("missing `{key}` (or a `preset`) for the compliant axes"),
            )
        }),
    }
}

/// `hardening_axis`: the linear axis that hardens (default: the one compliant linear axis).
fn hardening_axis(t: &mut Table<'_>, free: &[bool; 6]) -> Result<usize> {
    let linear: Vec<usize> = (0..3).filter(|a| free[*a]).collect();
    match t.opt("hardening_axis") {
        Some(f) => {
            let name = f.text()?;
            let k = AXES[..3].iter().position(|a| *a == name);
            match k {
                Some(k) if free[k] => Ok(k),
                _ => Err(f.error(format!(
                    "`{}` is not a compliant linear axis of this mount",
                    quote(name)
                ))),
            }
        }
        None => match linear[..] {
            [k] => Ok(k),
            _ => Err(t.error(
                "hardening_axis",
                "a hardening needs one linear axis: give `hardening_axis` (x, y or z)".into(),
            )),
        },
    }
}

/// A moving mount's path: `points` (`[t_s, dx_m, dy_m, dz_m]` rows, displacements from the
/// pose) or a periodic motion (`amplitude_m`, `frequency_hz`, `phase_rad`).
pub(crate) fn read_trajectory(t: &mut Table<'_>, type_field: &Field<'_>) -> Result<Trajectory> {
    if let Some(points) = t.opt("points") {
        let mut times_s = Vec::new();
        let mut positions_m = Vec::new();
        for row in points.items()? {
            let [time, x, y, z] = row.fixed::<4>(Bounds::within(ranges::MAX_DURATION_S))?;
            if times_s.last().is_some_and(|last| time <= *last) {
                return Err(row.error("the points' times must increase"));
            }
            times_s.push(time);
            positions_m.push(Vector3::new(x, y, z));
        }
        if times_s.is_empty() {
            return Err(points.error("no points: give at least one [t_s, dx_m, dy_m, dz_m]"));
        }
        return Ok(Trajectory::Points {
            times_s,
            positions_m,
        });
    }
    let Some(amplitude) = t.opt("amplitude_m") else {
        return Err(type_field.error(
            "a moving mount needs `points` ([t_s, dx_m, dy_m, dz_m] rows) or `amplitude_m` and \
             `frequency_hz`",
        ));
    };
    Ok(Trajectory::Periodic {
        amplitude_m: Vector3::from(amplitude.fixed::<3>(Bounds::within(100.0))?),
        frequency_hz: t
            .req("frequency_hz")?
            .number_in(Bounds::POSITIVE.at_most(1e4))?,
        phase_rad: t.number_in_or("phase_rad", Bounds::within(1e3), 0.0)?,
    })
}

/// The mass keys of an object: `mass_kg` with `inertia_kg_m2` (`[ixx, iyy, izz, ixy, ixz, iyz]`
/// about the centre of mass) and `com_m`, or `density_kg_m3`; only for objects that move.
fn read_mass(t: &mut Table<'_>, moves: bool) -> Result<Option<MassSpec>> {
    let mass = t.opt("mass_kg");
    let density = t.opt("density_kg_m3");
    let inertia = t.opt("inertia_kg_m2");
    let com = t.opt("com_m");
    if !moves {
        let given = [&mass, &density, &inertia, &com];
        if let Some(f) = given.into_iter().flatten().next() {
            return Err(f.error(
                "only a `free` or `compliant` object has a mass (a fixed or moving one is \
                 immovable, an attached one part of its link)",
            ));
        }
        return Ok(None);
    }
    match (mass, density) {
        (Some(_), Some(d)) => Err(d.error("give `mass_kg` or `density_kg_m3`, not both")),
        (None, Some(d)) => {
            if let Some(f) = inertia.or(com) {
                return Err(f.error("computed from `density_kg_m3`: give `mass_kg` to set it"));
            }
            Ok(Some(MassSpec::Density(
                d.number_in(Bounds::POSITIVE.at_most(1e6))?,
            )))
        }
        (Some(m), None) => {
            let mass_kg = m.number_in(Bounds::POSITIVE.at_most(1e4))?;
            let inertia_field = inertia.ok_or_else(|| {
                m.error("`mass_kg` needs `inertia_kg_m2` ([ixx, iyy, izz, ixy, ixz, iyz] about the centre of mass), or give `density_kg_m3` instead")
            })?;
            let inertia_kg_m2 = inertia_matrix(&inertia_field)?;
            let com_m = com
                .map(|f| f.fixed::<3>(Bounds::within(100.0)))
                .transpose()?
                .unwrap_or([0.0; 3]);
            Ok(Some(MassSpec::Given(BodyMass {
                mass_kg,
                com_m: Vector3::from(com_m),
                inertia_kg_m2,
            })))
        }
        (None, None) => Ok(None),
    }
}

/// `[ixx, iyy, izz, ixy, ixz, iyz]`, positive definite and physical (each principal moment at
/// most the sum of the other two).
fn inertia_matrix(field: &Field<'_>) -> Result<Matrix3<f64>> {
    let [ixx, iyy, izz, ixy, ixz, iyz] = field.fixed::<6>(Bounds::within(1e6))?;
    let m = Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz);
    let moments = m.symmetric_eigenvalues();
    let smallest = moments.min();
    if smallest <= 0.0 {
        return Err(field.error(format!(
            "not positive definite (smallest principal moment {smallest:.3e} kg·m²)"
        )));
    }
    let sum = moments.sum();
    if moments.iter().any(|i| *i > (sum - i) * (1.0 + 1e-9)) {
        return Err(field.error(
            "breaks the triangle inequality (a principal moment above the sum of the other two): \
             no body has it",
        ));
    }
    Ok(m)
}

/// Every `parent` names another object, and following parents never comes back.
fn check_parents(items: &[Field<'_>], objects: &[ObjectSpec]) -> Result<()> {
    let index = |name: &str| objects.iter().position(|o| o.name == name);
    for (k, object) in objects.iter().enumerate() {
        let Some(parent) = &object.parent else {
            continue;
        };
        let at = |message: String| parent_error(&items[k], message);
        if index(parent).is_none() {
            return Err(at(format!(
                "no object named `{}` (objects: {})",
                quote(parent),
                names(objects)
            )));
        }
        let mut seen = vec![k];
        let mut next = object.parent.as_deref().and_then(index);
        while let Some(p) = next {
            if seen.contains(&p) {
                let chain: Vec<&str> = seen.iter().map(|i| objects[*i].name.as_str()).collect();
                return Err(at(format!(
                    "a loop of parents: {} → {}",
                    chain.join(" → "),
                    objects[p].name
                )));
            }
            seen.push(p);
            next = objects[p].parent.as_deref().and_then(index);
        }
    }
    Ok(())
}

/// Every name in `collides_with` is `robot`, `environment` or an object.
fn check_touch_names(items: &[Field<'_>], objects: &[ObjectSpec]) -> Result<()> {
    for (item, object) in items.iter().zip(objects) {
        let Some(list) = &object.collides_with else {
            continue;
        };
        let known = |n: &str| {
            n == "robot"
                || n == forcelab_plant::ENVIRONMENT_OBJECT
                || objects.iter().any(|o| o.name == n)
        };
        if let Some(bad) = list.iter().find(|n| !known(n)) {
            let mut t = item.table()?;
            let at = t.req("collides_with")?;
            return Err(at.error(format!(
                "`{}` is neither `robot`, `environment` nor an object (objects: {})",
                quote(bad),
                names(objects)
            )));
        }
    }
    Ok(())
}

/// An error at an object's `parent`.
fn parent_error(item: &Field<'_>, message: String) -> SceneError {
    match item.table() {
        Ok(mut t) => match t.opt("parent") {
            Some(f) => f.error(message),
            None => item.error(message),
        },
        Err(e) => e,
    }
}

/// The objects' names, for messages.
fn names(objects: &[ObjectSpec]) -> String {
    let list: Vec<&str> = objects.iter().map(|o| o.name.as_str()).collect();
    list.join(", ")
}
