//! The GPU grading pass: one full-screen triangle that runs every step of a [`Look`] (the
//! sharpening reads its 3×3 neighbourhood with `textureLoad`, so it needs no extra pass).

use super::{Cube, Look};
use crate::gpu::Gpu;
use crate::gpu::formats::{Accepts, Check, TextureError};
use std::sync::Arc;

/// The uniform block of `grade.wgsl`. Keep in sync with grade.wgsl (`struct Grade`).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct GradeUniforms {
    pub selective_color: [f32; 4],
    pub selective_cmyk: [f32; 4],
    pub photo_color: [f32; 4],
    pub lut_min: [f32; 4],
    pub lut_max: [f32; 4],
    pub shaper_min: [f32; 4],
    pub shaper_max: [f32; 4],
    pub flags: u32,
    pub frame: u32,
    pub seed: u32,
    pub lut_size: u32,
    pub shaper_size: u32,
    pub shaper_width: u32,
    /// The graded region's size; the sharpening's clamp-to-edge uses it.
    pub size_x: u32,
    pub size_y: u32,
    pub sharpen: f32,
    pub in_black: f32,
    pub in_white: f32,
    pub inv_gamma: f32,
    pub out_black: f32,
    pub out_white: f32,
    pub brightness: f32,
    pub contrast: f32,
    pub saturation: f32,
    pub photo_density: f32,
    pub grain_amount: f32,
    pub grain_luma: f32,
    pub lut_mix: f32,
    pub _pad: [f32; 3],
}

/// Flags of [`GradeUniforms::flags`]; the same constants are in grade.wgsl.
pub mod flags {
    pub const SHARPEN: u32 = 1;
    pub const LEVELS: u32 = 2;
    pub const GAMMA: u32 = 4;
    pub const BRIGHTNESS: u32 = 8;
    pub const CONTRAST: u32 = 16;
    pub const SATURATION: u32 = 32;
    pub const SELECTIVE: u32 = 64;
    pub const PHOTO: u32 = 128;
    pub const LUT: u32 = 256;
    pub const LUT3D: u32 = 512;
    pub const SHAPER: u32 = 1024;
    pub const GRAIN: u32 = 2048;
    pub const SRGB_OUT: u32 = 4096;
}

/// Width of the 2D texture that holds a 1D shaper (rows wrap).
const SHAPER_ROW: usize = 4096;
/// 3D LUTs up to this size are stored as f32, larger ones as f16 (a 256³ table is 128 MiB
/// as f16; f16 is exact to 1/2048 near 1, well under an 8-bit step).
const LUT_F32_MAX: usize = 65;

fn v4(v: [f32; 3], w: f32) -> [f32; 4] {
    [v[0], v[1], v[2], w]
}

impl GradeUniforms {
    /// The uniforms for `look` at `frame`, graded region `size`. `srgb_out`: the target
    /// is an sRGB format (the shader then writes linear values that it encodes back).
    pub fn from_look(look: &Look, frame: u32, size: (u32, u32), srgb_out: bool) -> GradeUniforms {
        use flags::*;
        let mut f = 0;
        let set = |f: &mut u32, bit: u32, on: bool| {
            if on {
                *f |= bit;
            }
        };
        let l = &look.levels;
        let inv_gamma = 1.0 / l.gamma;
        set(&mut f, SHARPEN, !look.sharpen.is_identity());
        set(&mut f, LEVELS, !l.is_identity());
        set(&mut f, GAMMA, inv_gamma != 1.0);
        set(&mut f, BRIGHTNESS, look.adjust.brightness != 1.0);
        set(&mut f, CONTRAST, look.adjust.contrast != 1.0);
        set(&mut f, SATURATION, look.adjust.saturation != 1.0);
        set(&mut f, SELECTIVE, !look.selective.is_identity());
        set(&mut f, PHOTO, !look.photo_filter.is_identity());
        set(&mut f, GRAIN, !look.grain.is_identity());
        set(&mut f, SRGB_OUT, srgb_out);
        let mut u = GradeUniforms {
            selective_color: v4(look.selective.color, 0.0),
            selective_cmyk: look.selective.cmyk,
            photo_color: v4(look.photo_filter.color, 0.0),
            lut_min: [0.0; 4],
            lut_max: [1.0; 4],
            shaper_min: [0.0; 4],
            shaper_max: [1.0; 4],
            flags: 0,
            frame,
            seed: look.grain.seed,
            lut_size: 2,
            shaper_size: 2,
            shaper_width: 1,
            size_x: size.0.max(1),
            size_y: size.1.max(1),
            sharpen: look.sharpen.amount,
            in_black: l.in_black,
            in_white: l.in_white,
            inv_gamma,
            out_black: l.out_black,
            out_white: l.out_white,
            brightness: look.adjust.brightness,
            contrast: look.adjust.contrast,
            saturation: look.adjust.saturation,
            photo_density: look.photo_filter.density,
            grain_amount: look.grain.amount,
            grain_luma: look.grain.luma_weight,
            lut_mix: 0.0,
            _pad: [0.0; 3],
        };
        if let Some((cube, mix)) = look.lut_cube() {
            f |= LUT;
            u.lut_mix = mix;
            if let Some(t) = &cube.lut3d {
                f |= LUT3D;
                u.lut_size = t.size as u32;
                u.lut_min = v4(t.domain_min, 0.0);
                u.lut_max = v4(t.domain_max, 1.0);
            }
            if let Some(s) = &cube.shaper {
                f |= SHAPER;
                u.shaper_size = s.size as u32;
                u.shaper_width = s.size.min(SHAPER_ROW) as u32;
                u.shaper_min = v4(s.domain_min, 0.0);
                u.shaper_max = v4(s.domain_max, 1.0);
            }
        }
        u.flags = f;
        u
    }
}

/// The grading pass. Pipelines, layouts and the uniform buffer are created once; the LUT
/// textures when the look's LUT changes; a bind group per input view (a few are cached).
pub struct GradePass {
    output_format: wgpu::TextureFormat,
    pipeline: wgpu::RenderPipeline,
    input_layout: wgpu::BindGroupLayout,
    look_layout: wgpu::BindGroupLayout,
    uniforms: wgpu::Buffer,
    look_group: wgpu::BindGroup,
    lut: Option<Arc<Cube>>,
    lut_ok: bool,
    inputs: Vec<(wgpu::TextureView, wgpu::BindGroup)>,
}

const INPUT_CACHE: usize = 4;

fn texture_entry(binding: u32, dim: wgpu::TextureViewDimension) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::FRAGMENT,
        ty: wgpu::BindingType::Texture {
            sample_type: wgpu::TextureSampleType::Float { filterable: false },
            view_dimension: dim,
            multisampled: false,
        },
        count: None,
    }
}

impl GradePass {
    /// The GPU timing scope name, as `seafrost bench` prints it.
    pub const TIMING_SCOPE: &'static str = crate::frame::names::GRADE;

    /// What the pass reads: display-referred values with `textureLoad`, so any colour format
    /// read as float that is not sRGB (`Rgba16Float`, `Rgba8Unorm`, `Rgba32Float`, …).
    pub(crate) const INPUT: Accepts = Accepts::Float {
        filtered: false,
        srgb: false,
    };
    /// What it writes: any renderable float colour format, sRGB ones too.
    pub(crate) const OUTPUT: Accepts = Accepts::Target { srgb: true };

    /// Create the pass for targets of `output_format` (any renderable float colour format; for
    /// an sRGB format the shader hands linear values to the hardware's encoding), else
    /// [`TextureError::Format`].
    pub fn new(gpu: &Gpu, output_format: wgpu::TextureFormat) -> Result<Self, TextureError> {
        Check::new(gpu, Self::TIMING_SCOPE).format("output", output_format, Self::OUTPUT)?;
        Ok(gpu.scoped(|| Self::build(gpu, output_format)))
    }

    /// [`GradePass::new`] for a format known to be accepted (the renderer's own).
    pub(crate) fn build(gpu: &Gpu, output_format: wgpu::TextureFormat) -> Self {
        let device = &gpu.device;
        let module = gpu.shader("post.grade", super::WGSL);
        let look_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("post.grade look"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Buffer {
                        // Read-only storage: see `g` in grade.wgsl.
                        ty: wgpu::BufferBindingType::Storage { read_only: true },
                        has_dynamic_offset: false,
                        min_binding_size: wgpu::BufferSize::new(
                            std::mem::size_of::<GradeUniforms>() as u64,
                        ),
                    },
                    count: None,
                },
                texture_entry(1, wgpu::TextureViewDimension::D3),
                texture_entry(2, wgpu::TextureViewDimension::D2),
            ],
        });
        let input_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("post.grade input"),
            entries: &[texture_entry(0, wgpu::TextureViewDimension::D2)],
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("post.grade"),
            bind_group_layouts: &[Some(&look_layout), Some(&input_layout)],
            immediate_size: 0,
        });
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("post.grade"),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_fullscreen"),
                compilation_options: Default::default(),
                buffers: &[],
            },
            primitive: wgpu::PrimitiveState::default(),
            depth_stencil: None,
            multisample: wgpu::MultisampleState::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs_main"),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format: output_format,
                    blend: None,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        });
        let uniforms = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("post.grade uniforms"),
            size: std::mem::size_of::<GradeUniforms>() as u64,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let look_group = Self::make_look_group(gpu, &look_layout, &uniforms, None);
        GradePass {
            output_format,
            pipeline,
            input_layout,
            look_layout,
            uniforms,
            look_group,
            lut: None,
            lut_ok: true,
            inputs: Vec::new(),
        }
    }

    /// The format the pass writes.
    pub fn output_format(&self) -> wgpu::TextureFormat {
        self.output_format
    }

    fn make_look_group(
        gpu: &Gpu,
        layout: &wgpu::BindGroupLayout,
        uniforms: &wgpu::Buffer,
        cube: Option<&Cube>,
    ) -> wgpu::BindGroup {
        let (lut3d, shaper) = upload_lut(gpu, cube);
        let v3 = lut3d.create_view(&wgpu::TextureViewDescriptor {
            dimension: Some(wgpu::TextureViewDimension::D3),
            ..Default::default()
        });
        let v1 = shaper.create_view(&wgpu::TextureViewDescriptor::default());
        gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("post.grade look"),
            layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: uniforms.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(&v3),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::TextureView(&v1),
                },
            ],
        })
    }

    fn input_group(&mut self, gpu: &Gpu, input: &wgpu::TextureView) -> wgpu::BindGroup {
        if let Some((_, g)) = self.inputs.iter().find(|(v, _)| v == input) {
            return g.clone();
        }
        let g = gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("post.grade input"),
            layout: &self.input_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::TextureView(input),
            }],
        });
        if self.inputs.len() == INPUT_CACHE {
            self.inputs.remove(0);
        }
        self.inputs.push((input.clone(), g.clone()));
        g
    }

    /// Records the grading of `input` (display-referred values, Rgba16Float or Rgba8Unorm —
    /// any non-sRGB format read as float — read with `textureLoad`) into `output` (of the
    /// pass's format), over the region (0, 0)–`size`; pixels of `output` outside it are left
    /// as they were. Returns false, recording nothing, when the look is the identity, so the
    /// caller keeps `input`; [`TextureError`] (recording nothing) for a texture it cannot use.
    ///
    /// The uniforms are written with `queue.write_buffer`, so record at most once per pass
    /// object per queue submission. The look should be valid ([`Look::validate`]).
    #[allow(clippy::too_many_arguments)]
    pub fn record(
        &mut self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        input: &wgpu::TextureView,
        output: &wgpu::TextureView,
        size: (u32, u32),
        look: &Look,
        frame_index: u32,
    ) -> Result<bool, TextureError> {
        self.record_timed(gpu, encoder, input, output, size, look, frame_index, None)
    }

    /// [`GradePass::record`] with timestamp writes at the start and end of the render pass.
    #[allow(clippy::too_many_arguments)]
    pub fn record_timed(
        &mut self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        input: &wgpu::TextureView,
        output: &wgpu::TextureView,
        size: (u32, u32),
        look: &Look,
        frame_index: u32,
        timestamp_writes: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) -> Result<bool, TextureError> {
        let check = Check::new(gpu, Self::TIMING_SCOPE);
        check.input("input", input, Self::INPUT)?;
        check.target("output", output, self.output_format)?;
        Ok(gpu.scoped(|| {
            self.encode(
                gpu,
                encoder,
                input,
                output,
                size,
                look,
                frame_index,
                timestamp_writes,
            )
        }))
    }

    /// [`GradePass::record_timed`] without the checks, for the renderer's own targets.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn encode(
        &mut self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        input: &wgpu::TextureView,
        output: &wgpu::TextureView,
        size: (u32, u32),
        look: &Look,
        frame_index: u32,
        timestamp_writes: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) -> bool {
        if look.is_identity() {
            return false;
        }
        let cube = look.lut_cube().map(|(c, _)| c.clone());
        let changed = match (&self.lut, &cube) {
            (None, None) => false,
            (Some(a), Some(b)) => !Arc::ptr_eq(a, b),
            _ => true,
        };
        if changed {
            // A malformed cube built in code (the parser never makes one) is left out, not
            // uploaded short.
            self.lut_ok = match cube.as_deref().map(Cube::validate) {
                Some(Err(e)) => {
                    log::warn!("post.grade: the look's LUT is ignored: {e}");
                    false
                }
                _ => true,
            };
            let upload = cube.as_deref().filter(|_| self.lut_ok);
            self.look_group = Self::make_look_group(gpu, &self.look_layout, &self.uniforms, upload);
            self.lut = cube;
        }
        let out = output.texture().size();
        let w = size.0.min(out.width);
        let h = size.1.min(out.height);
        if w == 0 || h == 0 {
            return false;
        }
        let mut u =
            GradeUniforms::from_look(look, frame_index, (w, h), self.output_format.is_srgb());
        if !self.lut_ok {
            u.flags &= !(flags::LUT | flags::LUT3D | flags::SHAPER);
        }
        gpu.queue
            .write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&u));
        let input_group = self.input_group(gpu, input);
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some(Self::TIMING_SCOPE),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: output,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Load,
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: None,
            timestamp_writes,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_viewport(0.0, 0.0, w as f32, h as f32, 0.0, 1.0);
        pass.set_scissor_rect(0, 0, w, h);
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &self.look_group, &[]);
        pass.set_bind_group(1, &input_group, &[]);
        pass.draw(0..3, 0..1);
        true
    }
}

/// Upload a cube's tables (or 1-texel placeholders).
fn upload_lut(gpu: &Gpu, cube: Option<&Cube>) -> (wgpu::Texture, wgpu::Texture) {
    let lut3d = cube.and_then(|c| c.lut3d.as_ref());
    let shaper = cube.and_then(|c| c.shaper.as_ref());
    let (n, table): (usize, Vec<[f32; 3]>) = match lut3d {
        Some(l) => (l.size, l.table.clone()),
        None => (1, vec![[0.0; 3]]),
    };
    let half = n > LUT_F32_MAX;
    let format = if half {
        wgpu::TextureFormat::Rgba16Float
    } else {
        wgpu::TextureFormat::Rgba32Float
    };
    let bytes: Vec<u8> = if half {
        table
            .iter()
            .flat_map(|v| [v[0], v[1], v[2], 1.0])
            .flat_map(|x| crate::gpu::util::f32_to_half(x).to_le_bytes())
            .collect()
    } else {
        table
            .iter()
            .flat_map(|v| [v[0], v[1], v[2], 1.0])
            .flat_map(f32::to_le_bytes)
            .collect()
    };
    let bpp = if half { 8 } else { 16 };
    let n = n as u32;
    let tex3 = gpu.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("post.grade lut3d"),
        size: wgpu::Extent3d {
            width: n,
            height: n,
            depth_or_array_layers: n,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D3,
        format,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    gpu.queue.write_texture(
        tex3.as_image_copy(),
        &bytes,
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(n * bpp),
            rows_per_image: Some(n),
        },
        wgpu::Extent3d {
            width: n,
            height: n,
            depth_or_array_layers: n,
        },
    );
    let (len, mut table): (usize, Vec<[f32; 3]>) = match shaper {
        Some(s) => (s.size, s.table.clone()),
        None => (1, vec![[0.0; 3]]),
    };
    let width = len.min(SHAPER_ROW);
    let rows = len.div_ceil(width);
    table.resize(width * rows, [0.0; 3]);
    let bytes: Vec<u8> = table
        .iter()
        .flat_map(|v| [v[0], v[1], v[2], 1.0])
        .flat_map(f32::to_le_bytes)
        .collect();
    let tex1 = gpu.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("post.grade shaper"),
        size: wgpu::Extent3d {
            width: width as u32,
            height: rows as u32,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba32Float,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    gpu.queue.write_texture(
        tex1.as_image_copy(),
        &bytes,
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(width as u32 * 16),
            rows_per_image: Some(rows as u32),
        },
        wgpu::Extent3d {
            width: width as u32,
            height: rows as u32,
            depth_or_array_layers: 1,
        },
    );
    (tex3, tex1)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The WGSL struct's size and offsets, as naga lays the composed shader out. (A mirror
    /// smaller than the WGSL block also fails pipeline creation, through the layout's
    /// `min_binding_size`; tests/render/shaders.rs validates the shader itself.) WGSL `pad0`/`pad1`
    /// hold the region size, which the shader does not read.
    #[test]
    fn uniform_size_matches_wgsl() {
        use crate::shaders::{check_layout, compose_module, rust_layout};
        let m = compose_module("post.grade", super::super::WGSL).unwrap();
        let rust = rust_layout!(GradeUniforms {
            selective_color,
            selective_cmyk,
            photo_color,
            lut_min,
            lut_max,
            shaper_min,
            shaper_max,
            flags,
            frame,
            seed,
            lut_size,
            shaper_size,
            shaper_width,
            pad0 = size_x,
            pad1 = size_y,
            sharpen,
            in_black,
            in_white,
            inv_gamma,
            out_black,
            out_white,
            brightness,
            contrast,
            saturation,
            photo_density,
            grain_amount,
            grain_luma,
            lut_mix,
            pad2 = _pad,
            pad3 = _pad + 4,
            pad4 = _pad + 8,
        });
        if let Err(e) = check_layout(&m, "Grade", rust) {
            panic!("{e}");
        }
        assert_eq!(std::mem::size_of::<GradeUniforms>() % 16, 0);
    }

    #[test]
    fn half_rounding() {
        use crate::gpu::readback::half_to_f32;
        for v in [
            0.0f32,
            1.0,
            0.5,
            0.333_333,
            1e-5,
            65504.0,
            -2.0,
            0.999_9,
            1.0 / 3.0,
        ] {
            let h = half_to_f32(crate::gpu::util::f32_to_half(v));
            assert!((h - v).abs() <= v.abs() / 2048.0 + 6e-8, "{v} -> {h}");
        }
        assert_eq!(crate::gpu::util::f32_to_half(1.0), 0x3c00);
    }
}
