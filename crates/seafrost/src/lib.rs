//! # seafrost
//!
//! The real-time effects of Crytek's "Crysis Next-Gen Effects" (GDC 2008) on wgpu: a fully
//! dynamic HDR renderer, water and underwater, frozen surfaces, and post-effects.
//!
//! Layers, bottom up (a module uses only the ones below it; see `docs/ARCHITECTURE.md`):
//! 1. [`gpu`] (device, formats, helpers), [`shaders`], [`camera`] (projection and culling math),
//!    [`schema`] (how settings declare their keys, ranges and defaults);
//! 2. [`scene`]: what is drawn;
//! 3. [`frame`]: what every pass of a frame reads (context, targets, the scene on the GPU);
//! 4. the effects: [`noise`], [`frozen`], [`sky`], [`skin`], [`shadow`], [`scene_pass`],
//!    [`water`], [`post`];
//! 5. [`render`]: the renderer, its prepare step and its schedule;
//! 6. [`scene_file`]: the scene file format (a scene and its render settings) and the
//!    embedded default scene.

pub mod camera;
pub mod frame;
pub mod frozen;
pub mod gpu;
pub mod limits;
pub mod noise;
pub mod post;
pub mod render;
pub mod scene;
pub mod scene_file;
pub mod scene_pass;
pub mod schema;
pub mod settings;
pub mod shaders;
pub mod shadow;
pub mod skin;
pub mod sky;
pub mod testbed;
pub mod water;
