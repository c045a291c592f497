//! [`Renderer`]: draws a [`FrameState`] offscreen (MSAA, depth), reads it back and adds overlays.

use crate::adapter::Gpu;
use crate::overlay::{self, Canvas, ForceTrace};
use crate::scene::{prim, scaled, Attach, SceneGeometry};
use crate::targets::Targets;
use crate::{FrameState, RenderError, RenderSettings};
use nalgebra::{Isometry3, Matrix3, Matrix4, Translation3, UnitQuaternion, Vector3};
use wgpu::util::DeviceExt;

/// Per-draw data: model matrix, normal matrix, colour, and shading parameters.
#[repr(C)]
#[derive(Debug, Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Instance {
    model: [[f32; 4]; 4],
    normal: [[f32; 4]; 3],
    color: [f32; 4],
    /// x: 1 = checkered ground; y: specular strength.
    params: [f32; 4],
}

/// Per-frame uniforms (see `shader.wgsl`).
#[repr(C)]
#[derive(Debug, Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Globals {
    view_proj: [[f32; 4]; 4],
    eye: [f32; 4],
    light_dir: [f32; 4],
    ground: [f32; 4],
    background: [f32; 4],
}

/// Where one mesh lives in the shared vertex and index buffers.
#[derive(Debug, Clone, Copy)]
struct MeshRange {
    first_index: u32,
    index_count: u32,
    base_vertex: i32,
}

/// Ground colour, checker size and fade radius, m.
const GROUND_RGBA: [f32; 4] = [0.80, 0.81, 0.83, 1.0];
/// Checker square side, m.
const CHECKER_M: f32 = 0.25;
/// Side of the ground square, m; it fades into the background towards its edge.
const GROUND_SIZE_M: f64 = 10.0;
/// Colour of the force arrow.
const ARROW_RGBA: [f32; 4] = [0.86, 0.12, 0.10, 1.0];
/// Colour of the contact arrows.
const CONTACT_ARROW_RGBA: [f32; 4] = [0.56, 0.18, 0.86, 1.0];
/// Extra draws beyond the scene's parts: ground and the arrow's shaft and head.
const EXTRA_DRAWS: usize = 3;
/// Draws of one arrow: shaft and head.
const ARROW_DRAWS: usize = 2;

/// An offscreen renderer of one scene at one resolution.
pub struct Renderer {
    gpu: Gpu,
    pipeline: wgpu::RenderPipeline,
    /// Draws without depth test, for the force arrow (always visible).
    on_top: wgpu::RenderPipeline,
    globals: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    instances: wgpu::Buffer,
    /// How many [`Instance`]s `instances` holds.
    instance_capacity: usize,
    ranges: Vec<MeshRange>,
    targets: Targets,
    geometry: SceneGeometry,
    settings: RenderSettings,
    draws: Vec<(usize, Instance)>,
    /// How many of the last `draws` use the `on_top` pipeline.
    on_top_draws: usize,
    pixels: Vec<u8>,
    trace: ForceTrace,
}

impl Renderer {
    /// Opens a device (see the crate doc for the backend order) and uploads the scene.
    pub fn new(geometry: &SceneGeometry, settings: &RenderSettings) -> Result<Self, RenderError> {
        validate(settings)?;
        let gpu = Gpu::open()?;
        let device = &gpu.device;
        let (vertices, indices, ranges) = upload_meshes(device, geometry);
        let globals = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("globals"),
            size: std::mem::size_of::<Globals>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        // Room for a contact arrow per object; more contact forces grow the buffer.
        let instance_capacity =
            geometry.part_count() + EXTRA_DRAWS + ARROW_DRAWS * geometry.object_count();
        let instances = instance_buffer(device, instance_capacity);
        let layout = bind_group_layout(device);
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("globals"),
            layout: &layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: globals.as_entire_binding(),
            }],
        });
        let pipeline = create_pipeline(device, &layout, settings.msaa, false);
        let on_top = create_pipeline(device, &layout, settings.msaa, true);
        let targets = Targets::new(device, settings.width, settings.height, settings.msaa);
        gpu.check()?;
        Ok(Self {
            pipeline,
            on_top,
            globals,
            bind_group,
            vertices,
            indices,
            instances,
            instance_capacity,
            ranges,
            targets,
            geometry: geometry.clone(),
            settings: settings.clone(),
            draws: Vec::new(),
            on_top_draws: 0,
            pixels: vec![0; (settings.width * settings.height * 4) as usize],
            trace: ForceTrace::default(),
            gpu,
        })
    }

    /// The adapter in use: backend, device name, type and driver.
    pub fn adapter_info(&self) -> String {
        self.gpu.info.clone()
    }

    /// Image width in pixels.
    pub fn width(&self) -> u32 {
        self.settings.width
    }

    /// Image height in pixels.
    pub fn height(&self) -> u32 {
        self.settings.height
    }

    /// Adds a force sample (simulated time, N) to the force trace without rendering: the
    /// history a single image shows (a video's frames add theirs as they are rendered).
    pub fn trace_sample(&mut self, time_s: f64, force_n: f64) {
        self.trace
            .push(time_s, force_n, self.settings.overlays.trace_window_s);
    }

    /// Renders one frame; returns RGBA8, `width * height * 4` bytes, top row first.
    pub fn render(&mut self, state: &FrameState) -> Result<&[u8], RenderError> {
        self.collect_draws(state)?;
        let queue = &self.gpu.queue;
        queue.write_buffer(
            &self.globals,
            0,
            bytemuck::bytes_of(&self.globals_for_frame()),
        );
        let instances: Vec<Instance> = self.draws.iter().map(|d| d.1).collect();
        if instances.len() > self.instance_capacity {
            self.instance_capacity = instances.len();
            self.instances = instance_buffer(&self.gpu.device, self.instance_capacity);
        }
        queue.write_buffer(&self.instances, 0, bytemuck::cast_slice(&instances));
        let mut encoder = self
            .gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("frame"),
            });
        self.encode_pass(&mut encoder);
        self.targets.encode_copy(&mut encoder);
        let submission = queue.submit([encoder.finish()]);
        self.targets
            .read_back(&self.gpu.device, submission, &mut self.pixels)?;
        self.gpu.check()?;
        self.draw_overlays(state);
        Ok(&self.pixels)
    }

    /// Fills `self.draws` with the ground, the posed parts, the force arrow and the contact
    /// arrows.
    fn collect_draws(&mut self, state: &FrameState) -> Result<(), RenderError> {
        if state.link_poses.len() != self.geometry.link_count {
            return Err(RenderError::Input(format!(
                "{} link poses for a model with {} links",
                state.link_poses.len(),
                self.geometry.link_count
            )));
        }
        if state.object_poses.len() != self.geometry.object_count {
            return Err(RenderError::Input(format!(
                "{} object poses for a scene with {} objects",
                state.object_poses.len(),
                self.geometry.object_count
            )));
        }
        self.draws.clear();
        self.draws.push((prim::QUAD, self.ground_instance()));
        for part in &self.geometry.parts {
            let pose = match part.attach {
                Attach::Link(i) => state.link_poses[i],
                Attach::Block => match state.block_pose {
                    Some(p) => p,
                    None => continue,
                },
                Attach::Object(i) => state.object_poses[i],
            };
            let model = pose.to_homogeneous().cast::<f32>() * part.local;
            self.draws
                .push((part.mesh, instance(model, part.rgba, 0.0, 0.25)));
        }
        let first_on_top = self.draws.len();
        let overlays = &self.settings.overlays;
        if overlays.force_arrow {
            force_arrow(&mut self.draws, state, overlays.force_arrow_m_per_n);
        }
        if overlays.contact_arrows {
            for contact in &state.contact_forces {
                let force = Vector3::from(contact.force_n);
                if let Some(dir) = force.try_normalize(1e-12) {
                    let length = force.norm() * overlays.force_arrow_m_per_n;
                    let point = Vector3::from(contact.point_m);
                    push_arrow(&mut self.draws, point, dir, length, CONTACT_ARROW_RGBA);
                }
            }
        }
        self.on_top_draws = self.draws.len() - first_on_top;
        Ok(())
    }

    /// The ground square at the scene's ground height.
    fn ground_instance(&self) -> Instance {
        let origin = Isometry3::translation(0.0, 0.0, self.geometry.ground_z_m);
        let size = Vector3::new(GROUND_SIZE_M, GROUND_SIZE_M, 1.0);
        instance(scaled(&origin, size), GROUND_RGBA, 1.0, 0.05)
    }

    /// Camera, light, ground and background uniforms.
    fn globals_for_frame(&self) -> Globals {
        let s = &self.settings;
        let aspect = s.width as f32 / s.height as f32;
        let light = Vector3::new(-0.4f32, 0.5, -0.77).normalize();
        let [ex, ey, ez] = s.camera.eye();
        Globals {
            view_proj: s.camera.view_proj(aspect).into(),
            eye: [ex, ey, ez, 1.0],
            light_dir: [light.x, light.y, light.z, 0.0],
            ground: [
                CHECKER_M,
                self.geometry.ground_z_m as f32,
                GROUND_SIZE_M as f32 * 0.5,
                0.0,
            ],
            background: s.background,
        }
    }

    /// Records the render pass drawing every collected draw.
    fn encode_pass(&self, encoder: &mut wgpu::CommandEncoder) {
        let [r, g, b, a] = self.settings.background.map(f64::from);
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("scene"),
            color_attachments: &[Some(self.targets.color_attachment(wgpu::Color {
                r,
                g,
                b,
                a,
            }))],
            depth_stencil_attachment: Some(self.targets.depth_attachment()),
            ..Default::default()
        });
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &self.bind_group, &[]);
        pass.set_vertex_buffer(0, self.vertices.slice(..));
        pass.set_vertex_buffer(1, self.instances.slice(..));
        pass.set_index_buffer(self.indices.slice(..), wgpu::IndexFormat::Uint32);
        let first_on_top = self.draws.len() - self.on_top_draws;
        for (i, (mesh, _)) in self.draws.iter().enumerate() {
            if i == first_on_top {
                pass.set_pipeline(&self.on_top);
            }
            let range = self.ranges[*mesh];
            let indices = range.first_index..range.first_index + range.index_count;
            pass.draw_indexed(indices, range.base_vertex, i as u32..i as u32 + 1);
        }
    }

    /// Time text and force trace, composited on the read-back pixels.
    fn draw_overlays(&mut self, state: &FrameState) {
        let overlays = &self.settings.overlays;
        let scale = overlay::font_scale(self.settings.height);
        let mut canvas = Canvas {
            rgba: &mut self.pixels,
            width: self.settings.width as usize,
            height: self.settings.height as usize,
        };
        if overlays.force_trace {
            self.trace
                .push(state.time_s, state.force_n, overlays.trace_window_s);
            self.trace.draw(&mut canvas, overlays.trace_window_s, scale);
        }
        if overlays.time {
            overlay::draw_time(&mut canvas, state.time_s, scale);
        }
    }
}

/// Rejects settings the renderer cannot honour.
fn validate(settings: &RenderSettings) -> Result<(), RenderError> {
    if settings.width == 0 || settings.height == 0 {
        return Err(RenderError::Input("image size must be at least 1×1".into()));
    }
    if ![1, 4].contains(&settings.msaa) {
        return Err(RenderError::Input(format!(
            "msaa must be 1 or 4, not {}",
            settings.msaa
        )));
    }
    let window = settings.overlays.trace_window_s;
    if !(window.is_finite() && window > 0.0) {
        return Err(RenderError::Input("trace_window_s must be positive".into()));
    }
    Ok(())
}

/// An [`Instance`] for `model`, with the inverse-transpose normal matrix.
fn instance(model: Matrix4<f32>, rgba: [f32; 4], checker: f32, specular: f32) -> Instance {
    let linear: Matrix3<f32> = model.fixed_view::<3, 3>(0, 0).into_owned();
    let normal = linear
        .try_inverse()
        .map(|m| m.transpose())
        .unwrap_or_else(Matrix3::identity);
    let column = |k: usize| [normal[(0, k)], normal[(1, k)], normal[(2, k)], 0.0];
    Instance {
        model: model.into(),
        normal: [column(0), column(1), column(2)],
        color: rgba,
        params: [checker, specular, 0.0, 0.0],
    }
}

/// A vertex buffer of `capacity` [`Instance`]s.
fn instance_buffer(device: &wgpu::Device, capacity: usize) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("instances"),
        size: (capacity * std::mem::size_of::<Instance>()) as u64,
        usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}

/// Shaft and head of the force arrow, if the frame has a force to show.
fn force_arrow(draws: &mut Vec<(usize, Instance)>, state: &FrameState, m_per_n: f64) {
    let (Some(point), Some(dir)) = (state.force_point_m, state.force_dir) else {
        return;
    };
    let length = state.force_n * m_per_n;
    let dir = Vector3::from(dir) * length.signum();
    let (length, Some(dir)) = (length.abs(), dir.try_normalize(1e-12)) else {
        return;
    };
    push_arrow(draws, Vector3::from(point), dir, length, ARROW_RGBA);
}

/// Shaft (cylinder) and head (cone) of an arrow from `point` along the unit `dir`, `length`
/// long (none under 0.1 mm, or when not finite).
fn push_arrow(
    draws: &mut Vec<(usize, Instance)>,
    point: Vector3<f64>,
    dir: Vector3<f64>,
    length: f64,
    rgba: [f32; 4],
) {
    let drawable = length.is_finite() && length >= 1e-4 && point.iter().all(|v| v.is_finite());
    if !drawable {
        return;
    }
    let rotation = UnitQuaternion::rotation_between(&Vector3::z(), &dir).unwrap_or_else(|| {
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI)
    });
    let head = (0.35 * length).min(0.05);
    let shaft = length - head;
    let radius = (0.06 * length).clamp(0.004, 0.012);
    let at =
        |offset: f64| Isometry3::from_parts(Translation3::from(point + dir * offset), rotation);
    let shaft_m = scaled(&at(shaft * 0.5), Vector3::new(radius, radius, shaft));
    let head_m = scaled(&at(shaft), Vector3::new(radius * 2.2, radius * 2.2, head));
    draws.push((prim::CYLINDER, instance(shaft_m, rgba, 0.0, 0.35)));
    draws.push((prim::CONE, instance(head_m, rgba, 0.0, 0.35)));
}

/// Concatenates all meshes into one vertex and one index buffer.
fn upload_meshes(
    device: &wgpu::Device,
    geometry: &SceneGeometry,
) -> (wgpu::Buffer, wgpu::Buffer, Vec<MeshRange>) {
    let (mut vertices, mut indices, mut ranges) = (Vec::new(), Vec::new(), Vec::new());
    for mesh in &geometry.meshes {
        ranges.push(MeshRange {
            first_index: indices.len() as u32,
            index_count: mesh.indices.len() as u32,
            base_vertex: vertices.len() as i32,
        });
        vertices.extend_from_slice(&mesh.vertices);
        indices.extend_from_slice(&mesh.indices);
    }
    let buffer = |label, contents: &[u8], usage| {
        device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(label),
            contents,
            usage,
        })
    };
    (
        buffer(
            "vertices",
            bytemuck::cast_slice(&vertices),
            wgpu::BufferUsages::VERTEX,
        ),
        buffer(
            "indices",
            bytemuck::cast_slice(&indices),
            wgpu::BufferUsages::INDEX,
        ),
        ranges,
    )
}

/// The layout of the single uniform binding.
fn bind_group_layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("globals"),
        entries: &[wgpu::BindGroupLayoutEntry {
            binding: 0,
            visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        }],
    })
}

/// The lit-mesh pipeline: per-vertex position + normal, per-instance transform and colour.
/// `on_top`: no depth test or write, back faces culled (for closed convex overlay meshes).
fn create_pipeline(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    msaa: u32,
    on_top: bool,
) -> wgpu::RenderPipeline {
    let shader = device.create_shader_module(wgpu::include_wgsl!("shader.wgsl"));
    let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("scene"),
        bind_group_layouts: &[Some(layout)],
        immediate_size: 0,
    });
    let vertex_attrs = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3];
    let instance_attrs = wgpu::vertex_attr_array![
        2 => Float32x4, 3 => Float32x4, 4 => Float32x4, 5 => Float32x4,
        6 => Float32x4, 7 => Float32x4, 8 => Float32x4, 9 => Float32x4, 10 => Float32x4
    ];
    let buffers = [
        Some(wgpu::VertexBufferLayout {
            array_stride: std::mem::size_of::<crate::mesh::Vertex>() as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &vertex_attrs,
        }),
        Some(wgpu::VertexBufferLayout {
            array_stride: std::mem::size_of::<Instance>() as u64,
            step_mode: wgpu::VertexStepMode::Instance,
            attributes: &instance_attrs,
        }),
    ];
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("scene"),
        layout: Some(&pipeline_layout),
        vertex: wgpu::VertexState {
            module: &shader,
            entry_point: Some("vs_main"),
            compilation_options: Default::default(),
            buffers: &buffers,
        },
        primitive: wgpu::PrimitiveState {
            cull_mode: on_top.then_some(wgpu::Face::Back),
            ..Default::default()
        },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: crate::targets::DEPTH_FORMAT,
            depth_write_enabled: Some(!on_top),
            depth_compare: Some(if on_top {
                wgpu::CompareFunction::Always
            } else {
                wgpu::CompareFunction::Less
            }),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample: wgpu::MultisampleState {
            count: msaa,
            ..Default::default()
        },
        fragment: Some(wgpu::FragmentState {
            module: &shader,
            entry_point: Some("fs_main"),
            compilation_options: Default::default(),
            targets: &[Some(crate::targets::COLOR_FORMAT.into())],
        }),
        multiview_mask: None,
        cache: None,
    })
}
