//! `[render]` and its tables. Each `[render.NAME]` table is the schema of one settings struct
//! ([`crate::schema::Overrides`]): its keys, kinds and ranges are declared once, with
//! the struct. Values are range-checked by [`RenderSettings::validate`] after they are applied.

use crate::render::{
    BloomSettings, ExposureSettings, RenderSettings, ShadowSettings, SkySettings, Tonemapper,
};
use crate::schema::{Overrides, Settings};
use serde::{Deserialize, Serialize};

/// `[render.shadows]`, see [`crate::render::ShadowSettings`].
pub type ShadowsDesc = Overrides<ShadowSettings>;
/// `[render.bloom]`, see [`crate::render::BloomSettings`].
pub type BloomDesc = Overrides<BloomSettings>;
/// `[render.exposure]`, see [`crate::render::ExposureSettings`].
pub type ExposureDesc = Overrides<ExposureSettings>;
/// `[render.sky]`, see [`crate::render::SkySettings`].
pub type SkyDesc = Overrides<SkySettings>;

/// `[render]`: renderer settings ([`RenderSettings`]); each absent key keeps its default.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RenderDesc {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tonemapper: Option<Tonemapper>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shadows: Option<ShadowsDesc>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bloom: Option<BloomDesc>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub exposure: Option<ExposureDesc>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sky: Option<SkyDesc>,
    /// `[render.camera_blur]`, see [`crate::post::motion_blur::CameraBlurSettings`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub camera_blur: Option<crate::post::motion_blur::CameraBlurDesc>,
    /// `[render.object_blur]`, see [`crate::post::motion_blur::ObjectBlurSettings`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub object_blur: Option<crate::post::motion_blur::ObjectBlurDesc>,
    /// `[render.sun_shafts]`, see [`crate::post::sun_shafts::SunShaftsSettings`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sun_shafts: Option<crate::post::sun_shafts::SunShaftsDesc>,
    /// `[render.water]` (with `[render.water.ocean]` and `[render.water.grid]`), see
    /// [`crate::water::WaterSettings`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub water: Option<crate::water::desc::WaterDesc>,
    /// `[render.frost]`, the global look of the frost layer, see
    /// [`crate::frozen::FrostSettings`] (an object's own frost is its `frost = { ... }`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub frost: Option<crate::frozen::FrostSettingsDesc>,
}

fn put<S: Settings>(d: &Option<Overrides<S>>, s: &mut S) {
    if let Some(d) = d {
        d.apply(s);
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

    /// Everything but the water (whose table can fail to apply).
    fn apply_plain(&self) -> RenderSettings {
        let mut r = RenderSettings::default();
        if let Some(t) = self.tonemapper {
            r.tonemapper = t;
        }
        put(&self.shadows, &mut r.shadows);
        put(&self.bloom, &mut r.bloom);
        put(&self.exposure, &mut r.exposure);
        put(&self.sky, &mut r.sky);
        put(&self.camera_blur, &mut r.camera_blur);
        put(&self.object_blur, &mut r.object_blur);
        put(&self.sun_shafts, &mut r.sun_shafts);
        put(&self.frost, &mut r.frost);
        r
    }
}
