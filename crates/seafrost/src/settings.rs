//! Renderer settings: what users tune. Kept apart from the `#[repr(C)]` GPU uniforms.
//!
//! Every settings struct is declared once with [`settings_struct!`](crate::settings_struct):
//! each field's scene-file key, doc, default, range and viewer label. [`crate::schema`] reads
//! that declaration for validation, the scene file's `[render.*]` tables and the viewer's
//! sliders. This module is the top of the layers: it names the renderer's settings.

pub use crate::render::RenderSettings;
/// The schema moved to [`crate::schema`] (a low layer that every effect's settings use).
pub use crate::schema;
