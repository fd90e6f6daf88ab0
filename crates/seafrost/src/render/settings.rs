//! User-facing renderer settings, with documented ranges and defaults. Each validates into an
//! error, never a panic. The GPU-side uniforms are separate `#[repr(C)]` mirrors.

/// Which filmic curve maps HDR scene colour to display.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Tonemapper {
    /// Narkowicz's 2015 fit of the ACES reference rendering transform (RRT+ODT).
    #[default]
    AcesFitted,
    /// Hable's "Uncharted 2" filmic curve, white point 11.2.
    Hable,
    /// Extended Reinhard on luminance, white point 4.
    Reinhard,
}

crate::settings_choice!(Tonemapper {
    AcesFitted = "aces_fitted",
    Hable = "hable",
    Reinhard = "reinhard",
});

crate::settings_struct! {
    /// `[render.shadows]`: sun cascades and point-light cube shadows.
    #[derive(Clone, Debug, PartialEq)]
    pub struct ShadowSettings in "shadows" {
        /// Number of sun cascades, 3..=4.
        pub cascades: u32 = 4 => "sun cascades", range(3, 4);
        /// Resolution of each cascade, 256..=4096.
        pub cascade_resolution: u32 = 1024 => "cascade resolution", range(256, 4096);
        /// Distance covered by the cascades, metres, > near.
        pub distance: f32 = 250.0 => "distance (m)", range(1.0, 10000.0), log(1e-6);
        /// Split blend between uniform (0) and logarithmic (1) cascade splits.
        pub split_lambda: f32 = 0.8 => "split λ (uniform → log)", range(0.0, 1.0);
        /// Shadow-casting point lights, 0..=8 (the first lights flagged `cast_shadows`).
        pub max_point_shadows: u32 = 4 => "point-light shadows", range(0, 8);
        /// Resolution of each cube face, 64..=2048.
        pub point_resolution: u32 = 256 => "cube face resolution", range(64, 2048);
        /// PCF kernel radius in texels, 0..=4.
        pub pcf_radius: f32 = 1.5 => "PCF radius (texels)", range(0.0, 4.0);
        /// Depth bias in texels.
        pub bias: f32 = 1.0 => "depth bias (texels)", range(0.0, 10.0);
    }
}

crate::settings_struct! {
    /// `[render.bloom]`.
    #[derive(Clone, Debug, PartialEq)]
    pub struct BloomSettings in "bloom" {
        pub enabled: bool = true => "enabled";
        /// Amount of the blurred image added back, 0..=1.
        pub intensity: f32 = 0.04 => "intensity", range(0.0, 1.0);
        /// Blur radius as a fraction of the image height per mip, 0.1..=2.
        pub radius: f32 = 1.0 => "radius", range(0.1, 2.0);
    }
}

crate::settings_struct! {
    /// `[render.exposure]`. Also checked: `max_ev >= min_ev`.
    #[derive(Clone, Debug, PartialEq)]
    pub struct ExposureSettings in "exposure" {
        /// Eye adaptation from a luminance histogram; off = `fixed_ev`.
        pub auto: bool = true => "eye adaptation (auto)";
        /// Exposure value (EV100) used when `auto` is off.
        pub fixed_ev: f32 = 4.0 => "fixed EV100", range(-10.0, 20.0);
        /// Added to the metered exposure, in stops.
        pub compensation: f32 = 0.0 => "compensation (stops)", range(-10.0, 10.0);
        /// Limits of the metered EV100.
        pub min_ev: f32 = -8.0 => "min EV100", range(-10.0, 20.0);
        /// Upper limit of the metered EV100, at least `min_ev`.
        pub max_ev: f32 = 16.0 => "max EV100", range(-10.0, 20.0);
        /// Adaptation speed toward brighter / darker scenes, in 1/s.
        pub speed_up: f32 = 3.0 => "adapt to brighter (1/s)", range(0.0, 100.0);
        /// Adaptation speed toward darker scenes, in 1/s.
        pub speed_down: f32 = 1.0 => "adapt to darker (1/s)", range(0.0, 100.0);
    }
}

crate::settings_struct! {
    /// `[render.sky]`.
    #[derive(Clone, Debug, PartialEq)]
    pub struct SkySettings in "sky" {
        /// Rayleigh scattering scale (1 = Earth).
        pub rayleigh: f32 = 1.0 => "Rayleigh", range(0.0, 10.0);
        /// Mie scattering scale (haze; 1 = clear day).
        pub mie: f32 = 1.0 => "Mie (haze)", range(0.0, 100.0), log(1e-6);
        /// Scale of sky light used as ambient on surfaces.
        pub ambient: f32 = 1.0 => "sky ambient", range(0.0, 10.0);
        /// Distance fog density (1/m) along the view ray, tinted by the sky.
        pub fog_density: f32 = 0.0015 => "fog density (1/m)", range(0.0, 1.0), log(1e-5);
    }
}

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
        use crate::settings::schema::check;
        check(&self.shadows)?;
        check(&self.bloom)?;
        let e = &self.exposure;
        check(e)?;
        if e.max_ev < e.min_ev {
            return Err(format!(
                "exposure.max_ev = {} must be >= exposure.min_ev = {}",
                e.max_ev, e.min_ev
            ));
        }
        check(&self.sky)?;
        self.frost.validate()?;
        self.water.validate()?;
        self.grade.validate()?;
        self.camera_blur.validate()?;
        self.object_blur.validate()?;
        self.sun_shafts.validate()?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::settings::schema::{Settings, check};

    fn schema_is_sound<S: Settings>() {
        let mut keys: Vec<&str> = S::KEYS.to_vec();
        keys.sort();
        keys.dedup();
        assert_eq!(keys.len(), S::KEYS.len(), "{}: a key twice", S::PATH);
        for f in S::FIELDS {
            assert!(!f.label.is_empty(), "{}.{} has no label", S::PATH, f.key);
            assert!(f.min <= f.max, "{}.{}: empty range", S::PATH, f.key);
            assert!(f.log.is_none_or(|p| p > 0.0), "{}.{}", S::PATH, f.key);
        }
        check(&S::default()).unwrap_or_else(|e| panic!("default out of range: {e}"));
    }

    /// Every settings struct: keys once, a label and a range each, defaults in range.
    #[test]
    fn every_schema_is_sound() {
        schema_is_sound::<ShadowSettings>();
        schema_is_sound::<BloomSettings>();
        schema_is_sound::<ExposureSettings>();
        schema_is_sound::<SkySettings>();
        schema_is_sound::<crate::frozen::FrostSettings>();
        schema_is_sound::<crate::water::WaterSettings>();
        schema_is_sound::<crate::water::grid::GridShape>();
        schema_is_sound::<crate::water::DetailLayer>();
        schema_is_sound::<crate::post::motion_blur::CameraBlurSettings>();
        schema_is_sound::<crate::post::motion_blur::ObjectBlurSettings>();
        schema_is_sound::<crate::post::sun_shafts::SunShaftsSettings>();
        RenderSettings::default().validate().unwrap();
    }

    /// Cross-field rules run after the per-field ranges, naming both settings.
    #[test]
    fn cross_field_rules_name_both_settings() {
        let mut r = RenderSettings::default();
        r.exposure.min_ev = 5.0;
        r.exposure.max_ev = 2.0;
        let e = r.validate().unwrap_err();
        assert!(
            e.starts_with("exposure.max_ev = 2") && e.contains("min_ev = 5"),
            "{e}"
        );
        let mut r = RenderSettings::default();
        r.shadows.cascades = 9;
        assert_eq!(
            r.validate().unwrap_err(),
            "shadows.cascades = 9 is out of range [3, 4]"
        );
    }
}
