//! What every pass of a frame reads: the frame's input and context (cameras, sun, cascades,
//! lights, per-object state), its targets, the scene on the GPU, the uniform mirrors, pass
//! names and statistics, and the [`Recorder`] a pass records into.
//!
//! This layer sits above `gpu`, `shaders`, `camera` and `scene`, and below the effects
//! (`sky`, `shadow`, `skin`, `scene_pass`, `water`, `post`, ...), which read it; the renderer
//! (`render`) is above them all and runs the schedule. See `docs/ARCHITECTURE.md`.

pub mod context;
pub mod custom;
pub mod draw;
pub mod effect;
pub mod gpu_scene;
pub mod names;
pub mod recorder;
pub mod stats;
pub mod targets;
pub mod uniforms;

pub use context::{
    DrawState, FrameContext, FrameInput, LightNow, MirrorView, SunLight, View, WaterCamera,
};
pub use custom::{CustomPass, PassIo};
pub use draw::{Drawable, FrameLayouts, FrameResources, SceneGpu};
pub use effect::Effect;
pub use recorder::Recorder;
pub use stats::{FrameStats, PassStat};
pub use targets::{Slot, Targets};
