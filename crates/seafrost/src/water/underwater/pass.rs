//! `water.underwater`: the per-pixel waterline, the medium between the camera and what each
//! in-water pixel sees, and the meniscus (`underwater.wgsl`). Skipped unless the camera is
//! under or at the water.

use super::UnderwaterSettings;
use crate::frame::{FrameContext, Recorder, Slot, names};
use crate::gpu::Gpu;
use crate::gpu::formats::HDR_FORMAT;
use crate::gpu::util::{self, layout};

pub const WGSL: &str = include_str!("underwater.wgsl");

/// Keep in sync with `struct Underwater` in underwater.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct UnderwaterUniform {
    pub a: [f32; 4],
    pub b: [f32; 4],
}

/// What the pass needs of the water: its displacement texture and its tiling.
pub struct WaterInputs<'a> {
    /// The FFT displacement `[λDx, h, λDz, J]`; None for the sum of sines (flat waterline).
    pub displacement: Option<&'a wgpu::Texture>,
    /// Patch size L (m) and grid size N.
    pub tile: (f32, f32),
    pub sea_level: f32,
}

pub struct UnderwaterPass {
    /// With the per-pixel waterline (`fs_underwater`).
    pipeline: wgpu::RenderPipeline,
    /// With the surface flat at the camera's height (`fs_underwater_flat`).
    flat_pipeline: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
    uniform: wgpu::Buffer,
    /// Stands in for the displacement with the sum of sines.
    flat: wgpu::TextureView,
}

impl UnderwaterPass {
    pub fn new(gpu: &Gpu, frame_layout: &wgpu::BindGroupLayout) -> UnderwaterPass {
        let f = wgpu::ShaderStages::FRAGMENT;
        let d2 = wgpu::TextureViewDimension::D2;
        let layout = gpu
            .device
            .create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some(names::UNDERWATER),
                entries: &[
                    layout::uniform(0, f, false),
                    layout::texture(1, f, d2, false),
                    layout::texture(2, f, d2, false),
                    layout::texture(3, f, d2, false),
                ],
            });
        let pl = gpu
            .device
            .create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some(names::UNDERWATER),
                bind_group_layouts: &[Some(frame_layout), Some(&layout)],
                immediate_size: 0,
            });
        let module = gpu.shader(names::UNDERWATER, WGSL);
        let pipeline_for = |entry: &str| {
            util::fullscreen_pipeline(
                gpu,
                names::UNDERWATER,
                &pl,
                &module,
                entry,
                HDR_FORMAT,
                None,
            )
        };
        let (pipeline, flat_pipeline) = (
            pipeline_for("fs_underwater"),
            pipeline_for("fs_underwater_flat"),
        );
        let uniform = util::uniform_buffer(
            gpu,
            names::UNDERWATER,
            std::mem::size_of::<UnderwaterUniform>(),
        );
        let flat = util::solid_texture(
            gpu,
            "water.underwater.flat",
            [0; 4],
            wgpu::TextureFormat::Rgba8Unorm,
        );
        UnderwaterPass {
            pipeline,
            flat_pipeline,
            layout,
            uniform,
            flat,
        }
    }

    /// The uniform for a frame of `height` lines.
    pub fn uniform(s: &UnderwaterSettings, w: &WaterInputs, height: u32) -> UnderwaterUniform {
        UnderwaterUniform {
            a: [
                w.tile.0,
                w.tile.1,
                0.0,
                s.meniscus_width * height as f32 / 720.0,
            ],
            b: [s.meniscus_darkness, w.sea_level, 0.0, 0.0],
        }
    }

    /// `water.underwater`; false (nothing recorded) when off or the camera is clear of the
    /// water.
    pub fn record(
        &self,
        ctx: &FrameContext,
        rec: &mut Recorder,
        s: &UnderwaterSettings,
        water: Option<WaterInputs>,
    ) -> bool {
        let Some(w) = water else { return false };
        if !s.enabled || !ctx.water_camera.in_water() {
            return false;
        }
        let gpu = ctx.gpu;
        let u = Self::uniform(s, &w, ctx.size.1);
        // The per-pixel waterline (the FFT surface read and inverted per pixel) only where the
        // near plane crosses the surface; with all of it under the water every pixel is
        // below, and the flat surface at the camera gives each its depth (3× cheaper on
        // lavapipe at 720p).
        let per_pixel = w.displacement.is_some() && ctx.water_camera.at_surface;
        let pipeline = if per_pixel {
            &self.pipeline
        } else {
            &self.flat_pipeline
        };
        gpu.queue
            .write_buffer(&self.uniform, 0, bytemuck::bytes_of(&u));
        let disp_view = w
            .displacement
            .map(|t| t.create_view(&wgpu::TextureViewDescriptor::default()));
        let disp = disp_view.as_ref().unwrap_or(&self.flat);
        rec.targets.ensure_pair(gpu, Slot::Hdr);
        rec.scope(names::UNDERWATER, |enc, stats, tg| {
            let (src, dst) = tg.pair_views(Slot::Hdr).expect("the HDR pair");
            let bind = gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some(names::UNDERWATER),
                layout: &self.layout,
                entries: &[
                    wgpu::BindGroupEntry {
                        binding: 0,
                        resource: self.uniform.as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: wgpu::BindingResource::TextureView(src),
                    },
                    wgpu::BindGroupEntry {
                        binding: 2,
                        resource: wgpu::BindingResource::TextureView(&tg.depth_view),
                    },
                    wgpu::BindGroupEntry {
                        binding: 3,
                        resource: wgpu::BindingResource::TextureView(disp),
                    },
                ],
            });
            util::fullscreen_pass_groups(
                enc,
                names::UNDERWATER,
                dst,
                pipeline,
                &[ctx.gpu_scene.frame_bind(), &bind],
                wgpu::LoadOp::Clear(wgpu::Color::BLACK),
            );
            stats.ran(names::UNDERWATER);
            stats.draw(names::UNDERWATER, 1);
        });
        rec.targets.swap(Slot::Hdr);
        true
    }
}
