//! Offscreen render targets (MSAA colour, resolve, depth) and the padded read-back buffer.

use crate::RenderError;

/// Colour format of the image (bytes are read back as-is: RGBA8).
pub(crate) const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
/// Depth buffer format.
pub(crate) const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// The textures one frame is drawn into and the buffer it is copied to.
pub(crate) struct Targets {
    /// Multisampled colour (None when msaa = 1: draw straight into `resolve`).
    msaa: Option<wgpu::TextureView>,
    /// Single-sample colour that is copied out.
    resolve: wgpu::Texture,
    resolve_view: wgpu::TextureView,
    depth: wgpu::TextureView,
    readback: wgpu::Buffer,
    /// Bytes per row in `readback` (a multiple of 256).
    padded_row: u32,
    width: u32,
    height: u32,
}

impl Targets {
    /// Creates the targets for a `width × height` image with `msaa` samples.
    pub fn new(device: &wgpu::Device, width: u32, height: u32, msaa: u32) -> Self {
        let texture = |label, format, samples, usage| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size: wgpu::Extent3d {
                    width,
                    height,
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count: samples,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let attachment = wgpu::TextureUsages::RENDER_ATTACHMENT;
        let view = |t: wgpu::Texture| t.create_view(&Default::default());
        let msaa_view =
            (msaa > 1).then(|| view(texture("msaa colour", COLOR_FORMAT, msaa, attachment)));
        let resolve = texture(
            "colour",
            COLOR_FORMAT,
            1,
            attachment | wgpu::TextureUsages::COPY_SRC,
        );
        let padded_row = (width * 4).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT)
            * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        Self {
            msaa: msaa_view,
            resolve_view: resolve.create_view(&Default::default()),
            resolve,
            depth: view(texture("depth", DEPTH_FORMAT, msaa, attachment)),
            readback: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("readback"),
                size: u64::from(padded_row) * u64::from(height),
                usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }),
            padded_row,
            width,
            height,
        }
    }

    /// The colour attachment, cleared to `clear`, resolving into the copied texture.
    pub fn color_attachment(&self, clear: wgpu::Color) -> wgpu::RenderPassColorAttachment<'_> {
        let (view, resolve_target) = match &self.msaa {
            Some(msaa) => (msaa, Some(&self.resolve_view)),
            None => (&self.resolve_view, None),
        };
        wgpu::RenderPassColorAttachment {
            view,
            depth_slice: None,
            resolve_target,
            ops: wgpu::Operations {
                load: wgpu::LoadOp::Clear(clear),
                store: wgpu::StoreOp::Store,
            },
        }
    }

    /// The depth attachment, cleared to the far plane.
    pub fn depth_attachment(&self) -> wgpu::RenderPassDepthStencilAttachment<'_> {
        wgpu::RenderPassDepthStencilAttachment {
            view: &self.depth,
            depth_ops: Some(wgpu::Operations {
                load: wgpu::LoadOp::Clear(1.0),
                store: wgpu::StoreOp::Discard,
            }),
            stencil_ops: None,
        }
    }

    /// Records the copy of the resolved image into the read-back buffer.
    pub fn encode_copy(&self, encoder: &mut wgpu::CommandEncoder) {
        encoder.copy_texture_to_buffer(
            self.resolve.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &self.readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(self.padded_row),
                    rows_per_image: Some(self.height),
                },
            },
            wgpu::Extent3d {
                width: self.width,
                height: self.height,
                depth_or_array_layers: 1,
            },
        );
    }

    /// Waits for `submission`, maps the buffer and copies it unpadded into `out`.
    pub fn read_back(
        &self,
        device: &wgpu::Device,
        submission: wgpu::SubmissionIndex,
        out: &mut [u8],
    ) -> Result<(), RenderError> {
        let slice = self.readback.slice(..);
        let (tx, rx) = std::sync::mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |r| {
            let _ = tx.send(r);
        });
        let wait = wgpu::PollType::Wait {
            submission_index: Some(submission),
            timeout: None,
        };
        device
            .poll(wait)
            .map_err(|e| RenderError::Device(format!("waiting for the frame: {e}")))?;
        rx.recv()
            .map_err(|e| RenderError::Device(format!("map callback lost: {e}")))?
            .map_err(|e| RenderError::Device(format!("mapping the read-back buffer: {e}")))?;
        self.unpad(out)?;
        self.readback.unmap();
        Ok(())
    }

    /// Copies the mapped rows without their padding into `out`.
    fn unpad(&self, out: &mut [u8]) -> Result<(), RenderError> {
        let mapped = self
            .readback
            .get_mapped_range(..)
            .map_err(|e| RenderError::Device(format!("reading the mapped buffer: {e}")))?;
        let row = (self.width * 4) as usize;
        for (dst, src) in out
            .chunks_exact_mut(row)
            .zip(mapped.chunks_exact(self.padded_row as usize))
        {
            dst.copy_from_slice(&src[..row]);
        }
        Ok(())
    }
}
