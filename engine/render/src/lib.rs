//! forcelab offscreen renderer: the robot, the environment block, the world's objects and the
//! measured force drawn headless with wgpu, read back as RGBA8, and written as PNG or H.264 MP4.
//!
//! - [`SceneGeometry`]: meshes built once from a [`forcelab_model::RobotModel`] (+ [`BlockSpec`],
//!   + [`ObjectVisual`]s).
//! - [`Renderer`]: one frame per [`FrameState`] (plain poses; no physics dependency).
//! - [`Mp4Writer`], [`FrameSequence`], [`FfmpegPipe`], [`VideoSink`], [`write_png`]: output.
//! - [`RenderThread`]: rendering and encoding off the simulation thread.
//! - [`FrameClock`]: which simulated instants become frames (with slow motion).
//!
//! Backends: `WGPU_BACKEND` (e.g. `vulkan`, `gl`) if set, else Vulkan then GL, then the fallback
//! adapter. Without a GPU, Mesa's lavapipe (`mesa-vulkan-drivers`) or llvmpipe (EGL) work.

#![forbid(unsafe_code)]

mod adapter;
mod camera;
mod clock;
mod error;
pub mod mesh;
pub mod overlay;
mod renderer;
mod scene;
mod targets;
mod thread;
mod video;

pub use camera::CameraSpec;
pub use clock::FrameClock;
pub use error::RenderError;
pub use renderer::Renderer;
pub use scene::{
    BlockSpec, ObjectVisual, SceneGeometry, VisualShape, HALFSPACE_LIFT_M, HALFSPACE_SIDE_M,
};
pub use thread::RenderThread;
pub use video::{write_png, FfmpegPipe, FrameSequence, Mp4Writer, VideoSink, VideoStats};

use nalgebra::Isometry3;

/// Everything that moves in one frame, as plain data.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FrameState {
    /// Simulated time, s.
    pub time_s: f64,
    /// World pose of every model link frame (index = link index).
    pub link_poses: Vec<Isometry3<f64>>,
    /// World pose of the environment block's body frame, if there is one.
    pub block_pose: Option<Isometry3<f64>>,
    /// Measured normal force, N.
    pub force_n: f64,
    /// Where the force arrow starts (world, m).
    pub force_point_m: Option<[f64; 3]>,
    /// Direction of the force arrow (world, need not be unit); a negative force flips it.
    pub force_dir: Option<[f64; 3]>,
    /// World pose of every object frame, in the order of [`SceneGeometry::add_object`].
    pub object_poses: Vec<Isometry3<f64>>,
    /// Contact forces drawn as arrows when [`Overlays::contact_arrows`] is on.
    pub contact_forces: Vec<ContactForce>,
}

/// A force acting at a point, drawn as an arrow from the point along the force.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactForce {
    /// Where the force acts (world, m).
    pub point_m: [f64; 3],
    /// The force (world, N).
    pub force_n: [f64; 3],
}

/// What is drawn over the 3D scene.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Overlays {
    /// A 3D arrow of length `force_n × force_arrow_m_per_n` along `force_dir` at `force_point_m`.
    pub force_arrow: bool,
    /// Arrow length per newton, m/N (the force arrow and the contact arrows).
    pub force_arrow_m_per_n: f64,
    /// An arrow per [`FrameState::contact_forces`] entry: from its point along its force,
    /// `|F| × force_arrow_m_per_n` long.
    pub contact_arrows: bool,
    /// The simulated time as text, top left.
    pub time: bool,
    /// A force-vs-time trace, bottom right.
    pub force_trace: bool,
    /// Simulated time spanned by the trace, s.
    pub trace_window_s: f64,
}

impl Default for Overlays {
    /// All overlays but the contact arrows on, 1 cm per newton, a 2 s trace.
    fn default() -> Self {
        Self {
            force_arrow: true,
            force_arrow_m_per_n: 0.01,
            contact_arrows: false,
            time: true,
            force_trace: true,
            trace_window_s: 2.0,
        }
    }
}

/// Image size, background, camera, overlays and anti-aliasing.
#[derive(Debug, Clone, PartialEq)]
pub struct RenderSettings {
    /// Width, pixels.
    pub width: u32,
    /// Height, pixels.
    pub height: u32,
    /// Background colour, RGBA 0..1.
    pub background: [f32; 4],
    /// The camera.
    pub camera: CameraSpec,
    /// Overlays.
    pub overlays: Overlays,
    /// MSAA samples: 4 (default) or 1.
    pub msaa: u32,
}

impl Default for RenderSettings {
    /// 640×480, light grey-blue background, default camera and overlays, 4× MSAA.
    fn default() -> Self {
        Self {
            width: 640,
            height: 480,
            background: [0.86, 0.89, 0.93, 1.0],
            camera: CameraSpec::default(),
            overlays: Overlays::default(),
            msaa: 4,
        }
    }
}
