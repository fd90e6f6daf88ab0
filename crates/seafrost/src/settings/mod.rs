//! Renderer settings: what users tune. Kept apart from the `#[repr(C)]` GPU uniforms.
//!
//! Every settings struct is declared once with [`settings_struct!`](crate::settings_struct):
//! each field's scene-file key, doc, default, range and viewer label. [`schema`] reads that
//! declaration for validation, the scene file's `[render.*]` tables and the viewer's sliders.
pub mod schema;

pub use crate::render::RenderSettings;
