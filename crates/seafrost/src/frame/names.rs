//! Every pass name of the frame, in one place. A name is the pass's GPU timing scope, its
//! record in [`super::FrameStats`], and the row `seafrost bench` prints.

pub const SKINNING: &str = "scene.skinning";
pub const SKY_LUT: &str = "sky.lut";
pub const SHADOW_SUN: &str = "shadow.sun";
pub const SHADOW_POINTS: &str = "shadow.points";
pub const PREPASS: &str = "scene.prepass";
pub const OPAQUE: &str = "scene.opaque";
pub const SKY: &str = "sky";
/// Blended surfaces (`crate::scene_pass::transparent`): the scope of both of its nodes.
pub const TRANSPARENT: &str = "scene.transparent";
/// The node that draws the blended surfaces beyond the water, before it.
pub const TRANSPARENT_FAR: &str = "scene.transparent.far";
pub const WATER_REFLECTION: &str = "water.reflection";
pub const WATER_REFRACTION_COPY: &str = "water.refraction_copy";
pub const WATER_CAUSTICS: &str = "water.caustics";
pub const WATER_SURFACE: &str = "water.surface";
pub const WATER_VISIBILITY: &str = "water.visibility";
/// The wave field that floating objects push, compute (`crate::water::interaction`).
pub const WATER_INTERACTION: &str = "water.interaction";
pub const WATER_DECALS: &str = "water.decals";
/// Rolling waves on the shore's breaking crests (`crate::water::rollers`).
pub const WATER_ROLLERS: &str = "water.rollers";
/// Swash running up the beach and the wet sand behind it (`crate::water::swash`).
pub const WATER_SWASH: &str = "water.swash";
/// The particles' fixed-step simulation, compute (`crate::particles`).
pub const PARTICLES_SIMULATE: &str = "particles.simulate";
/// The particles' soft, lit sprites (`crate::particles`).
pub const PARTICLES_DRAW: &str = "particles.draw";
/// Underwater light scattering and the per-pixel waterline (`crate::water::underwater`).
pub const UNDERWATER: &str = "water.underwater";
/// Underwater god rays (`crate::water::underwater::god_rays`).
pub const GOD_RAYS: &str = "water.god_rays";
/// Drops on the lens after leaving the water, distortion inside (`crate::water::lens_water`).
pub const LENS_WATER: &str = "post.lens_water";
pub const OBJECT_BLUR_VELOCITY: &str = "post.object_blur.velocity";
/// The motion-blur node of the schedule (camera blur, then object blur).
pub const MOTION_BLUR: &str = "post.motion_blur";
pub const CAMERA_BLUR: &str = "post.camera_blur";
pub const OBJECT_BLUR_MASK: &str = "post.object_blur.mask";
pub const OBJECT_BLUR_DILATE: &str = "post.object_blur.dilate";
pub const OBJECT_BLUR_GATHER: &str = "post.object_blur.gather";
pub const SUN_SHAFTS: &str = "post.sun_shafts";
pub const MOTION_REFERENCE: &str = "post.motion_reference";
pub const BLOOM: &str = "post.bloom";
pub const EXPOSURE: &str = "post.exposure";
pub const TONEMAP: &str = "post.tonemap";
pub const GRADE: &str = "post.grade";
/// Spatial anti-aliasing (`crate::post::fxaa`), on the display output.
pub const FXAA: &str = "post.fxaa";
/// Temporal anti-aliasing (`crate::post::taa`), on the HDR colour before motion blur.
pub const TAA: &str = "post.taa";

/// CPU stages of a frame (`FrameStats::cpu_ms`).
pub const CPU_PREPARE: &str = "cpu.prepare";
pub const CPU_RECORD: &str = "cpu.record";
pub const CPU_SUBMIT: &str = "cpu.submit";
