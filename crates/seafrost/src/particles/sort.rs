//! Back to front inside each alpha-blended emitter: a bitonic sort on the GPU (`sort.wgsl`)
//! of every alpha emitter's draw list by view distance, then a gather of the sorted instances
//! into a second instance buffer that the alpha draws read.
//!
//! Every alpha list is padded to the same power of two P ≥ the largest alpha capacity and the
//! lists are sorted as segments of one array: each pass of the network compares entries `j`
//! apart within runs of `k`, and since `j < k ≤ P` and the segments are P-aligned, no pass
//! crosses a segment. A sort is `log₂P (log₂P + 1) / 2` passes (136 for P = 2¹⁶), one
//! dispatch of `segments · P / 2` compare-and-swaps each, their (j, k) picked by a dynamic
//! offset into a table of all passes written once. Keys are the view distance along the
//! camera's axis (what the soft fade compares); entries past a list's count key −1 and sort
//! last, where the indirect draw's count ends before them.

use super::Instance;
use crate::gpu::Gpu;
use crate::gpu::util::layout;
use crate::scene::emitter::MAX_EMITTERS;

pub const WGSL: &str = include_str!("sort.wgsl");

/// Byte stride of the passes' (j, k) table (the dynamic offset's alignment; a read-only
/// storage buffer, see sort.wgsl).
const PASS_STRIDE: u64 = 256;
/// Most passes: P up to 2²¹.
const MAX_PASSES: usize = 21 * 22 / 2;

/// Keep in sync with `SortInfo` in sort.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct SortInfo {
    pub camera: [f32; 4],
    pub forward: [f32; 4],
    pub counts: [u32; 4],
    pub segments: [[u32; 4]; MAX_EMITTERS],
}

/// The (j, k) of every pass of a bitonic sort of `p` (a power of two) entries, in order.
pub fn passes(p: u32) -> Vec<(u32, u32)> {
    let mut out = Vec::new();
    let mut k = 2;
    while k <= p {
        let mut j = k / 2;
        while j >= 1 {
            out.push((j, k));
            j /= 2;
        }
        k *= 2;
    }
    out
}

/// The sort's pipelines, its table of passes and its buffers for one set of lists.
pub struct Sorter {
    keys: wgpu::ComputePipeline,
    bitonic: wgpu::ComputePipeline,
    gather: wgpu::ComputePipeline,
    layout: wgpu::BindGroupLayout,
    passes: wgpu::Buffer,
    info: wgpu::Buffer,
    /// (segments, P) the entries are sized for, and the entries.
    entries: Option<((u32, u32), wgpu::Buffer)>,
}

impl Sorter {
    pub fn new(gpu: &Gpu) -> Sorter {
        let d = &gpu.device;
        let cs = wgpu::ShaderStages::COMPUTE;
        let bl = d.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("particles.sort"),
            entries: &[
                layout::storage_dynamic(0, cs),
                layout::storage(1, cs, true),
                layout::storage(2, cs, false),
                layout::storage(3, cs, true),
                layout::storage(4, cs, false),
                layout::storage(5, cs, true),
            ],
        });
        let pl = d.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("particles.sort"),
            bind_group_layouts: &[Some(&bl)],
            immediate_size: 0,
        });
        let module = gpu.shader("particles.sort", WGSL);
        let pipeline = |entry: &str| {
            d.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some("particles.sort"),
                layout: Some(&pl),
                module: &module,
                entry_point: Some(entry),
                compilation_options: Default::default(),
                cache: None,
            })
        };
        // the table of every pass of the largest sort: the passes of P are the first rows of
        // any larger P's (the stages k = 2 … P), so one table serves every P
        let all = passes(1 << 21);
        debug_assert_eq!(all.len(), MAX_PASSES);
        let mut table = vec![0u8; MAX_PASSES * PASS_STRIDE as usize];
        for (n, (j, k)) in all.iter().enumerate() {
            let at = n * PASS_STRIDE as usize;
            table[at..at + 8].copy_from_slice(bytemuck::cast_slice(&[*j, *k]));
        }
        let passes = d.create_buffer(&wgpu::BufferDescriptor {
            label: Some("particles.sort.passes"),
            size: table.len() as u64,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        gpu.queue.write_buffer(&passes, 0, &table);
        let info = crate::gpu::util::storage_buffer(
            gpu,
            "particles.sort.info",
            std::mem::size_of::<SortInfo>(),
        );
        Sorter {
            keys: pipeline("keys"),
            bitonic: pipeline("bitonic"),
            gather: pipeline("gather"),
            layout: bl,
            passes,
            info,
            entries: None,
        }
    }

    /// Sort the lists of `segments` — (emitter index, first slot, capacity) of each alpha
    /// emitter — of `instances` into `sorted` (same layout), seen from `camera` along
    /// `forward`. `compact`: the lists' counts are in `draw_args` (else every slot is listed,
    /// dead ones of size 0).
    #[allow(clippy::too_many_arguments)]
    pub fn record(
        &mut self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        segments: &[(u32, u32, u32)],
        instances: &wgpu::Buffer,
        sorted: &wgpu::Buffer,
        draw_args: &wgpu::Buffer,
        view: (glam::Vec3, glam::Vec3),
        compact: bool,
    ) {
        if segments.is_empty() {
            return;
        }
        let cap = segments.iter().map(|s| s.2).max().unwrap_or(1).max(2);
        let p = cap.next_power_of_two();
        let n = segments.len() as u32;
        if self
            .entries
            .as_ref()
            .is_none_or(|(size, _)| *size != (n, p))
        {
            let buf = gpu.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("particles.sort.entries"),
                size: (n * p) as u64 * 8,
                usage: wgpu::BufferUsages::STORAGE,
                mapped_at_creation: false,
            });
            self.entries = Some(((n, p), buf));
        }
        let mut info = SortInfo {
            camera: view.0.extend(0.0).to_array(),
            forward: view.1.extend(0.0).to_array(),
            counts: [n, p, compact as u32, 0],
            ..Default::default()
        };
        for (i, s) in segments.iter().enumerate() {
            info.segments[i] = [s.0, s.1, s.2, 0];
        }
        gpu.queue
            .write_buffer(&self.info, 0, bytemuck::bytes_of(&info));
        let entries = &self.entries.as_ref().expect("made above").1;
        let bind = gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("particles.sort"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                        buffer: &self.passes,
                        offset: 0,
                        size: std::num::NonZeroU64::new(16),
                    }),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: self.info.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: entries.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: instances.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 4,
                    resource: sorted.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 5,
                    resource: draw_args.as_entire_binding(),
                },
            ],
        });
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("particles.sort"),
            timestamp_writes: None,
        });
        let all = (n * p).div_ceil(64);
        pass.set_pipeline(&self.keys);
        pass.set_bind_group(0, &bind, &[0]);
        pass.dispatch_workgroups(all, 1, 1);
        pass.set_pipeline(&self.bitonic);
        for row in 0..passes(p).len() {
            pass.set_bind_group(0, &bind, &[(row as u64 * PASS_STRIDE) as u32]);
            pass.dispatch_workgroups((n * p / 2).div_ceil(64), 1, 1);
        }
        pass.set_pipeline(&self.gather);
        pass.set_bind_group(0, &bind, &[0]);
        pass.dispatch_workgroups(all, 1, 1);
    }
}

/// Bytes of an instance buffer of `n` sprites.
pub fn instance_bytes(n: u32) -> u64 {
    n.max(1) as u64 * std::mem::size_of::<Instance>() as u64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn info_matches_wgsl() {
        use crate::shaders::{check_layout, compose_module, rust_layout};
        let m = compose_module("particles.sort", WGSL).unwrap();
        let rust = rust_layout!(SortInfo {
            camera,
            forward,
            counts,
            segments
        });
        if let Err(e) = check_layout(&m, "SortInfo", rust) {
            panic!("{e}");
        }
    }

    /// The network on the CPU: it sorts, descending, every segment of random keys, and the
    /// passes of P are the first rows of the table of the largest P.
    #[test]
    fn the_network_sorts_each_segment() {
        let p = 64u32;
        let segs = 3;
        let mut keys: Vec<f32> = (0..p * segs)
            .map(|i| crate::particles::cpu::rnd(5, i, 0))
            .collect();
        for (j, k) in passes(p) {
            for t in 0..segs * p / 2 {
                let i = (t / j) * 2 * j + (t % j);
                let l = i + j;
                let down = ((i & (p - 1)) & k) == 0;
                let swap = if down {
                    keys[i as usize] < keys[l as usize]
                } else {
                    keys[i as usize] > keys[l as usize]
                };
                if swap {
                    keys.swap(i as usize, l as usize);
                }
            }
        }
        for s in keys.chunks(p as usize) {
            assert!(s.windows(2).all(|w| w[0] >= w[1]), "{s:?}");
        }
        let big = passes(1 << 21);
        assert_eq!(big.len(), MAX_PASSES);
        assert_eq!(&big[..passes(p).len()], &passes(p)[..]);
        assert_eq!(passes(1 << 16).len(), 136);
    }
}
