//! User-facing renderer settings, with documented ranges and defaults. Each validates into an
//! error, never a panic. The GPU-side uniforms are separate `#[repr(C)]` mirrors.
//!
//! Each effect's settings live in its folder; [`RenderSettings`] gathers them.

pub use crate::post::bloom::BloomSettings;
pub use crate::post::exposure::ExposureSettings;
pub use crate::post::tonemap::Tonemapper;
pub use crate::shadow::ShadowSettings;
pub use crate::sky::SkySettings;

/// Everything the renderer lets a user tune. Effects add their own fields as they land.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct RenderSettings {
    pub shadows: ShadowSettings,
    pub bloom: BloomSettings,
    pub exposure: ExposureSettings,
    pub sky: SkySettings,
    pub tonemapper: Tonemapper,
    /// The frost layer of frozen objects (`crate::frozen`).
    pub frost: crate::frozen::FrostSettings,
    /// The ocean surface (used when the scene's sea is enabled).
    pub water: crate::water::WaterSettings,
    /// Camera motion blur, and the camera's shutter (`crate::post::motion_blur`).
    pub camera_blur: crate::post::motion_blur::CameraBlurSettings,
    /// Object motion blur (`crate::post::motion_blur`).
    pub object_blur: crate::post::motion_blur::ObjectBlurSettings,
    /// Screen-space sun shafts (`crate::post::sun_shafts`).
    pub sun_shafts: crate::post::sun_shafts::SunShaftsSettings,
    /// Colour grading after tonemapping (`crate::post::grade`): the scene's looks by hour, or
    /// a look that replaces them.
    pub grade: crate::post::grade::GradeSettings,
}

impl RenderSettings {
    /// Check every range. The message names the setting.
    pub fn validate(&self) -> Result<(), String> {
        fn range(name: &str, v: f32, lo: f32, hi: f32) -> Result<(), String> {
            if v.is_finite() && v >= lo && v <= hi {
                Ok(())
            } else {
                Err(format!("{name} = {v} is out of range [{lo}, {hi}]"))
            }
        }
        let s = &self.shadows;
        if !(3..=4).contains(&s.cascades) {
            return Err(format!("shadows.cascades = {} must be 3 or 4", s.cascades));
        }
        if !(256..=4096).contains(&s.cascade_resolution) {
            return Err(format!(
                "shadows.cascade_resolution = {} must be in 256..=4096",
                s.cascade_resolution
            ));
        }
        if !(64..=2048).contains(&s.point_resolution) {
            return Err(format!(
                "shadows.point_resolution = {} must be in 64..=2048",
                s.point_resolution
            ));
        }
        if s.max_point_shadows > 8 {
            return Err(format!(
                "shadows.max_point_shadows = {} must be at most 8",
                s.max_point_shadows
            ));
        }
        range("shadows.distance", s.distance, 1.0, 10000.0)?;
        range("shadows.split_lambda", s.split_lambda, 0.0, 1.0)?;
        range("shadows.pcf_radius", s.pcf_radius, 0.0, 4.0)?;
        range("shadows.bias", s.bias, 0.0, 10.0)?;
        range("bloom.intensity", self.bloom.intensity, 0.0, 1.0)?;
        range("bloom.radius", self.bloom.radius, 0.1, 2.0)?;
        let e = &self.exposure;
        range("exposure.fixed_ev", e.fixed_ev, -10.0, 20.0)?;
        range("exposure.compensation", e.compensation, -10.0, 10.0)?;
        range("exposure.min_ev", e.min_ev, -10.0, 20.0)?;
        range("exposure.max_ev", e.max_ev, e.min_ev, 20.0)?;
        range("exposure.speed_up", e.speed_up, 0.0, 100.0)?;
        range("exposure.speed_down", e.speed_down, 0.0, 100.0)?;
        range("sky.rayleigh", self.sky.rayleigh, 0.0, 10.0)?;
        range("sky.mie", self.sky.mie, 0.0, 100.0)?;
        range("sky.ambient", self.sky.ambient, 0.0, 10.0)?;
        range("sky.fog_density", self.sky.fog_density, 0.0, 1.0)?;
        self.frost.validate()?;
        self.water.validate()?;
        self.grade.validate()?;
        self.camera_blur.validate()?;
        self.object_blur.validate()?;
        self.sun_shafts.validate()?;
        Ok(())
    }
}
