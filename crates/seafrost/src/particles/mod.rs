//! The GPU particle system: `particles.simulate` (compute) and `particles.draw` (sprites).
//!
//! **The seed.** "Crysis Next-Gen Effects" (GDC 2008) lists among the water's effects "water
//! particles similar to soft-particles": spray and splashes drawn as sprites that do not cut
//! hard lines where they meet the water and the scene. Soft particles are Lorach's (T. Lorach,
//! "Soft Particles", NVIDIA whitepaper, 2007): a sprite reads the depth of what is behind it
//! and fades out as it gets close, through a contrast curve, over a distance in metres.
//!
//! **What we built** (see docs/PARTICLES.md for the why):
//!
//! * Emitters come from the scene (`[[emitters]]`, [`crate::scene::Emitter`]): a shape, a
//!   rate, a lifetime, a velocity and its spread, gravity, drag towards a wind, size and
//!   colour over life, a procedural sprite (soft blob or smoke puff), a blend mode, the soft
//!   distance, what the water does to them and their foam.
//! * **Simulation** (`simulate.wgsl`, twin [`cpu`]): every emitter owns `capacity` slots of
//!   one storage buffer (additive emitters first, then the alpha ones). A frame brings the
//!   state to step `floor(t · 120)` of a fixed 1/120 s step ([`cpu::Clock`]) — one dispatch,
//!   each invocation looping over the frame's steps for its slot: births from a hash of
//!   (seed, spawn index) by a per-step table of birth counts computed on the CPU in f64,
//!   semi-implicit Euler, and the water surface (the FFT displacement the water pass draws,
//!   inverted by the same fixed-point steps as `water.underwater`'s waterline; a flat sea
//!   with the sum of sines or none). Then each live particle is appended to its emitter's
//!   list (within the emitter's range of an instance buffer) with an atomic counter that is
//!   the instance count of the emitter's indirect draw.
//! * **Drawing** (`draw.wgsl`): instanced quads (6 vertices from the vertex index, no vertex
//!   buffer but the instance list), facing the camera; the fragment reads the Depth target
//!   (the scene's and, after `water.surface`, the water's) and applies
//!   [`cpu::soft_fade`]; lit by the sun with its cascaded shadow (`sun_shadow_factor`) and the
//!   sky's hemisphere ambient, fogged as the scene. Additive emitters are drawn first and
//!   not sorted (their sum does not depend on order); then the alpha-blended emitters, one
//!   draw each, back to front by their distance from the camera (sorted on the CPU), each
//!   list itself back to front by a bitonic sort on the GPU ([`sort`]).
//!
//! * **Spray** ([`spray`]): emitters fed by a per-frame list of bursts instead of a rate and a
//!   shape (the renderer's spray and splashes, `crate::render::spray`); their birth counter is
//!   kept here across frames ([`Particles::set_feeds`]).
//!
//! **When it runs.** `particles.simulate` is skipped without emitters; `particles.draw` also
//! when no particle can be alive (none born within a lifetime). The counter `particles_live`
//! is the GPU's count, read back without stalling (a frame or two late).

pub mod coverage;
pub mod cpu;
mod order;
pub use order::draw_order;
mod readback;
pub mod sort;
pub mod spray;

use crate::frame::{FrameContext, Recorder, names};
use crate::gpu::Gpu;
use crate::gpu::formats::HDR_FORMAT;
use crate::gpu::util::{self, layout};
use crate::scene::emitter::{Blend, Emitter, EmitterShape, MAX_EMITTERS, OnWater, Sprite};
use crate::water::particle_foam::{FoamParams, ParticleFoam};
use cpu::{Advance, Clock, Particle, STEP};

pub const SIMULATE_WGSL: &str = include_str!("simulate.wgsl");
pub const DRAW_WGSL: &str = include_str!("draw.wgsl");

/// Most steps one frame runs (more than the longest lifetime, 15 s, needs after a jump).
pub const MAX_STEPS_PER_FRAME: u32 = 2048;
/// Name of the live-particle counter in `FrameStats::counters`.
pub const LIVE_COUNTER: &str = "particles_live";
/// Name of the counter of this frame's spray bursts ([`spray`]).
pub const SPRAY_BURSTS_COUNTER: &str = "spray_bursts";

/// Keep in sync with `Emitter` in simulate.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct EmitterGpu {
    pub position: [f32; 4],
    pub extent: [f32; 4],
    pub velocity: [f32; 4],
    pub gravity: [f32; 4],
    pub wind: [f32; 4],
    pub look: [f32; 4],
    pub color0: [f32; 4],
    pub color1: [f32; 4],
    pub slots: [u32; 4],
    pub spawn: [u32; 4],
}

impl EmitterGpu {
    /// Emitter `e` in slots from `base`, for a frame whose first step is `start`.
    pub fn new(e: &Emitter, base: u32, start: u64) -> EmitterGpu {
        let shape = match e.shape {
            EmitterShape::Point => 0.0,
            EmitterShape::Sphere => 1.0,
            EmitterShape::Box => 2.0,
            EmitterShape::Disc => 3.0,
        };
        let [x, y, z] = e.position;
        let v4 = |v: [f32; 3], w: f32| [v[0], v[1], v[2], w];
        let born = e.spawned_before(start);
        let cap = e.capacity();
        EmitterGpu {
            position: [x, y, z, shape],
            extent: v4(e.extent, e.velocity_spread),
            velocity: v4(e.velocity, e.drag),
            gravity: v4(e.gravity, e.restitution),
            wind: v4(e.wind, e.lit),
            look: [
                e.size[0],
                e.size[1],
                e.soft_distance,
                match e.sprite {
                    Sprite::Soft => 0.0,
                    Sprite::Smoke => 1.0,
                },
            ],
            color0: e.color_start,
            color1: e.color_end,
            slots: [base, cap, e.lifetime_steps(), e.seed],
            spawn: [
                born as u32,
                (born % cap as u64) as u32,
                match e.on_water {
                    OnWater::Die => 0,
                    OnWater::Bounce => 1,
                    OnWater::Ignore => 2,
                },
                foam_counts(e.foam),
            ],
        }
    }
}

/// The foam counts a particle drowned with `foam` adds to its cell (`spawn.w`).
pub fn foam_counts(foam: f32) -> u32 {
    (foam * crate::water::particle_foam::COUNTS_PER_UNIT) as u32
}

/// Keep in sync with `Sim` in simulate.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct SimUniform {
    pub counts: [u32; 4],
    pub lists: [u32; 4],
    pub water: [f32; 4],
    pub frame: [f32; 4],
    pub foam: [f32; 4],
}

/// One sprite of a draw list (`Instance` in simulate.wgsl; the draw's instance buffer).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Instance {
    pub pos_size: [f32; 4],
    pub color: [f32; 4],
    pub misc: [f32; 4],
}

/// The water the particles collide with.
#[derive(Clone, Copy)]
pub struct WaterSurface<'a> {
    /// The FFT displacement `[λDx, h, λDz, J]`; None: a flat sea at `sea_level`.
    pub displacement: Option<&'a wgpu::Texture>,
    /// Patch size L (m) and grid size N of the displacement.
    pub tile: (f32, f32),
    pub sea_level: f32,
    /// World y that no point of the surface reaches (a flat sea: `sea_level`; an FFT sea:
    /// [`ceiling`] of its displacement). A particle above it skips the surface query: the
    /// query could only say "above".
    pub ceiling: f32,
    /// The foam map that drowned particles add to, and the camera's (x, z) its window is
    /// centred on.
    pub foam: Option<(&'a ParticleFoam, [f32; 2])>,
}

/// [`WaterSurface::ceiling`] of an FFT sea at `sea_level` with displacement texels
/// `[λDx, h, λDz, J]`: the highest h (the surface's height anywhere is a bilinear blend of
/// texels' h) plus a millimetre for the blend's rounding.
pub fn ceiling(sea_level: f32, displacement: &[[f32; 4]]) -> f32 {
    let top = displacement
        .iter()
        .map(|t| t[1])
        .fold(f32::NEG_INFINITY, f32::max);
    if top.is_finite() {
        sea_level + top + 1e-3
    } else {
        f32::INFINITY
    }
}

/// The camera the alpha lists are sorted for: its position and unit forward axis.
#[derive(Clone, Copy, Debug)]
pub struct SortView {
    pub position: glam::Vec3,
    pub forward: glam::Vec3,
}

/// Where each emitter's slots are: additive emitters first, then the alpha ones, each in
/// scene order.
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    /// Per scene emitter: its first slot and its capacity.
    pub ranges: Vec<(u32, u32)>,
    /// Slots of the additive emitters (the alpha list starts there).
    pub additive: u32,
    /// All slots.
    pub total: u32,
}

impl Layout {
    pub fn of(emitters: &[Emitter]) -> Layout {
        let mut ranges = vec![(0, 0); emitters.len()];
        let mut base = 0;
        let mut additive = 0;
        for pass in [Blend::Additive, Blend::Alpha] {
            for (i, e) in emitters.iter().enumerate() {
                if e.blend == pass {
                    ranges[i] = (base, e.capacity());
                    base += e.capacity();
                }
            }
            if pass == Blend::Additive {
                additive = base;
            }
        }
        Layout {
            ranges,
            additive,
            total: base,
        }
    }
}

/// The buffers sized for one set of emitters.
struct Sized {
    emitters: Vec<Emitter>,
    layout: Layout,
    particles: wgpu::Buffer,
    instances: wgpu::Buffer,
    /// The alpha emitters' lists back to front (same layout as `instances`).
    sorted: wgpu::Buffer,
}

/// The particle system's pipelines and buffers.
pub struct Particles {
    sim_pipeline: wgpu::ComputePipeline,
    sim_layout: wgpu::BindGroupLayout,
    draw_layout: wgpu::BindGroupLayout,
    additive_pipeline: wgpu::RenderPipeline,
    alpha_pipeline: wgpu::RenderPipeline,
    sim_buf: wgpu::Buffer,
    emitter_buf: wgpu::Buffer,
    spawn_buf: wgpu::Buffer,
    args_buf: wgpu::Buffer,
    flat: wgpu::Texture,
    /// Stands in for the foam counts without water.
    no_foam: wgpu::Buffer,
    sized: Option<Sized>,
    clock: Clock,
    readback: readback::AsyncReadback,
    /// Indirect draws from the lists' atomic counts (else one instance per slot, dead ones
    /// of size 0).
    indirect: bool,
    /// Particles may be alive this frame (set by the simulation).
    may_draw: bool,
    sorter: sort::Sorter,
    /// The alpha lists were sorted this frame (the alpha draws read `Sized::sorted`).
    sorted: bool,
    /// The bursts of the fed emitters ([`spray`]), by emitter index, for the next frame.
    feeds: Vec<Option<Vec<crate::water::spray::Burst>>>,
    /// Per fed emitter: particles born since the last reset, and the last step with a birth.
    fed: Vec<(u64, Option<u64>)>,
    /// This frame's bursts of every fed emitter ([`spray::BurstGpu`], [`spray::MAX_BURSTS`]).
    burst_buf: wgpu::Buffer,
    /// The draw's second target, the particles' coverage (TAA's reactive mask).
    pub coverage: coverage::Coverage,
}

/// The indirect draws' arguments at the start of a frame, one per emitter: 6 vertices, no
/// instance yet.
const ARGS_CLEAR: [[u32; 4]; MAX_EMITTERS] = [[6, 0, 0, 0]; MAX_EMITTERS];
/// Bytes of the indirect draws' arguments.
const ARGS_BYTES: u64 = (MAX_EMITTERS * 16) as u64;

impl Particles {
    pub fn new(gpu: &Gpu, frame_layout: &wgpu::BindGroupLayout) -> Particles {
        gpu.scoped(|| Self::build(gpu, frame_layout))
    }

    fn build(gpu: &Gpu, frame_layout: &wgpu::BindGroupLayout) -> Particles {
        let d = &gpu.device;
        let cs = wgpu::ShaderStages::COMPUTE;
        let sim_layout = d.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some(names::PARTICLES_SIMULATE),
            entries: &[
                layout::storage(0, cs, true),
                layout::storage(1, cs, true),
                layout::storage(2, cs, true),
                layout::storage(3, cs, false),
                layout::storage(4, cs, false),
                layout::storage(5, cs, false),
                layout::texture(6, cs, wgpu::TextureViewDimension::D2, false),
                layout::storage(7, cs, false),
                layout::storage(8, cs, true),
            ],
        });
        let module = gpu.shader(names::PARTICLES_SIMULATE, SIMULATE_WGSL);
        let pl = d.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some(names::PARTICLES_SIMULATE),
            bind_group_layouts: &[Some(&sim_layout)],
            immediate_size: 0,
        });
        let sim_pipeline = d.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some(names::PARTICLES_SIMULATE),
            layout: Some(&pl),
            module: &module,
            entry_point: Some("simulate"),
            compilation_options: Default::default(),
            cache: None,
        });
        let fs = wgpu::ShaderStages::FRAGMENT;
        let draw_layout = d.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some(names::PARTICLES_DRAW),
            entries: &[layout::texture(
                0,
                fs,
                wgpu::TextureViewDimension::D2,
                false,
            )],
        });
        let dpl = d.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some(names::PARTICLES_DRAW),
            bind_group_layouts: &[Some(frame_layout), Some(&draw_layout)],
            immediate_size: 0,
        });
        let draw_module = gpu.shader(names::PARTICLES_DRAW, DRAW_WGSL);
        let pipeline = |label: &str, color: wgpu::BlendComponent| {
            let attrs = wgpu::vertex_attr_array![0 => Float32x4, 1 => Float32x4, 2 => Float32x4];
            d.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(label),
                layout: Some(&dpl),
                vertex: wgpu::VertexState {
                    module: &draw_module,
                    entry_point: Some("vs_sprite"),
                    compilation_options: Default::default(),
                    buffers: &[Some(wgpu::VertexBufferLayout {
                        array_stride: std::mem::size_of::<Instance>() as u64,
                        step_mode: wgpu::VertexStepMode::Instance,
                        attributes: &attrs,
                    })],
                },
                primitive: wgpu::PrimitiveState::default(),
                depth_stencil: None,
                multisample: Default::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &draw_module,
                    entry_point: Some("fs_sprite"),
                    compilation_options: Default::default(),
                    targets: &[
                        Some(wgpu::ColorTargetState {
                            format: HDR_FORMAT,
                            blend: Some(wgpu::BlendState {
                                color,
                                alpha: wgpu::BlendComponent {
                                    src_factor: wgpu::BlendFactor::Zero,
                                    dst_factor: wgpu::BlendFactor::One,
                                    operation: wgpu::BlendOperation::Add,
                                },
                            }),
                            write_mask: wgpu::ColorWrites::ALL,
                        }),
                        Some(wgpu::ColorTargetState {
                            format: coverage::COVERAGE_FORMAT,
                            blend: Some(wgpu::BlendState {
                                color: coverage::COVERAGE_BLEND,
                                alpha: coverage::COVERAGE_BLEND,
                            }),
                            write_mask: wgpu::ColorWrites::ALL,
                        }),
                    ],
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        let additive_pipeline = pipeline(
            "particles.draw.additive",
            wgpu::BlendComponent {
                src_factor: wgpu::BlendFactor::One,
                dst_factor: wgpu::BlendFactor::One,
                operation: wgpu::BlendOperation::Add,
            },
        );
        let alpha_pipeline = pipeline(
            "particles.draw.alpha",
            wgpu::BlendComponent {
                src_factor: wgpu::BlendFactor::One,
                dst_factor: wgpu::BlendFactor::OneMinusSrcAlpha,
                operation: wgpu::BlendOperation::Add,
            },
        );
        let sim_buf = util::storage_buffer(gpu, "particles.sim", std::mem::size_of::<SimUniform>());
        let emitter_buf = util::storage_buffer(
            gpu,
            "particles.emitters",
            MAX_EMITTERS * std::mem::size_of::<EmitterGpu>(),
        );
        let spawn_buf = util::storage_buffer(
            gpu,
            "particles.spawn_table",
            (MAX_STEPS_PER_FRAME as usize + 1) * MAX_EMITTERS * 4,
        );
        let args_buf = d.create_buffer(&wgpu::BufferDescriptor {
            label: Some("particles.draw_args"),
            size: ARGS_BYTES,
            usage: wgpu::BufferUsages::STORAGE
                | wgpu::BufferUsages::INDIRECT
                | wgpu::BufferUsages::COPY_DST
                | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let flat = d.create_texture(&wgpu::TextureDescriptor {
            label: Some("particles.flat_sea"),
            size: wgpu::Extent3d {
                width: 1,
                height: 1,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::Rgba32Float,
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        });
        gpu.queue.write_texture(
            flat.as_image_copy(),
            &[0u8; 16],
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(16),
                rows_per_image: Some(1),
            },
            wgpu::Extent3d {
                width: 1,
                height: 1,
                depth_or_array_layers: 1,
            },
        );
        let no_foam = util::storage_buffer(gpu, "particles.no_foam", 16);
        let burst_buf = util::storage_buffer(
            gpu,
            "particles.bursts",
            spray::MAX_BURSTS * std::mem::size_of::<spray::BurstGpu>(),
        );
        let indirect = gpu
            .adapter
            .get_downlevel_capabilities()
            .flags
            .contains(wgpu::DownlevelFlags::INDIRECT_EXECUTION);
        Particles {
            sim_pipeline,
            sim_layout,
            draw_layout,
            additive_pipeline,
            alpha_pipeline,
            sim_buf,
            emitter_buf,
            spawn_buf,
            args_buf,
            flat,
            no_foam,
            sized: None,
            clock: Clock::default(),
            readback: readback::AsyncReadback::new(gpu, "particles.live", ARGS_BYTES),
            indirect,
            may_draw: false,
            sorter: sort::Sorter::new(gpu),
            sorted: false,
            feeds: Vec::new(),
            fed: Vec::new(),
            burst_buf,
            coverage: Default::default(),
        }
    }

    /// Feed emitter `i` of the next [`Particles::simulate`] from bursts instead of its rate
    /// and shape ([`spray`]); `None` entries stay scene emitters. Taken by that frame.
    pub fn set_feeds(&mut self, feeds: Vec<Option<Vec<crate::water::spray::Burst>>>) {
        self.feeds = feeds;
    }

    /// Particles born so far by fed emitter `i` (since the last restart; 0 for others).
    pub fn fed_born(&self, i: usize) -> u64 {
        self.fed.get(i).map_or(0, |f| f.0)
    }

    /// Whether the draws are indirect (from the atomic counts).
    pub fn indirect(&self) -> bool {
        self.indirect
    }

    /// Draw every slot (dead ones at size 0) instead of the counted lists, as on an adapter
    /// without `INDIRECT_EXECUTION` (for the tests of that path on adapters that have it).
    pub fn set_direct_draws(&mut self) {
        self.indirect = false;
    }

    /// The slots' layout of the current emitters.
    pub fn layout(&self) -> Option<&Layout> {
        self.sized.as_ref().map(|s| &s.layout)
    }

    /// The particle slots (`Particle`s, [`Layout::total`] of them), for tests.
    pub fn particle_buffer(&self) -> Option<&wgpu::Buffer> {
        self.sized.as_ref().map(|s| &s.particles)
    }

    /// The draw lists (`Instance`s in each emitter's slot range) and the alpha lists sorted,
    /// for tests.
    pub fn instance_buffers(&self) -> Option<(&wgpu::Buffer, &wgpu::Buffer)> {
        self.sized.as_ref().map(|s| (&s.instances, &s.sorted))
    }

    /// The live count of the latest frame read back (all emitters), if any yet.
    pub fn live(&self) -> Option<u32> {
        let b = self.readback.latest()?;
        let w: &[u32] = bytemuck::cast_slice(b);
        Some(w.chunks_exact(4).map(|a| a[1]).sum())
    }

    /// Make buffers for `emitters` unless they are the current ones.
    fn ensure(&mut self, gpu: &Gpu, emitters: &[Emitter]) {
        if self.sized.as_ref().is_some_and(|s| s.emitters == emitters) {
            return;
        }
        let layout = Layout::of(emitters);
        let n = layout.total.max(1) as u64;
        let particles = gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("particles.slots"),
            size: n * std::mem::size_of::<Particle>() as u64,
            usage: wgpu::BufferUsages::STORAGE
                | wgpu::BufferUsages::COPY_SRC
                | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let instance_buffer = |label| {
            gpu.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: sort::instance_bytes(n as u32),
                usage: wgpu::BufferUsages::STORAGE
                    | wgpu::BufferUsages::VERTEX
                    | wgpu::BufferUsages::COPY_SRC,
                mapped_at_creation: false,
            })
        };
        let instances = instance_buffer("particles.instances");
        let sorted = instance_buffer("particles.sorted");
        self.sized = Some(Sized {
            emitters: emitters.to_vec(),
            layout,
            particles,
            instances,
            sorted,
        });
        self.clock.reset();
        self.readback.clear();
        self.fed = vec![(0, None); emitters.len()];
    }

    /// Bring the particles of `emitters` to scene time `time` and write the draw lists
    /// (`particles.simulate` without a frame: the tests call it). `time` is the frame's; the
    /// surface is the water's at that time (every step of the frame collides with it).
    /// Returns the steps run.
    pub fn simulate(
        &mut self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        emitters: &[Emitter],
        time: f32,
        water: Option<WaterSurface>,
        view: Option<SortView>,
    ) -> Advance {
        // (a scene's emitters are validated: at most MAX_EMITTERS)
        let emitters = &emitters[..emitters.len().min(MAX_EMITTERS)];
        self.readback.collect();
        self.ensure(gpu, emitters);
        let warm = cpu::warm_steps(emitters).min(MAX_STEPS_PER_FRAME);
        let adv = self.clock.advance(time, warm);
        let sized = self.sized.as_ref().expect("ensure made the buffers");
        // births before each step, relative to the first step's
        let rows = adv.steps as usize + 1;
        let mut table = vec![0u32; rows * MAX_EMITTERS];
        let mut gpu_emitters = [EmitterGpu::default(); MAX_EMITTERS];
        let feeds = std::mem::take(&mut self.feeds);
        let mut bursts: Vec<spray::BurstGpu> = Vec::new();
        for (i, e) in emitters.iter().enumerate() {
            gpu_emitters[i] = EmitterGpu::new(e, sized.layout.ranges[i].0, adv.start);
            if let Some(Some(list)) = feeds.get(i) {
                // a fed emitter: this frame's bursts, after its cumulative count
                let fed = &mut self.fed[i];
                if adv.reset {
                    *fed = (0, None);
                }
                let cap = e.capacity();
                let first = bursts.len();
                let (packed, total) = spray::pack(list, cap, spray::MAX_BURSTS - first);
                let total = if adv.steps == 0 { 0 } else { total };
                bursts.extend(packed);
                for (j, n) in spray::births_table(total, adv.steps, adv.reset)
                    .into_iter()
                    .enumerate()
                {
                    table[j * MAX_EMITTERS + i] = n;
                }
                let g = &mut gpu_emitters[i];
                g.position[3] = spray::SHAPE_BURSTS;
                g.extent[0] = first as f32;
                g.extent[1] = (bursts.len() - first) as f32;
                g.spawn[0] = fed.0 as u32;
                g.spawn[1] = (fed.0 % cap as u64) as u32;
                fed.0 += total as u64;
                if total > 0 {
                    fed.1 = Some(adv.start + adv.steps as u64);
                }
                continue;
            }
            let s0 = e.spawned_before(adv.start);
            for j in 0..rows {
                table[j * MAX_EMITTERS + i] = (e.spawned_before(adv.start + j as u64) - s0) as u32;
            }
        }
        let target = adv.start + adv.steps as u64;
        let frac = (time as f64 - target as f64 * STEP as f64).clamp(0.0, STEP as f64) as f32;
        // the foam: none from a restart's catching up (a burst of a lifetime's deaths), which
        // clears the map instead
        let foam = water.and_then(|w| w.foam);
        let foam_window = match foam {
            Some((_, cam)) if !adv.reset => FoamParams::new(cam, 0.0).window,
            _ => [0.0; 4],
        };
        let (wat, disp) = match water {
            Some(w) => match w.displacement {
                Some(t) => ([w.sea_level, w.tile.0, w.tile.1, 1.0], t),
                None => ([w.sea_level, 1.0, 1.0, 1.0], &self.flat),
            },
            None => ([0.0, 1.0, 1.0, 0.0], &self.flat),
        };
        let u = SimUniform {
            counts: [
                adv.steps,
                emitters.len() as u32,
                adv.reset as u32,
                sized.layout.total,
            ],
            lists: [0, self.indirect as u32, 0, 0],
            water: wat,
            frame: [frac, STEP, water.map_or(f32::INFINITY, |w| w.ceiling), 0.0],
            foam: foam_window,
        };
        let q = &gpu.queue;
        q.write_buffer(&self.sim_buf, 0, bytemuck::bytes_of(&u));
        q.write_buffer(&self.emitter_buf, 0, bytemuck::cast_slice(&gpu_emitters));
        q.write_buffer(&self.spawn_buf, 0, bytemuck::cast_slice(&table));
        q.write_buffer(&self.args_buf, 0, bytemuck::cast_slice(&ARGS_CLEAR));
        if !bursts.is_empty() {
            q.write_buffer(&self.burst_buf, 0, bytemuck::cast_slice(&bursts));
        }
        let disp_view = disp.create_view(&Default::default());
        let bind = gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some(names::PARTICLES_SIMULATE),
            layout: &self.sim_layout,
            entries: &[
                entry(0, self.sim_buf.as_entire_binding()),
                entry(1, self.emitter_buf.as_entire_binding()),
                entry(2, self.spawn_buf.as_entire_binding()),
                entry(3, sized.particles.as_entire_binding()),
                entry(4, sized.instances.as_entire_binding()),
                entry(5, self.args_buf.as_entire_binding()),
                entry(6, wgpu::BindingResource::TextureView(&disp_view)),
                entry(
                    7,
                    foam.map_or(&self.no_foam, |(f, _)| &f.counts)
                        .as_entire_binding(),
                ),
                entry(8, self.burst_buf.as_entire_binding()),
            ],
        });
        {
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some(names::PARTICLES_SIMULATE),
                timestamp_writes: None,
            });
            pass.set_pipeline(&self.sim_pipeline);
            pass.set_bind_group(0, &bind, &[]);
            pass.dispatch_workgroups(sized.layout.total.div_ceil(64), 1, 1);
        }
        if let Some((f, cam)) = foam {
            let seconds = if adv.reset {
                f32::INFINITY
            } else {
                adv.steps as f32 * STEP
            };
            f.record_decay(gpu, encoder, &FoamParams::new(cam, seconds));
        }
        // the alpha lists back to front
        let segments: Vec<(u32, u32, u32)> = emitters
            .iter()
            .enumerate()
            .filter(|(_, e)| e.blend == Blend::Alpha)
            .map(|(i, _)| (i as u32, sized.layout.ranges[i].0, sized.layout.ranges[i].1))
            .collect();
        self.sorted = false;
        if let Some(v) = view
            && !segments.is_empty()
        {
            self.sorter.record(
                gpu,
                encoder,
                &segments,
                &sized.instances,
                &sized.sorted,
                &self.args_buf,
                (v.position, v.forward),
                self.indirect,
            );
            self.sorted = true;
        }
        self.readback.copy_from(encoder, &self.args_buf);
        let fed = &self.fed;
        self.may_draw = emitters.iter().enumerate().any(|(i, e)| {
            let life = e.lifetime_steps() as u64;
            if feeds.get(i).is_some_and(|f| f.is_some()) {
                return fed[i].1.is_some_and(|last| last + life >= target);
            }
            e.spawned_before(target) > e.spawned_before(target.saturating_sub(life))
        });
        adv
    }

    /// `particles.simulate`: false (nothing recorded) without emitters. `spray`: the
    /// renderer's spray emitters ([`spray`]) and each one's bursts this frame, after the
    /// scene's emitters (left out when they would pass [`MAX_EMITTERS`] or
    /// [`crate::scene::emitter::MAX_PARTICLES`]).
    pub fn record_simulate(
        &mut self,
        ctx: &FrameContext,
        rec: &mut Recorder,
        water: Option<WaterSurface>,
        spray: Option<(&[Emitter], Vec<Vec<crate::water::spray::Burst>>)>,
    ) -> bool {
        let scene = &ctx.scene.emitters;
        let mut all = scene.clone();
        let mut bursts = 0;
        if let Some((es, feeds)) = spray
            && scene.len() + es.len() <= MAX_EMITTERS
        {
            all.extend_from_slice(es);
            // (a scene near MAX_PARTICLES keeps its own emitters and goes without spray)
            if crate::scene::emitter::validate(&all).is_ok() {
                bursts = feeds.iter().map(Vec::len).sum::<usize>();
                let mut f: Vec<Option<Vec<_>>> = vec![None; scene.len()];
                f.extend(feeds.into_iter().map(Some));
                self.set_feeds(f);
            } else {
                all.truncate(scene.len());
            }
        }
        let emitters = &all;
        // (`Renderer::new` validated the scene; one changed since is not drawn, never a panic)
        if emitters.is_empty() || crate::scene::emitter::validate(emitters).is_err() {
            self.sized = None;
            self.may_draw = false;
            self.feeds.clear();
            return false;
        }
        let water = water.or(ctx.scene.sea.enabled.then_some(WaterSurface {
            displacement: None,
            tile: (1.0, 1.0),
            sea_level: ctx.scene.sea.level,
            ceiling: ctx.scene.sea.level,
            foam: None,
        }));
        rec.scope(names::PARTICLES_SIMULATE, |enc, stats, _| {
            let view = SortView {
                position: ctx.view.position,
                forward: ctx.view.forward,
            };
            self.simulate(ctx.gpu, enc, emitters, ctx.input.time, water, Some(view));
            stats.ran(names::PARTICLES_SIMULATE);
            stats.counter(LIVE_COUNTER, self.live().unwrap_or(0) as f64);
            stats.counter(SPRAY_BURSTS_COUNTER, bursts as f64);
        });
        true
    }

    /// Draw the lists into `color` (loaded), softened against `depth` (`Depth32Float`, bound
    /// as an unfilterable float texture), with the frame's group 0 `frame_bind`. Returns the
    /// draw calls.
    pub fn draw(
        &self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        frame_bind: &wgpu::BindGroup,
        (color, covered): (&wgpu::TextureView, &wgpu::TextureView),
        depth: &wgpu::TextureView,
        camera: glam::Vec3,
    ) -> u32 {
        let Some(sized) = &self.sized else { return 0 };
        let bind = gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some(names::PARTICLES_DRAW),
            layout: &self.draw_layout,
            entries: &[entry(0, wgpu::BindingResource::TextureView(depth))],
        });
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some(names::PARTICLES_DRAW),
            color_attachments: &[
                Some(wgpu::RenderPassColorAttachment {
                    view: color,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Load,
                        store: wgpu::StoreOp::Store,
                    },
                }),
                Some(wgpu::RenderPassColorAttachment {
                    view: covered,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                        store: wgpu::StoreOp::Store,
                    },
                }),
            ],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_bind_group(0, frame_bind, &[]);
        pass.set_bind_group(1, &bind, &[]);
        let stride = std::mem::size_of::<Instance>() as u64;
        let mut calls = 0;
        for (i, alpha) in draw_order(&sized.emitters, camera) {
            let (first, count) = sized.layout.ranges[i];
            if count == 0 {
                continue;
            }
            pass.set_pipeline(if alpha {
                &self.alpha_pipeline
            } else {
                &self.additive_pipeline
            });
            let from = first as u64 * stride;
            let to = (first + count) as u64 * stride;
            let list = if alpha && self.sorted {
                &sized.sorted
            } else {
                &sized.instances
            };
            pass.set_vertex_buffer(0, list.slice(from..to));
            if self.indirect {
                pass.draw_indirect(&self.args_buf, i as u64 * 16);
            } else {
                pass.draw(0..6, 0..count);
            }
            calls += 1;
        }
        calls
    }

    /// `particles.draw`: into the current HDR colour over the Depth target, and their
    /// coverage ([`coverage`]); false when no particle can be alive.
    pub fn record_draw(&mut self, ctx: &FrameContext, rec: &mut Recorder) -> bool {
        if self.sized.is_none() || !self.may_draw {
            self.coverage.skip();
            return false;
        }
        let live = self.live().unwrap_or(0) as u64;
        let mut cov = std::mem::take(&mut self.coverage);
        let covered = cov.begin(ctx.gpu, ctx.size);
        let this = &*self;
        rec.scope(names::PARTICLES_DRAW, |enc, stats, tg| {
            let calls = this.draw(
                ctx.gpu,
                enc,
                ctx.gpu_scene.frame_bind(),
                (tg.hdr_current(), covered),
                &tg.depth_view,
                ctx.view.position,
            );
            stats.ran(names::PARTICLES_DRAW);
            for _ in 0..calls {
                stats.draw(names::PARTICLES_DRAW, 0);
            }
            stats.pass(names::PARTICLES_DRAW).triangles = 2 * live;
        });
        self.coverage = cov;
        true
    }

    /// After the frame's submission (starts the live count's readback).
    pub fn after_submit(&mut self) {
        self.readback.after_submit();
    }
}

fn entry(binding: u32, resource: wgpu::BindingResource<'_>) -> wgpu::BindGroupEntry<'_> {
    wgpu::BindGroupEntry { binding, resource }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shaders::{check_layout, compose_module, rust_layout};

    #[test]
    fn mirrors_match_wgsl() {
        let m = compose_module(names::PARTICLES_SIMULATE, SIMULATE_WGSL).unwrap();
        let rust = rust_layout!(EmitterGpu {
            position,
            extent,
            velocity,
            gravity,
            wind,
            look,
            color0,
            color1,
            slots,
            spawn
        });
        if let Err(e) = check_layout(&m, "Emitter", rust) {
            panic!("{e}");
        }
        let rust = rust_layout!(SimUniform {
            counts,
            lists,
            water,
            frame,
            foam
        });
        if let Err(e) = check_layout(&m, "Sim", rust) {
            panic!("{e}");
        }
        let rust = rust_layout!(Particle { pos, age, vel, id });
        if let Err(e) = check_layout(&m, "Particle", rust) {
            panic!("{e}");
        }
        let rust = rust_layout!(Instance {
            pos_size,
            color,
            misc
        });
        if let Err(e) = check_layout(&m, "Instance", rust) {
            panic!("{e}");
        }
        compose_module(names::PARTICLES_DRAW, DRAW_WGSL).unwrap();
    }

    #[test]
    fn additive_emitters_come_first() {
        let a = Emitter {
            blend: Blend::Alpha,
            rate: 10.0,
            ..Default::default()
        };
        let b = Emitter {
            blend: Blend::Additive,
            rate: 20.0,
            ..Default::default()
        };
        let l = Layout::of(&[a.clone(), b.clone(), a.clone()]);
        assert_eq!(l.additive, b.capacity());
        assert_eq!(l.ranges[1], (0, b.capacity()));
        assert_eq!(l.ranges[0], (b.capacity(), a.capacity()));
        assert_eq!(l.ranges[2], (b.capacity() + a.capacity(), a.capacity()));
        assert_eq!(l.total, b.capacity() + 2 * a.capacity());
    }
}
