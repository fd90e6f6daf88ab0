//! The floor of a full-screen pass, for `seafrost bench`: one draw that reads an HDR image
//! once (`textureLoad`, no filtering) and writes it once, at the same size and format.
//!
//! Every full-screen pass does at least this much memory traffic, so its GPU time divided by
//! the floor's (the `floor_ratio` of `bench --json`) says how far the pass is above what its
//! reads and writes alone cost on this adapter, independent of the adapter's speed. Measured
//! with timestamp queries around the pass, like the frame's own passes.

use super::Gpu;
use super::formats::HDR_FORMAT;

/// The floor pass and its targets, for one image size.
pub struct FloorPass {
    pipeline: wgpu::RenderPipeline,
    bind: wgpu::BindGroup,
    source: wgpu::Texture,
    target: wgpu::Texture,
    timing: Option<Timing>,
}

struct Timing {
    queries: wgpu::QuerySet,
    resolve: wgpu::Buffer,
    read: wgpu::Buffer,
    period_ns: f32,
}

impl FloorPass {
    /// A floor at `size`; its source is filled with a non-constant pattern so that no
    /// compression or fast-clear path makes it cheaper than a real image.
    pub fn new(gpu: &Gpu, size: (u32, u32)) -> FloorPass {
        let texture = |label, usage| {
            gpu.device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size: wgpu::Extent3d {
                    width: size.0,
                    height: size.1,
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: HDR_FORMAT,
                usage,
                view_formats: &[],
            })
        };
        use wgpu::TextureUsages as U;
        let source = texture(
            "floor.source",
            U::TEXTURE_BINDING | U::COPY_DST | U::COPY_SRC,
        );
        let target = texture("floor.target", U::RENDER_ATTACHMENT | U::COPY_SRC);
        let texels: Vec<u16> = (0..size.0 as u64 * size.1 as u64 * 4)
            .map(|i| super::util::f32_to_half((i % 1021) as f32 / 1021.0))
            .collect();
        gpu.queue.write_texture(
            source.as_image_copy(),
            bytemuck::cast_slice(&texels),
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(size.0 * 8),
                rows_per_image: Some(size.1),
            },
            source.size(),
        );
        let module = gpu.shader("floor", include_str!("floor.wgsl"));
        let pipeline = gpu
            .device
            .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some("floor"),
                layout: None,
                vertex: wgpu::VertexState {
                    module: &module,
                    entry_point: Some("vs_fullscreen"),
                    compilation_options: Default::default(),
                    buffers: &[],
                },
                fragment: Some(wgpu::FragmentState {
                    module: &module,
                    entry_point: Some("fs_copy"),
                    compilation_options: Default::default(),
                    targets: &[Some(HDR_FORMAT.into())],
                }),
                primitive: Default::default(),
                depth_stencil: None,
                multisample: Default::default(),
                multiview_mask: None,
                cache: None,
            });
        let bind = gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("floor"),
            layout: &pipeline.get_bind_group_layout(0),
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::TextureView(
                    &source.create_view(&Default::default()),
                ),
            }],
        });
        let timing = gpu
            .features
            .contains(wgpu::Features::TIMESTAMP_QUERY)
            .then(|| Timing {
                queries: gpu.device.create_query_set(&wgpu::QuerySetDescriptor {
                    label: Some("floor"),
                    ty: wgpu::QueryType::Timestamp,
                    count: 2,
                }),
                resolve: gpu.device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("floor.resolve"),
                    size: 16,
                    usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
                    mapped_at_creation: false,
                }),
                read: gpu.device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("floor.read"),
                    size: 16,
                    usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                    mapped_at_creation: false,
                }),
                period_ns: gpu.queue.get_timestamp_period(),
            });
        FloorPass {
            pipeline,
            bind,
            source,
            target,
            timing,
        }
    }

    /// Run the floor once and return its GPU time in milliseconds (`None` without timestamp
    /// queries, or when they could not be read).
    pub fn measure(&self, gpu: &Gpu) -> Option<f64> {
        let mut enc = gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("floor"),
            });
        self.record(&mut enc);
        let t = self.timing.as_ref()?;
        enc.resolve_query_set(&t.queries, 0..2, &t.resolve, 0);
        enc.copy_buffer_to_buffer(&t.resolve, 0, &t.read, 0, 16);
        gpu.queue.submit([enc.finish()]);
        let (tx, rx) = std::sync::mpsc::channel();
        t.read.map_async(wgpu::MapMode::Read, .., move |r| {
            let _ = tx.send(r);
        });
        gpu.wait();
        rx.recv().ok()?.ok()?;
        let ticks: [u64; 2] = {
            let view = t.read.get_mapped_range(..).ok()?;
            bytemuck::pod_read_unaligned(&view[..16])
        };
        t.read.unmap();
        let ns = ticks[1].checked_sub(ticks[0])? as f64 * t.period_ns as f64;
        Some(ns * 1e-6)
    }

    /// Record the pass (with its timestamps, when there are any) into `enc`.
    pub fn record(&self, enc: &mut wgpu::CommandEncoder) {
        let view = self.target.create_view(&Default::default());
        let mut pass = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("floor"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: self
                .timing
                .as_ref()
                .map(|t| wgpu::RenderPassTimestampWrites {
                    query_set: &t.queries,
                    beginning_of_pass_write_index: Some(0),
                    end_of_pass_write_index: Some(1),
                }),
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &self.bind, &[]);
        pass.draw(0..3, 0..1);
    }

    /// The image the floor reads.
    pub fn source(&self) -> &wgpu::Texture {
        &self.source
    }

    /// The image the floor writes (a copy of the source).
    pub fn target(&self) -> &wgpu::Texture {
        &self.target
    }
}
