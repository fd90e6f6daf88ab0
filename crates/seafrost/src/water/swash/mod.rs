//! Swash and wet sand (`water.swash`, issue 14 part 3): after each wave of the shore's swell
//! breaks, a sheet of foamy water runs up the beach and back down, and the sand behind it is
//! darker, drying until the next wave.
//!
//! The seed lists "surface interaction with shoreline" among its things for the future and
//! says no more; this is what beaches show.
//!
//! * **When** ([`cpu::shoreline`], once per shore field): the swell's complex amplitude `A`
//!   where it breaks (water 0.4 to 1.5 m deep) is carried up the beach to every cell within
//!   `reach` metres, breadth first from the nearest breaking cell. The phase of `A e^{−iωt}`
//!   there is the swash's cycle, so each stretch of beach is reached when its own wave
//!   arrives, and the cycle lasts the swell's period.
//! * **How far** (`swash.wgsl`): the run-up height by Hunt's formula, `R = ξ·H` with the surf
//!   similarity `ξ = tan β / √(H / L0)`, H the breaking height there (2|A|), β the beach's
//!   slope (from the bathymetry), L0 the deep-water wavelength `g T² / 2π`; at most 2.5 H.
//! * **The cycle** (`level.wgsl`, CPU twins in [`cpu`]): the sheet's edge runs up over 30 % of
//!   the period (a quarter sine) and back over the rest (a parabola). A point at height
//!   `l·R` above the sea is covered while the edge is above it, and wet: after the backwash
//!   leaves it, its wetness falls as `exp(−Δ / drying)` (Δ in periods) to a damp floor, up to
//!   the top of the run-up. The sheet carries a band of foam just behind its edge, bright in
//!   the uprush, thinning as it runs back; the foam pattern laces the edge.
//! * **Drawing**: a full-screen pass over the opaque scene, after `water.caustics` and before
//!   the refraction copy (so the water refracts the wet sand too), blended premultiplied:
//!   `scene · (1 − foam) · (1 − darkening · wetness) + foam · lit white`.
//!
//! Not modelled: the sheet's own reflection and refraction (it is foam and darkening, not a
//! water surface), its thickness and speed (the edge is the cycle's, not a solved bore), and
//! swash on anything but the terrain that the shore field was solved over.

pub mod cpu;

use crate::frame::names;
use crate::gpu::Gpu;
use crate::gpu::util::{self, layout};
use seafrost_ocean::shore::ShoreWaves;

pub const WGSL: &str = include_str!("swash.wgsl");

crate::settings_struct! {
    /// `[render.swash]`: the swash running up the beach and the wet sand behind it.
    #[derive(Clone, Copy, Debug, PartialEq)]
    pub struct SwashSettings in "swash" {
        /// Swash and wet sand (with shore waves in the scene).
        pub enabled: bool = true => "enabled";
        /// Scale of Hunt's run-up height.
        pub run_up: f32 = 1.0 => "run-up (× Hunt)", range(0.0, 4.0);
        /// Foam on the sheet, 0..=2.
        pub foam: f32 = 1.0 => "foam", range(0.0, 2.0);
        /// How much darker wet sand is, 0..=1.
        pub darkening: f32 = 0.35 => "wet darkening", range(0.0, 1.0);
        /// How fast the sand dries after the backwash, in wave periods (e-folding).
        pub drying: f32 = 0.6 => "drying (periods)", range(0.01, 20.0);
        /// Wetness the sand keeps between waves inside the run-up, 0..=1.
        pub damp: f32 = 0.35 => "damp", range(0.0, 1.0);
    }
}

impl crate::schema::Panel for SwashSettings {
    const TITLE: &'static str = "Swash and wet sand";
    const ROWS: &'static [crate::schema::Row] = &[
        crate::schema::Row::Keys(&["enabled", "run_up", "foam"]),
        crate::schema::Row::Keys(&["darkening", "drying", "damp"]),
    ];
}

/// How far up the beach (m) the shoreline's phase is carried.
pub const REACH_M: f32 = 30.0;
/// Beyond these distances (m) from the camera the swash fades out.
pub const FADE: (f32, f32) = (250.0, 450.0);

/// Keep in sync with `Swash` in swash.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct SwashUniform {
    pub grid: [f32; 4],
    pub phase: [f32; 4],
    pub look: [f32; 4],
    pub fade: [f32; 4],
}

/// The swash's pass, its shoreline texture and the bind group over the frame's depth copy.
pub struct Swash {
    pipeline: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
    uniform: wgpu::Buffer,
    shore_view: wgpu::TextureView,
    /// origin x, z, cell (m); ω (rad/s); L0 (m). None: no shore field.
    field: Option<([f32; 3], f64, f32)>,
    bind: Option<(usize, wgpu::BindGroup)>,
    on: bool,
}

/// The beach slope |∇depth| of every cell of `waves`, averaged over 5×5 cells.
fn slopes(waves: &ShoreWaves) -> Vec<f32> {
    let (nx, nz) = (waves.nx, waves.nz);
    let at = |i: usize, j: usize| waves.depth[i.min(nx - 1) + j.min(nz - 1) * nx];
    let mut g = vec![0.0f32; nx * nz];
    for j in 0..nz {
        for i in 0..nx {
            let dx = at(i + 1, j) - at(i.saturating_sub(1), j);
            let dz = at(i, j + 1) - at(i, j.saturating_sub(1));
            g[i + j * nx] = dx.hypot(dz) / (2.0 * waves.dx);
        }
    }
    let mut out = vec![0.0f32; nx * nz];
    for j in 0..nz {
        for i in 0..nx {
            let (mut sum, mut n) = (0.0, 0.0);
            for b in j.saturating_sub(2)..(j + 3).min(nz) {
                for a in i.saturating_sub(2)..(i + 3).min(nx) {
                    sum += g[a + b * nx];
                    n += 1.0;
                }
            }
            out[i + j * nx] = sum / n;
        }
    }
    out
}

impl Swash {
    /// The pass over the lit passes' group 0 (`frame`), drawing into `hdr`; its shoreline
    /// from `waves` (the shore field's swell; None: the pass draws nothing); `foam` and
    /// `sampler` the water's foam pattern.
    pub fn new(
        gpu: &Gpu,
        (frame, hdr): (&wgpu::BindGroupLayout, wgpu::TextureFormat),
        waves: Option<&ShoreWaves>,
        period: f32,
    ) -> Swash {
        let d = &gpu.device;
        let fs = wgpu::ShaderStages::FRAGMENT;
        let d2 = wgpu::TextureViewDimension::D2;
        let layout = d.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("water.swash"),
            entries: &[
                layout::uniform(0, fs, false),
                layout::utexture(1, fs),
                layout::texture(2, fs, d2, false),
                layout::texture(3, fs, d2, false),
                layout::texture(4, fs, d2, true),
                layout::sampler(5, fs, wgpu::SamplerBindingType::Filtering),
            ],
        });
        let pl = d.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("water.swash"),
            bind_group_layouts: &[Some(frame), Some(&layout)],
            immediate_size: 0,
        });
        let module = gpu.shader("water.swash", WGSL);
        let premultiplied = wgpu::BlendComponent {
            src_factor: wgpu::BlendFactor::One,
            dst_factor: wgpu::BlendFactor::OneMinusSrcAlpha,
            operation: wgpu::BlendOperation::Add,
        };
        let keep_alpha = wgpu::BlendComponent {
            src_factor: wgpu::BlendFactor::Zero,
            dst_factor: wgpu::BlendFactor::One,
            operation: wgpu::BlendOperation::Add,
        };
        let blend = wgpu::BlendState {
            color: premultiplied,
            alpha: keep_alpha,
        };
        let pipeline = util::fullscreen_pipeline(
            gpu,
            "water.swash",
            &pl,
            &module,
            "fs_swash",
            hdr,
            Some(blend),
        );
        let uniform = util::uniform_buffer(gpu, "water.swash", size_of::<SwashUniform>());
        let (texels, size, field) = match waves {
            Some(w) => {
                let mut t = cpu::shoreline(w, (REACH_M / w.dx).ceil() as usize);
                for (texel, s) in t.iter_mut().zip(slopes(w)) {
                    texel[2] = s;
                }
                let l0 = 9.81 * period * period / std::f32::consts::TAU;
                (
                    t,
                    (w.nx, w.nz),
                    Some(([w.origin[0], w.origin[1], w.dx], w.omega, l0)),
                )
            }
            None => (vec![[0.0; 4]], (1, 1), None),
        };
        let shore_view = crate::water::shore::rgba32f(gpu, "water.swash.shoreline", size, &texels)
            .create_view(&Default::default());
        Swash {
            pipeline,
            layout,
            uniform,
            shore_view,
            field,
            bind: None,
            on: false,
        }
    }

    /// This frame's uniform at the water's time `t` (the same clock as the shore's swell), and
    /// the bind group over `depth` (the water's depth copy, a new one at each resize:
    /// `generation` tells) and the prepass `normals`.
    #[allow(clippy::too_many_arguments)]
    pub fn prepare(
        &mut self,
        gpu: &Gpu,
        s: &SwashSettings,
        (t, sea_level): (f32, f32),
        (depth, generation, normals): (&wgpu::TextureView, usize, &wgpu::TextureView),
        (foam, sampler): (&wgpu::TextureView, &wgpu::Sampler),
    ) {
        self.on = s.enabled && self.field.is_some();
        let Some((grid, omega, l0)) = self.field.filter(|_| self.on) else {
            return;
        };
        let wt = (omega * t as f64).rem_euclid(std::f64::consts::TAU);
        let u = SwashUniform {
            grid: [grid[0], grid[1], grid[2], 1.0],
            phase: [wt.cos() as f32, wt.sin() as f32, sea_level, s.run_up],
            look: [l0, s.foam, s.darkening, s.drying],
            fade: [FADE.0, FADE.1, s.damp, 0.0],
        };
        gpu.queue
            .write_buffer(&self.uniform, 0, bytemuck::bytes_of(&u));
        if self.bind.as_ref().is_some_and(|(g, _)| *g == generation) {
            return;
        }
        let view = |binding, v| wgpu::BindGroupEntry {
            binding,
            resource: wgpu::BindingResource::TextureView(v),
        };
        let bind = gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("water.swash"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: self.uniform.as_entire_binding(),
                },
                view(1, depth),
                view(2, normals),
                view(3, &self.shore_view),
                view(4, foam),
                wgpu::BindGroupEntry {
                    binding: 5,
                    resource: wgpu::BindingResource::Sampler(sampler),
                },
            ],
        });
        self.bind = Some((generation, bind));
    }

    /// `water.swash` into `hdr`. False (nothing recorded) when off or without a field.
    pub fn record(
        &self,
        enc: &mut wgpu::CommandEncoder,
        frame_bind: &wgpu::BindGroup,
        hdr: &wgpu::TextureView,
    ) -> bool {
        let Some((_, bind)) = self.bind.as_ref().filter(|_| self.on) else {
            return false;
        };
        let groups = [frame_bind, bind];
        util::fullscreen_pass_groups(
            enc,
            names::WATER_SWASH,
            hdr,
            &self.pipeline,
            &groups,
            wgpu::LoadOp::Load,
        );
        true
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn layouts_match_wgsl() {
        use crate::shaders::{check_layout, compose_module, rust_layout};
        let m = compose_module("water.swash", super::WGSL).unwrap();
        check_layout(
            &m,
            "Swash",
            rust_layout!(super::SwashUniform {
                grid,
                phase,
                look,
                fade
            }),
        )
        .unwrap();
    }
}
