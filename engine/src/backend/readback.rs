//! Copying a render target back into host memory (what every GPU pass ends with): rows padded to wgpu's 256-byte alignment on
//! the way out, unpadded and decoded into f32 on the way in.

use super::{GpuContext, GpuError};

/// A texture copy in flight: the staging buffer and how its rows are laid out.
#[derive(Debug)]
pub struct Readback {
    buffer: wgpu::Buffer,
    width: u32,
    height: u32,
    padded_row: u32,
    format: wgpu::TextureFormat,
}

/// Bytes per texel of the formats read back, and their channel count.
fn texel(format: wgpu::TextureFormat) -> (u32, usize) {
    match format {
        wgpu::TextureFormat::Rgba32Float => (16, 4),
        wgpu::TextureFormat::Rgba16Float => (8, 4),
        wgpu::TextureFormat::Rg32Float => (8, 2),
        wgpu::TextureFormat::Rg16Float => (4, 2),
        wgpu::TextureFormat::R32Float => (4, 1),
        other => unreachable!("{other:?} is not read back"),
    }
}

impl Readback {
    /// Records the copy of `texture` (single-sampled, `format`) into a new staging buffer.
    pub fn record(
        gpu: &GpuContext,
        encoder: &mut wgpu::CommandEncoder,
        texture: &wgpu::Texture,
        format: wgpu::TextureFormat,
    ) -> Readback {
        let (width, height) = (texture.width(), texture.height());
        let (bytes, _) = texel(format);
        let padded_row = (width * bytes).next_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
        let buffer = gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: padded_row as u64 * height as u64,
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        encoder.copy_texture_to_buffer(
            texture.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(padded_row),
                    rows_per_image: Some(height),
                },
            },
            texture.size(),
        );
        Readback { buffer, width, height, padded_row, format }
    }

    /// After the copy was submitted: maps the buffer, waits, and returns the texels as f32
    /// channels, row-major, rows unpadded.
    pub fn finish(self, gpu: &GpuContext) -> Result<Vec<f32>, GpuError> {
        let (bytes, channels) = texel(self.format);
        let mapped = gpu.map_for_reading(&self.buffer)?;
        let mut out = Vec::with_capacity(self.width as usize * self.height as usize * channels);
        for row in 0..self.height as usize {
            let start = row * self.padded_row as usize;
            let line = &mapped[start..start + (self.width * bytes) as usize];
            match bytes as usize / channels {
                4 => out.extend(line.chunks_exact(4).map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))),
                _ => out.extend(line.chunks_exact(2).map(|b| half::f16::from_le_bytes([b[0], b[1]]).to_f32())),
            }
        }
        drop(mapped);
        self.buffer.unmap();
        Ok(out)
    }
}
