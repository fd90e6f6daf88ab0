//! The water's user settings (`[render.water]`): the wave model, the surface's look, the
//! reflection's update tricks, the foam, and the checks of their ranges. The `#[repr(C)]`
//! mirror the shader reads is `WaterUniform` in the module above.

use super::{grid, reflection};
use seafrost_ocean::OceanParams;

/// How the waves are made.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum WaveModel {
    /// Tessendorf FFT on the CPU (the seed's high-spec path).
    #[default]
    Fft,
    /// A sum of `sine_count` Gerstner sines drawn from the same spectrum, evaluated in the
    /// water's vertex shader (`seafrost_ocean::SINES_WGSL`) and, for floating objects, by its
    /// CPU twin: the seed's path for lower hardware specs.
    Sines,
}

crate::settings_choice!(WaveModel {
    Fft = "fft",
    Sines = "sines",
});

crate::settings_struct! {
    /// One detail normal layer: scale (1/m), scroll velocity (texture repeats per second),
    /// weight. In the scene file, one of the 4 `detail_layers` of `[render.water]`.
    #[derive(Clone, Copy, Debug, PartialEq)]
    pub struct DetailLayer in "water.detail_layers" {
        pub scale: f32 = 1.0 => "scale (1/m)", range(0.001, 100.0);
        pub velocity: [f32; 2] = [0.0, 0.0] => "velocity", range(-10.0, 10.0);
        pub weight: f32 = 0.0 => "weight", range(0.0, 4.0);
    }
}

const fn layer(scale: f32, velocity: [f32; 2], weight: f32) -> DetailLayer {
    DetailLayer {
        scale,
        velocity,
        weight,
    }
}

crate::settings_struct! {
    /// Everything a user can tune about the water (`[render.water]`). Ranges are checked by
    /// [`WaterSettings::validate`].
    #[derive(Clone, Debug, PartialEq)]
    pub struct WaterSettings in "water" {
        pub enabled: bool = true => "enabled (off: a flat sea plane)";
        pub model: WaveModel = WaveModel::Fft => "wave model";
        /// The water's clock against the scene's: 1 real time, 0.5 slow motion, 0 the waves
        /// held at their state at t = 0 (the temporal-stability measure of docs/QUALITY.md).
        pub time_scale: f32 = 1.0 => "time scale (0: frozen)", range(0.0, 10.0);
        /// Number of waves of the sum of sines (`model = "sines"`), 1..=64.
        pub sine_count: u32 = 24 => "sines", range(1, seafrost_ocean::SINES_MAX_WAVES);
        /// Grid spacing (m) where the vertex displacement starts to fade, and where it is gone.
        pub displacement_fade: [f32; 2] = [3.0, 12.0] => "displacement fade (m spacing)",
            range(0.0, 1000.0);
        /// Beer-Lambert absorption per metre, linear RGB (red goes first).
        pub absorption: [f32; 3] = [0.45, 0.09, 0.06] => "absorption (1/m)", range(0.0, 10.0),
            log(1e-4);
        /// Colour of light scattered inside the water (deep colour), linear RGB.
        pub scatter_color: [f32; 3] = [0.002, 0.014, 0.022] => "deep colour", range(0.0, 10.0),
            log(1e-4);
        /// Strength of sunlight scattered through wave crests, 0..=4.
        pub crest_scatter: f32 = 1.0 => "crest scattering", range(0.0, 4.0);
        /// Depth over which the water fades in at the shore (soft intersection), metres.
        pub soft_depth: f32 = 0.6 => "shore soft depth (m)", range(0.0, 10.0);
        pub refraction: bool = true => "refraction";
        /// Screen-space refraction offset per unit normal tilt, 0..=0.2.
        pub refraction_strength: f32 = 0.04 => "strength", range(0.0, 0.2);
        pub dispersion: bool = true => "chromatic dispersion";
        /// Relative spread of the R/G/B refraction offsets: R = 1 − k, G = 1, B = 1 + k. 0..=1.
        pub dispersion_amount: f32 = 0.35 => "dispersion", range(0.0, 1.0);
        /// Planar reflection distortion by the normal, 0..=0.2.
        pub reflection_distortion: f32 = 0.03 => "distortion", range(0.0, 0.2);
        /// The planar reflection (`water.reflection`); off: the sky along the reflected ray.
        pub reflection: bool = true => "planar reflection (off: sky only)";
        /// Size of the reflection relative to the screen, 0.125..=1 (the seed: half).
        pub reflection_scale: f32 = 0.5 => "size (× screen)", range(0.125, 1.0);
        /// Vertical blur of the reflection, σ in reflection texels, 0..=16 (0: none).
        pub reflection_blur: f32 = 1.5 => "vertical blur σ (texels)", range(0.0, 16.0);
        /// Update tricks: seconds after which the reflection is re-rendered (with a quarter of the
        /// screen or more covered by water; up to 4× longer with less), 0..=10. 0: every frame.
        pub reflection_max_age: f32 = 0.12 => "update after (s)", range(0.0, 10.0), log(1e-3);
        /// Update tricks: camera translation (m) since the last update that forces one, 0..=100.
        pub reflection_move: f32 = 0.5 => "update on move (m)", range(0.0, 100.0), log(1e-3);
        /// Update tricks: camera rotation (degrees) since the last update that forces one, 0..=180.
        pub reflection_turn: f32 = 2.0 => "update on turn (°)", range(0.0, 180.0), log(1e-3);
        /// Objects whose bounding sphere's projected radius is below this fraction of the screen
        /// height are left out of the reflection, 0..=0.5 (0: none left out).
        pub reflection_min_size: f32 = 0.03 => "skip objects below (× height)", range(0.0, 0.5);
        /// The clip plane sits this far below the mean water level (so that wave troughs still
        /// reflect what stands in the water), metres, 0..=10.
        pub reflection_clip_offset: f32 = 0.15 => "clip plane below water (m)", range(0.0, 10.0),
            log(1e-3);
        pub foam_waves: bool = true => "wave foam";
        pub foam_shore: bool = true => "shore foam";
        /// Height above sea level where wave foam starts, metres.
        pub foam_height: f32 = 0.9 => "wave foam from height (m)", range(-10.0, 50.0);
        /// J below which the surface is foamy (compression), 0..=1.5.
        pub foam_jacobian: f32 = 0.35 => "wave foam below J", range(0.0, 1.5);
        /// Width of the shore foam band (water thickness), metres.
        pub foam_shore_width: f32 = 1.2 => "shore band width (m)", range(0.0, 20.0);
        pub foam_strength: f32 = 1.0 => "strength", range(0.0, 4.0);
        pub detail: bool = true => "detail layers";
        pub detail_strength: f32 = 1.0 => "strength", range(0.0, 4.0);
        /// Base GGX roughness of the sun's glitter, 0.01..=0.5.
        pub glitter_roughness: f32 = 0.08 => "sun glitter roughness", range(0.01, 0.5);
        /// Procedural caustics on underwater geometry (`water.caustics`).
        pub caustics: bool = true => "caustics";
        /// Caustic brightness (multiplies the lit colour by 1 + c), 0..=8.
        pub caustics_intensity: f32 = 2.0 => "intensity", range(0.0, 8.0);
        /// Caustic pattern frequency, 1/m, 0.01..=10.
        pub caustics_scale: f32 = 0.3 => "frequency (1/m)", range(0.01, 10.0), log(1e-3);
        /// Fade of the caustics with depth below the surface, 1/m, 0..=10.
        pub caustics_depth_fade: f32 = 0.18 => "depth fade (1/m)", range(0.0, 10.0), log(1e-3);
        /// Spread of the R/G/B caustic patterns per metre of depth (dispersion), 0..=0.2.
        pub caustics_dispersion: f32 = 0.015 => "dispersion (per m)", range(0.0, 0.2);
        /// Height of the darkened wet band above the waterline, metres, 0..=5.
        pub wet_height: f32 = 0.5 => "wet band height (m)", range(0.0, 5.0);
        /// How much the wet band darkens, 0..=0.9.
        pub wet_darkening: f32 = 0.3 => "wet darkening", range(0.0, 0.9);
    }
    nested {
        /// The simulation (grid size, patch, wind, spectrum, choppiness, seed, ...):
        /// `[render.water.ocean]`, checked by [`OceanParams::validate`].
        pub ocean: OceanParams = OceanParams {
            size: 64,
            patch: 96.0,
            wind_speed: 9.0,
            wind_dir: [0.8, 0.6],
            choppiness: 1.2,
            seed: 3,
            ..Default::default()
        };
        /// `[render.water.grid]`.
        pub grid: grid::GridShape = grid::GridShape::default();
        /// Exactly 4 detail normal layers.
        pub detail_layers: [DetailLayer; 4] = [
            layer(0.19, [0.021, 0.013], 0.35),
            layer(0.31, [-0.017, 0.029], 0.25),
            layer(0.83, [0.041, -0.033], 0.12),
            layer(1.37, [-0.052, -0.047], 0.08),
        ];
    }
}

impl WaterSettings {
    /// The reflection's update tricks.
    pub fn reflection_policy(&self) -> reflection::UpdatePolicy {
        reflection::UpdatePolicy {
            max_age: self.reflection_max_age,
            move_threshold: self.reflection_move,
            turn_threshold: self.reflection_turn,
        }
    }

    /// Check every range (the ocean's with [`OceanParams::validate`]); the message names the
    /// setting (`water.reflection_scale = ...`, `water.detail_layers[2].scale = ...`).
    pub fn validate(&self) -> Result<(), String> {
        use crate::schema::{check, check_at};
        self.ocean.validate().map_err(|e| ocean_error(&e))?;
        check(self)?;
        let [from, to] = self.displacement_fade;
        if to < from {
            return Err(format!(
                "water.displacement_fade[1] = {to} must be >= water.displacement_fade[0] = {from}"
            ));
        }
        check(&self.grid)?;
        for (i, l) in self.detail_layers.iter().enumerate() {
            check_at(l, &format!("water.detail_layers[{i}]"))?;
        }
        Ok(())
    }

    /// Whether going from `self` to `other` needs a new [`Water`] (a new simulation, grid or
    /// none at all): `enabled`, `model`, `ocean` or `grid` differ. Every other field can be
    /// handed to a running one with [`Water::set_live_settings`].
    pub fn needs_rebuild(&self, other: &WaterSettings) -> bool {
        self.enabled != other.enabled
            || self.model != other.model
            || self.sine_count != other.sine_count
            || self.ocean != other.ocean
            || self.grid != other.grid
    }

    pub(super) fn flags(&self) -> u32 {
        (self.refraction as u32)
            | (self.dispersion as u32) << 1
            | (self.foam_waves as u32) << 2
            | (self.foam_shore as u32) << 3
            | (self.detail as u32) << 4
    }
}

/// An error of [`OceanParams::validate`] as `water.ocean.KEY ...`, naming the scene-file key.
pub(super) fn ocean_error(e: &seafrost_ocean::OceanError) -> String {
    use seafrost_ocean::OceanError as E;
    match e {
        E::InvalidSize(n) => format!("water.ocean.size = {n} must be a power of two in 16..=1024"),
        E::InvalidParameter {
            name,
            value,
            requirement,
        } => format!("water.ocean.{name} = {value}: {requirement}"),
        E::InvalidThreads { got, max } => {
            format!("water.ocean.threads = {got} is out of range [1, {max}]")
        }
        E::TmaNeedsDepth => format!("water.ocean.depth: {e}"),
        other => format!("water.ocean: {other}"),
    }
}
