//! Headless adapter and device selection: `WGPU_BACKEND`, else Vulkan then GL, then the
//! fallback (software) adapter.

use crate::RenderError;
use std::sync::{Arc, Mutex};

/// What to install when no adapter is found.
const NO_ADAPTER_HINT: &str = "on a machine without a GPU install a software driver: \
    `apt-get install -y --no-install-recommends mesa-vulkan-drivers` (Vulkan, lavapipe) or \
    `libegl1 libgl1-mesa-dri` (GL, llvmpipe); choose one with WGPU_BACKEND=vulkan|gl";

/// An open device with its queue, the adapter's description, and the first uncaptured error.
pub(crate) struct Gpu {
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
    /// "backend: name (type, driver)".
    pub info: String,
    /// The first validation / device error not caught elsewhere.
    pub error: Arc<Mutex<Option<String>>>,
}

impl Gpu {
    /// Opens the first adapter found (see the module doc) and a device on it.
    pub fn open() -> Result<Self, RenderError> {
        let adapter = pollster::block_on(find_adapter())?;
        let info = describe(&adapter.get_info());
        let desc = wgpu::DeviceDescriptor {
            label: Some("forcelab-render"),
            required_limits: wgpu::Limits::downlevel_defaults().using_resolution(adapter.limits()),
            ..Default::default()
        };
        let (device, queue) = pollster::block_on(adapter.request_device(&desc))
            .map_err(|e| RenderError::Device(format!("{info}: {e}")))?;
        let error = Arc::new(Mutex::new(None));
        let sink = Arc::clone(&error);
        device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
            if let Ok(mut slot) = sink.lock() {
                slot.get_or_insert_with(|| e.to_string());
            }
        }));
        Ok(Self {
            device,
            queue,
            info,
            error,
        })
    }

    /// Turns a recorded uncaptured error into a [`RenderError::Device`].
    pub fn check(&self) -> Result<(), RenderError> {
        match self.error.lock().ok().and_then(|mut e| e.take()) {
            Some(message) => Err(RenderError::Device(message)),
            None => Ok(()),
        }
    }
}

/// Tries each candidate backend set, first for a normal adapter, then for the fallback one.
async fn find_adapter() -> Result<wgpu::Adapter, RenderError> {
    let candidates = match wgpu::Backends::from_env() {
        Some(chosen) => vec![chosen],
        None => vec![wgpu::Backends::VULKAN, wgpu::Backends::GL],
    };
    let mut tried = Vec::new();
    for fallback in [false, true] {
        for &backends in &candidates {
            match request(backends, fallback).await {
                Ok(adapter) => return Ok(adapter),
                Err(e) => tried.push(format!(
                    "{backends:?}{}: {e}",
                    if fallback { " (fallback)" } else { "" }
                )),
            }
        }
    }
    Err(RenderError::NoAdapter {
        tried: tried.join("; "),
        hint: NO_ADAPTER_HINT.into(),
    })
}

/// One headless adapter request on `backends`.
async fn request(
    backends: wgpu::Backends,
    force_fallback_adapter: bool,
) -> Result<wgpu::Adapter, wgpu::RequestAdapterError> {
    let mut desc = wgpu::InstanceDescriptor::new_without_display_handle().with_env();
    desc.backends = backends;
    let instance = wgpu::Instance::new(desc);
    let options = wgpu::RequestAdapterOptions {
        power_preference: wgpu::PowerPreference::HighPerformance,
        force_fallback_adapter,
        compatible_surface: None,
        ..Default::default()
    };
    instance.request_adapter(&options).await
}

/// "Vulkan: llvmpipe (LLVM 15.0.6, 256 bits) (Cpu, llvmpipe Mesa 22.3.6)".
fn describe(info: &wgpu::AdapterInfo) -> String {
    let driver = [info.driver.trim(), info.driver_info.trim()]
        .into_iter()
        .filter(|s| !s.is_empty())
        .collect::<Vec<_>>()
        .join(" ");
    format!(
        "{:?}: {} ({:?}, {driver})",
        info.backend, info.name, info.device_type
    )
}
