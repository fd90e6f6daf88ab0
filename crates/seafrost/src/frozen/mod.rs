//! Frozen surfaces: a one-switch procedural frost layer for any material.
//!
//! After the seed (Crytek, "Crysis Next-Gen Effects", GDC 2008, "Frozen Surfaces"): reused
//! assets, a dynamic freeze with a transition, no extra control for artists ("artists just
//! press button to enable frozen"), cheap to render. An object (or a material) gets a frost
//! amount in [0, 1]; everything else is procedural or generated here at start-up:
//!
//! * **variation**: 3 octaves of Perlin's improved noise ([`crate::noise`]) in object space,
//!   offset and warped so that patterns do not repeat;
//! * **the freeze**: a per-pixel threshold of that noise against the amount, so that frost
//!   spreads through the noise instead of fading in ([`freeze_coverage`]); the amount can follow
//!   a [`FreezeSchedule`] (freeze, thaw, or loop) or the viewer's [`FrostSettings::freeze_all`];
//! * **snow on top** by the normal's up component, in world or object space ([`snow_amount`]);
//! * **frozen droplets on the sides**: two layers of a generated droplet texture
//!   ([`droplet_texture`]) with different scales and parallax depths;
//! * **rime**, a thin white hoarfrost over the rest;
//! * **glitter**: a 2D texture of random vectors ([`glitter_levels`]),
//!   g = pow(saturate(dot(noise, view)), big), multiplied by a large value above a threshold so
//!   that bloom picks it up ([`glitter_value`]). The sparkles are cells anchored to the surface
//!   in object space, never smaller than a few pixels (a coarser level of independent vectors
//!   takes over with distance), so they do not shimmer when the camera moves.
//!
//! The layer is the WGSL function `frost_layer` in `frozen.wgsl`: it rewrites the `Surface` that
//! every shading model reads (albedo, normal, roughness, metalness, f0, translucency) and adds a
//! glitter term to every light, so it works with Blinn-Phong, GGX and foliage, the sun and every
//! point light, with their shadows. An object whose amount is 0 skips the layer entirely and
//! renders bit-for-bit as unfrozen. See `docs/FROZEN.md`.

pub mod scenes;

use crate::gpu::Gpu;
use crate::scene::{Material, Object, TextureData};
use bytemuck::{Pod, Zeroable};

/// The frost layer's WGSL, the shared module `seafrost::frozen` (it imports `seafrost::common`,
/// `seafrost::lighting` and `seafrost::noise`; see [`crate::shaders`]).
pub const WGSL: &str = include_str!("frozen.wgsl");

pub use crate::scene::frost::{FreezeMode, FreezeSchedule, Frost, SnowSpace};

/// Object flag bit (in `ObjectUniform::params.y`): snow follows the object's up axis.
pub const FLAG_SNOW_OBJECT_SPACE: u32 = 2;

/// The frost amount of `object` (drawn with `material`) at time `t` under `settings`:
/// the larger of the object's and the material's amounts, scaled by the object's schedule,
/// at least `freeze_all`; 0 when frost is disabled.
pub fn object_amount(
    object: &Object,
    material: &Material,
    t: f32,
    settings: &FrostSettings,
) -> f32 {
    if !settings.enabled {
        return 0.0;
    }
    let base = object.frost.amount.max(material.frozen);
    let a = base * object.frost.schedule.map_or(1.0, |s| s.factor(t));
    let a = a.max(settings.freeze_all);
    if a.is_finite() {
        a.clamp(0.0, 1.0)
    } else {
        0.0
    }
}

crate::settings_struct! {
    /// Global look of the frost layer (`[render.frost]`). Every field has a documented range
    /// that [`FrostSettings::validate`] enforces.
    #[derive(Clone, Debug, PartialEq)]
    pub struct FrostSettings in "frost" {
        /// Off: nothing is frozen (every amount reads as 0).
        pub enabled: bool = true => "enabled";
        /// Every scene object is at least this frozen, [0, 1] (the viewer's freeze slider).
        pub freeze_all: f32 = 0.0 => "freeze everything", range(0.0, 1.0);
        /// Linear albedo of snow, each in [0, 1].
        pub snow_color: [f32; 3] = [0.86, 0.89, 0.93] => "snow", range(0.0, 1.0);
        /// Roughness of snow, [0.02, 1].
        pub snow_roughness: f32 = 0.75 => "snow roughness", range(0.02, 1.0);
        /// Up component of the normal above which a fully frozen surface holds snow, [-1, 1]
        /// (the default 0.5: slopes up to 60°).
        pub snow_level: f32 = 0.5 => "snow above up =", range(-1.0, 1.0);
        /// Half-width of the snow edge in up-component units, [0.01, 1].
        pub snow_softness: f32 = 0.12 => "snow edge softness", range(0.01, 1.0);
        /// How far the noise moves the snow line, in up-component units, [0, 1].
        pub snow_variation: f32 = 0.3 => "snow line variation", range(0.0, 1.0);
        /// Linear tint of ice (droplets, rime, the frozen base), each in [0, 1].
        pub ice_color: [f32; 3] = [0.72, 0.84, 0.95] => "ice", range(0.0, 1.0);
        /// Roughness of the clear ice of droplets, [0.02, 1].
        pub ice_roughness: f32 = 0.12 => "ice roughness", range(0.02, 1.0);
        /// Amount of rime (thin white hoarfrost) on frozen surfaces, [0, 1].
        pub rime: f32 = 0.8 => "rime", range(0.0, 1.0);
        /// Repeats per metre of the two droplet layers, each in [0.1, 100].
        pub droplet_scale: [f32; 2] = [1.1, 1.7] => "repeats per m", range(0.1, 100.0), log(1e-6);
        /// Parallax depth (m) of the two droplet layers below the surface, each in [0, 0.1].
        pub droplet_depth: [f32; 2] = [0.002, 0.009] => "depth (m)", range(0.0, 0.1);
        /// Droplet cover on the sides, [0, 1].
        pub droplet_amount: f32 = 0.9 => "droplet cover", range(0.0, 1.0);
        /// Droplet bump strength, [0, 4].
        pub droplet_normal: f32 = 1.0 => "droplet bump", range(0.0, 4.0);
        /// Size (m) of the first noise octave, [0.01, 100].
        pub noise_scale: f32 = 0.45 => "noise size (m)", range(0.01, 100.0), log(1e-6);
        /// Domain warp of the later octaves, in noise cells, [0, 4].
        pub noise_warp: f32 = 0.7 => "noise warp", range(0.0, 4.0);
        /// Width of the freeze front in noise units, [0.01, 1].
        pub front_width: f32 = 0.08 => "freeze front width", range(0.01, 1.0);
        /// Glitter exponent ("big value"), [1, 4096].
        pub glitter_exponent: f32 = 32.0 => "exponent", range(1.0, 4096.0), log(1e-6);
        /// Glitter values above this are boosted, [0, 1].
        pub glitter_threshold: f32 = 0.5 => "threshold", range(0.0, 1.0);
        /// The boost ("multiply by big value for HDR"), [1, 1000].
        pub glitter_boost: f32 = 40.0 => "HDR boost", range(1.0, 1000.0), log(1e-6);
        /// Overall glitter, [0, 10] (0 = none).
        pub glitter_strength: f32 = 1.0 => "strength", range(0.0, 10.0);
        /// Size (m) of a glitter cell up close, [0.001, 1].
        pub glitter_cell: f32 = 0.008 => "cell size (m)", range(0.001, 1.0), log(1e-6);
        /// Smallest glitter cell on screen, in pixels, [1, 32]: farther away a coarser level of
        /// cells takes over, so sparkles never get smaller than this and do not shimmer.
        pub glitter_min_pixels: f32 = 4.0 => "smallest cell (px)", range(1.0, 32.0);
    }
}

/// The viewer's section (`seafrost view`), drawn from the schema.
impl crate::schema::Panel for FrostSettings {
    const TITLE: &'static str = "Frost";
    const ROWS: &'static [crate::schema::Row] = &[
        crate::schema::Row::Keys(&["enabled"]),
        crate::schema::Row::When {
            key: "enabled",
            on: true,
            rows: &[
                crate::schema::Row::Keys(&["freeze_all"]),
                crate::schema::Row::Heading("Snow"),
                crate::schema::Row::Keys(&[
                    "snow_color",
                    "snow_roughness",
                    "snow_level",
                    "snow_softness",
                    "snow_variation",
                ]),
                crate::schema::Row::Heading("Ice"),
                crate::schema::Row::Keys(&["ice_color", "ice_roughness", "rime"]),
                crate::schema::Row::Heading("Droplets"),
                crate::schema::Row::Elements {
                    keys: &["droplet_scale", "droplet_depth"],
                    prefix: "layer",
                },
                crate::schema::Row::Keys(&["droplet_amount", "droplet_normal"]),
                crate::schema::Row::Heading("Variation and freeze front"),
                crate::schema::Row::Keys(&["noise_scale", "noise_warp", "front_width"]),
                crate::schema::Row::Heading("Glitter"),
                crate::schema::Row::Keys(&[
                    "glitter_exponent",
                    "glitter_threshold",
                    "glitter_boost",
                    "glitter_strength",
                    "glitter_cell",
                    "glitter_min_pixels",
                ]),
            ],
        },
    ];
}

impl FrostSettings {
    /// Check every range; the message names the setting (as `frost.NAME`).
    pub fn validate(&self) -> Result<(), String> {
        crate::schema::check(self)
    }

    /// The GPU mirror.
    pub fn uniform(&self) -> FrostUniform {
        let [sr, sg, sb] = self.snow_color;
        let [ir, ig, ib] = self.ice_color;
        FrostUniform {
            snow: [sr, sg, sb, self.snow_roughness],
            ice: [ir, ig, ib, self.ice_roughness],
            snow_params: [
                self.snow_level,
                self.snow_softness,
                self.snow_variation,
                self.rime,
            ],
            drops: [
                self.droplet_scale[0],
                self.droplet_scale[1],
                self.droplet_depth[0],
                self.droplet_depth[1],
            ],
            drops_b: [self.droplet_amount, self.droplet_normal, 0.0, 0.0],
            noise: [
                1.0 / self.noise_scale,
                self.noise_warp,
                self.front_width,
                0.0,
            ],
            glitter: [
                self.glitter_exponent,
                self.glitter_threshold,
                self.glitter_boost,
                self.glitter_strength,
            ],
            glitter_b: [
                self.glitter_cell,
                self.glitter_min_pixels,
                GLITTER_LEVELS as f32,
                0.0,
            ],
        }
    }
}

/// `[render.frost]` of a scene file, see [`FrostSettings`] (ranges as
/// [`FrostSettings::validate`] checks them). Not the per-object `frost = { amount, ... }`.
pub type FrostSettingsDesc = crate::schema::Overrides<FrostSettings>;

/// Keep in sync with `struct Frost` in `frozen.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable, PartialEq)]
pub struct FrostUniform {
    pub snow: [f32; 4],
    pub ice: [f32; 4],
    pub snow_params: [f32; 4],
    pub drops: [f32; 4],
    pub drops_b: [f32; 4],
    pub noise: [f32; 4],
    pub glitter: [f32; 4],
    pub glitter_b: [f32; 4],
}

// ---- CPU twins of frozen.wgsl ----------------------------------------------------------------

/// GLSL/WGSL `smoothstep` (for e0 < e1).
pub fn smoothstep(e0: f32, e1: f32, x: f32) -> f32 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// Twin of WGSL `freeze_coverage`: the frozen fraction at amount `a` where the noise is `n01`
/// in [0, 1]. Exactly 0 at a = 0 and 1 at a = 1 for every n01.
pub fn freeze_coverage(a: f32, n01: f32, width: f32) -> f32 {
    let x = a * (1.0 + 2.0 * width) - width;
    smoothstep(n01 - width, n01 + width, x)
}

/// Twin of WGSL `snow_amount`: snow cover from the normal's up component. Non-decreasing in
/// `up` for every noise value `n` and frozen fraction `cover`; 0 everywhere at cover 0.
pub fn snow_amount(up: f32, n: f32, cover: f32, level: f32, softness: f32, variation: f32) -> f32 {
    let line = level + (1.0 - cover) * (1.0 - level + 2.0 * softness + variation);
    smoothstep(line - softness, line + softness, up + variation * n)
}

/// Twin of WGSL `frost_variation`: (freeze-front noise in [0, 1], snow-line noise, rime noise).
pub fn frost_variation(n: [f32; 3]) -> [f32; 3] {
    let n01 = (crate::noise::fbm_sum(n) * 1.8 + 0.5).clamp(0.0, 1.0);
    let snow = (n[1] + 0.5 * n[2] - 0.3 * n[0]).clamp(-1.0, 1.0);
    let rime = (1.5 * n[2] + 0.5 * n[1]).clamp(-1.0, 1.0);
    [n01, snow, rime]
}

/// Twin of WGSL `glitter_value`: pow(saturate(d), exponent), times `boost` above `threshold`.
pub fn glitter_value(d: f32, exponent: f32, threshold: f32, boost: f32) -> f32 {
    let g = d.clamp(0.0, 1.0).powf(exponent);
    if g > threshold { g * boost } else { g }
}

// ---- generated textures ----------------------------------------------------------------------

/// A small deterministic generator (SplitMix64).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    fn f(&mut self) -> f32 {
        (self.next() >> 40) as f32 / (1u64 << 24) as f32
    }
}

/// Side of the droplet texture.
pub const DROPLET_SIZE: u32 = 256;
/// Side of the glitter texture's first level.
pub const GLITTER_SIZE: u32 = 256;
/// Levels of the glitter texture (256² down to 8²), each of independent vectors.
pub const GLITTER_LEVELS: u32 = 6;

/// The frozen-droplet texture, tileable, `size`² RGBA8 linear: r, g = the height's slopes
/// d/du, d/dv per texel (encoded `0.5 + slope / 4`), b = height (0..1), a = coverage. Droplets
/// are spherical caps stretched downward (+v) into a tear shape: many small, a few large.
pub fn droplet_texture(size: u32, seed: u64) -> TextureData {
    let n = size as usize;
    let mut h = vec![0.0f32; n * n];
    let mut rng = Rng(seed);
    let sz = size as f32;
    let k = sz / 256.0;
    // (count, radius range in texels at 256²)
    for &(count, r0, r1) in &[(28usize, 7.0f32, 13.0f32), (90, 3.5, 7.0), (320, 1.3, 3.2)] {
        for _ in 0..count {
            let cx = rng.f() * sz;
            let cy = rng.f() * sz;
            let r = (r0 + (r1 - r0) * rng.f()) * k;
            let up = 1.2 + 0.6 * rng.f(); // stretch above the centre (a thin neck)
            let down = 0.85 + 0.25 * rng.f(); // below: the round bulb
            let ext = (r * up.max(down)).ceil() as i32 + 1;
            for dy in -ext..=ext {
                for dx in -ext..=ext {
                    let fx = (cx.floor() + dx as f32 + 0.5 - cx) / r;
                    let fyr = cy.floor() + dy as f32 + 0.5 - cy;
                    let fy = if fyr < 0.0 {
                        fyr / (r * up)
                    } else {
                        fyr / (r * down)
                    };
                    // Narrower toward the top: a tear.
                    let fx = if fy < 0.0 { fx * (1.0 - 0.45 * fy) } else { fx };
                    let d2 = fx * fx + fy * fy;
                    if d2 >= 1.0 {
                        continue;
                    }
                    let height = (1.0 - d2).sqrt() * r;
                    let x = (cx.floor() as i32 + dx).rem_euclid(size as i32) as usize;
                    let y = (cy.floor() as i32 + dy).rem_euclid(size as i32) as usize;
                    let c = &mut h[y * n + x];
                    *c = c.max(height);
                }
            }
        }
    }
    let hmax = 13.0 * k;
    let at =
        |x: i32, y: i32| h[(y.rem_euclid(n as i32) as usize) * n + x.rem_euclid(n as i32) as usize];
    let mut rgba8 = Vec::with_capacity(n * n * 4);
    let q = |v: f32| (v.clamp(0.0, 1.0) * 255.0 + 0.5) as u8;
    for y in 0..n as i32 {
        for x in 0..n as i32 {
            let sx = (at(x + 1, y) - at(x - 1, y)) * 0.5;
            let sy = (at(x, y + 1) - at(x, y - 1)) * 0.5;
            let hv = at(x, y);
            let cov = (hv / (0.6 * k)).min(1.0);
            rgba8.extend_from_slice(&[q(0.5 + sx / 4.0), q(0.5 + sy / 4.0), q(hv / hmax), q(cov)]);
        }
    }
    TextureData {
        name: "frost.droplets".into(),
        width: size,
        height: size,
        rgba8,
        srgb: false,
    }
}

/// The glitter texture's levels: level `l` is `(size >> l)²` texels of independent random unit
/// vectors (xyz, uniform on the sphere) and a random brightness (w in [0, 1]), as `Rgba8Snorm`
/// bytes. Independent levels (not averages) keep sparkles as dense and as sharp at a distance.
pub fn glitter_levels(size: u32, levels: u32, seed: u64) -> Vec<Vec<[i8; 4]>> {
    let mut rng = Rng(seed);
    let q = |v: f32| (v.clamp(-1.0, 1.0) * 127.0).round() as i8;
    (0..levels)
        .map(|l| {
            let s = (size >> l).max(1) as usize;
            (0..s * s)
                .map(|_| {
                    let z = rng.f() * 2.0 - 1.0;
                    let a = rng.f() * std::f32::consts::TAU;
                    let r = (1.0 - z * z).max(0.0).sqrt();
                    [q(r * a.cos()), q(r * a.sin()), q(z), q(rng.f())]
                })
                .collect()
        })
        .collect()
}

/// The frost layer's GPU resources: its uniform and the two generated textures. Bound in the
/// scene passes' frame group (group 0, bindings 7..=9).
pub struct FrostGpu {
    pub uniform: wgpu::Buffer,
    pub droplets: wgpu::TextureView,
    pub glitter: wgpu::TextureView,
}

impl FrostGpu {
    /// Generate and upload the textures (a few milliseconds, once per renderer).
    pub fn new(gpu: &Gpu) -> FrostGpu {
        let uniform =
            crate::gpu::util::uniform_buffer(gpu, "frost", std::mem::size_of::<FrostUniform>());
        let droplets = crate::frame::gpu_scene::upload_texture(
            gpu,
            &droplet_texture(DROPLET_SIZE, 0x5eaf_0057),
        );
        let levels = glitter_levels(GLITTER_SIZE, GLITTER_LEVELS, 0x6117_7e12);
        let tex = gpu.device.create_texture(&wgpu::TextureDescriptor {
            label: Some("frost.glitter"),
            size: wgpu::Extent3d {
                width: GLITTER_SIZE,
                height: GLITTER_SIZE,
                depth_or_array_layers: 1,
            },
            mip_level_count: GLITTER_LEVELS,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::Rgba8Snorm,
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        });
        for (l, data) in levels.iter().enumerate() {
            let s = (GLITTER_SIZE >> l).max(1);
            gpu.queue.write_texture(
                wgpu::TexelCopyTextureInfo {
                    texture: &tex,
                    mip_level: l as u32,
                    origin: wgpu::Origin3d::ZERO,
                    aspect: wgpu::TextureAspect::All,
                },
                bytemuck::cast_slice(data),
                wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(s * 4),
                    rows_per_image: Some(s),
                },
                wgpu::Extent3d {
                    width: s,
                    height: s,
                    depth_or_array_layers: 1,
                },
            );
        }
        let glitter = tex.create_view(&wgpu::TextureViewDescriptor::default());
        FrostGpu {
            uniform,
            droplets,
            glitter,
        }
    }

    /// Upload the settings for this frame.
    pub fn write(&self, gpu: &Gpu, settings: &FrostSettings) {
        gpu.queue
            .write_buffer(&self.uniform, 0, bytemuck::bytes_of(&settings.uniform()));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every field is in `[render.frost]`: a value that differs from the default in every field
    /// survives `from_settings` → `apply`. (A new field must be added to this literal, and then
    /// fails here until it is also in the table.)
    #[test]
    fn scene_file_table_carries_every_field() {
        let f = FrostSettings {
            enabled: false,
            freeze_all: 0.5,
            snow_color: [0.5, 0.6, 0.7],
            snow_roughness: 0.5,
            snow_level: 0.2,
            snow_softness: 0.3,
            snow_variation: 0.4,
            ice_color: [0.1, 0.2, 0.3],
            ice_roughness: 0.3,
            rime: 0.1,
            droplet_scale: [2.0, 3.0],
            droplet_depth: [0.01, 0.02],
            droplet_amount: 0.5,
            droplet_normal: 2.0,
            noise_scale: 1.5,
            noise_warp: 1.0,
            front_width: 0.2,
            glitter_exponent: 64.0,
            glitter_threshold: 0.7,
            glitter_boost: 10.0,
            glitter_strength: 2.0,
            glitter_cell: 0.02,
            glitter_min_pixels: 8.0,
        };
        f.validate().unwrap();
        let mut back = FrostSettings::default();
        FrostSettingsDesc::from_settings(&f).apply(&mut back);
        assert_eq!(back, f);
    }

    #[test]
    fn uniform_size_matches_wgsl() {
        use crate::shaders::{check_layout, compose_module, rust_layout};
        // The shared module composed on its own keeps every item, `Frost` included.
        let m = compose_module("frozen", WGSL).unwrap();
        let rust = rust_layout!(FrostUniform {
            snow,
            ice,
            snow_params,
            drops,
            drops_b,
            noise,
            glitter,
            glitter_b,
        });
        if let Err(e) = check_layout(&m, "Frost", rust) {
            panic!("{e}");
        }
    }

    #[test]
    fn defaults_validate() {
        FrostSettings::default().validate().unwrap();
    }
}
