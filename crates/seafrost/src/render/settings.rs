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
    /// The viewer's sections of the effects that declare one ([`crate::schema::Panel`], in
    /// each effect's folder), in the panel's order. The water (nested tables), the tonemapper
    /// (a choice, not a table) and the grade (a look) have sections of their own in the viewer.
    pub fn panels(&mut self, v: &mut impl crate::schema::PanelVisitor) {
        v.section(&mut self.shadows);
        v.section(&mut self.sky);
        v.section(&mut self.camera_blur);
        v.section(&mut self.object_blur);
        v.section(&mut self.sun_shafts);
        v.section(&mut self.frost);
        v.section(&mut self.bloom);
        v.section(&mut self.exposure);
    }

    /// Check every range. The message names the setting.
    pub fn validate(&self) -> Result<(), String> {
        use crate::schema::check;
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
    use crate::schema::{Settings, check};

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

    /// Every key a panel section names is a field of its settings, and every field is on the
    /// panel once.
    #[test]
    fn every_panel_names_each_field_once() {
        struct Keys(Vec<String>);
        impl crate::schema::PanelVisitor for Keys {
            fn section<P: crate::schema::Panel>(&mut self, _: &mut P) {
                let mut named = P::row_keys();
                named.sort();
                let before = named.len();
                named.dedup();
                assert_eq!(named.len(), before, "{}: a key twice on the panel", P::PATH);
                let mut fields: Vec<&str> = P::FIELDS.iter().map(|f| f.key).collect();
                fields.sort();
                assert_eq!(named, fields, "{}: panel keys against fields", P::PATH);
                self.0.push(P::TITLE.to_string());
            }
        }
        let mut v = Keys(Vec::new());
        RenderSettings::default().panels(&mut v);
        assert_eq!(v.0.len(), 8, "{:?}", v.0);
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
