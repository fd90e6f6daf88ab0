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
//!
//! **The size follows the live counts.** With compacted lists (indirect draws) a list's
//! entries are its first `count` slots, so the network need only be as large as the longest
//! list this frame, not the capacity (a spray emitter has 8192 slots and, on the island, a
//! few hundred to two thousand live drops). The counts are on the GPU (the simulation's
//! atomics, earlier in the same command buffer), so one invocation (`sort_size.wgsl`) picks
//! P from them and writes the passes' indirect dispatches: the first `log₂P (log₂P + 1) / 2`
//! bitonic passes get `segments · P / 2` invocations, the remaining passes of the layout's
//! size none. For P = 2048 instead of 8192 and four lists that is 66 passes of 4096 pairs
//! instead of 91 of 16 384. The entries sit at `segment · P + i` for this frame's P, and the
//! gather writes each list's first P sorted sprites, which hold its whole count. Without
//! indirect execution the lists are not compacted, live sprites sit anywhere in the slots,
//! and P is the capacities' (written by the CPU, the passes dispatched directly).

use super::Instance;
use crate::gpu::Gpu;
use crate::gpu::util::layout;
use crate::scene::emitter::MAX_EMITTERS;

pub const WGSL: &str = include_str!("sort.wgsl");
pub const SIZE_WGSL: &str = include_str!("sort_size.wgsl");

/// Byte stride of the passes' (j, k) table (the dynamic offset's alignment; a read-only
/// storage buffer, see sort.wgsl).
const PASS_STRIDE: u64 = 256;
/// Most passes: P up to 2²¹.
const MAX_PASSES: usize = 21 * 22 / 2;
/// u32 words of the dispatch buffer: P, the keys' and gather's dispatch, then one dispatch
/// (x, y, z, unused) per bitonic pass (sort_size.wgsl).
const DISPATCH_WORDS: usize = 8 + 4 * MAX_PASSES;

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
    size: wgpu::ComputePipeline,
    size_layout: wgpu::BindGroupLayout,
    passes: wgpu::Buffer,
    info: wgpu::Buffer,
    /// This frame's P and the passes' indirect dispatches (`sort_size.wgsl`).
    dispatch: wgpu::Buffer,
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
                layout::storage(6, cs, true),
            ],
        });
        let size_layout = d.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("particles.sort.size"),
            entries: &[
                layout::storage(0, cs, true),
                layout::storage(1, cs, true),
                layout::storage(2, cs, false),
            ],
        });
        let size_pl = d.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("particles.sort.size"),
            bind_group_layouts: &[Some(&size_layout)],
            immediate_size: 0,
        });
        let size_module = gpu.shader("particles.sort.size", SIZE_WGSL);
        let size = d.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some("particles.sort.size"),
            layout: Some(&size_pl),
            module: &size_module,
            entry_point: Some("size"),
            compilation_options: Default::default(),
            cache: None,
        });
        let dispatch = d.create_buffer(&wgpu::BufferDescriptor {
            label: Some("particles.sort.dispatch"),
            size: (DISPATCH_WORDS * 4) as u64,
            usage: wgpu::BufferUsages::STORAGE
                | wgpu::BufferUsages::INDIRECT
                | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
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
            size,
            size_layout,
            passes,
            info,
            dispatch,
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
        let rows = passes(p).len();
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
            counts: [n, p, compact as u32, rows as u32],
            ..Default::default()
        };
        for (i, s) in segments.iter().enumerate() {
            info.segments[i] = [s.0, s.1, s.2, 0];
        }
        gpu.queue
            .write_buffer(&self.info, 0, bytemuck::bytes_of(&info));
        if !compact {
            // every slot is listed: the layout's P, dispatched directly
            gpu.queue
                .write_buffer(&self.dispatch, 0, bytemuck::cast_slice(&[p, 0, 0, 0]));
        }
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
                entry(1, &self.info),
                entry(2, entries),
                entry(3, instances),
                entry(4, sorted),
                entry(5, draw_args),
                entry(6, &self.dispatch),
            ],
        });
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("particles.sort"),
            timestamp_writes: None,
        });
        let all = (n * p).div_ceil(64);
        let pairs = (n * p / 2).div_ceil(64);
        if compact {
            let size_bind = gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("particles.sort.size"),
                layout: &self.size_layout,
                entries: &[
                    entry(0, &self.info),
                    entry(1, draw_args),
                    entry(2, &self.dispatch),
                ],
            });
            pass.set_pipeline(&self.size);
            pass.set_bind_group(0, &size_bind, &[]);
            pass.dispatch_workgroups(1, 1, 1);
        }
        let dispatch = |pass: &mut wgpu::ComputePass<'_>, word: usize, direct: u32| {
            if compact {
                pass.dispatch_workgroups_indirect(&self.dispatch, word as u64 * 4);
            } else {
                pass.dispatch_workgroups(direct, 1, 1);
            }
        };
        pass.set_pipeline(&self.keys);
        pass.set_bind_group(0, &bind, &[0]);
        dispatch(&mut pass, 4, all);
        pass.set_pipeline(&self.bitonic);
        for row in 0..rows {
            pass.set_bind_group(0, &bind, &[(row as u64 * PASS_STRIDE) as u32]);
            dispatch(&mut pass, 8 + 4 * row, pairs);
        }
        pass.set_pipeline(&self.gather);
        pass.set_bind_group(0, &bind, &[0]);
        dispatch(&mut pass, 4, all);
    }
}

fn entry(binding: u32, b: &wgpu::Buffer) -> wgpu::BindGroupEntry<'_> {
    wgpu::BindGroupEntry {
        binding,
        resource: b.as_entire_binding(),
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
        for (name, src) in [("particles.sort", WGSL), ("particles.sort.size", SIZE_WGSL)] {
            let m = compose_module(name, src).unwrap();
            let rust = rust_layout!(SortInfo {
                camera,
                forward,
                counts,
                segments
            });
            if let Err(e) = check_layout(&m, "SortInfo", rust) {
                panic!("{name}: {e}");
            }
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
