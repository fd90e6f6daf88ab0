//! Dynamic surface interaction (issue 14, part 1; the seed's "Things for the Future": "dynamic
//! surface interaction"): a small wave field on a grid that follows the camera, pushed by the
//! scene's floating objects, added to the FFT ocean where it is drawn (`water.surface`) and
//! where the physics asks (the surface handed to floating objects).
//!
//! * **The scheme** is Tessendorf's iWave ("Interactive Water Surfaces", Game Programming
//!   Gems 4, 2004): `∂²h/∂t² + α ∂h/∂t = −g √(−∇²) h + f`, whose operator has the symbol |k|
//!   (deep-water dispersion, ω² = g|k|: what gives a moving boat its Kelvin wake). The GPU has
//!   no FFT here, so √(−∇²) is a radial convolution of up to 113 taps ([`kernel`]: iWave's
//!   kernel shape, its weights fitted to |k|), and the step runs as a compute shader
//!   (`interaction.wgsl`) at a fixed Δt (`step`, 1/15 s by default), as many steps a frame as
//!   the frame's time holds, so the field is the same at any frame rate. Its borders absorb
//!   (Cerjan et al., "A nonreflecting boundary condition for discrete acoustic and elastic
//!   wave equations", Geophysics 1985). The scheme is written out in [`twin`].
//! * **The CPU twin** ([`twin::Field`]) runs the same steps with the same inputs; the physics
//!   reads it ([`surface::WaterNow`], ocean + field), so a body behind the boat feels the
//!   wake. The GPU and the twin agree to 1e-5 of the field's range after 300 steps (`tests`).
//! * **Pushers** ([`pushers`]): each floating object presses a Gaussian patch per footprint
//!   width along its length (a 6 m × 2.2 m boat: three of σ = 1.2 m), at its kinematic pose
//!   (its animation) at each fixed step's time.
//! * **The grid** (`cells`² of `cell_size` m) follows the camera in whole cells, its centre
//!   `lead` of its width ahead of the camera; a move is a shift read by the next step (cells
//!   that come in are still water).
//! * **Determinism.** The steps fall at fixed times k·Δt of the scene clock. On the first
//!   frame, after a jump of the clock (backwards, or more than 16 steps ahead) or a change of
//!   settings, the twin starts from still water `warm_up` seconds before and steps to now (the
//!   grid where the camera is now), and its state is uploaded to the GPU: `seafrost render
//!   --time T` shows the wake developed at T, the same on every run.
//! * **Cost.** Nothing is stepped or recorded (the pass is skipped) when nothing pushes and
//!   the field is flat; docs/PERFORMANCE.md has the pass's cost on lavapipe.

pub mod gpu;
pub mod kernel;
pub mod pushers;
pub use pushers::Pushing;
pub mod surface;
pub mod twin;

#[cfg(test)]
mod tests;

use crate::frame::{FrameContext, Recorder, names};
use crate::gpu::Gpu;
use crate::scene::Scene;
use glam::Vec3;
use kernel::Tap;
use twin::{Field, StepParams};

crate::settings_struct! {
    /// The interactive wave field (`[render.interaction]`).
    #[derive(Clone, Copy, Debug, PartialEq)]
    pub struct InteractionSettings in "interaction" {
        /// The field at all (with water and floating objects in the scene).
        pub enabled: bool = true => "enabled";
        /// Cells per side (rounded down to a multiple of 16), 16..=256.
        pub cells: u32 = 128 => "cells per side", range(16, gpu::MAX_CELLS);
        /// Cell size, metres. The kernel carries waves of 3.5 to 10.5 cells well: at 0.8 m, the
        /// island boat's (3.3 m/s: transverse waves of 7 m, the cusp's 4.7 m).
        pub cell_size: f32 = 0.8 => "cell size (m)", range(0.05, 4.0);
        /// The fixed step, seconds. 1/15 s keeps 20 steps in the period of the shortest wave
        /// the kernel carries on 0.8 m cells (1.3 s), and halves 1/30 s's cost.
        pub step: f32 = 1.0 / 15.0 => "step (s)", range(0.004, 0.1);
        /// Damping α inside the grid, 1/s.
        pub damping: f32 = 0.05 => "damping (1/s)", range(0.0, 10.0);
        /// Width of the absorbing border, cells.
        pub border: u32 = 12 => "border (cells)", range(1, 64);
        /// Damping rate at the grid's edge (the taper's exp(−rate·Δt·s²)), 1/s.
        pub border_damping: f32 = 8.0 => "border damping (1/s)", range(0.0, 100.0);
        /// Kernel radius, cells: 6 (113 taps) carries |k| within 4 % over waves of 3.5–10.5
        /// cells; 4 (49 taps) within 5 % over 5–8 only, and the boat's wake then measures 32°.
        pub taps: u32 = 6 => "kernel radius (cells)", range(2, kernel::MAX_RADIUS);
        /// Pressure of a pusher at its centre, m/s².
        pub strength: f32 = 12.0 => "push (m/s²)", range(0.0, 100.0);
        /// History simulated on the CPU before the first frame, seconds.
        pub warm_up: f32 = 12.0 => "warm-up (s)", range(0.0, 120.0);
        /// The grid's centre ahead of the camera, as a fraction of its width.
        pub lead: f32 = 0.25 => "lead (× width)", range(0.0, 0.5);
    }
}

impl crate::schema::Panel for InteractionSettings {
    const TITLE: &'static str = "Interaction (wakes)";
    const ROWS: &'static [crate::schema::Row] = {
        use crate::schema::Row;
        &[
            Row::Keys(&["enabled", "cells", "cell_size", "step"]),
            Row::Keys(&["damping", "border", "border_damping", "taps"]),
            Row::Keys(&["strength", "warm_up", "lead"]),
        ]
    };
}

impl InteractionSettings {
    /// Cells per side as used: a multiple of 16 (the texture copy's row alignment).
    pub fn grid_cells(&self) -> usize {
        ((self.cells.clamp(16, gpu::MAX_CELLS) / 16) * 16) as usize
    }
}

/// The field at one instant, for the physics: heights on the grid (row-major) and where the
/// grid lies.
#[derive(Clone, Debug, Default)]
pub struct Snapshot {
    pub h: Vec<f32>,
    pub n: usize,
    pub dx: f32,
    /// World x, z of cell (0, 0)'s centre.
    pub origin: [f32; 2],
}

impl seafrost_ocean::HeightField for Snapshot {
    fn height_slope(&self, x: f32, z: f32) -> (f32, [f32; 2]) {
        seafrost_ocean::sample_grid(&self.h, (self.n, self.n), self.dx, self.origin, (x, z))
    }
}

/// The field's CPU twin, its GPU simulation and the per-frame state that drives both.
pub struct Interaction {
    gpu: gpu::FieldGpu,
    twin: Field,
    taps: Vec<Tap>,
    applied: Option<InteractionSettings>,
    /// World cell index of cell (0, 0).
    origin: [i64; 2],
    /// The scene time the field is at.
    at: Option<f64>,
    /// This frame's steps for the GPU.
    steps: Vec<StepParams>,
    /// The GPU's state must be replaced by the twin's.
    upload: bool,
    active: bool,
    now: Option<Snapshot>,
    prev: Option<Snapshot>,
    /// The CPU time of the last prepare, ms (the twin's steps), and the steps it took.
    pub cpu_ms: f64,
    pub steps_taken: usize,
    /// The last step's pushers (cells of the grid now).
    last_pushers: Vec<[f32; 4]>,
}

/// Where the scene's objects push the water at a time: their kinematic world matrices
/// (floating ones not yet placed on the water: `render::prepare::object_worlds(scene, t,
/// None)`), free dynamic bodies at their simulated poses and weights
/// (`crate::water::float::bodies::Bodies::pushing`).
pub type Worlds<'a> = &'a dyn Fn(f32) -> Pushing;

impl Interaction {
    pub fn new(gpu: &Gpu) -> Interaction {
        Interaction {
            gpu: gpu::FieldGpu::new(gpu),
            twin: Field::new(16),
            taps: vec![],
            applied: None,
            origin: [0, 0],
            at: None,
            steps: vec![],
            upload: false,
            active: false,
            now: None,
            prev: None,
            cpu_ms: 0.0,
            steps_taken: 0,
            last_pushers: vec![],
        }
    }

    /// The grid origin (world cells) that puts the camera `lead` behind the centre.
    fn target_origin(s: &InteractionSettings, camera: (Vec3, Vec3)) -> [i64; 2] {
        let n = s.grid_cells() as f32;
        let f = glam::Vec2::new(camera.1.x, camera.1.z).normalize_or_zero();
        let c = glam::Vec2::new(camera.0.x, camera.0.z) + f * (s.lead * n * s.cell_size);
        let o = |v: f32| (v / s.cell_size - 0.5 * n).round() as i64;
        [o(c.x), o(c.y)]
    }

    /// The record of one step with the objects at `worlds` and the grid moved to `origin`.
    fn step_params(
        &self,
        s: &InteractionSettings,
        scene: &Scene,
        worlds: &Pushing,
        origin: [i64; 2],
    ) -> StepParams {
        let shift = [
            (origin[0] - self.origin[0]) as i32,
            (origin[1] - self.origin[1]) as i32,
        ];
        let o = [
            origin[0] as f32 * s.cell_size,
            origin[1] as f32 * s.cell_size,
        ];
        let list = pushers::pushers(scene, worlds, s, o, s.grid_cells() as f32);
        StepParams::new(s, self.taps.len(), shift, &list)
    }

    /// One step of the twin, recorded for the GPU when `record`.
    fn step(
        &mut self,
        s: &InteractionSettings,
        scene: &Scene,
        worlds: Worlds,
        tau: f64,
        origin: [i64; 2],
        record: bool,
    ) {
        let w = worlds(tau as f32);
        let p = self.step_params(s, scene, &w, origin);
        self.twin.step(&self.taps, &p);
        self.origin = origin;
        self.last_pushers = p.pushers[..p.grid[3] as usize].to_vec();
        if record {
            self.steps.push(p);
        }
    }

    /// The field for the physics: the twin's heights with each pusher's own pressure hollow
    /// filled ([`fill_hollows`]).
    fn snapshot(&self, s: &InteractionSettings) -> Snapshot {
        let mut h = self.twin.heights();
        fill_hollows(&mut h, self.twin.n, &self.last_pushers);
        Snapshot {
            h,
            n: self.twin.n,
            dx: s.cell_size,
            origin: [
                self.origin[0] as f32 * s.cell_size,
                self.origin[1] as f32 * s.cell_size,
            ],
        }
    }

    /// Before the objects are placed: step the twin to scene time `t` (fixed steps at k·Δt),
    /// or restart it from `warm_up` seconds of history; keep this frame's steps for the GPU.
    pub fn prepare(
        &mut self,
        gpu: &Gpu,
        s: &InteractionSettings,
        scene: &Scene,
        worlds: Worlds,
        (t, dt): (f32, f32),
        camera: (Vec3, Vec3),
    ) {
        let start = std::time::Instant::now();
        self.steps.clear();
        let floating = scene.objects.iter().any(|o| o.floating.is_some());
        if !s.enabled || !floating {
            self.active = false;
            (self.now, self.prev, self.applied, self.at) = (None, None, None, None);
            return;
        }
        let step = f64::from(s.step);
        let t = f64::from(t);
        let k_now = (t / step).floor() as i64;
        let target = Self::target_origin(s, camera);
        let restart = self.applied != Some(*s)
            || self.at.is_none_or(|a| {
                t < a || ((t / step).floor() - (a / step).floor()) as usize > gpu::MAX_STEPS
            });
        if restart {
            let n = s.grid_cells();
            if self.twin.n != n {
                self.twin = Field::new(n);
            }
            if self.applied.is_none_or(|a| a.taps != s.taps) {
                self.taps = kernel::taps(s.taps);
                self.gpu.set_taps(gpu, &self.taps);
            }
            self.twin.clear();
            self.origin = target;
            self.applied = Some(*s);
            let k0 = ((t - f64::from(s.warm_up)) / step).floor() as i64;
            let k_prev = ((t - f64::from(dt)) / step).floor() as i64;
            self.prev = None;
            for k in k0 + 1..=k_now {
                self.step(s, scene, worlds, k as f64 * step, target, false);
                if k == k_prev {
                    self.prev = Some(self.snapshot(s));
                }
            }
            self.upload = true;
        } else {
            let k_at = (self.at.unwrap_or(t) / step).floor() as i64;
            self.prev = self.now.take();
            for k in k_at + 1..=k_now {
                self.step(s, scene, worlds, k as f64 * step, target, true);
            }
        }
        self.at = Some(t);
        self.steps_taken = self.steps.len();
        let o = [
            target[0] as f32 * s.cell_size,
            target[1] as f32 * s.cell_size,
        ];
        let n = s.grid_cells() as f32;
        let pushing = self.steps.iter().any(|p| p.grid[3] > 0)
            || !pushers::pushers(scene, &worlds(t as f32), s, o, n).is_empty();
        let flat = self.twin.max_abs() < 1e-6;
        if !pushing && flat {
            // Still water and nothing to disturb it: nothing to step, draw or feel.
            if self.active {
                self.twin.clear();
                self.upload = true;
            }
            self.active = false;
            self.steps.clear();
            (self.now, self.prev) = (None, None);
        } else {
            if !self.active {
                self.upload = true;
            }
            self.active = true;
            let now = self.snapshot(s);
            self.prev = self.prev.take().or_else(|| Some(now.clone()));
            self.now = Some(now);
        }
        if self.upload && self.active {
            // The twin's state is already at t: the GPU takes it and steps nothing this frame.
            self.gpu.upload(gpu, &self.twin.cells);
            self.upload = false;
            self.steps.clear();
        }
        self.cpu_ms = start.elapsed().as_secs_f64() * 1e3;
    }

    /// `water.interaction`: this frame's steps and the publish into the water's texture.
    /// False (nothing recorded) when the field is flat and nothing pushes.
    pub fn record(&mut self, ctx: &FrameContext, rec: &mut Recorder) -> bool {
        if !self.active {
            return false;
        }
        let n = self.twin.n as u32;
        let (g, steps) = (&mut self.gpu, &self.steps);
        rec.scope(names::WATER_INTERACTION, |enc, stats, _| {
            g.record(ctx.gpu, enc, steps, n);
            stats.ran(names::WATER_INTERACTION);
        });
        true
    }

    /// What water.wgsl needs: [x, z of cell (0, 0)'s centre, cell size, cells per side], the
    /// last 0 when there is no field to add.
    pub fn window(&self) -> [f32; 4] {
        match (&self.now, self.active) {
            (Some(s), true) => [s.origin[0], s.origin[1], s.dx, s.n as f32],
            _ => [0.0; 4],
        }
    }

    /// The texture water.wgsl reads ([h, ∂h/∂x, ∂h/∂z, 0], slopes per cell).
    pub fn view(&self) -> &wgpu::TextureView {
        &self.gpu.view
    }

    /// The field now and a frame ago, for the physics (None: flat).
    pub fn now(&self) -> Option<&Snapshot> {
        self.now.as_ref()
    }

    pub fn prev(&self) -> Option<&Snapshot> {
        self.prev.as_ref()
    }

    /// The GPU simulation (tests).
    pub fn gpu_field(&self) -> &gpu::FieldGpu {
        &self.gpu
    }

    /// The CPU twin (tests).
    pub fn twin(&self) -> &Field {
        &self.twin
    }
}

/// Fill each pusher's own hollow in `h` (an `n`² grid): within 2σ of its centre the height
/// blends (smoothstep from σ to 2σ) to the mean of the ring 2σ to 2σ + 1.5 cells out.
///
/// A pressure patch presses a hollow under itself; the body that presses it *is* that hollow
/// (its hull's displacement is its `floating.draft`), so the body must float on the water
/// around it, not sink into its own hollow and tip into its slopes (measured before this: the
/// island's boat sank past its deck at `strength` = 30). The wake outside the patches is
/// kept: a body behind the boat feels it. The drawn field keeps the hollow, under the hull.
pub fn fill_hollows(h: &mut [f32], n: usize, pushers: &[[f32; 4]]) {
    let n = n as i32;
    for p in pushers {
        let r_in = 2.0 * p[2];
        let r_out = r_in + 1.5;
        let reach = r_out.ceil() as i32 + 1;
        let (ci, cj) = (p[0].round() as i32, p[1].round() as i32);
        let cells = || {
            ((cj - reach).max(0)..(cj + reach + 1).min(n)).flat_map(move |j| {
                ((ci - reach).max(0)..(ci + reach + 1).min(n)).map(move |i| {
                    let (x, z) = (i as f32 - p[0], j as f32 - p[1]);
                    (i, j, (x * x + z * z).sqrt())
                })
            })
        };
        let (mut sum, mut count) = (0.0f64, 0u32);
        for (i, j, r) in cells() {
            if (r_in..r_out).contains(&r) {
                sum += f64::from(h[(j * n + i) as usize]);
                count += 1;
            }
        }
        if count == 0 {
            continue;
        }
        let mean = (sum / f64::from(count)) as f32;
        for (i, j, r) in cells() {
            if r < r_in {
                let t = ((r - p[2]) / (r_in - p[2])).clamp(0.0, 1.0);
                let w = t * t * (3.0 - 2.0 * t);
                let c = &mut h[(j * n + i) as usize];
                *c = mean + (*c - mean) * w;
            }
        }
    }
}
