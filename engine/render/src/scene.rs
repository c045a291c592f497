//! [`SceneGeometry`]: the meshes and their placement, built once from a [`RobotModel`] (and
//! the world's objects, [`SceneGeometry::add_object`]).

use crate::mesh::MeshData;
use crate::RenderError;
use forcelab_model::{Geometry, RobotModel, Shape};
use nalgebra::{Isometry3, Matrix4, Vector3};
use std::collections::HashMap;
use std::path::PathBuf;

/// The environment block drawn at [`crate::FrameState::block_pose`].
///
/// Its body frame has x along the outward surface normal, the surface at x = 0 and the block at
/// x < 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BlockSpec {
    /// Size, m: x = thickness along the outward normal, y and z tangent.
    pub size_m: [f64; 3],
    /// Colour, RGBA 0..1.
    pub rgba: [f32; 4],
}

/// The shape of an [`ObjectVisual`], in its shape frame.
#[derive(Debug, Clone, PartialEq)]
pub enum VisualShape {
    /// A box of these full extents along x, y, z, centred on the origin, m.
    Box {
        /// Full extents, m.
        size_m: [f64; 3],
    },
    /// A sphere centred on the origin.
    Sphere {
        /// Radius, m.
        radius_m: f64,
    },
    /// A cylinder along z, centred on the origin.
    Cylinder {
        /// Radius, m.
        radius_m: f64,
        /// Length along z, m.
        length_m: f64,
    },
    /// A capsule along z, centred on the origin: a cylinder of `length_m` with hemispherical
    /// caps.
    Capsule {
        /// Radius, m.
        radius_m: f64,
        /// Length of the cylindrical part along z, m.
        length_m: f64,
    },
    /// The half-space below the x-y plane, drawn as a square of [`HALFSPACE_SIDE_M`] centred on
    /// the origin, lifted [`HALFSPACE_LIFT_M`] along +z (off a ground plane at the same height).
    HalfSpace,
    /// A triangle mesh, m, scaled along x, y, z.
    Mesh {
        /// The triangles, m.
        mesh: MeshData,
        /// Scale along x, y, z.
        scale: [f64; 3],
    },
}

/// Side of the square a [`VisualShape::HalfSpace`] is drawn as, m.
pub const HALFSPACE_SIDE_M: f64 = 4.0;

/// How far a [`VisualShape::HalfSpace`] is drawn above its plane, m: enough for the depth test
/// to keep it over a ground plane at the same height, too little to see.
pub const HALFSPACE_LIFT_M: f64 = 1e-3;

/// A world object beside the robot, drawn at its entry of [`crate::FrameState::object_poses`].
#[derive(Debug, Clone, PartialEq)]
pub struct ObjectVisual {
    /// The shape, in the shape frame.
    pub shape: VisualShape,
    /// Pose of the shape frame in the object frame.
    pub origin: Isometry3<f64>,
    /// Colour, RGBA 0..1.
    pub rgba: [f32; 4],
}

/// What a [`Part`] moves with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Attach {
    /// A model link (index into the link poses).
    Link(usize),
    /// The environment block.
    Block,
    /// A world object (index into the object poses).
    Object(usize),
}

/// One drawable: a mesh, where it hangs, its local transform (scale included) and colour.
#[derive(Debug, Clone)]
pub(crate) struct Part {
    /// What it moves with.
    pub attach: Attach,
    /// Index into [`SceneGeometry::meshes`].
    pub mesh: usize,
    /// Mesh → attachment frame transform, with the shape's size as a scale.
    pub local: Matrix4<f32>,
    /// Colour.
    pub rgba: [f32; 4],
}

/// Indices of the built-in unit primitives in [`SceneGeometry::meshes`].
pub(crate) mod prim {
    /// Unit cube.
    pub const BOX: usize = 0;
    /// Unit cylinder along z.
    pub const CYLINDER: usize = 1;
    /// Unit sphere.
    pub const SPHERE: usize = 2;
    /// Unit cone along z.
    pub const CONE: usize = 3;
    /// Unit quad in xy.
    pub const QUAD: usize = 4;
}

/// Default colour of visuals without a URDF material.
const DEFAULT_RGBA: [f32; 4] = [0.6, 0.6, 0.62, 1.0];

/// Everything static in the scene: meshes, parts, and the ground height.
#[derive(Debug, Clone)]
pub struct SceneGeometry {
    /// Meshes: the unit primitives (see `prim`) then the loaded mesh files.
    pub(crate) meshes: Vec<MeshData>,
    /// Drawables.
    pub(crate) parts: Vec<Part>,
    /// Number of model links (= expected length of `FrameState::link_poses`).
    pub(crate) link_count: usize,
    /// Number of objects (= expected length of `FrameState::object_poses`).
    pub(crate) object_count: usize,
    /// Height of the ground plane, m: the lowest point of the root link's visuals (root at the
    /// origin), or 0 without any; may be overridden.
    pub ground_z_m: f64,
}

impl SceneGeometry {
    /// Builds the scene from the model's visuals (loading mesh files) and an optional block.
    pub fn from_model(
        model: &RobotModel,
        environment: Option<BlockSpec>,
    ) -> Result<Self, RenderError> {
        let mut scene = Self {
            meshes: vec![
                MeshData::unit_box(),
                MeshData::unit_cylinder(),
                MeshData::unit_sphere(),
                MeshData::unit_cone(),
                MeshData::unit_quad(),
            ],
            parts: Vec::new(),
            link_count: model.links.len(),
            object_count: 0,
            ground_z_m: 0.0,
        };
        let mut loaded = HashMap::new();
        for (index, link) in model.links.iter().enumerate() {
            for visual in &link.visuals {
                let part = scene.part_for(visual, Attach::Link(index), &mut loaded)?;
                scene.parts.push(part);
            }
        }
        scene.ground_z_m = scene.lowest_root_point().unwrap_or(0.0);
        if let Some(block) = environment {
            scene.parts.push(block_part(&block));
        }
        Ok(scene)
    }

    /// Number of drawables (visuals, the block, and the objects' parts).
    pub fn part_count(&self) -> usize {
        self.parts.len()
    }

    /// Number of objects added (the length [`crate::FrameState::object_poses`] must have).
    pub fn object_count(&self) -> usize {
        self.object_count
    }

    /// Adds a world object; returns its index in [`crate::FrameState::object_poses`]. The
    /// ground stays where the model put it.
    pub fn add_object(&mut self, object: ObjectVisual) -> usize {
        let index = self.object_count;
        self.object_count += 1;
        self.add_parts(Attach::Object(index), object);
        index
    }

    /// Adds an object carried by model link `link` at `pose` in the link frame (it moves with
    /// the link's entry of [`crate::FrameState::link_poses`]). The ground stays where the model
    /// put it.
    pub fn add_link_object(
        &mut self,
        link: usize,
        pose: &Isometry3<f64>,
        object: ObjectVisual,
    ) -> Result<(), RenderError> {
        if link >= self.link_count {
            return Err(RenderError::Input(format!(
                "link {link} of a model with {} links",
                self.link_count
            )));
        }
        let origin = pose * object.origin;
        self.add_parts(Attach::Link(link), ObjectVisual { origin, ..object });
        Ok(())
    }

    /// The parts drawing `object`, moving with `attach`.
    fn add_parts(&mut self, attach: Attach, object: ObjectVisual) {
        let origin = &object.origin;
        let part = |mesh: usize, local: Matrix4<f32>| Part {
            attach,
            mesh,
            local,
            rgba: object.rgba,
        };
        let parts = match object.shape {
            VisualShape::Box { size_m } => vec![part(prim::BOX, scaled(origin, size_m.into()))],
            VisualShape::Sphere { radius_m } => vec![part(
                prim::SPHERE,
                scaled(origin, Vector3::repeat(radius_m)),
            )],
            VisualShape::Cylinder { radius_m, length_m } => vec![part(
                prim::CYLINDER,
                scaled(origin, Vector3::new(radius_m, radius_m, length_m)),
            )],
            VisualShape::Capsule { radius_m, length_m } => {
                let cap = |z: f64| {
                    let at = origin * Isometry3::translation(0.0, 0.0, z);
                    scaled(&at, Vector3::repeat(radius_m))
                };
                vec![
                    part(
                        prim::CYLINDER,
                        scaled(origin, Vector3::new(radius_m, radius_m, length_m)),
                    ),
                    part(prim::SPHERE, cap(0.5 * length_m)),
                    part(prim::SPHERE, cap(-0.5 * length_m)),
                ]
            }
            VisualShape::HalfSpace => {
                let at = origin * Isometry3::translation(0.0, 0.0, HALFSPACE_LIFT_M);
                let side = Vector3::new(HALFSPACE_SIDE_M, HALFSPACE_SIDE_M, 1.0);
                vec![part(prim::QUAD, scaled(&at, side))]
            }
            VisualShape::Mesh { mesh, .. } if mesh.indices.is_empty() => Vec::new(),
            VisualShape::Mesh { mesh, scale } => {
                self.meshes.push(mesh);
                vec![part(self.meshes.len() - 1, scaled(origin, scale.into()))]
            }
        };
        self.parts.extend(parts);
    }

    /// Whether an environment block was given.
    pub fn has_block(&self) -> bool {
        self.parts.iter().any(|p| p.attach == Attach::Block)
    }

    /// A part for one URDF visual, loading its mesh file once.
    fn part_for(
        &mut self,
        visual: &Geometry,
        attach: Attach,
        loaded: &mut HashMap<PathBuf, usize>,
    ) -> Result<Part, RenderError> {
        let (mesh, scale) = match &visual.shape {
            Shape::Box { size_m } => (prim::BOX, *size_m),
            Shape::Cylinder { radius_m, length_m } => (
                prim::CYLINDER,
                Vector3::new(*radius_m, *radius_m, *length_m),
            ),
            Shape::Sphere { radius_m } => (prim::SPHERE, Vector3::repeat(*radius_m)),
            Shape::Mesh { path, scale } => (self.mesh_index(path, loaded)?, *scale),
        };
        let rgba = visual
            .rgba
            .map(|c| c.map(|v| v as f32))
            .unwrap_or(DEFAULT_RGBA);
        Ok(Part {
            attach,
            mesh,
            local: scaled(&visual.origin, scale),
            rgba,
        })
    }

    /// Index of the mesh loaded from `path`, loading it on first use.
    fn mesh_index(
        &mut self,
        path: &PathBuf,
        loaded: &mut HashMap<PathBuf, usize>,
    ) -> Result<usize, RenderError> {
        if let Some(&i) = loaded.get(path) {
            return Ok(i);
        }
        self.meshes.push(MeshData::load(path)?);
        let i = self.meshes.len() - 1;
        loaded.insert(path.clone(), i);
        Ok(i)
    }

    /// Lowest z of the root link's parts' bounding boxes, with the root at the origin.
    fn lowest_root_point(&self) -> Option<f64> {
        self.parts
            .iter()
            .filter(|p| p.attach == Attach::Link(0))
            .flat_map(|p| {
                let (lo, hi) = self.meshes[p.mesh].bounds();
                (0..8).map(move |c| {
                    let pick = |k: usize| if c >> k & 1 == 0 { lo[k] } else { hi[k] };
                    let corner = p.local * nalgebra::Vector4::new(pick(0), pick(1), pick(2), 1.0);
                    f64::from(corner.z)
                })
            })
            .reduce(f64::min)
    }
}

/// The block as a scaled unit box occupying x ∈ [−thickness, 0].
fn block_part(block: &BlockSpec) -> Part {
    let [t, y, z] = block.size_m;
    let origin = Isometry3::translation(-t / 2.0, 0.0, 0.0);
    Part {
        attach: Attach::Block,
        mesh: prim::BOX,
        local: scaled(&origin, Vector3::new(t, y, z)),
        rgba: block.rgba,
    }
}

/// `origin · diag(scale)` as an f32 matrix.
pub(crate) fn scaled(origin: &Isometry3<f64>, scale: Vector3<f64>) -> Matrix4<f32> {
    let m = origin.to_homogeneous() * Matrix4::new_nonuniform_scaling(&scale);
    m.cast::<f32>()
}
