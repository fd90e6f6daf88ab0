//! Foam raised by particles that die in the water (`crate::particles`, `on_water = "die"`
//! with `foam` > 0): a world-space map of [`CELLS`]² cells of [`CELL_M`] m around the camera,
//! that `particles.simulate` splats into and `water.surface` reads as more foam.
//!
//! * **Splat.** A particle drowned at (x, z) adds `foam · 256` to the count of its cell
//!   (an `atomicAdd` on a `u32`, so no two threads lose each other's foam), if the cell lies
//!   inside the window around the camera.
//! * **Decay** (`particle_foam.wgsl`, after the simulation in the same node): `level ←
//!   level · exp(−Δt / FOAM_SECONDS) + count / 256`, the count cleared; Δt is the simulated
//!   time of the frame (its fixed steps), so the foam fades alike at any frame rate.
//! * **Read** (`particle_foam_at` in water.wgsl): bilinear over the four cells around the
//!   point, 0 outside the window; the water takes `min(level, 1)` as a foam amount beside
//!   its wave and shore foam, under the same moving foam pattern.
//!
//! The cells are addressed toroidally (world cell index modulo [`CELLS`]): the window moves
//! with the camera without copying, and a cell that leaves one side and comes back on the
//! other has had the time of the camera's crossing (16 m at least) to fade.

use crate::gpu::Gpu;
use crate::gpu::util::{self, layout};

pub const WGSL: &str = include_str!("particle_foam.wgsl");

/// Cells per side of the map.
pub const CELLS: u32 = 256;
/// Size of a cell (m): the map covers 64 m around the camera.
pub const CELL_M: f32 = 0.25;
/// Time constant (s) of the foam's fading.
pub const FOAM_SECONDS: f32 = 2.5;
/// Counts per unit of foam (the splat's fixed point).
pub const COUNTS_PER_UNIT: f32 = 256.0;

/// Keep in sync with `FoamParams` in particle_foam.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct FoamParams {
    pub window: [f32; 4],
    pub decay: [f32; 4],
}

impl FoamParams {
    /// The window around `camera` (x, z), snapped to whole cells, for a frame that simulated
    /// `seconds`.
    pub fn new(camera: [f32; 2], seconds: f32) -> FoamParams {
        let snap = |v: f32| (v / CELL_M).floor() * CELL_M + 0.5 * CELL_M;
        FoamParams {
            window: [snap(camera[0]), snap(camera[1]), CELL_M, CELLS as f32],
            decay: [
                (-seconds.max(0.0) / FOAM_SECONDS).exp(),
                1.0 / COUNTS_PER_UNIT,
                0.0,
                0.0,
            ],
        }
    }
}

/// The map's buffers and its decay pass.
pub struct ParticleFoam {
    /// `CELLS²` atomic counts the particles add to.
    pub counts: wgpu::Buffer,
    /// A header `[centre x, centre z, cell, n]` and `CELLS²` levels, read by water.wgsl.
    pub levels: wgpu::Buffer,
    params: wgpu::Buffer,
    pipeline: wgpu::ComputePipeline,
    bind: wgpu::BindGroup,
}

impl ParticleFoam {
    pub fn new(gpu: &Gpu) -> ParticleFoam {
        let d = &gpu.device;
        let cells = (CELLS * CELLS) as u64;
        let buffer = |label, size| {
            d.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size,
                usage: wgpu::BufferUsages::STORAGE
                    | wgpu::BufferUsages::COPY_SRC
                    | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            })
        };
        let counts = buffer("water.particle_foam.counts", cells * 4);
        let levels = buffer("water.particle_foam.levels", (cells + 4) * 4);
        let params = util::uniform_buffer(
            gpu,
            "water.particle_foam",
            std::mem::size_of::<FoamParams>(),
        );
        let cs = wgpu::ShaderStages::COMPUTE;
        let bl = d.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("water.particle_foam"),
            entries: &[
                layout::uniform(0, cs, false),
                layout::storage(1, cs, false),
                layout::storage(2, cs, false),
            ],
        });
        let pl = d.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("water.particle_foam"),
            bind_group_layouts: &[Some(&bl)],
            immediate_size: 0,
        });
        let module = gpu.shader("water.particle_foam", WGSL);
        let pipeline = d.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some("water.particle_foam"),
            layout: Some(&pl),
            module: &module,
            entry_point: Some("decay"),
            compilation_options: Default::default(),
            cache: None,
        });
        let bind = d.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("water.particle_foam"),
            layout: &bl,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: params.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: counts.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: levels.as_entire_binding(),
                },
            ],
        });
        ParticleFoam {
            counts,
            levels,
            params,
            pipeline,
            bind,
        }
    }

    /// Fold this frame's counts into the levels (after the particles' simulation): `p` from
    /// [`FoamParams::new`]. Writes the parameters with `queue.write_buffer`: once per
    /// submission.
    pub fn record_decay(&self, gpu: &Gpu, encoder: &mut wgpu::CommandEncoder, p: &FoamParams) {
        gpu.queue
            .write_buffer(&self.params, 0, bytemuck::bytes_of(p));
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("water.particle_foam"),
            timestamp_writes: None,
        });
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &self.bind, &[]);
        pass.dispatch_workgroups((CELLS * CELLS).div_ceil(64), 1, 1);
    }
}

/// The cell of world (x, z) in the map (toroidal), and whether it is inside the window
/// `p.window` (`foam_cell` in simulate.wgsl).
pub fn cell_of(p: &FoamParams, x: f32, z: f32) -> Option<u32> {
    let [cx, cz, cell, n] = p.window;
    let half = 0.5 * n * cell - 2.0 * cell;
    if (x - cx).abs() >= half || (z - cz).abs() >= half {
        return None;
    }
    let n = n as i64;
    let i = ((x / cell).floor() as i64).rem_euclid(n);
    let j = ((z / cell).floor() as i64).rem_euclid(n);
    Some((j * n + i) as u32)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn params_match_wgsl() {
        use crate::shaders::{check_layout, compose_module, rust_layout};
        let m = compose_module("water.particle_foam", WGSL).unwrap();
        let rust = rust_layout!(FoamParams { window, decay });
        if let Err(e) = check_layout(&m, "FoamParams", rust) {
            panic!("{e}");
        }
    }

    #[test]
    fn cells_wrap_and_the_window_follows_the_camera() {
        let p = FoamParams::new([100.3, -7.9], 1.0 / 30.0);
        assert!(cell_of(&p, 100.0, -8.0).is_some());
        assert!(cell_of(&p, 100.0 + 40.0, -8.0).is_none());
        // one world cell apart: neighbours in the map, wrapping at the edge
        let a = cell_of(&p, 100.0, -8.0).unwrap();
        let b = cell_of(&p, 100.0 + CELL_M, -8.0).unwrap();
        assert_eq!((a + 1) % CELLS, b % CELLS);
        // the same point from another window lands in the same cell
        let q = FoamParams::new([110.0, -2.0], 1.0 / 30.0);
        assert_eq!(cell_of(&q, 100.0, -8.0), Some(a));
        // a frame of 0 s does not fade, 2.5 s fades to 1/e
        assert_eq!(FoamParams::new([0.0; 2], 0.0).decay[0], 1.0);
        assert!((FoamParams::new([0.0; 2], FOAM_SECONDS).decay[0] - (-1.0f32).exp()).abs() < 1e-6);
    }
}
