//! `[render]` and its tables: [`RenderDesc`], declared with [`crate::render::RenderSettings`]
//! from the same list (`render/settings.rs`). Each `[render.NAME]` table is the schema of one
//! settings struct ([`crate::schema::Overrides`]): its keys, kinds and ranges are declared once,
//! with the struct. Values are range-checked by `RenderSettings::validate` after they are
//! applied.

pub use crate::render::RenderDesc;
use crate::render::{BloomSettings, ExposureSettings, ShadowSettings, SkySettings};
use crate::schema::Overrides;

/// `[render.shadows]`, see [`crate::render::ShadowSettings`].
pub type ShadowsDesc = Overrides<ShadowSettings>;
/// `[render.bloom]`, see [`crate::render::BloomSettings`].
pub type BloomDesc = Overrides<BloomSettings>;
/// `[render.exposure]`, see [`crate::render::ExposureSettings`].
pub type ExposureDesc = Overrides<ExposureSettings>;
/// `[render.sky]`, see [`crate::render::SkySettings`].
pub type SkyDesc = Overrides<SkySettings>;
