//! The frame's schedule: every pass of a frame, in order, with the targets it reads and
//! writes. The renderer runs it node by node after the prepare step; a node whose `run`
//! returns false recorded nothing this frame and is listed in `FrameStats::skipped`.
//! Passes from outside the crate go after a named node (`Renderer::insert_pass`).
//!
//! Adding an effect: its folder (settings, an [`Effect`](crate::frame::Effect) or record
//! methods, WGSL, CPU twin, tests), a field in [`Effects`], and its line here.

use super::effects::Effects;
use super::settings::RenderSettings;
use crate::frame::Slot::*;
use crate::frame::{FrameContext, Recorder, Slot, effect, names};
use crate::post::motion_blur::effect::WaterMotion;
use crate::scene_pass::transparent::Side;
use crate::water::passes::WaterEffect;

/// Records a node's passes; false when it recorded nothing.
pub type Run = fn(&mut Effects, &RenderSettings, &FrameContext, &mut Recorder) -> bool;

/// One node of the schedule.
pub struct Node {
    pub name: &'static str,
    pub reads: &'static [Slot],
    pub writes: &'static [Slot],
    pub run: Run,
}

const fn node(
    name: &'static str,
    reads: &'static [Slot],
    writes: &'static [Slot],
    run: Run,
) -> Node {
    Node {
        name,
        reads,
        writes,
        run,
    }
}

/// The frame, in order.
#[rustfmt::skip]
pub const FRAME: &[Node] = &[
    node(names::SKINNING, &[], &[Skinned], |e, _, c, r| e.skin.record(c, r)),
    node(names::SKY_LUT, &[], &[SkyLut], |e, _, c, r| e.sky.record_lut(c, r)),
    node(names::SHADOW_SUN, &[Skinned], &[ShadowMaps], |e, _, c, r| e.shadows.record_sun(c, r)),
    node(names::SHADOW_POINTS, &[Skinned], &[ShadowMaps], |e, _, c, r| e.shadows.record_points(c, r)),
    node(names::PARTICLES_SIMULATE, &[], &[], |e, _, c, r| e.record_particles_simulate(c, r)),
    node(names::WATER_INTERACTION, &[], &[], |e, _, c, r| e.water.as_mut().is_some_and(|w| w.water.interaction.record(c, r))),
    node(names::PREPASS, &[Skinned], &[Depth, Normal, Id, Velocity], |e, _, c, r| e.scene.record_prepass(c, r)),
    node(names::OPAQUE, &[Depth, ShadowMaps, SkyLut], &[Hdr], |e, _, c, r| e.scene.record_opaque(c, r)),
    node(names::SKY, &[Depth, SkyLut], &[Hdr], |e, _, c, r| e.sky.record(c, r)),
    node(names::WATER_REFLECTION, &[ShadowMaps, SkyLut], &[Reflection],
        |e, _, c, r| e.water.as_ref().is_some_and(|w| w.record_reflection(c, r, &e.sky, e.transparent.as_ref()))),
    node(names::TRANSPARENT_FAR, &[Depth, ShadowMaps, SkyLut], &[Hdr],
        |e, _, c, r| e.transparent.as_ref().is_some_and(|t| t.record(c, r, Side::Far))),
    node(names::WATER_DECALS, &[], &[], |e, _, c, r| e.water.as_ref().is_some_and(|w| w.water.decals.record(c, r))),
    node(names::WATER_SURFACE, &[Hdr, Depth, Normal, Reflection], &[Hdr, Depth, WaterCopies],
        |e, _, c, r| e.water.as_ref().is_some_and(|w| w.record_surface(c, r))),
    node(names::WATER_ROLLERS, &[Hdr, Depth, ShadowMaps, SkyLut], &[Hdr],
        |e, _, c, r| e.water.as_ref().is_some_and(|w| w.water.record_rollers(c, r))),
    node(names::WATER_VISIBILITY, &[Depth, WaterCopies], &[WaterCopies],
        |e, _, c, r| e.water.as_mut().is_some_and(|w| w.record_visibility(c, r))),
    node(names::PARTICLES_DRAW, &[Hdr, Depth, ShadowMaps, SkyLut], &[Hdr, ParticleCoverage], |e, _, c, r| e.particles.record_draw(c, r)),
    node(names::UNDERWATER, &[Hdr, Depth], &[Hdr], |e, s, c, r| e.record_underwater(c, r, &s.underwater)),
    node(names::TRANSPARENT, &[Depth, ShadowMaps, SkyLut], &[Hdr], |e, _, c, r| {
        let side = if e.water.is_some() { Side::Near } else { Side::All };
        e.transparent.as_ref().is_some_and(|t| t.record(c, r, side))
    }),
    node(names::GOD_RAYS, &[Depth], &[Hdr], |e, s, c, r| e.record_god_rays(c, r, &s.underwater)),
    node(names::TAA, &[Hdr, Depth, Id, Velocity, WaterCopies, ParticleCoverage], &[Hdr],
        |e, s, c, r| e.taa.record(c, r, (&s.antialiasing, &s.taa, &s.exposure), e.finish.exposure.buffer(),
            (water_motion(e.water.as_ref()).map(|w| w.view), e.particles.coverage.view()), s.water.time_scale)),
    node(names::MOTION_BLUR, &[Hdr, Depth, Id, Skinned, WaterCopies], &[Hdr, ObjectVelocity],
        |e, s, c, r| effect::run(&mut e.motion_blur, c, r, &(&s.camera_blur, &s.object_blur, water_motion(e.water.as_ref())))),
    node(names::SUN_SHAFTS, &[Hdr, Depth], &[Hdr], |e, s, c, r| effect::run(&mut e.sun_shafts, c, r, &s.sun_shafts)),
    node(names::LENS_WATER, &[Hdr], &[Hdr], |e, s, c, r| effect::run(&mut e.lens_water, c, r, &s.underwater)),
    node(names::MOTION_REFERENCE, &[Hdr], &[], |e, _, c, r| e.accumulate_reference(c, r)),
    node(names::BLOOM, &[Hdr], &[], |e, s, c, r| !c.reference_subframe && e.finish.record_bloom(c, r, &s.bloom)),
    node(names::EXPOSURE, &[Hdr], &[], |e, s, c, r| !c.reference_subframe && e.finish.record_exposure(c, r, &s.exposure)),
    node(names::TONEMAP, &[Hdr], &[Ldr, Output], |e, s, c, r| {
        !c.reference_subframe
            && e.finish.record_tonemap(c, r, (&s.bloom, &s.exposure, s.tonemapper), e.tonemap_to_ldr())
    }),
    node(names::GRADE, &[Ldr], &[Output], |e, _, c, r| !c.reference_subframe && e.record_grade(c, r)),
    node(names::FXAA, &[Output], &[Output], |e, s, c, r| !c.reference_subframe && e.fxaa.record(c, r, &s.antialiasing)),
];

/// The water's own motion for camera blur, when the frame has water.
fn water_motion(w: Option<&WaterEffect>) -> Option<WaterMotion<'_>> {
    let w = &w?.water;
    Some(WaterMotion {
        view: w.motion_view()?,
        step_m: w.step_m(),
        sea_level: w.sea_level(),
    })
}

/// The first node of the display part (the `--motion-reference` mean runs from here).
pub const DISPLAY_FROM: &str = names::BLOOM;

/// The node named `name`, and its index.
pub fn find(name: &str) -> Option<(usize, &'static Node)> {
    FRAME.iter().enumerate().find(|(_, n)| n.name == name)
}

/// The image a custom pass after `node` works on: the last colour pair the node writes (for
/// `post.tonemap`, the LDR image when a grade follows, else the output).
pub fn image_after(node: &Node, graded: bool) -> Option<Slot> {
    if node.writes.contains(&Ldr) && node.writes.contains(&Output) {
        return Some(if graded { Ldr } else { Output });
    }
    [Output, Ldr, Hdr]
        .into_iter()
        .find(|s| node.writes.contains(s))
}
