//! The wave field on the GPU: two state buffers ([h, h one step before] per cell) ping-ponged
//! by `step_field` (one dispatch per fixed step, each with its own [`StepParams`] record
//! picked by a dynamic offset), then `publish` writes [h, ∂h/∂x, ∂h/∂z, 0] and a copy puts it
//! in the texture that water.wgsl reads. Every buffer is sized for [`MAX_CELLS`]² once, so a
//! change of grid size rebuilds nothing that other bind groups hold.

use super::kernel::{MAX_RADIUS, Tap};
use super::twin::StepParams;
use crate::gpu::Gpu;
use crate::gpu::util::layout;

pub const WGSL: &str = include_str!("interaction.wgsl");
pub const PUBLISH_WGSL: &str = include_str!("publish.wgsl");

/// The largest grid, cells per side.
pub const MAX_CELLS: u32 = 256;
/// Fixed steps recorded in one frame at most (more is a jump: the CPU twin restarts).
pub const MAX_STEPS: usize = 16;
/// Bytes between step records (a multiple of every storage offset alignment wgpu allows).
const STRIDE: u64 = 512;
const _: () = assert!(std::mem::size_of::<StepParams>() as u64 <= STRIDE);

pub struct FieldGpu {
    params: wgpu::Buffer,
    taps: wgpu::Buffer,
    state: [wgpu::Buffer; 2],
    surface: wgpu::Buffer,
    texture: wgpu::Texture,
    pub view: wgpu::TextureView,
    step_pipeline: wgpu::ComputePipeline,
    publish_pipeline: wgpu::ComputePipeline,
    /// Reads state[k], writes state[1 − k].
    step_binds: [wgpu::BindGroup; 2],
    /// Publishes state[k].
    publish_binds: [wgpu::BindGroup; 2],
    /// Which state buffer holds the field now.
    cur: usize,
}

fn pipeline(
    gpu: &Gpu,
    label: &str,
    src: &str,
    entry: &str,
    bl: &wgpu::BindGroupLayout,
) -> wgpu::ComputePipeline {
    let d = &gpu.device;
    let pl = d.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some(label),
        bind_group_layouts: &[Some(bl)],
        immediate_size: 0,
    });
    let module = gpu.shader(label, src);
    d.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some(label),
        layout: Some(&pl),
        module: &module,
        entry_point: Some(entry),
        compilation_options: Default::default(),
        cache: None,
    })
}

impl FieldGpu {
    pub fn new(gpu: &Gpu) -> FieldGpu {
        let d = &gpu.device;
        let cells = u64::from(MAX_CELLS * MAX_CELLS);
        let buffer = |label, size, extra| {
            d.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size,
                usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST | extra,
                mapped_at_creation: false,
            })
        };
        let src = wgpu::BufferUsages::COPY_SRC;
        let params = buffer(
            "water.interaction.steps",
            STRIDE * MAX_STEPS as u64,
            wgpu::BufferUsages::empty(),
        );
        let taps_n = u64::from((2 * MAX_RADIUS + 1) * (2 * MAX_RADIUS + 1));
        let taps = buffer(
            "water.interaction.taps",
            taps_n * 16,
            wgpu::BufferUsages::empty(),
        );
        let state = [
            buffer("water.interaction.state0", cells * 8, src),
            buffer("water.interaction.state1", cells * 8, src),
        ];
        let surface = buffer("water.interaction.surface", cells * 16, src);
        let texture = d.create_texture(&wgpu::TextureDescriptor {
            label: Some("water.interaction"),
            size: wgpu::Extent3d {
                width: MAX_CELLS,
                height: MAX_CELLS,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::Rgba32Float,
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        });
        let view = texture.create_view(&Default::default());
        let cs = wgpu::ShaderStages::COMPUTE;
        let step_layout = d.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("water.interaction.step"),
            entries: &[
                layout::storage_dynamic(0, cs),
                layout::storage(1, cs, true),
                layout::storage(2, cs, true),
                layout::storage(3, cs, false),
            ],
        });
        let publish_layout = d.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("water.interaction.publish"),
            entries: &[
                layout::storage_dynamic(0, cs),
                layout::storage(1, cs, true),
                layout::storage(2, cs, false),
            ],
        });
        let record = wgpu::BindingResource::Buffer(wgpu::BufferBinding {
            buffer: &params,
            offset: 0,
            size: wgpu::BufferSize::new(std::mem::size_of::<StepParams>() as u64),
        });
        let entry = |binding, resource| wgpu::BindGroupEntry { binding, resource };
        let step_bind = |k: usize| {
            d.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("water.interaction.step"),
                layout: &step_layout,
                entries: &[
                    entry(0, record.clone()),
                    entry(1, taps.as_entire_binding()),
                    entry(2, state[k].as_entire_binding()),
                    entry(3, state[1 - k].as_entire_binding()),
                ],
            })
        };
        let publish_bind = |k: usize| {
            d.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("water.interaction.publish"),
                layout: &publish_layout,
                entries: &[
                    entry(0, record.clone()),
                    entry(1, state[k].as_entire_binding()),
                    entry(2, surface.as_entire_binding()),
                ],
            })
        };
        let step_binds = [step_bind(0), step_bind(1)];
        let publish_binds = [publish_bind(0), publish_bind(1)];
        let step_pipeline = pipeline(
            gpu,
            "water.interaction.step",
            WGSL,
            "step_field",
            &step_layout,
        );
        let publish_pipeline = pipeline(
            gpu,
            "water.interaction.publish",
            PUBLISH_WGSL,
            "publish",
            &publish_layout,
        );
        FieldGpu {
            params,
            taps,
            state,
            surface,
            texture,
            view,
            step_pipeline,
            publish_pipeline,
            step_binds,
            publish_binds,
            cur: 0,
        }
    }

    /// The kernel's taps ([di, dj, w, 0] each).
    pub fn set_taps(&self, gpu: &Gpu, taps: &[Tap]) {
        let v: Vec<[f32; 4]> = taps
            .iter()
            .map(|t| [t.di as f32, t.dj as f32, t.w, 0.0])
            .collect();
        gpu.queue
            .write_buffer(&self.taps, 0, bytemuck::cast_slice(&v));
    }

    /// Replace the field's state (the twin's after a restart; row-major, `n`² cells).
    pub fn upload(&mut self, gpu: &Gpu, cells: &[[f32; 2]]) {
        self.cur = 0;
        gpu.queue
            .write_buffer(&self.state[0], 0, bytemuck::cast_slice(cells));
    }

    /// Record `steps` (at most [`MAX_STEPS`]) on an `n`² grid, then publish the field to the
    /// texture. Writes the step records with `queue.write_buffer`: once per submission.
    pub fn record(
        &mut self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        steps: &[StepParams],
        n: u32,
    ) {
        let steps = &steps[..steps.len().min(MAX_STEPS)];
        let mut bytes = vec![0u8; STRIDE as usize * steps.len().max(1)];
        let mut first = StepParams::default();
        first.grid[0] = n as i32;
        let records: Vec<StepParams> = if steps.is_empty() {
            vec![first]
        } else {
            steps.to_vec()
        };
        for (k, s) in records.iter().enumerate() {
            let at = k * STRIDE as usize;
            bytes[at..at + std::mem::size_of::<StepParams>()]
                .copy_from_slice(bytemuck::bytes_of(s));
        }
        gpu.queue.write_buffer(&self.params, 0, &bytes);
        let groups = n.div_ceil(8);
        {
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("water.interaction"),
                timestamp_writes: None,
            });
            pass.set_pipeline(&self.step_pipeline);
            for k in 0..steps.len() {
                pass.set_bind_group(0, &self.step_binds[self.cur], &[(k as u64 * STRIDE) as u32]);
                pass.dispatch_workgroups(groups, groups, 1);
                self.cur = 1 - self.cur;
            }
            pass.set_pipeline(&self.publish_pipeline);
            pass.set_bind_group(0, &self.publish_binds[self.cur], &[0]);
            pass.dispatch_workgroups(groups, groups, 1);
        }
        encoder.copy_buffer_to_texture(
            wgpu::TexelCopyBufferInfo {
                buffer: &self.surface,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(n * 16),
                    rows_per_image: Some(n),
                },
            },
            wgpu::TexelCopyTextureInfo {
                texture: &self.texture,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::Extent3d {
                width: n,
                height: n,
                depth_or_array_layers: 1,
            },
        );
    }

    /// The field's state now (`n`² cells), read back (tests).
    pub fn read_state(&self, gpu: &Gpu, n: usize) -> Result<Vec<[f32; 2]>, crate::gpu::GpuError> {
        let v = crate::gpu::readback::read_buffer_f32(gpu, &self.state[self.cur], n * n * 2)?;
        Ok(v.chunks_exact(2).map(|c| [c[0], c[1]]).collect())
    }

    /// The published surface (`n`² × [h, ∂h/∂x, ∂h/∂z, 0], slopes per cell), read back (tests).
    pub fn read_surface(&self, gpu: &Gpu, n: usize) -> Result<Vec<f32>, crate::gpu::GpuError> {
        crate::gpu::readback::read_buffer_f32(gpu, &self.surface, n * n * 4)
    }
}
