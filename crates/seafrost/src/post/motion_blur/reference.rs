//! Ground truth for motion blur: `seafrost render --motion-reference K` renders K sharp
//! sub-frames spread evenly over the shutter interval (centred on the frame time, blur effects
//! off), sums them in FP32, and writes the mean into the HDR target, which is then bloomed,
//! exposed and tonemapped as any frame ([`crate::render::Renderer::render_motion_reference`]).
//!
//! With K sub-frames the reference is a K-tap box filter in time: fine detail moving more than
//! about `blur / K` pixels per sub-frame shows K distinct copies, so K should exceed the longest
//! blur in pixels for a clean reference (64–256 in `docs/QUALITY.md`).

use crate::frame::FrameInput;
use crate::gpu::Gpu;
use crate::gpu::util::{self, layout};
use crate::scene::CameraPose;

/// Keep in sync with `AccumUniform` in reference.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct AccumUniform {
    pub params: [f32; 4],
}

/// The sub-frame times of a frame at `time` with delta `dt`: `k` times evenly spread over
/// `[time − shutter·dt/2, time + shutter·dt/2]` (midpoints of k equal slices).
pub fn subframe_times(time: f32, dt: f32, shutter: f32, k: u32) -> Vec<f32> {
    let k = k.max(1);
    (0..k)
        .map(|i| time + shutter * dt * ((i as f32 + 0.5) / k as f32 - 0.5))
        .collect()
}

/// The sub-frames of `frame`: each at its own time, with the camera from `camera_at` (the
/// scene's path, or a fixed pose under `--static-camera`). The previous camera of each
/// sub-frame is `camera_at(t − dt)`, so velocities stay meaningful, though no blur uses them.
pub fn subframes(
    frame: &FrameInput,
    k: u32,
    shutter: f32,
    camera_at: impl Fn(f32) -> CameraPose,
) -> Vec<FrameInput> {
    subframe_times(frame.time, frame.dt, shutter, k)
        .into_iter()
        .map(|t| FrameInput {
            time: t,
            dt: frame.dt,
            camera: camera_at(t),
            prev_camera: camera_at(t - frame.dt),
            frame_index: frame.frame_index,
        })
        .collect()
}

/// Sums HDR sub-frames (FP32, in a storage buffer: FP16 would lose about a bit per doubling
/// of K, and the GL backend cannot render to `Rgba32Float`) and resolves their mean.
pub struct Accumulator {
    size: (u32, u32),
    sums: wgpu::Buffer,
    accumulate: wgpu::ComputePipeline,
    resolve: wgpu::RenderPipeline,
    accumulate_layout: wgpu::BindGroupLayout,
    resolve_layout: wgpu::BindGroupLayout,
    uniforms: Vec<wgpu::Buffer>,
    count: u32,
}

impl Accumulator {
    /// Fails (with a message) when the sums do not fit the adapter's storage-buffer limit.
    pub fn new(gpu: &Gpu, size: (u32, u32)) -> Result<Accumulator, String> {
        let d = &gpu.device;
        let bytes = size.0 as u64 * size.1 as u64 * 16;
        let limit =
            (gpu.limits.max_storage_buffer_binding_size as u64).min(gpu.limits.max_buffer_size);
        if bytes > limit {
            return Err(format!(
                "--motion-reference at {}x{} needs a {bytes}-byte buffer; the adapter allows {limit}",
                size.0, size.1
            ));
        }
        let module = gpu.shader("post.motion_reference", super::REFERENCE_WGSL);
        let cs = wgpu::ShaderStages::COMPUTE;
        let fs = wgpu::ShaderStages::FRAGMENT;
        let d2 = wgpu::TextureViewDimension::D2;
        let accumulate_layout = d.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("post.motion_reference.accumulate"),
            entries: &[
                layout::uniform(0, cs, false),
                layout::texture(1, cs, d2, false),
                layout::storage(2, cs, false),
            ],
        });
        let resolve_layout = d.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("post.motion_reference.resolve"),
            entries: &[layout::uniform(0, fs, false), layout::storage(3, fs, true)],
        });
        let pl = |l: &wgpu::BindGroupLayout| {
            d.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("post.motion_reference"),
                bind_group_layouts: &[Some(l)],
                immediate_size: 0,
            })
        };
        let accumulate = d.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some("post.motion_reference.accumulate"),
            layout: Some(&pl(&accumulate_layout)),
            module: &module,
            entry_point: Some("cs_accumulate"),
            compilation_options: Default::default(),
            cache: None,
        });
        let resolve = util::fullscreen_pipeline(
            gpu,
            "post.motion_reference.resolve",
            &pl(&resolve_layout),
            &module,
            "fs_resolve",
            crate::gpu::formats::HDR_FORMAT,
            None,
        );
        let sums = d.create_buffer(&wgpu::BufferDescriptor {
            label: Some("post.motion_reference.sums"),
            size: bytes,
            usage: wgpu::BufferUsages::STORAGE,
            mapped_at_creation: false,
        });
        let uniforms = (0..3)
            .map(|_| {
                util::uniform_buffer(
                    gpu,
                    "post.motion_reference",
                    std::mem::size_of::<AccumUniform>(),
                )
            })
            .collect();
        Ok(Accumulator {
            size,
            sums,
            accumulate,
            resolve,
            accumulate_layout,
            resolve_layout,
            uniforms,
            count: 0,
        })
    }

    pub fn size(&self) -> (u32, u32) {
        self.size
    }

    /// Start a new sum.
    pub fn reset(&mut self) {
        self.count = 0;
    }

    /// Number of sub-frames summed since [`Accumulator::reset`].
    pub fn count(&self) -> u32 {
        self.count
    }

    fn params(&self, first: bool, inv_count: f32) -> AccumUniform {
        AccumUniform {
            params: [
                if first { 1.0 } else { 0.0 },
                inv_count,
                self.size.0 as f32,
                self.size.1 as f32,
            ],
        }
    }

    /// Add `hdr` to the sum. Submit the encoder before the next call (the uniform is rewritten).
    pub fn add(&mut self, gpu: &Gpu, encoder: &mut wgpu::CommandEncoder, hdr: &wgpu::TextureView) {
        let buf = &self.uniforms[(self.count % 2) as usize];
        gpu.queue.write_buffer(
            buf,
            0,
            bytemuck::bytes_of(&self.params(self.count == 0, 0.0)),
        );
        let bg = gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("post.motion_reference.accumulate"),
            layout: &self.accumulate_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: buf.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(hdr),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: self.sums.as_entire_binding(),
                },
            ],
        });
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("post.motion_reference.accumulate"),
            timestamp_writes: None,
        });
        pass.set_pipeline(&self.accumulate);
        pass.set_bind_group(0, &bg, &[]);
        pass.dispatch_workgroups(self.size.0.div_ceil(8), self.size.1.div_ceil(8), 1);
        drop(pass);
        self.count += 1;
    }

    /// Write the mean of the summed sub-frames into `hdr`.
    pub fn resolve(&self, gpu: &Gpu, encoder: &mut wgpu::CommandEncoder, hdr: &wgpu::TextureView) {
        gpu.queue.write_buffer(
            &self.uniforms[2],
            0,
            bytemuck::bytes_of(&self.params(false, 1.0 / self.count.max(1) as f32)),
        );
        let bg = gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("post.motion_reference.resolve"),
            layout: &self.resolve_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: self.uniforms[2].as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: self.sums.as_entire_binding(),
                },
            ],
        });
        util::fullscreen_pass(
            encoder,
            "post.motion_reference.resolve",
            hdr,
            &self.resolve,
            &bg,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn subframes_cover_the_centred_shutter() {
        let t = subframe_times(10.0, 0.1, 0.5, 4);
        assert_eq!(t.len(), 4);
        let expect = [
            10.0 - 0.025 + 0.00625,
            10.0 - 0.00625,
            10.0 + 0.00625,
            10.0 + 0.025 - 0.00625,
        ];
        for (a, b) in t.iter().zip(expect) {
            assert!((a - b).abs() < 1e-5, "{a} vs {b}");
        }
        let mean: f32 = t.iter().sum::<f32>() / 4.0;
        assert!((mean - 10.0).abs() < 1e-5);
        assert_eq!(subframe_times(3.0, 0.1, 0.0, 3), vec![3.0; 3]);
    }

    #[test]
    fn uniform_size() {
        use crate::shaders::{check_layout, compose_module, rust_layout};
        let m = compose_module("post.motion_reference", super::super::REFERENCE_WGSL).unwrap();
        if let Err(e) = check_layout(&m, "AccumUniform", rust_layout!(AccumUniform { params })) {
            panic!("{e}");
        }
    }
}
