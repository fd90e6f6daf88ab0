//! Shore waves in the renderer (issue 14, part 3): the swell of `seafrost_ocean::shore` over
//! the scene's terrain, added to the FFT ocean in `water.surface` and in the physics' surface.
//!
//! **What it does.** When the scene has water and a procedural terrain, the renderer solves
//! one swell ([`ShoreSettings`]: period, direction, deep-water amplitude) over the terrain's
//! bathymetry once, at its creation ([`ShoreField::new`]): the dispersion
//! `ω² = g k tanh(k D)` in every cell, the eikonal phase by fast sweeping (crests slow down,
//! turn toward the beach and wrap around the island), shoaling, and McCowan's breaking
//! (see `seafrost_ocean::shore` for the method and its tests). The result is two RGBA32F
//! textures ([`seafrost_ocean::shore::ShoreWaves::texels`]) that `shore.wgsl` samples
//! bilinearly exactly as the CPU's `ShoreWaves::sample` does:
//!
//! * the vertex stage adds the swell's height and horizontal displacement to the FFT ocean's,
//!   and fades the FFT ocean out where the water is shallower than `fft_depth` (the deep-water
//!   spectrum would run through the beach: the seed's waves know no bottom);
//! * the fragment stage adds the swell's slope to the normal and foam where it breaks (on
//!   its crests, where the shoaled height exceeds the depth-limited one).
//!
//! The shore field is static (a property of the terrain and the swell); only its phase
//! `ω t` moves, on the water's clock. Not built: swash running up the sand and the wet sand
//! behind it.

pub mod surface;

use crate::gpu::Gpu;
use crate::scene::terrain::TerrainParams;
use seafrost_ocean::shore::{Bathymetry, ShoreWaves, Swell};

pub const WGSL: &str = include_str!("shore.wgsl");

crate::settings_struct! {
    /// The swell that breaks on the shore (`[render.shore]`), over the scene's terrain.
    #[derive(Clone, Copy, Debug, PartialEq)]
    pub struct ShoreSettings in "shore" {
        /// Shore waves at all (with water and a terrain in the scene).
        pub enabled: bool = true => "enabled";
        /// Period of the swell, seconds.
        pub period: f32 = 7.0 => "period (s)", range(2.0, 30.0);
        /// Direction the swell travels in deep water, degrees from +x toward +z.
        pub direction_deg: f32 = 200.0 => "direction (°)", range(-360.0, 360.0);
        /// Deep-water amplitude (half the height), metres.
        pub amplitude: f32 = 0.35 => "amplitude (m)", range(0.0, 5.0);
        /// Horizontal (Gerstner) displacement, 0..=1 (kept below the fold).
        pub choppiness: f32 = 0.6 => "choppiness", range(0.0, 1.0);
        /// Cell of the swell's grid, metres.
        pub cell: f32 = 1.0 => "cell (m)", range(0.25, 10.0);
        /// Depth (m) from which the FFT ocean is at full height; it fades to nothing at the
        /// waterline. The swell takes over the other way: whole up to this depth, gone at
        /// twice it (and over the grid's outer 16 cells), so it shows only near the shore.
        pub fft_depth: f32 = 6.0 => "hand-over depth (m)", range(0.5, 100.0);
        /// Foam where the waves break, 0..=4.
        pub foam: f32 = 1.0 => "breaking foam", range(0.0, 4.0);
    }
}

impl crate::schema::Panel for ShoreSettings {
    const TITLE: &'static str = "Shore waves";
    const ROWS: &'static [crate::schema::Row] = {
        use crate::schema::Row;
        &[
            Row::Keys(&["enabled", "period", "direction_deg", "amplitude"]),
            Row::Keys(&["choppiness", "cell", "fft_depth", "foam"]),
        ]
    };
}

/// Most cells per side of the swell's grid.
pub const MAX_CELLS: usize = 1024;
/// Cells over which the swell fades out toward the grid's edges.
pub const EDGE_CELLS: usize = 16;

/// WGSL's `smoothstep`: `t²(3 − 2t)` of `t = (x − a) / (b − a)` clamped to 0..=1 (the CPU
/// twins of the shore's passes share it).
pub(crate) fn smoothstep(a: f32, b: f32, x: f32) -> f32 {
    let t = ((x - a) / (b - a)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// The swell over the scene's terrain, on the CPU and the GPU.
pub struct ShoreField {
    /// The solved field (also the physics' surface; shared with the dynamic bodies' twin).
    pub waves: std::sync::Arc<ShoreWaves>,
    /// The settings it was solved for.
    pub settings: ShoreSettings,
    /// `[Re A, Im A, λ, depth]` and `[direction x, direction z, k, breaking]`.
    pub textures: [wgpu::Texture; 2],
}

/// The bathymetry of `terrain` below `sea_level` on cells of `cell` metres over its patch
/// (and a tenth of it around), at most [`MAX_CELLS`] per side.
pub fn bathymetry(terrain: &TerrainParams, sea_level: f32, cell: f32) -> Bathymetry {
    let extent = terrain.size * 1.1;
    let n = ((extent / cell).ceil() as usize + 1).clamp(2, MAX_CELLS);
    let dx = extent / (n - 1) as f32;
    let origin = [-0.5 * extent, -0.5 * extent];
    Bathymetry::from_fn((n, n), dx, origin, |x, z| sea_level - terrain.height(x, z))
}

impl ShoreSettings {
    /// The deep-water swell these settings describe.
    pub fn swell(&self) -> Swell {
        let a = self.direction_deg.to_radians();
        Swell {
            period: self.period,
            direction: [a.cos(), a.sin()],
            amplitude: self.amplitude,
            gravity: 9.81,
            choppiness: self.choppiness,
        }
    }
}

/// The hand-over between the swell and the FFT ocean: the swell whole up to `fft_depth`, gone
/// at twice it, and faded over the grid's outer [`EDGE_CELLS`] cells.
pub fn hand_over(waves: &mut ShoreWaves, s: &ShoreSettings) {
    let d = s.fft_depth;
    waves.scale_amplitude(|depth, edge| {
        let by_depth = 1.0 - smoothstep(d, 2.0 * d, depth);
        by_depth * smoothstep(0.0, EDGE_CELLS as f32, edge as f32)
    });
}

impl ShoreField {
    /// Solve the swell of `s` over the first of `terrains` below `sea_level`; None when
    /// switched off, without a terrain, or when the swell has nowhere to come in (an
    /// error of the field is logged, never fatal: the water is drawn without it).
    pub fn new(
        gpu: &Gpu,
        s: &ShoreSettings,
        terrains: &[TerrainParams],
        sea_level: f32,
    ) -> Option<ShoreField> {
        let terrain = terrains.first()?;
        if !s.enabled {
            return None;
        }
        let bathy = bathymetry(terrain, sea_level, s.cell);
        let mut waves = match ShoreWaves::new(&bathy, &s.swell()) {
            Ok(w) => w,
            Err(e) => {
                log::warn!("shore waves left out: {e}");
                return None;
            }
        };
        hand_over(&mut waves, s);
        let (t0, t1) = waves.texels();
        let make = |label, data: &[[f32; 4]]| rgba32f(gpu, label, (waves.nx, waves.nz), data);
        let textures = [make("water.shore.0", &t0), make("water.shore.1", &t1)];
        Some(ShoreField {
            waves: std::sync::Arc::new(waves),
            settings: *s,
            textures,
        })
    }

    /// The shader's view of it at the water's time `t` (`Water::shore` in water.wgsl):
    /// `[origin x, origin z, cell (m), 1]` and `[cos ωt, sin ωt, fft_depth, foam]`.
    pub fn uniform(&self, t: f64) -> [[f32; 4]; 2] {
        let w = &self.waves;
        let wt = (w.omega * t).rem_euclid(std::f64::consts::TAU);
        [
            [w.origin[0], w.origin[1], w.dx, 1.0],
            [
                wt.cos() as f32,
                wt.sin() as f32,
                self.settings.fft_depth,
                self.settings.foam,
            ],
        ]
    }
}

/// The uniform of no shore field: no cells (the shader reads nothing), the FFT ocean everywhere.
pub const NO_SHORE: [[f32; 4]; 2] = [[0.0, 0.0, 1.0, 0.0], [1.0, 0.0, 0.0, 0.0]];

/// What the water pass binds for the shore: the field's textures, or 1×1 stand-ins.
pub struct Shore {
    pub field: Option<ShoreField>,
    views: [wgpu::TextureView; 2],
}

impl Shore {
    pub fn new(gpu: &Gpu, field: Option<ShoreField>) -> Shore {
        // (no field: the shader's grid says so and reads nothing it uses)
        let stand_in = rgba32f(gpu, "water.shore.none", (1, 1), &[[0.0; 4]]);
        let views = [0, 1].map(|i| {
            field
                .as_ref()
                .map_or(&stand_in, |f| &f.textures[i])
                .create_view(&Default::default())
        });
        Shore { field, views }
    }

    /// The views for bindings 12 and 13 of the water pass.
    pub fn views(&self) -> &[wgpu::TextureView; 2] {
        &self.views
    }

    /// The uniform at the water's time `t` ([`ShoreField::uniform`], or [`NO_SHORE`]).
    pub fn uniform(&self, t: f64) -> [[f32; 4]; 2] {
        self.field.as_ref().map_or(NO_SHORE, |f| f.uniform(t))
    }
}

/// A sampled RGBA32F texture of `(w, h)` texels holding `data` (row by row).
pub(crate) fn rgba32f(
    gpu: &Gpu,
    label: &str,
    (w, h): (usize, usize),
    data: &[[f32; 4]],
) -> wgpu::Texture {
    use wgpu::util::DeviceExt;
    gpu.device.create_texture_with_data(
        &gpu.queue,
        &wgpu::TextureDescriptor {
            label: Some(label),
            size: wgpu::Extent3d {
                width: w as u32,
                height: h as u32,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::Rgba32Float,
            usage: wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        },
        wgpu::util::TextureDataOrder::LayerMajor,
        bytemuck::cast_slice(data),
    )
}
