//! The renderer: a fully dynamic HDR forward renderer with a deferred-style prepass, run as a
//! declared schedule of passes over a frame context computed once per frame.
//!
//! This is the top layer: it gathers every effect's settings ([`RenderSettings`]), owns the
//! effects ([`effects`]), computes the frame context ([`prepare`]) and runs the passes in the
//! order of [`schedule::FRAME`]. See `docs/ARCHITECTURE.md`.

pub mod bodies;
pub mod effects;
pub mod prepare;
pub mod renderer;
pub mod schedule;
pub mod settings;
pub mod spray;
pub mod supersample;

pub use renderer::{FrameInput, RenderError, Renderer};
pub use settings::*;
pub use supersample::Supersampled;

// Paths of modules that moved down the layers (kept so that code using them still builds).
pub use crate::camera;
pub use crate::frame::stats::{FrameStats, PassStat};
pub use crate::frame::{gpu_scene, stats, uniforms as frame};
pub use crate::gpu::util;
pub use crate::scene_pass::lighting;
pub use crate::{skin, sky};
