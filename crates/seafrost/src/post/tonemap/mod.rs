//! Filmic tonemapping from HDR scene colour to display-encoded sRGB.
//!
//! The exposed HDR colour `c · exposure` (with bloom mixed in) goes through a filmic curve,
//! then the sRGB transfer function. Three curves are offered:
//! * **ACES fitted** (default): Narkowicz 2015's fit of the ACES RRT+ODT,
//!   `x(2.51x + 0.03) / (x(2.43x + 0.59) + 0.14)`.
//! * **Hable**: the "Uncharted 2" curve (Hable 2010), exposure bias 2, white point 11.2.
//! * **Reinhard**: the extended operator on luminance (Reinhard et al. 2002), white point 4.
//!
//! [`tonemap_display`] is the CPU twin of `tonemap.wgsl`; a test compares the two.
//!
//! **Formats** ([`TonemapPass`]): the HDR input (and bloom) any colour format sampled as
//! filterable float (`Rgba16Float`, `Rg11b10Ufloat`, …); the output any renderable float colour
//! format that is not sRGB (`Rgba8Unorm`, `Bgra8Unorm`, `Rgba16Float`, …): the pass writes
//! sRGB-encoded values itself. Others are a [`TextureError`].

use crate::gpu::Gpu;
use crate::gpu::formats::{Accepts, Check, TextureError};

/// What [`TonemapPass`] reads: HDR colour through a filtering sampler.
const INPUT: Accepts = Accepts::Float {
    filtered: true,
    srgb: true,
};
/// What it writes: display-encoded values, so not an sRGB format.
const OUTPUT: Accepts = Accepts::Target { srgb: false };

/// Which filmic curve maps HDR scene colour to display.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Tonemapper {
    /// Narkowicz's 2015 fit of the ACES reference rendering transform (RRT+ODT).
    #[default]
    AcesFitted,
    /// Hable's "Uncharted 2" filmic curve, white point 11.2.
    Hable,
    /// Extended Reinhard on luminance, white point 4.
    Reinhard,
}

crate::settings_choice!(Tonemapper {
    AcesFitted = "aces_fitted",
    Hable = "hable",
    Reinhard = "reinhard",
});

pub const WGSL: &str = include_str!("tonemap.wgsl");

fn hable_partial(x: f32) -> f32 {
    let (a, b, c, d, e, f) = (0.15, 0.50, 0.10, 0.20, 0.02, 0.30);
    ((x * (a * x + c * b) + d * e) / (x * (a * x + b) + d * f)) - e / f
}

/// Luma weights (Rec. 709).
pub fn luma(c: [f32; 3]) -> f32 {
    0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]
}

/// The curve alone: exposed linear colour to linear display colour in [0, 1].
pub fn tonemap_linear(rgb: [f32; 3], op: Tonemapper) -> [f32; 3] {
    let c = rgb.map(|v| v.max(0.0));
    match op {
        Tonemapper::AcesFitted => {
            c.map(|x| ((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14)).clamp(0.0, 1.0))
        }
        Tonemapper::Hable => {
            let w = hable_partial(11.2);
            c.map(|x| (hable_partial(x * 2.0) / w).clamp(0.0, 1.0))
        }
        Tonemapper::Reinhard => {
            let l = luma(c);
            if l <= 0.0 {
                return [0.0; 3];
            }
            let ld = l * (1.0 + l / 16.0) / (1.0 + l);
            c.map(|x| (x * ld / l).clamp(0.0, 1.0))
        }
    }
}

/// sRGB transfer function (IEC 61966-2-1), linear to encoded.
pub fn srgb_encode(v: f32) -> f32 {
    if v <= 0.0031308 {
        v * 12.92
    } else {
        1.055 * v.max(0.0).powf(1.0 / 2.4) - 0.055
    }
}

/// sRGB encoded to linear.
pub fn srgb_decode(v: f32) -> f32 {
    if v <= 0.04045 {
        v / 12.92
    } else {
        ((v.max(0.0) + 0.055) / 1.055).powf(2.4)
    }
}

/// Linear HDR colour to display-encoded sRGB in [0, 1]: `srgb(curve(rgb · exposure))`.
pub fn tonemap_display(rgb_linear: [f32; 3], op: Tonemapper, exposure: f32) -> [f32; 3] {
    tonemap_linear(rgb_linear.map(|v| v * exposure), op).map(srgb_encode)
}

/// Keep in sync with `TonemapUniform` in tonemap.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct TonemapUniform {
    pub params: [f32; 4],
    pub params2: [f32; 4],
}

pub(crate) fn op_index(op: Tonemapper) -> f32 {
    match op {
        Tonemapper::AcesFitted => 0.0,
        Tonemapper::Hable => 1.0,
        Tonemapper::Reinhard => 2.0,
    }
}

/// Where the exposure multiplier comes from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Exposure {
    /// A fixed multiplier.
    Fixed(f32),
    /// The first float of the auto-exposure buffer.
    Auto,
}

/// The tonemapping pass: one full-screen triangle.
pub struct TonemapPass {
    format: wgpu::TextureFormat,
    pipeline: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
    uniform: wgpu::Buffer,
    sampler: wgpu::Sampler,
    /// Used when the caller has no exposure buffer / bloom texture.
    default_exposure: wgpu::Buffer,
    black: wgpu::TextureView,
}

impl TonemapPass {
    /// The GPU timing scope name, and the pass's name in its errors.
    pub const NAME: &'static str = crate::frame::names::TONEMAP;

    /// A pass that writes `output_format`: a renderable float colour format, not sRGB (see
    /// the module's formats), else [`TextureError::Format`].
    pub fn new(gpu: &Gpu, output_format: wgpu::TextureFormat) -> Result<Self, TextureError> {
        Check::new(gpu, Self::NAME).format("output", output_format, OUTPUT)?;
        Ok(gpu.scoped(|| Self::build(gpu, output_format)))
    }

    /// [`TonemapPass::new`] for a format known to be accepted (the renderer's own).
    pub(crate) fn build(gpu: &Gpu, output_format: wgpu::TextureFormat) -> Self {
        let d = &gpu.device;
        let module = gpu.shader("post.tonemap", WGSL);
        let tex = |b| wgpu::BindGroupLayoutEntry {
            binding: b,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Texture {
                sample_type: wgpu::TextureSampleType::Float { filterable: true },
                view_dimension: wgpu::TextureViewDimension::D2,
                multisampled: false,
            },
            count: None,
        };
        let layout = d.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("tonemap"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                    count: None,
                },
                tex(1),
                tex(2),
                wgpu::BindGroupLayoutEntry {
                    binding: 3,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 4,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Storage { read_only: true },
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                    count: None,
                },
            ],
        });
        let pl = d.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("tonemap"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let pipeline = crate::gpu::util::fullscreen_pipeline(
            gpu,
            "post.tonemap",
            &pl,
            &module,
            "fs_tonemap",
            output_format,
            None,
        );
        let uniform =
            crate::gpu::util::uniform_buffer(gpu, "tonemap", std::mem::size_of::<TonemapUniform>());
        let sampler = d.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("tonemap"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            address_mode_u: wgpu::AddressMode::ClampToEdge,
            address_mode_v: wgpu::AddressMode::ClampToEdge,
            ..Default::default()
        });
        let default_exposure = d.create_buffer(&wgpu::BufferDescriptor {
            label: Some("tonemap.default_exposure"),
            size: 16,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        gpu.queue
            .write_buffer(&default_exposure, 0, bytemuck::cast_slice(&[1.0f32; 4]));
        let black = crate::gpu::util::solid_texture(
            gpu,
            "black",
            [0, 0, 0, 0],
            wgpu::TextureFormat::Rgba16Float,
        );
        TonemapPass {
            format: output_format,
            pipeline,
            layout,
            uniform,
            sampler,
            default_exposure,
            black,
        }
    }

    /// Tonemap `hdr` into `output`; `bloom` = (view, mix weight, scale of the view's values).
    /// `output` must be of the pass's format, the inputs of a format the module's table
    /// accepts, else [`TextureError`] (and nothing is recorded). Writes the uniform with
    /// `queue.write_buffer`: record at most once per submission.
    #[allow(clippy::too_many_arguments)]
    pub fn record(
        &self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        hdr: &wgpu::TextureView,
        bloom: Option<(&wgpu::TextureView, f32, f32)>,
        exposure: Exposure,
        exposure_buffer: Option<&wgpu::Buffer>,
        op: Tonemapper,
        output: &wgpu::TextureView,
    ) -> Result<(), TextureError> {
        let check = Check::new(gpu, Self::NAME);
        check.input("HDR input", hdr, INPUT)?;
        if let Some((b, _, _)) = bloom {
            check.input("bloom input", b, INPUT)?;
        }
        check.target("output", output, self.format)?;
        gpu.scoped(|| {
            self.encode(
                gpu,
                encoder,
                hdr,
                bloom,
                exposure,
                exposure_buffer,
                op,
                output,
            )
        });
        Ok(())
    }

    /// [`TonemapPass::record`] without the checks, for the renderer's own targets.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn encode(
        &self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        hdr: &wgpu::TextureView,
        bloom: Option<(&wgpu::TextureView, f32, f32)>,
        exposure: Exposure,
        exposure_buffer: Option<&wgpu::Buffer>,
        op: Tonemapper,
        output: &wgpu::TextureView,
    ) {
        let (bloom_view, bloom_k, bloom_scale) = bloom.unwrap_or((&self.black, 0.0, 0.0));
        let (auto, fixed) = match exposure {
            Exposure::Fixed(e) => (0.0, e),
            Exposure::Auto => (1.0, 1.0),
        };
        let u = TonemapUniform {
            params: [op_index(op), bloom_k, auto, fixed],
            params2: [bloom_scale, 0.0, 0.0, 0.0],
        };
        gpu.queue
            .write_buffer(&self.uniform, 0, bytemuck::bytes_of(&u));
        let exp_buf = exposure_buffer.unwrap_or(&self.default_exposure);
        let bg = gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("tonemap"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: self.uniform.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(hdr),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::TextureView(bloom_view),
                },
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: wgpu::BindingResource::Sampler(&self.sampler),
                },
                wgpu::BindGroupEntry {
                    binding: 4,
                    resource: exp_buf.as_entire_binding(),
                },
            ],
        });
        crate::gpu::util::fullscreen_pass(encoder, "post.tonemap", output, &self.pipeline, &bg);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn curves_are_monotonic_and_bounded() {
        for op in [
            Tonemapper::AcesFitted,
            Tonemapper::Hable,
            Tonemapper::Reinhard,
        ] {
            let mut prev = -1.0;
            for i in 0..1000 {
                let x = i as f32 * 0.02;
                let y = tonemap_linear([x; 3], op)[0];
                assert!((0.0..=1.0).contains(&y), "{op:?} {x} -> {y}");
                assert!(y >= prev - 1e-6, "{op:?} not monotonic at {x}");
                prev = y;
            }
            // Black stays black (Hable's rational curve is 0 at 0 up to float rounding).
            assert!(
                tonemap_linear([0.0; 3], op).iter().all(|v| v.abs() < 1e-6),
                "{op:?}"
            );
        }
    }

    #[test]
    fn srgb_round_trip() {
        for i in 0..=100 {
            let v = i as f32 / 100.0;
            assert!((srgb_decode(srgb_encode(v)) - v).abs() < 1e-5);
        }
    }
}
