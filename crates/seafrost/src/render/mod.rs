//! The renderer: a fully dynamic HDR forward renderer with a deferred-style prepass.
//!
//! See [`renderer`] for the order of passes in a frame.

pub mod camera;
pub mod frame;
pub mod gpu_scene;
pub mod lighting;
pub mod renderer;
mod settings;
pub mod skin;
pub mod sky;
pub mod stats;
pub mod util;

pub use renderer::{FrameInput, RenderError, Renderer};
pub use settings::*;
pub use stats::{FrameStats, PassStat};
