//! Shared test scene: the DD Arm II at the golden pose over a block, with a force.
#![allow(dead_code)]

use forcelab_model::{load_urdf, Dynamics, LoadOptions, RobotModel};
use forcelab_render::{
    BlockSpec, FrameState, RenderError, RenderSettings, Renderer, SceneGeometry,
};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use std::path::PathBuf;

/// The golden joint configuration.
pub const Q: [f64; 6] = [0.0, 0.35, -1.92, 0.0, 0.0, 0.0];

/// The robot model, its dynamics workspace and the scene built from it.
pub struct Arm {
    /// The model.
    pub model: RobotModel,
    /// Forward kinematics.
    pub dynamics: Dynamics,
    /// The scene (visuals + block).
    pub geometry: SceneGeometry,
    /// Block pose: surface at the tool tip at [`Q`], outward normal +z.
    pub block_pose: Isometry3<f64>,
    /// Tool tip position at [`Q`].
    pub tip: Vector3<f64>,
}

/// Path of a file relative to the repository root.
pub fn repo_path(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(rel)
}

/// Loads the DD Arm II and places a block under its tool at [`Q`].
pub fn arm() -> Arm {
    let urdf = repo_path("robots/dd_arm_ii/dd_arm_ii.urdf");
    let model = load_urdf(&urdf, &LoadOptions::default())
        .expect("the DD Arm II URDF loads")
        .model;
    let mut dynamics = Dynamics::new(&model);
    let tcp = model.link_index("tcp").expect("the arm has a tcp link");
    let tip = dynamics.link_poses(&model, &Q)[tcp].translation.vector;
    let up = UnitQuaternion::rotation_between(&Vector3::x(), &Vector3::z()).expect("not opposite");
    let block_pose = Isometry3::from_parts(Translation3::from(tip), up);
    let block = BlockSpec {
        size_m: [0.12, 0.5, 0.5],
        rgba: [0.45, 0.62, 0.45, 1.0],
    };
    let geometry = SceneGeometry::from_model(&model, Some(block)).expect("scene builds");
    Arm {
        model,
        dynamics,
        geometry,
        block_pose,
        tip,
    }
}

impl Arm {
    /// A frame at joint angles `q`, time `t` and force `force_n` pushing up at the tool tip.
    pub fn frame(&mut self, q: &[f64], time_s: f64, force_n: f64) -> FrameState {
        FrameState {
            time_s,
            link_poses: self.dynamics.link_poses(&self.model, q).to_vec(),
            block_pose: Some(self.block_pose),
            force_n,
            force_point_m: Some(self.tip.into()),
            force_dir: Some([0.0, 0.0, 1.0]),
            ..FrameState::default()
        }
    }
}

/// A renderer, or `None` (with the reason printed) when no graphics adapter exists.
pub fn renderer_or_skip(geometry: &SceneGeometry, settings: &RenderSettings) -> Option<Renderer> {
    match Renderer::new(geometry, settings) {
        Ok(r) => {
            eprintln!("adapter: {}", r.adapter_info());
            Some(r)
        }
        Err(e @ RenderError::NoAdapter { .. }) => {
            eprintln!("SKIPPED (no graphics adapter): {e}");
            None
        }
        Err(e) => panic!("renderer: {e}"),
    }
}

/// Renders the golden sequence (10 frames, force ramping to 20 N) and returns the last frame.
pub fn golden_frames(arm: &mut Arm, renderer: &mut Renderer, frames: usize) -> Vec<u8> {
    let mut last = Vec::new();
    for k in 0..frames {
        let t = k as f64 * 0.01;
        let force = 20.0 * (k as f64 / (frames.max(2) - 1) as f64);
        let mut q = Q;
        q[0] = 0.02 * (k as f64).sin();
        let state = arm.frame(&q, t, force);
        last = renderer.render(&state).expect("frame renders").to_vec();
    }
    last
}
