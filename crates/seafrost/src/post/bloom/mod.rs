//! Bloom: a mip chain of the HDR image, downsampled with a 13-tap filter and upsampled with a
//! 3×3 tent, as in Jimenez 2014 ("Next Generation Post Processing in Call of Duty: Advanced
//! Warfare"). The result is mixed into the scene by the tonemapper:
//! `c' = lerp(c, bloom, intensity)`, which conserves energy (no threshold, so nothing pops).
//!
//! **Formats** ([`Bloom::record`]): the HDR input any colour format sampled as filterable
//! float (`Rgba16Float`, `Rg11b10Ufloat`, …), of the size the chain was made for; its own mip
//! chain is `Rgba16Float`. Others are a [`TextureError`].

use crate::gpu::Gpu;
use crate::gpu::formats::{Accepts, Check, TextureError};
use crate::gpu::util;

crate::settings_struct! {
    /// `[render.bloom]`.
    #[derive(Clone, Debug, PartialEq)]
    pub struct BloomSettings in "bloom" {
        pub enabled: bool = true => "enabled";
        /// Amount of the blurred image added back, 0..=1.
        pub intensity: f32 = 0.04 => "intensity", range(0.0, 1.0);
        /// Blur radius as a fraction of the image height per mip, 0.1..=2.
        pub radius: f32 = 1.0 => "radius", range(0.1, 2.0);
    }
}

/// The viewer's section (`seafrost view`), drawn from the schema.
impl crate::schema::Panel for BloomSettings {
    const TITLE: &'static str = "Bloom";
    const ROWS: &'static [crate::schema::Row] = &[
        crate::schema::Row::Keys(&["enabled"]),
        crate::schema::Row::When {
            key: "enabled",
            on: true,
            rows: &[crate::schema::Row::Keys(&["intensity", "radius"])],
        },
    ];
}

pub const WGSL: &str = include_str!("bloom.wgsl");
const MAX_LEVELS: u32 = 6;

pub struct Bloom {
    /// The full-resolution size the chain was made for.
    size: (u32, u32),
    texture: wgpu::Texture,
    views: Vec<wgpu::TextureView>,
    sizes: Vec<(u32, u32)>,
    down: wgpu::RenderPipeline,
    up: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
    params: Vec<wgpu::Buffer>,
}

impl Bloom {
    /// The mip chain for a full-resolution image of `size`.
    pub fn new(gpu: &Gpu, size: (u32, u32)) -> Bloom {
        gpu.scoped(|| Self::build(gpu, size))
    }

    fn build(gpu: &Gpu, (w, h): (u32, u32)) -> Bloom {
        let d = &gpu.device;
        let (bw, bh) = ((w / 2).max(1), (h / 2).max(1));
        let levels = (32 - bw.min(bh).leading_zeros()).clamp(1, MAX_LEVELS);
        let texture = d.create_texture(&wgpu::TextureDescriptor {
            label: Some("post.bloom"),
            size: wgpu::Extent3d {
                width: bw,
                height: bh,
                depth_or_array_layers: 1,
            },
            mip_level_count: levels,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::Rgba16Float,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        });
        let views = (0..levels)
            .map(|m| {
                texture.create_view(&wgpu::TextureViewDescriptor {
                    base_mip_level: m,
                    mip_level_count: Some(1),
                    ..Default::default()
                })
            })
            .collect();
        let sizes = (0..levels)
            .map(|m| ((bw >> m).max(1), (bh >> m).max(1)))
            .collect();
        let module = gpu.shader("post.bloom", WGSL);
        let fs = wgpu::ShaderStages::FRAGMENT;
        let layout = d.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("bloom"),
            entries: &[
                util::layout::texture(0, fs, wgpu::TextureViewDimension::D2, true),
                util::layout::sampler(1, fs, wgpu::SamplerBindingType::Filtering),
                util::layout::uniform(2, fs, false),
            ],
        });
        let pl = d.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("bloom"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let f = wgpu::TextureFormat::Rgba16Float;
        let down =
            util::fullscreen_pipeline(gpu, "post.bloom.down", &pl, &module, "fs_down", f, None);
        let add = wgpu::BlendState {
            color: wgpu::BlendComponent {
                src_factor: wgpu::BlendFactor::One,
                dst_factor: wgpu::BlendFactor::One,
                operation: wgpu::BlendOperation::Add,
            },
            alpha: wgpu::BlendComponent::REPLACE,
        };
        let up =
            util::fullscreen_pipeline(gpu, "post.bloom.up", &pl, &module, "fs_up", f, Some(add));
        let sampler = d.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("bloom"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let params = (0..levels * 2)
            .map(|_| util::uniform_buffer(gpu, "bloom.params", 16))
            .collect();
        Bloom {
            size: (w, h),
            texture,
            views,
            sizes,
            down,
            up,
            layout,
            sampler,
            params,
        }
    }

    /// Number of render passes recorded per frame.
    pub fn passes(&self) -> u32 {
        self.views.len() as u32 * 2 - 1
    }

    /// The bloom texture's mip `i` view.
    pub fn view(&self, i: usize) -> &wgpu::TextureView {
        &self.views[i]
    }

    /// Record the chain from `hdr` (of the size given to [`Bloom::new`]); returns the index of
    /// the result view (mip 0), whose value is the sum of all levels (divide by
    /// [`Bloom::levels`] for their average), or [`TextureError`] (recording nothing).
    pub fn record(
        &self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        hdr: &wgpu::TextureView,
        radius: f32,
    ) -> Result<usize, TextureError> {
        let check = Check::new(gpu, crate::frame::names::BLOOM);
        let input = Accepts::Float {
            filtered: true,
            srgb: true,
        };
        check.input("HDR input", hdr, input)?;
        check.size("HDR input", hdr, self.size)?;
        Ok(gpu.scoped(|| self.encode(gpu, encoder, hdr, radius)))
    }

    /// [`Bloom::record`] without the checks, for the renderer's own targets.
    pub(crate) fn encode(
        &self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        hdr: &wgpu::TextureView,
        radius: f32,
    ) -> usize {
        let _ = &self.texture;
        let n = self.views.len();
        let bind = |src: &wgpu::TextureView, p: &wgpu::Buffer| {
            gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("bloom"),
                layout: &self.layout,
                entries: &[
                    wgpu::BindGroupEntry {
                        binding: 0,
                        resource: wgpu::BindingResource::TextureView(src),
                    },
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: wgpu::BindingResource::Sampler(&self.sampler),
                    },
                    wgpu::BindGroupEntry {
                        binding: 2,
                        resource: p.as_entire_binding(),
                    },
                ],
            })
        };
        // Down: level i from level i-1 (level 0 from the full-resolution HDR image).
        for i in 0..n {
            let (sw, sh) = if i == 0 {
                (self.sizes[0].0 * 2, self.sizes[0].1 * 2)
            } else {
                self.sizes[i - 1]
            };
            let p = [
                1.0 / sw as f32,
                1.0 / sh as f32,
                if i == 0 { 1.0 } else { 0.0 },
                1.0,
            ];
            gpu.queue
                .write_buffer(&self.params[i], 0, bytemuck::cast_slice(&p));
            let src = if i == 0 { hdr } else { &self.views[i - 1] };
            let bg = bind(src, &self.params[i]);
            util::fullscreen_pass(encoder, "post.bloom.down", &self.views[i], &self.down, &bg);
        }
        // Up: level i += tent(level i+1), from the smallest up; each level then holds the sum
        // of itself and all smaller ones, so divide by the level count at the end (in the
        // tonemapper's mix weight).
        for i in (0..n - 1).rev() {
            let (sw, sh) = self.sizes[i + 1];
            let p = [1.0 / sw as f32, 1.0 / sh as f32, 0.0, radius];
            gpu.queue
                .write_buffer(&self.params[n + i], 0, bytemuck::cast_slice(&p));
            let bg = bind(&self.views[i + 1], &self.params[n + i]);
            util::fullscreen_pass_load(
                encoder,
                "post.bloom.up",
                &self.views[i],
                &self.up,
                &bg,
                wgpu::LoadOp::Load,
            );
        }
        0
    }

    /// Number of levels summed in mip 0.
    pub fn levels(&self) -> usize {
        self.views.len()
    }
}
