//! Water decals (`water.decals`): foam patches and trails and oil slicks lying on the sea,
//! from the scene's `[[water_decals]]` ([`crate::scene::WaterDecal`]).
//!
//! The seed names "special animated water decal geometry" among its things for the future.
//! Crysis drew such decals as meshes over the water; here they are drawn the way Crest feeds
//! its "foam inputs" into the ocean: into a world-space map that the water's own shading
//! reads, so a decal rides the waves, is lit, refracted and fogged exactly as the water is,
//! and needs no depth bias against the displaced surface.
//!
//! * **Placing** ([`cpu::place`], each frame on the CPU): a decal's centre drifts at its
//!   `velocity` from `position`, it grows by `growth`, and its strength fades in and out over
//!   `fade` s at its `start` and end. Decals off the window or not alive are left out.
//! * **Drawing** (`decals.wgsl`): one instanced quad per decal over its bounding square in a
//!   map of [`CELLS`]² cells of [`CELL_M`] m around the camera (its origin on whole cells), each
//!   texel the decal's value at the texel's centre, added (r foam, g oil). Nothing is drawn,
//!   and the water reads nothing, in a frame with no decal in the window.
//! * **Reading** (`decals_at` in water.wgsl): bilinear over the texels, fading out over the
//!   outer 8 % of the window. Foam joins the water's wave and shore foam under the same moving
//!   foam pattern; oil darkens the sea and tints its reflection with the colours of a thin
//!   film (a cosine of the film's optical path, 2·n·d·cos θt, per red, green and blue).
//!
//! The CPU twin ([`cpu::raster`]) computes the same map; `tests/water/water_decals.rs` compares
//! the two.

pub mod cpu;
pub mod trails;

use crate::frame::{FrameContext, Recorder, names};
use crate::gpu::Gpu;
use crate::gpu::util::{self, layout};
use crate::scene::WaterDecal;
use crate::scene::water_decal::MAX_WATER_DECALS;
use cpu::{Placed, Window};

pub const WGSL: &str = include_str!("decals.wgsl");

/// Cells per side of the map.
pub const CELLS: u32 = 512;
/// Size of a cell (m): the map covers 256 m around the camera.
pub const CELL_M: f32 = 0.5;
/// The map's format: r foam, g oil (sums of the decals' values).
pub const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;

crate::settings_struct! {
    /// `[render.water_decals]`: the scene's `[[water_decals]]` drawn or not.
    #[derive(Clone, Copy, Debug, PartialEq)]
    pub struct DecalSettings in "water_decals" {
        /// Draw the scene's water decals.
        pub enabled: bool = true => "enabled";
        /// Foam trails behind the floating objects that move ([`trails`]).
        pub trails: bool = true => "foam trails";
        /// How long a trail's foam lasts, seconds.
        pub trail_seconds: f32 = 8.0 => "trail length (s)", range(0.0, 60.0);
        /// A trail's foam at the hull, 0..=1.
        pub trail_strength: f32 = 0.6 => "trail foam", range(0.0, 1.0);
        /// Slower than this (m/s) an object leaves no trail; full foam from twice it.
        pub trail_min_speed: f32 = 0.5 => "trail from (m/s)", range(0.0, 20.0);
    }
}

impl crate::schema::Panel for DecalSettings {
    const TITLE: &'static str = "Water decals";
    const ROWS: &'static [crate::schema::Row] = &[
        crate::schema::Row::Keys(&["enabled", "trails"]),
        crate::schema::Row::Keys(&["trail_seconds", "trail_strength", "trail_min_speed"]),
    ];
}

/// Keep in sync with `DecalWindow` in decals.wgsl: origin x, z (m), cell (m), cells.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct DecalWindow {
    pub w: [f32; 4],
}

/// The map, its pass and this frame's decals.
pub struct Decals {
    pub texture: wgpu::Texture,
    pub view: wgpu::TextureView,
    pipeline: wgpu::RenderPipeline,
    window_buf: wgpu::Buffer,
    decal_buf: wgpu::Buffer,
    bind: wgpu::BindGroup,
    /// Decals drawn this frame.
    count: u32,
    window: Window,
}

impl Decals {
    pub fn new(gpu: &Gpu) -> Decals {
        let d = &gpu.device;
        let texture = util::render_target(
            gpu,
            names::WATER_DECALS,
            (CELLS, CELLS),
            FORMAT,
            wgpu::TextureUsages::COPY_SRC,
        );
        let view = texture.create_view(&Default::default());
        let window_buf = util::storage_buffer(gpu, "water.decals.window", size_of::<DecalWindow>());
        let decal_buf = util::storage_buffer(
            gpu,
            "water.decals.list",
            MAX_WATER_DECALS * size_of::<Placed>(),
        );
        let vf = wgpu::ShaderStages::VERTEX_FRAGMENT;
        let bl = d.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("water.decals"),
            entries: &[layout::storage(0, vf, true), layout::storage(1, vf, true)],
        });
        let bind = d.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("water.decals"),
            layout: &bl,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: window_buf.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: decal_buf.as_entire_binding(),
                },
            ],
        });
        let pl = d.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("water.decals"),
            bind_group_layouts: &[Some(&bl)],
            immediate_size: 0,
        });
        let module = gpu.shader("water.decals", WGSL);
        let add = wgpu::BlendComponent {
            src_factor: wgpu::BlendFactor::One,
            dst_factor: wgpu::BlendFactor::One,
            operation: wgpu::BlendOperation::Add,
        };
        let pipeline = d.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("water.decals"),
            layout: Some(&pl),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_decal"),
                compilation_options: Default::default(),
                buffers: &[],
            },
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs_decal"),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format: FORMAT,
                    blend: Some(wgpu::BlendState {
                        color: add,
                        alpha: add,
                    }),
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            primitive: wgpu::PrimitiveState::default(),
            depth_stencil: None,
            multisample: Default::default(),
            multiview_mask: None,
            cache: None,
        });
        Decals {
            texture,
            view,
            pipeline,
            window_buf,
            decal_buf,
            bind,
            count: 0,
            window: Window::around([0.0, 0.0], CELL_M, CELLS),
        }
    }

    /// This frame's decals: those of `decals` alive at `t` and reaching the window around
    /// `camera` (x, z), placed, then the foam trails `trails` ([`trails::trails`]) that reach
    /// it, at most [`MAX_WATER_DECALS`] in all, uploaded (none when `s` switches them off).
    pub fn prepare(
        &mut self,
        gpu: &Gpu,
        s: &DecalSettings,
        (decals, trails): (&[WaterDecal], &[Placed]),
        t: f32,
        camera: [f32; 2],
    ) {
        self.window = Window::around(camera, CELL_M, CELLS);
        let mut placed = if s.enabled {
            placed(decals, t, &self.window)
        } else {
            Vec::new()
        };
        if s.enabled {
            let w = self.window;
            let reaching = trails
                .iter()
                .filter(|p| w.reaches(p.centre_half[0], p.centre_half[1], p.shape[2]));
            let room = MAX_WATER_DECALS - placed.len();
            placed.extend(reaching.take(room));
        }
        self.count = placed.len() as u32;
        if self.count > 0 {
            let w = DecalWindow {
                w: self.window.words(),
            };
            gpu.queue
                .write_buffer(&self.window_buf, 0, bytemuck::bytes_of(&w));
            gpu.queue
                .write_buffer(&self.decal_buf, 0, bytemuck::cast_slice(&placed));
        }
    }

    /// Clear the map and draw the prepared decals into it (what `water.decals` records).
    pub fn draw(&self, enc: &mut wgpu::CommandEncoder) {
        let clear = wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT);
        let mut pass = util::color_pass(enc, names::WATER_DECALS, &self.view, clear);
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &self.bind, &[]);
        pass.draw(0..6, 0..self.count);
    }

    /// The window of this frame's map.
    pub fn window(&self) -> Window {
        self.window
    }

    /// Decals drawn this frame.
    pub fn count(&self) -> u32 {
        self.count
    }

    /// What water.wgsl needs (`Water::decals`): the map's origin x, z, cell and cells; all 0
    /// in a frame without decals (the water then reads none).
    pub fn uniform(&self) -> [f32; 4] {
        if self.count == 0 {
            return [0.0; 4];
        }
        self.window.words()
    }

    /// `water.decals`: clear the map and draw this frame's decals into it. False (nothing
    /// recorded) without any.
    pub fn record(&self, _ctx: &FrameContext, rec: &mut Recorder) -> bool {
        if self.count == 0 {
            return false;
        }
        rec.scope(names::WATER_DECALS, |enc, stats, _| {
            self.draw(enc);
            stats.draw(names::WATER_DECALS, 2 * self.count as u64);
            stats.ran(names::WATER_DECALS);
            stats.counter(COUNTER, self.count as f64);
        });
        true
    }
}

/// Counter of `water.decals`: decals drawn.
pub const COUNTER: &str = "water_decals";

/// The decals of `decals` on the water at `t` that reach window `w`, placed, at most
/// [`MAX_WATER_DECALS`].
pub fn placed(decals: &[WaterDecal], t: f32, w: &Window) -> Vec<Placed> {
    decals
        .iter()
        .filter_map(|d| cpu::place(d, t))
        .filter(|p| w.reaches(p.centre_half[0], p.centre_half[1], p.shape[2]))
        .take(MAX_WATER_DECALS)
        .collect()
}

#[cfg(test)]
mod tests {
    #[test]
    fn layouts_match_wgsl() {
        use crate::shaders::{check_layout, compose_module, rust_layout};
        let m = compose_module("water.decals", super::WGSL).unwrap();
        check_layout(
            &m,
            "Placed",
            rust_layout!(super::Placed {
                centre_half,
                turn_amount,
                shape
            }),
        )
        .unwrap();
        check_layout(&m, "DecalWindow", rust_layout!(super::DecalWindow { w })).unwrap();
    }
}
