//! Copying textures back to the CPU (image output, tests).

use super::{Gpu, GpuError};

/// Bytes per texel of the colour formats we read back.
fn texel_size(format: wgpu::TextureFormat) -> Result<u32, GpuError> {
    format
        .block_copy_size(None)
        .ok_or_else(|| GpuError::Readback(format!("cannot read back {format:?}")))
}

/// Read mip 0, layer `layer` of a 2D colour texture (made with `COPY_SRC`) into tightly
/// packed rows.
pub fn read_texture(gpu: &Gpu, texture: &wgpu::Texture, layer: u32) -> Result<Vec<u8>, GpuError> {
    if !texture.usage().contains(wgpu::TextureUsages::COPY_SRC) {
        return Err(GpuError::Readback(format!(
            "the texture ({:?}) was made without COPY_SRC usage",
            texture.format()
        )));
    }
    gpu.scoped(|| read_layer(gpu, texture, layer))
}

fn read_layer(gpu: &Gpu, texture: &wgpu::Texture, layer: u32) -> Result<Vec<u8>, GpuError> {
    let (w, h) = (texture.width(), texture.height());
    let bpp = texel_size(texture.format())?;
    let unpadded = w * bpp;
    let padded =
        unpadded.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    let buffer = gpu.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("readback"),
        size: (padded * h) as u64,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut enc = gpu
        .device
        .create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("readback"),
        });
    enc.copy_texture_to_buffer(
        wgpu::TexelCopyTextureInfo {
            texture,
            mip_level: 0,
            origin: wgpu::Origin3d {
                x: 0,
                y: 0,
                z: layer,
            },
            aspect: wgpu::TextureAspect::All,
        },
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(padded),
                rows_per_image: Some(h),
            },
        },
        wgpu::Extent3d {
            width: w,
            height: h,
            depth_or_array_layers: 1,
        },
    );
    gpu.queue.submit([enc.finish()]);
    let (tx, rx) = std::sync::mpsc::channel();
    buffer.map_async(wgpu::MapMode::Read, .., move |r| {
        let _ = tx.send(r);
    });
    gpu.wait();
    let mapped = rx
        .recv()
        .map_err(|e| e.to_string())
        .and_then(|r| r.map_err(|e| e.to_string()));
    if let Err(e) = mapped {
        gpu.check_lost()?;
        return Err(GpuError::Readback(e));
    }
    let mut out = Vec::with_capacity((unpadded * h) as usize);
    {
        let view = buffer
            .get_mapped_range(..)
            .map_err(|e| GpuError::Readback(format!("{e:?}")))?;
        for row in 0..h {
            let start = (row * padded) as usize;
            out.extend_from_slice(&view[start..start + unpadded as usize]);
        }
    }
    buffer.unmap();
    Ok(out)
}

/// Read an `Rgba8Unorm`/`Rgba8UnormSrgb` texture as RGBA8.
pub fn read_rgba8(gpu: &Gpu, texture: &wgpu::Texture) -> Result<Vec<u8>, GpuError> {
    read_texture(gpu, texture, 0)
}

/// Read an `Rgba16Float` or `Rgba32Float` texture as linear f32 RGBA.
pub fn read_rgba_f32(gpu: &Gpu, texture: &wgpu::Texture) -> Result<Vec<[f32; 4]>, GpuError> {
    let bytes = read_texture(gpu, texture, 0)?;
    match texture.format() {
        wgpu::TextureFormat::Rgba16Float => Ok(bytes
            .chunks_exact(8)
            .map(|c| {
                let h = |i: usize| half_to_f32(u16::from_le_bytes([c[i], c[i + 1]]));
                [h(0), h(2), h(4), h(6)]
            })
            .collect()),
        wgpu::TextureFormat::Rgba32Float => {
            Ok(bytemuck::cast_slice::<u8, [f32; 4]>(&bytes).to_vec())
        }
        f => Err(GpuError::Readback(format!(
            "read_rgba_f32 does not read {f:?}"
        ))),
    }
}

/// Read an `R32Float` or `R32Uint` texture as raw 32-bit words.
pub fn read_r32(gpu: &Gpu, texture: &wgpu::Texture) -> Result<Vec<u32>, GpuError> {
    let bytes = read_texture(gpu, texture, 0)?;
    Ok(bytemuck::cast_slice::<u8, u32>(&bytes).to_vec())
}

/// IEEE 754 binary16 bits to f32 (the `half` crate).
pub fn half_to_f32(h: u16) -> f32 {
    half::f16::from_bits(h).to_f32()
}

/// Read the first `count` floats of a buffer that has `COPY_SRC` usage.
pub fn read_buffer_f32(
    gpu: &Gpu,
    buffer: &wgpu::Buffer,
    count: usize,
) -> Result<Vec<f32>, GpuError> {
    gpu.scoped(|| read_buffer(gpu, buffer, count))
}

fn read_buffer(gpu: &Gpu, buffer: &wgpu::Buffer, count: usize) -> Result<Vec<f32>, GpuError> {
    let size = (count * 4).div_ceil(4) as u64 * 4;
    let staging = gpu.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("readback.buffer"),
        size,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut enc = gpu
        .device
        .create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("readback.buffer"),
        });
    enc.copy_buffer_to_buffer(buffer, 0, &staging, 0, size);
    gpu.queue.submit([enc.finish()]);
    let (tx, rx) = std::sync::mpsc::channel();
    staging.map_async(wgpu::MapMode::Read, .., move |r| {
        let _ = tx.send(r);
    });
    gpu.wait();
    rx.recv()
        .map_err(|e| GpuError::Readback(e.to_string()))?
        .map_err(|e| GpuError::Readback(e.to_string()))?;
    let out = {
        let view = staging
            .get_mapped_range(..)
            .map_err(|e| GpuError::Readback(format!("{e:?}")))?;
        bytemuck::cast_slice::<u8, f32>(&view)[..count].to_vec()
    };
    staging.unmap();
    Ok(out)
}

#[cfg(test)]
mod tests {
    #[test]
    fn half_conversion() {
        use super::half_to_f32;
        assert_eq!(half_to_f32(0x3c00), 1.0);
        assert_eq!(half_to_f32(0xc000), -2.0);
        assert_eq!(half_to_f32(0x7bff), 65504.0);
        assert!((half_to_f32(0x0001) - 5.960_464_5e-8).abs() < 1e-12);
        assert_eq!(half_to_f32(0x3555), 0.333_251_95);
    }
}
