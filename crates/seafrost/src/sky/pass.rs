//! The sky's passes: `sky.lut` fills the radiance table for the current sun, `sky` draws the
//! background where the depth is still clear (and, for the planar reflection, behind the
//! mirrored scene).

use crate::frame::{FrameContext, Recorder, names};
use crate::gpu::Gpu;
use crate::gpu::formats::{DEPTH_FORMAT, HDR_FORMAT};
use crate::gpu::util::{self, layout};

/// The WGSL of the sky passes; it imports what it needs (see [`crate::shaders`]).
pub fn sky_wgsl() -> &'static str {
    super::WGSL
}

pub struct SkyPass {
    layout: wgpu::BindGroupLayout,
    lut_pipeline: wgpu::RenderPipeline,
    background: wgpu::RenderPipeline,
    lut: wgpu::Texture,
    lut_view: wgpu::TextureView,
    /// Frame uniform + a dummy texture: the LUT pass reads only the uniform.
    lut_bind: Option<wgpu::BindGroup>,
    /// Frame uniform + the table, for the background of the main view.
    sky_bind: Option<wgpu::BindGroup>,
}

impl SkyPass {
    pub fn new(gpu: &Gpu) -> SkyPass {
        let d = &gpu.device;
        let fs = wgpu::ShaderStages::FRAGMENT;
        let layout = d.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("sky"),
            entries: &[
                layout::uniform(0, fs, false),
                layout::texture(1, fs, wgpu::TextureViewDimension::D2, true),
                layout::sampler(2, fs, wgpu::SamplerBindingType::Filtering),
            ],
        });
        let module = gpu.shader("sky", sky_wgsl());
        let pl = d.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("sky"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let lut_pipeline =
            util::fullscreen_pipeline(gpu, "sky.lut", &pl, &module, "fs_lut", HDR_FORMAT, None);
        let background = d.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("sky"),
            layout: Some(&pl),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_sky"),
                compilation_options: Default::default(),
                buffers: &[],
            },
            primitive: Default::default(),
            depth_stencil: Some(wgpu::DepthStencilState {
                format: DEPTH_FORMAT,
                depth_write_enabled: Some(false),
                depth_compare: Some(wgpu::CompareFunction::Equal),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs_sky"),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format: HDR_FORMAT,
                    blend: None,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        });
        // COPY_SRC: tests read the table back (`Renderer::sky_lut`).
        let lut = util::render_target(
            gpu,
            "sky.lut",
            super::LUT_SIZE,
            HDR_FORMAT,
            wgpu::TextureUsages::COPY_SRC,
        );
        let lut_view = lut.create_view(&wgpu::TextureViewDescriptor::default());
        SkyPass {
            layout,
            lut_pipeline,
            background,
            lut,
            lut_view,
            lut_bind: None,
            sky_bind: None,
        }
    }

    /// The radiance table (read by frame group 0).
    pub fn lut_view(&self) -> &wgpu::TextureView {
        &self.lut_view
    }
    pub fn lut_texture(&self) -> &wgpu::Texture {
        &self.lut
    }

    /// A sky bind group over a frame uniform (`frame_buf`) and the table.
    pub fn bind_for(
        &self,
        gpu: &Gpu,
        frame_buf: &wgpu::Buffer,
        sampler: &wgpu::Sampler,
    ) -> wgpu::BindGroup {
        self.group(gpu, frame_buf, &self.lut_view, sampler)
    }

    fn group(
        &self,
        gpu: &Gpu,
        frame_buf: &wgpu::Buffer,
        tex: &wgpu::TextureView,
        sampler: &wgpu::Sampler,
    ) -> wgpu::BindGroup {
        gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("sky"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: frame_buf.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(tex),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::Sampler(sampler),
                },
            ],
        })
    }

    /// Bind the main view's frame uniform (once, after the scene is on the GPU).
    pub fn bind_main(&mut self, gpu: &Gpu, frame_buf: &wgpu::Buffer, sampler: &wgpu::Sampler) {
        let dummy = util::solid_texture(gpu, "dummy", [0; 4], HDR_FORMAT);
        self.lut_bind = Some(self.group(gpu, frame_buf, &dummy, sampler));
        self.sky_bind = Some(self.bind_for(gpu, frame_buf, sampler));
    }

    /// Draw the background into an open pass (depth-equal against the cleared depth).
    pub fn draw_background(&self, pass: &mut wgpu::RenderPass<'_>, bind: &wgpu::BindGroup) {
        pass.set_pipeline(&self.background);
        pass.set_bind_group(0, bind, &[]);
        pass.draw(0..3, 0..1);
    }

    /// `sky.lut`: the radiance table for the current sun.
    pub fn record_lut(&self, _ctx: &FrameContext, rec: &mut Recorder) -> bool {
        let Some(bind) = &self.lut_bind else {
            return false;
        };
        rec.scope(names::SKY_LUT, |enc, stats, _| {
            // Every texel is written: the clear colour does not matter.
            util::fullscreen_pass(
                enc,
                names::SKY_LUT,
                &self.lut_view,
                &self.lut_pipeline,
                bind,
            );
            stats.draw(names::SKY_LUT, 1);
        });
        true
    }

    /// `sky`: the background where nothing was drawn.
    pub fn record(&self, _ctx: &FrameContext, rec: &mut Recorder) -> bool {
        let Some(bind) = &self.sky_bind else {
            return false;
        };
        rec.scope(names::SKY, |enc, stats, tg| {
            let mut pass = util::color_depth_pass(
                enc,
                names::SKY,
                tg.hdr_current(),
                wgpu::LoadOp::Load,
                &tg.depth_view,
                None,
            );
            self.draw_background(&mut pass, bind);
            stats.draw(names::SKY, 1);
        });
        true
    }
}
