//! User-facing renderer settings, with documented ranges and defaults. Each validates into an
//! error, never a panic. The GPU-side uniforms are separate `#[repr(C)]` mirrors.
//!
//! Each effect's settings live in its folder, declared once with `settings_struct!` (their
//! keys, ranges, defaults and labels) and `schema::Panel` (their viewer section).
//! [`RenderSettings`] gathers them: an effect whose settings are one such table is one line of
//! the `tables` list below, which gives it its field here, its range check in
//! [`RenderSettings::validate`], its section in [`RenderSettings::panels`] and its
//! `[render.NAME]` table in [`RenderDesc`] (the scene file's `[render]`). The tonemapper (a
//! choice), the water (nested tables) and the grade (looks) are written out.

pub use crate::post::bloom::BloomSettings;
pub use crate::post::exposure::ExposureSettings;
pub use crate::post::tonemap::Tonemapper;
use crate::schema::Overrides;
pub use crate::shadow::ShadowSettings;
pub use crate::sky::SkySettings;
use serde::{Deserialize, Serialize};

/// [`RenderSettings`] and [`RenderDesc`] from the list of table settings (see the module doc).
macro_rules! render_settings {
    (tables { $( $(#[doc = $doc:literal])* $f:ident : $t:ty, )* }) => {
        /// Everything the renderer lets a user tune.
        #[derive(Clone, Debug, PartialEq, Default)]
        pub struct RenderSettings {
            pub tonemapper: Tonemapper,
            $( $(#[doc = $doc])* pub $f: $t, )*
            /// The ocean surface (used when the scene's sea is enabled).
            pub water: crate::water::WaterSettings,
            /// Colour grading after tonemapping (`crate::post::grade`): the scene's looks by
            /// hour, or a look that replaces them.
            pub grade: crate::post::grade::GradeSettings,
        }

        /// `[render]` of a scene file: each table is the schema of one settings struct
        /// ([`Overrides`]), every key optional; an absent key keeps its default.
        #[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
        #[serde(deny_unknown_fields, default)]
        pub struct RenderDesc {
            #[serde(skip_serializing_if = "Option::is_none")]
            pub tonemapper: Option<Tonemapper>,
            $(
                $(#[doc = $doc])*
                #[serde(skip_serializing_if = "Option::is_none")]
                pub $f: Option<Overrides<$t>>,
            )*
            /// `[render.water]` (with `[render.water.ocean]` and `[render.water.grid]`), see
            /// [`crate::water::WaterSettings`].
            #[serde(skip_serializing_if = "Option::is_none")]
            pub water: Option<crate::water::desc::WaterDesc>,
        }

        impl RenderSettings {
            /// The viewer's sections of the table settings ([`crate::schema::Panel`], in each
            /// effect's folder), in order. The water, the tonemapper and the grade have
            /// sections of their own in the viewer.
            pub fn panels(&mut self, v: &mut impl crate::schema::PanelVisitor) {
                $( v.section(&mut self.$f); )*
            }

            /// Every table's declared ranges.
            fn check_tables(&self) -> Result<(), String> {
                $( crate::schema::check(&self.$f)?; )*
                Ok(())
            }
        }

        impl RenderDesc {
            /// Everything but the water (whose table can fail to apply).
            fn apply_plain(&self) -> RenderSettings {
                let mut r = RenderSettings::default();
                if let Some(t) = self.tonemapper {
                    r.tonemapper = t;
                }
                $( if let Some(d) = &self.$f { d.apply(&mut r.$f); } )*
                r
            }
        }
    };
}

render_settings! {
    tables {
        shadows: ShadowSettings,
        bloom: BloomSettings,
        exposure: ExposureSettings,
        sky: SkySettings,
        /// Camera motion blur, and the camera's shutter (`crate::post::motion_blur`).
        camera_blur: crate::post::motion_blur::CameraBlurSettings,
        /// Object motion blur (`crate::post::motion_blur`).
        object_blur: crate::post::motion_blur::ObjectBlurSettings,
        /// Screen-space sun shafts (`crate::post::sun_shafts`).
        sun_shafts: crate::post::sun_shafts::SunShaftsSettings,
        /// The frost layer of frozen objects (`crate::frozen`; an object's own frost is its
        /// `frost = { ... }`).
        frost: crate::frozen::FrostSettings,
        /// Anti-aliasing (`crate::post::fxaa`): `[render] antialiasing = "fxaa"`, or the table
        /// `[render.antialiasing]` with FXAA's parameters.
        antialiasing: crate::post::fxaa::AntialiasingSettings,
        /// Temporal anti-aliasing's parameters (`crate::post::taa`), used when
        /// `antialiasing = "taa"`.
        taa: crate::post::taa::TaaSettings,
        /// Underwater: the medium, the waterline, god rays and the lens
        /// (`crate::water::underwater`).
        underwater: crate::water::underwater::UnderwaterSettings,
        /// Spray and splashes from the water (`crate::water::spray`, `crate::particles::spray`).
        spray: crate::water::spray::SpraySettings,
        /// The wave field that floating objects push (`crate::water::interaction`).
        interaction: crate::water::interaction::InteractionSettings,
        /// The swell that breaks on the shore (`crate::water::shore`).
        shore: crate::water::shore::ShoreSettings,
        /// The scene's foam and oil decals on the water (`crate::water::decals`).
        water_decals: crate::water::decals::DecalSettings,
        /// Rolling waves on the shore's breaking crests (`crate::water::rollers`).
        rollers: crate::water::rollers::RollerSettings,
        /// Swash up the beach and wet sand behind it (`crate::water::swash`).
        swash: crate::water::swash::SwashSettings,
    }
}

impl RenderSettings {
    /// Check every range, then the rules between settings. The message names the setting.
    pub fn validate(&self) -> Result<(), String> {
        self.check_tables()?;
        let e = &self.exposure;
        if e.max_ev < e.min_ev {
            return Err(format!(
                "exposure.max_ev = {} must be >= exposure.min_ev = {}",
                e.max_ev, e.min_ev
            ));
        }
        self.water.validate()?;
        self.grade.validate()?;
        Ok(())
    }

    /// Whether `self` differs from `before` only in what the display part of the frame
    /// reads (bloom, exposure, the tonemapper, the grade), so that
    /// [`crate::render::Renderer::redisplay`] shows it without drawing the scene again.
    /// TAA resolves with the exposure, so with TAA on either side the exposure is not
    /// display-only. False when nothing differs.
    pub fn display_only_change(&self, before: &RenderSettings) -> bool {
        use crate::post::fxaa::Antialiasing;
        let taa = [self, before]
            .iter()
            .any(|s| s.antialiasing.mode == Antialiasing::Taa);
        let mut same = before.clone();
        same.bloom = self.bloom.clone();
        same.tonemapper = self.tonemapper;
        same.grade = self.grade.clone();
        if !taa {
            same.exposure = self.exposure.clone();
        }
        self != before && same == *self
    }
}

impl RenderDesc {
    /// The renderer's defaults with this table's values on top. A key that does not fit
    /// (a `[render.water.ocean]` key of another spectrum) is left out; [`RenderDesc::try_apply`]
    /// reports it.
    pub fn apply(&self) -> RenderSettings {
        let mut r = self.apply_plain();
        if let Some(d) = &self.water {
            let mut w = r.water.clone();
            if d.apply(&mut w).is_ok() {
                r.water = w;
            }
        }
        r
    }

    /// [`RenderDesc::apply`], failing on a key that does not fit, with a message that starts
    /// with the key's dotted path under `render` (`water.ocean.fetch: ...`). Ranges are
    /// [`RenderSettings::validate`]'s job.
    pub fn try_apply(&self) -> Result<RenderSettings, String> {
        let mut r = self.apply_plain();
        if let Some(d) = &self.water {
            d.apply(&mut r.water)?;
        }
        Ok(r)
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

    #[test]
    fn display_only_changes_are_the_display_parts_settings() {
        use crate::post::fxaa::Antialiasing;
        let base = RenderSettings::default();
        assert!(!base.display_only_change(&base), "no change");
        let mut s = base.clone();
        s.exposure.fixed_ev += 1.0;
        s.bloom.intensity *= 2.0;
        s.tonemapper = crate::post::tonemap::Tonemapper::Reinhard;
        assert!(s.display_only_change(&base));
        s.sun_shafts.enabled = !s.sun_shafts.enabled;
        assert!(
            !s.display_only_change(&base),
            "sun shafts are drawn before the display"
        );
        let mut t = base.clone();
        t.antialiasing.mode = Antialiasing::Taa;
        let mut u = t.clone();
        u.exposure.fixed_ev += 1.0;
        assert!(!u.display_only_change(&t), "TAA resolves with the exposure");
        u.exposure = t.exposure.clone();
        u.bloom.intensity *= 2.0;
        assert!(u.display_only_change(&t));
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
        assert_eq!(v.0.len(), 17, "{:?}", v.0);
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
        schema_is_sound::<crate::post::fxaa::AntialiasingSettings>();
        schema_is_sound::<crate::post::taa::TaaSettings>();
        schema_is_sound::<crate::water::underwater::UnderwaterSettings>();
        schema_is_sound::<crate::water::spray::SpraySettings>();
        schema_is_sound::<crate::water::shore::ShoreSettings>();
        schema_is_sound::<crate::water::decals::DecalSettings>();
        schema_is_sound::<crate::water::rollers::RollerSettings>();
        schema_is_sound::<crate::water::swash::SwashSettings>();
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
