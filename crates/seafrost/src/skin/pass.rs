//! `scene.skinning`: linear blend skinning of every skinned object in a compute pass, once with
//! the previous frame's joint matrices and once with the current ones (storage buffers: no
//! bone limit, unlike the seed's DX9 constant registers). The joint matrices are uploaded by
//! the renderer's prepare step.

use crate::frame::{FrameContext, Recorder, names};
use crate::gpu::Gpu;
use crate::gpu::util::layout;

/// The WGSL of the skinning pass.
pub fn skin_wgsl() -> &'static str {
    super::WGSL
}

pub struct SkinPass {
    /// Group 0: bind-pose vertices, joint ids, weights, joint matrices, output, params.
    pub layout: wgpu::BindGroupLayout,
    pipeline: wgpu::ComputePipeline,
}

impl SkinPass {
    pub fn new(gpu: &Gpu) -> SkinPass {
        let d = &gpu.device;
        let cs = wgpu::ShaderStages::COMPUTE;
        let layout = d.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("skin"),
            entries: &[
                layout::storage(0, cs, true),
                layout::storage(1, cs, true),
                layout::storage(2, cs, true),
                layout::storage(3, cs, true),
                layout::storage(4, cs, false),
                layout::uniform(5, cs, false),
            ],
        });
        let module = gpu.shader("skin", skin_wgsl());
        let pl = d.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("skin"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let pipeline = d.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some("skin"),
            layout: Some(&pl),
            module: &module,
            entry_point: Some("cs_skin"),
            compilation_options: Default::default(),
            cache: None,
        });
        SkinPass { layout, pipeline }
    }

    pub fn record(&self, ctx: &FrameContext, rec: &mut Recorder) -> bool {
        let g = ctx.gpu_scene;
        if g.skinned.is_empty() {
            return false;
        }
        rec.scope(names::SKINNING, |enc, stats, _| {
            let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some(names::SKINNING),
                timestamp_writes: None,
            });
            pass.set_pipeline(&self.pipeline);
            for sk in &g.skinned {
                let n = g.meshes[g.drawables[sk.object].mesh].vertex_count;
                for bg in [&sk.bind_previous, &sk.bind_current] {
                    pass.set_bind_group(0, bg, &[]);
                    pass.dispatch_workgroups(n.div_ceil(64), 1, 1);
                    stats.ran(names::SKINNING);
                    stats.pass(names::SKINNING).draw_calls += 1;
                }
            }
        });
        true
    }
}
