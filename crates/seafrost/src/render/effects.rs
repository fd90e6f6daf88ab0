//! The effects the schedule runs, and the little per-frame state they share.

use crate::frame::{FrameContext, Recorder};
use crate::post::finish::Finish;
use crate::post::fxaa::FxaaPass;
use crate::post::grade::Look;
use crate::post::motion_blur::MotionBlur;
use crate::post::motion_blur::reference::Accumulator;
use crate::post::sun_shafts::SunShafts;
use crate::scene_pass::ScenePass;
use crate::shadow::Shadows;
use crate::skin::SkinPass;
use crate::sky::SkyPass;
use crate::water::passes::WaterEffect;

pub struct Effects {
    pub skin: SkinPass,
    pub sky: SkyPass,
    pub shadows: Shadows,
    pub scene: ScenePass,
    /// `scene.transparent` (when the scene has blended materials).
    pub transparent: Option<crate::scene_pass::transparent::TransparentPass>,
    /// The water with its planar reflection (when the scene has a sea and the water is on).
    pub water: Option<WaterEffect>,
    pub motion_blur: MotionBlur,
    pub sun_shafts: SunShafts,
    /// `post.lens_water`: drops on the lens after surfacing, the wobble inside.
    pub lens_water: crate::water::lens_water::LensWater,
    pub finish: Finish,
    /// `post.fxaa`, on the display output.
    pub fxaa: FxaaPass,
    /// `post.taa`, on the HDR colour, with its history.
    pub taa: crate::post::taa::Taa,
    /// `water.underwater`: the waterline and the medium from below.
    pub underwater: crate::water::underwater::pass::UnderwaterPass,
    /// `water.god_rays`.
    pub god_rays: crate::water::underwater::god_rays::GodRays,
    /// `particles.simulate` and `particles.draw`: the scene's emitters.
    pub particles: crate::particles::Particles,
    /// The spray and splashes fed to the particle system (`super::spray`).
    pub spray: super::spray::SprayState,
    /// Dynamic floating objects, simulated on the water's twin (`water.bodies`).
    pub bodies: crate::water::float::bodies::Bodies,
    /// Sums of `--motion-reference` sub-frames (created on first use).
    pub reference: Option<Accumulator>,
    /// This frame's look (the scene's looks at the sun's hour, or the settings' override);
    /// None: no grade, tonemapping writes the output.
    pub look: Option<Look>,
    /// Tonemap into the 16-bit LDR target even without a look (the supersampled reference
    /// filters it before grading, `render::supersample`); the output is then not written.
    pub keep_ldr: bool,
    /// The last time the camera's eye was below the water (the lens' drops count from it).
    pub last_below: Option<f32>,
}

impl Effects {
    /// `post.motion_reference`: in a `--motion-reference` sub-frame, add the HDR image to the
    /// sums (post is skipped).
    pub fn accumulate_reference(&mut self, ctx: &FrameContext, rec: &mut Recorder) -> bool {
        if !ctx.reference_subframe {
            return false;
        }
        let acc = self
            .reference
            .as_mut()
            .expect("render_motion_reference creates the accumulator");
        let hdr = rec.targets.hdr_current();
        acc.add(ctx.gpu, rec.encoder, hdr);
        true
    }

    /// Whether tonemapping writes the LDR target (a grade follows, or `keep_ldr`).
    pub fn tonemap_to_ldr(&self) -> bool {
        self.look.is_some() || self.keep_ldr
    }

    /// `water.underwater` (when the scene has water and the camera is under or at it).
    pub fn record_underwater(
        &mut self,
        ctx: &FrameContext,
        rec: &mut Recorder,
        s: &crate::water::underwater::UnderwaterSettings,
    ) -> bool {
        let level = ctx.scene.sea.level;
        let inputs = self
            .water
            .as_ref()
            .map(|w| w.water.underwater_inputs(level));
        self.underwater.record(ctx, rec, s, inputs)
    }

    /// `water.god_rays` (when the scene has water and the camera is under or at it).
    pub fn record_god_rays(
        &mut self,
        ctx: &FrameContext,
        rec: &mut Recorder,
        s: &crate::water::underwater::UnderwaterSettings,
    ) -> bool {
        let pattern = self.water.as_ref().map(|w| w.water.caustic_pattern());
        self.god_rays.record(ctx, rec, s, pattern)
    }

    /// `particles.simulate`, against the water's surface (the FFT displacement, or flat).
    pub fn record_particles_simulate(&mut self, ctx: &FrameContext, rec: &mut Recorder) -> bool {
        let level = ctx.scene.sea.level;
        let water = self.water.as_ref().map(|w| {
            let i = w.water.underwater_inputs(level);
            let ceiling = match (i.displacement, w.water.surface_now().waves) {
                (Some(_), crate::water::Waves::Fft(f)) => {
                    crate::particles::ceiling(i.sea_level, f.displacement_j())
                }
                _ => i.sea_level,
            };
            crate::particles::WaterSurface {
                displacement: i.displacement,
                tile: i.tile,
                sea_level: i.sea_level,
                ceiling,
                foam: Some((
                    &w.water.particle_foam,
                    [ctx.view.position.x, ctx.view.position.z],
                )),
            }
        });
        let spray = (!self.spray.emitters.is_empty())
            .then(|| (&self.spray.emitters[..], self.spray.bursts.clone()));
        self.particles.record_simulate(ctx, rec, water, spray)
    }

    /// `post.grade` with this frame's look.
    pub fn record_grade(&mut self, ctx: &FrameContext, rec: &mut Recorder) -> bool {
        self.finish.record_grade(ctx, rec, self.look.as_ref())
    }
}
