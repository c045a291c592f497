//! From the scene to the renderer: the [`RenderSettings`] of a `[video]` table, the frame
//! count of a run, and the [`Look`] and [`Poser`] that turn a physics step into a frame.

use forcelab_plant::{ObjectConfig, ObjectShape, Plant};
use forcelab_render::mesh::MeshData;
use forcelab_render::{
    BlockSpec, CameraSpec, ContactForce, FrameState, ObjectVisual, Overlays, RenderError,
    RenderSettings, SceneGeometry, VisualShape,
};
use forcelab_runtime::StepView;
use forcelab_scene::{GeometrySpec, MountSpec, ObjectSpec, Preset, Scene, VideoSpec};
use nalgebra::{Isometry3, Translation3, Vector3};
use std::ops::Range;

/// Relative slack when comparing a step's time with a requested instant.
pub const TIME_SLACK: f64 = 1e-9;

/// The renderer's settings for a `[video]` table.
pub fn render_settings(spec: &VideoSpec) -> RenderSettings {
    RenderSettings {
        width: spec.width_px,
        height: spec.height_px,
        background: spec.background_rgba.map(|v| v as f32),
        camera: CameraSpec {
            eye_m: spec.camera_eye_m,
            target_m: spec.camera_target_m,
            up: spec.camera_up,
            fov_deg: spec.camera_fov_deg,
        },
        overlays: Overlays {
            force_arrow: spec.overlay_force_arrow,
            force_arrow_m_per_n: spec.force_arrow_m_per_n,
            contact_arrows: spec.overlay_contact_arrows,
            time: spec.overlay_time,
            force_trace: spec.overlay_force_trace,
            ..Overlays::default()
        },
        msaa: spec.msaa,
    }
}

/// Frames a video of `duration_s` simulated seconds holds: frame 0 at t = 0, then every
/// `speed / fps` seconds up to the end.
pub fn expected_frames(duration_s: f64, spec: &VideoSpec) -> u64 {
    let interval = spec.speed / spec.fps;
    (duration_s / interval * (1.0 + TIME_SLACK)).floor() as u64 + 1
}

/// Colour of an object whose scene entry gives none: a neutral grey, darker than aluminium.
pub const DEFAULT_OBJECT_RGBA: [f32; 4] = [0.55, 0.57, 0.60, 1.0];

/// What the scene says about drawing: the block's and the objects' colours and the link the
/// force arrow starts at.
#[derive(Debug, Clone)]
pub struct Look {
    /// The environment block's colour, RGBA.
    block_rgba: [f32; 4],
    /// Each scene object's colour, RGBA, by name.
    object_rgba: Vec<(String, [f32; 4])>,
    /// The scene's objects carried by robot links (the plant's objects are the others).
    attached: Vec<Attached>,
    /// The link the force arrow starts at (the tool link, else the first contact link).
    force_link: Option<String>,
}

impl Look {
    /// The look of `scene`.
    pub fn of(scene: &Scene) -> Self {
        let preset = scene.environment.as_ref().map(|e| e.preset);
        let object_rgba = scene
            .objects
            .iter()
            .map(|o| (o.name.clone(), object_colour(o)))
            .collect();
        let attached = scene
            .objects
            .iter()
            .filter_map(|o| match &o.mount {
                MountSpec::Attached { link } => Some(Attached {
                    link: link.clone(),
                    pose: Isometry3::from_parts(
                        Translation3::from(Vector3::from(o.pose.position_m)),
                        o.pose.rotation,
                    ),
                    geometry: o.geometry.clone(),
                    rgba: object_colour(o),
                }),
                _ => None,
            })
            .collect();
        Self {
            block_rgba: block_colour(preset),
            object_rgba,
            attached,
            force_link: scene
                .robot
                .tool_link
                .clone()
                .or_else(|| scene.robot.contact_links.first().cloned()),
        }
    }

    /// The scene geometry of the model, the plant's environment block and its other objects,
    /// and the scene's objects attached to robot links (mesh files read again here).
    pub fn geometry(&self, view: &StepView<'_>) -> Result<SceneGeometry, RenderError> {
        let block = view.plant.environment().map(|env| BlockSpec {
            // The plant's collider: thickness (size_m.z) along the body x = the normal.
            size_m: [env.size_m.z, env.size_m.x, env.size_m.y],
            rgba: self.block_rgba,
        });
        let mut geometry = SceneGeometry::from_model(view.model, block)?;
        for k in drawn_objects(view.plant) {
            if let Some(object) = view.plant.object(k) {
                geometry.add_object(self.visual(object));
            }
        }
        for a in &self.attached {
            let link = view
                .model
                .link_index(&a.link)
                .ok_or_else(|| RenderError::Input(format!("the robot has no link `{}`", a.link)))?;
            let visual = ObjectVisual {
                shape: attached_shape(&a.geometry)?,
                origin: Isometry3::identity(),
                rgba: a.rgba,
            };
            geometry.add_link_object(link, &a.pose, visual)?;
        }
        Ok(geometry)
    }

    /// How `object` is drawn: its shape and the scene's colour for it.
    fn visual(&self, object: &ObjectConfig) -> ObjectVisual {
        let rgba = self
            .object_rgba
            .iter()
            .find(|(name, _)| *name == object.name)
            .map_or(DEFAULT_OBJECT_RGBA, |(_, rgba)| *rgba);
        let shape = match &object.shape {
            ObjectShape::Box { half_extents_m } => VisualShape::Box {
                size_m: (half_extents_m * 2.0).into(),
            },
            ObjectShape::Sphere { radius_m } => VisualShape::Sphere {
                radius_m: *radius_m,
            },
            ObjectShape::Cylinder { radius_m, length_m } => VisualShape::Cylinder {
                radius_m: *radius_m,
                length_m: *length_m,
            },
            ObjectShape::Capsule { radius_m, length_m } => VisualShape::Capsule {
                radius_m: *radius_m,
                length_m: *length_m,
            },
            ObjectShape::HalfSpace => VisualShape::HalfSpace,
            ObjectShape::Mesh {
                vertices_m,
                triangles,
            } => VisualShape::Mesh {
                mesh: MeshData::from_indexed(vertices_m, triangles),
                scale: [1.0; 3],
            },
        };
        ObjectVisual {
            shape,
            origin: object.shape_origin,
            rgba,
        }
    }

    /// The [`Poser`] for the model of `view`.
    pub fn poser(&self, view: &StepView<'_>) -> Poser {
        Poser {
            links: view.model.links.len(),
            objects: drawn_objects(view.plant),
            force_link: self
                .force_link
                .as_deref()
                .and_then(|name| view.model.link_index(name)),
        }
    }
}

/// A scene object carried by a robot link.
#[derive(Debug, Clone)]
struct Attached {
    /// The link's name.
    link: String,
    /// Pose in the link frame.
    pose: Isometry3<f64>,
    /// The shape.
    geometry: GeometrySpec,
    /// Colour, RGBA.
    rgba: [f32; 4],
}

/// The colour of a scene object: its `color`, else [`DEFAULT_OBJECT_RGBA`].
fn object_colour(object: &ObjectSpec) -> [f32; 4] {
    object.color.map_or(DEFAULT_OBJECT_RGBA, |[r, g, b]| {
        [r as f32, g as f32, b as f32, 1.0]
    })
}

/// How an attached object's geometry is drawn (a mesh file read and scaled).
fn attached_shape(geometry: &GeometrySpec) -> Result<VisualShape, RenderError> {
    Ok(match geometry {
        GeometrySpec::Box { size_m } => VisualShape::Box { size_m: *size_m },
        GeometrySpec::Sphere { radius_m } => VisualShape::Sphere {
            radius_m: *radius_m,
        },
        GeometrySpec::Cylinder { radius_m, length_m } => VisualShape::Cylinder {
            radius_m: *radius_m,
            length_m: *length_m,
        },
        GeometrySpec::Capsule { radius_m, length_m } => VisualShape::Capsule {
            radius_m: *radius_m,
            length_m: *length_m,
        },
        GeometrySpec::HalfSpace => VisualShape::HalfSpace,
        GeometrySpec::Mesh { file, scale } => VisualShape::Mesh {
            mesh: MeshData::load(file)?,
            scale: *scale,
        },
    })
}

/// The block's colour for an environment preset (aluminium when there is none).
fn block_colour(preset: Option<Preset>) -> [f32; 4] {
    match preset {
        Some(Preset::BubbleSheet) => [0.72, 0.84, 0.93, 1.0],
        Some(Preset::SoftSpring) => [0.88, 0.78, 0.42, 1.0],
        Some(Preset::RubberPad) => [0.25, 0.25, 0.27, 1.0],
        Some(Preset::Aluminium) | None => [0.66, 0.69, 0.74, 1.0],
    }
}

/// The plant's objects drawn as objects: all but `[environment]`'s (object 0, drawn as the
/// block).
fn drawn_objects(plant: &Plant) -> Range<usize> {
    usize::from(plant.environment().is_some())..plant.object_count()
}

/// Copies what one frame shows out of the plant.
#[derive(Debug, Clone)]
pub struct Poser {
    /// Links of the model.
    links: usize,
    /// The plant's objects drawn as objects ([`drawn_objects`]).
    objects: Range<usize>,
    /// Index of the link the force arrow starts at.
    force_link: Option<usize>,
}

impl Poser {
    /// The frame state at the step of `view`.
    pub fn frame(&self, view: &StepView<'_>) -> FrameState {
        let plant: &Plant = view.plant;
        let block_pose = plant.surface_pose();
        let point = |l| {
            plant
                .link_pose(l)
                .map(|p: Isometry3<f64>| p.translation.vector.into())
        };
        FrameState {
            time_s: view.time_s,
            link_poses: (0..self.links)
                .map(|l| plant.link_pose(l).unwrap_or_else(Isometry3::identity))
                .collect(),
            block_pose,
            force_n: if view.force_measured_n.is_finite() {
                view.force_measured_n
            } else {
                0.0
            },
            force_point_m: self.force_link.and_then(point),
            // Pushing into the surface: −n, the body's −x.
            force_dir: block_pose.map(|p| (p.rotation * -Vector3::x()).into()),
            object_poses: self
                .objects
                .clone()
                .map(|k| plant.object_pose(k).unwrap_or_else(Isometry3::identity))
                .collect(),
            contact_forces: self
                .objects
                .clone()
                .filter_map(|k| plant.object_contact_force(k))
                .map(|(point, force)| ContactForce {
                    point_m: point.into(),
                    force_n: force.into(),
                })
                .collect(),
        }
    }
}

/// Unit tests of this module.
#[cfg(test)]
mod tests {
    use super::*;

    /// A default `[video]` table gives the renderer's default settings.
    #[test]
    fn scene_defaults_are_the_renderer_defaults() {
        assert_eq!(
            render_settings(&VideoSpec::default()),
            RenderSettings::default()
        );
    }

    /// The frame count follows duration, fps and speed.
    #[test]
    fn frame_count_follows_duration_fps_and_speed() {
        let spec = |fps, speed| VideoSpec {
            fps,
            speed,
            ..VideoSpec::default()
        };
        assert_eq!(expected_frames(2.0, &spec(30.0, 1.0)), 61);
        assert_eq!(expected_frames(0.01, &spec(30.0, 0.05)), 7);
        assert_eq!(expected_frames(2.5, &spec(30.0, 1.0)), 76);
    }
}
