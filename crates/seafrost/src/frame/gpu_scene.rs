//! The scene uploaded to the GPU: vertex/index buffers, material bind groups, skinning.

use super::uniforms::{MaterialUniform, UNIFORM_STRIDE};
use crate::gpu::Gpu;
use crate::gpu::util;
use crate::scene::{Blend, MeshData, Scene, ShadingModel};
use wgpu::util::DeviceExt;

/// Interleaved vertex: position, normal, uv, tangent (48 bytes).
pub const VERTEX_FLOATS: usize = 12;
pub const VERTEX_STRIDE: u64 = (VERTEX_FLOATS * 4) as u64;

pub struct GpuMesh {
    pub vertices: wgpu::Buffer,
    pub indices: wgpu::Buffer,
    pub index_count: u32,
    pub vertex_count: u32,
    /// Bounding sphere in object space (bind pose for skinned meshes, padded).
    pub center: glam::Vec3,
    pub radius: f32,
    /// For skinned meshes: joint ids (2 words/vertex) and weights.
    pub skin_inputs: Option<(wgpu::Buffer, wgpu::Buffer)>,
}

/// Per skinned object: skinned vertices for this frame and the previous one.
pub struct SkinnedInstance {
    pub object: usize,
    pub current: wgpu::Buffer,
    pub previous: wgpu::Buffer,
    pub joints_current: wgpu::Buffer,
    pub joints_previous: wgpu::Buffer,
    pub bind_current: wgpu::BindGroup,
    pub bind_previous: wgpu::BindGroup,
    pub joint_count: usize,
}

pub struct GpuMaterial {
    pub bind_group: wgpu::BindGroup,
    pub double_sided: bool,
    pub model: ShadingModel,
    pub blend: Blend,
}

pub fn interleave(m: &MeshData) -> Vec<f32> {
    let mut v = Vec::with_capacity(m.positions.len() * VERTEX_FLOATS);
    for i in 0..m.positions.len() {
        v.extend_from_slice(&m.positions[i]);
        v.extend_from_slice(&m.normals[i]);
        v.extend_from_slice(&m.uvs[i]);
        v.extend_from_slice(&m.tangents[i]);
    }
    v
}

/// Refuse, before anything is created, a mesh whose vertex or index buffer is over the
/// device's `max_buffer_size` (wgpu would panic in `create_buffer_init`). The scene's own
/// limits ([`crate::limits::MAX_MESH_VERTICES`]) keep meshes under the 256 MiB every device
/// allows; this catches a device that allows less.
pub fn check_buffers(gpu: &Gpu, meshes: &[MeshData]) -> Result<(), String> {
    let max = gpu.limits.max_buffer_size;
    for m in meshes {
        let vb = m.positions.len() as u64 * VERTEX_STRIDE;
        let ib = m.indices.len() as u64 * 4;
        if vb.max(ib) > max {
            return Err(format!(
                "mesh '{}' needs a {} buffer, over this device's limit of {}",
                m.name,
                crate::limits::bytes(vb.max(ib)),
                crate::limits::bytes(max)
            ));
        }
    }
    Ok(())
}

pub fn upload_mesh(gpu: &Gpu, m: &MeshData) -> GpuMesh {
    let d = &gpu.device;
    let data = interleave(m);
    let vertices = d.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some(&m.name),
        contents: bytemuck::cast_slice(&data),
        usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::STORAGE,
    });
    let indices = d.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some(&m.name),
        contents: bytemuck::cast_slice(&m.indices),
        usage: wgpu::BufferUsages::INDEX,
    });
    let b = m.bounds();
    let skin_inputs = match (&m.joints, &m.weights) {
        (Some(j), Some(w)) => {
            let ids: Vec<u32> = j
                .iter()
                .flat_map(|j| {
                    [
                        j[0] as u32 | (j[1] as u32) << 16,
                        j[2] as u32 | (j[3] as u32) << 16,
                    ]
                })
                .collect();
            let ib = d.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("skin.joint_ids"),
                contents: bytemuck::cast_slice(&ids),
                usage: wgpu::BufferUsages::STORAGE,
            });
            let wb = d.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("skin.weights"),
                contents: bytemuck::cast_slice(w),
                usage: wgpu::BufferUsages::STORAGE,
            });
            Some((ib, wb))
        }
        _ => None,
    };
    // Skinned meshes move away from the bind pose: pad their bounds generously.
    let pad = if skin_inputs.is_some() { 2.0 } else { 1.0 };
    GpuMesh {
        vertices,
        indices,
        index_count: m.indices.len() as u32,
        vertex_count: m.positions.len() as u32,
        center: b.center(),
        radius: b.radius() * pad,
        skin_inputs,
    }
}

pub fn upload_texture(gpu: &Gpu, t: &crate::scene::TextureData) -> wgpu::TextureView {
    let format = if t.srgb {
        wgpu::TextureFormat::Rgba8UnormSrgb
    } else {
        wgpu::TextureFormat::Rgba8Unorm
    };
    // Full mip chain, box-filtered on the CPU (in the stored encoding; adequate for albedo).
    let mips = 32 - t.width.max(t.height).leading_zeros();
    let tex = gpu.device.create_texture(&wgpu::TextureDescriptor {
        label: Some(&t.name),
        size: wgpu::Extent3d {
            width: t.width,
            height: t.height,
            depth_or_array_layers: 1,
        },
        mip_level_count: mips,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    let (mut w, mut h) = (t.width, t.height);
    let mut level = t.rgba8.clone();
    for mip in 0..mips {
        gpu.queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture: &tex,
                mip_level: mip,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            &level,
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(w * 4),
                rows_per_image: Some(h),
            },
            wgpu::Extent3d {
                width: w,
                height: h,
                depth_or_array_layers: 1,
            },
        );
        if mip + 1 == mips {
            break;
        }
        let (nw, nh) = ((w / 2).max(1), (h / 2).max(1));
        let mut next = vec![0u8; (nw * nh * 4) as usize];
        for y in 0..nh {
            for x in 0..nw {
                for c in 0..4 {
                    let mut s = 0u32;
                    for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                        let sx = (x * 2 + dx).min(w - 1);
                        let sy = (y * 2 + dy).min(h - 1);
                        s += level[((sy * w + sx) * 4 + c) as usize] as u32;
                    }
                    next[((y * nw + x) * 4 + c) as usize] = ((s + 2) / 4) as u8;
                }
            }
        }
        level = next;
        w = nw;
        h = nh;
    }
    tex.create_view(&wgpu::TextureViewDescriptor::default())
}

pub fn material_uniform(m: &crate::scene::Material) -> MaterialUniform {
    let model = match m.model {
        ShadingModel::BlinnPhong => 0.0,
        ShadingModel::Ggx => 1.0,
        ShadingModel::Foliage => 2.0,
    };
    let [r, g, b, a] = m.base_color;
    let blend = match m.blend {
        Blend::Opaque => 0.0,
        Blend::Mask => 1.0,
        Blend::Alpha => 2.0,
        Blend::Additive => 3.0,
    };
    MaterialUniform {
        base_color: [r, g, b, a * m.opacity],
        emissive: [m.emissive[0], m.emissive[1], m.emissive[2], model],
        params: [m.roughness, m.metallic, m.f0, m.normal_scale],
        params2: [
            m.translucency,
            m.wrap,
            if m.normal_texture.is_some() { 1.0 } else { 0.0 },
            if m.blend == Blend::Mask {
                m.alpha_cutoff
            } else {
                0.0
            },
        ],
        params3: [blend, 0.0, 0.0, 0.0],
    }
}

/// Upload all materials; returns their bind groups.
pub fn upload_materials(
    gpu: &Gpu,
    scene: &Scene,
    extra: &[crate::scene::Material],
    layout: &wgpu::BindGroupLayout,
    sampler: &wgpu::Sampler,
) -> Vec<GpuMaterial> {
    let textures: Vec<wgpu::TextureView> = scene
        .textures
        .iter()
        .map(|t| upload_texture(gpu, t))
        .collect();
    let white = util::solid_texture(
        gpu,
        "white",
        [255, 255, 255, 255],
        wgpu::TextureFormat::Rgba8UnormSrgb,
    );
    let flat = util::solid_texture(
        gpu,
        "flat_normal",
        [128, 128, 255, 255],
        wgpu::TextureFormat::Rgba8Unorm,
    );
    scene
        .materials
        .iter()
        .chain(extra)
        .map(|m| {
            let u = material_uniform(m);
            let buf = gpu
                .device
                .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some(&m.name),
                    contents: bytemuck::bytes_of(&u),
                    // Read-only storage: see `material` in scene.wgsl.
                    usage: wgpu::BufferUsages::STORAGE,
                });
            let base = m.base_color_texture.map(|i| &textures[i]).unwrap_or(&white);
            let normal = m.normal_texture.map(|i| &textures[i]).unwrap_or(&flat);
            let bind_group = gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some(&m.name),
                layout,
                entries: &[
                    wgpu::BindGroupEntry {
                        binding: 0,
                        resource: buf.as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: wgpu::BindingResource::TextureView(base),
                    },
                    wgpu::BindGroupEntry {
                        binding: 2,
                        resource: wgpu::BindingResource::TextureView(normal),
                    },
                    wgpu::BindGroupEntry {
                        binding: 3,
                        resource: wgpu::BindingResource::Sampler(sampler),
                    },
                ],
            });
            GpuMaterial {
                bind_group,
                double_sided: m.double_sided,
                model: m.model,
                blend: m.blend,
            }
        })
        .collect()
}

/// A dynamic-offset array of `count` records of [`UNIFORM_STRIDE`] bytes: a uniform buffer
/// ([`UniformArray::new`]) or a read-only storage buffer ([`UniformArray::storage`]).
pub struct UniformArray {
    pub buffer: wgpu::Buffer,
    pub capacity: usize,
    staging: Vec<u8>,
}

impl UniformArray {
    pub fn new(gpu: &Gpu, label: &str, capacity: usize) -> Self {
        Self::with_usage(gpu, label, capacity, wgpu::BufferUsages::UNIFORM)
    }
    /// The records in a storage buffer (bound read-only, with a dynamic offset).
    pub fn storage(gpu: &Gpu, label: &str, capacity: usize) -> Self {
        Self::with_usage(gpu, label, capacity, wgpu::BufferUsages::STORAGE)
    }
    fn with_usage(gpu: &Gpu, label: &str, capacity: usize, usage: wgpu::BufferUsages) -> Self {
        let capacity = capacity.max(1);
        let buffer = gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size: capacity as u64 * UNIFORM_STRIDE,
            usage: usage | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        UniformArray {
            buffer,
            capacity,
            staging: vec![0; capacity * UNIFORM_STRIDE as usize],
        }
    }
    pub fn set<T: bytemuck::Pod>(&mut self, i: usize, v: &T) {
        let o = i * UNIFORM_STRIDE as usize;
        let b = bytemuck::bytes_of(v);
        self.staging[o..o + b.len()].copy_from_slice(b);
    }
    pub fn upload(&self, gpu: &Gpu, count: usize) {
        let n = count.min(self.capacity) * UNIFORM_STRIDE as usize;
        if n > 0 {
            gpu.queue.write_buffer(&self.buffer, 0, &self.staging[..n]);
        }
    }
    pub fn offset(i: usize) -> u32 {
        (i as u64 * UNIFORM_STRIDE) as u32
    }
}
