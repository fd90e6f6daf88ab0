//! Motion blur as an effect of the frame: which objects moved (from the frame context), the
//! object velocity pass that draws them again, the camera and object plans, and the chain of
//! [`MotionBlur::record`]. The `--motion-reference` ground truth is in [`super::reference`].

use super::{CameraBlurSettings, MotionBlur, ObjectBlurSettings, camera, object};
use crate::frame::{Effect, FrameContext, Recorder, names};

/// The visible drawables whose transform or bones changed this frame (object blur draws them).
pub fn moving(ctx: &FrameContext, os: &ObjectBlurSettings, shutter: f32) -> Vec<usize> {
    if !os.enabled || shutter <= 0.0 {
        return Vec::new();
    }
    ctx.visible().filter(|&i| ctx.draws[i].moving).collect()
}

/// Object blur's plan from the longest estimated screen motion of the `moving` drawables
/// (their own motion plus the camera's at their near side).
pub fn object_plan(
    ctx: &FrameContext,
    os: &ObjectBlurSettings,
    shutter: f32,
    moving: &[usize],
) -> Option<object::ObjectPlan> {
    if moving.is_empty() {
        return None;
    }
    let v = &ctx.view;
    let h = ctx.size.1;
    let f_px = v.proj.y_axis.y * h as f32 * 0.5;
    let eff = camera::effective_previous_view(v.view, v.prev_view, shutter);
    let est = moving
        .iter()
        .map(|&i| {
            let st = &ctx.draws[i];
            let depth = -v.view.transform_point3(st.center).z;
            let near_side = (depth - st.radius).max(v.near);
            let cam_px = if ctx.gpu_scene.drawables[i].first_person {
                0.0
            } else {
                camera::motion_px(v.view, eff, v.proj, h as f32, near_side)
            };
            object::estimate_px(st.motion, depth, st.radius, v.near, f_px, shutter, cam_px)
        })
        .fold(0.0, f32::max);
    Some(object::plan(os, est, h))
}

/// The water's own motion, for camera blur: `water.surface`'s motion target and how far its
/// surface moved over the frame at most (m), at `sea_level`.
#[derive(Clone, Copy)]
pub struct WaterMotion<'a> {
    pub view: &'a wgpu::TextureView,
    pub step_m: f32,
    pub sea_level: f32,
}

/// The longest blur (px) the water's own motion can make: its largest step over the shutter
/// at the nearest the surface can be, the camera's height above it (at least the near plane
/// and half a metre).
pub fn water_px(ctx: &FrameContext, w: &WaterMotion, shutter: f32) -> f32 {
    let v = &ctx.view;
    let f_px = v.proj.y_axis.y * ctx.size.1 as f32 * 0.5;
    let nearest = (v.position.y - w.sea_level).abs().max(v.near).max(0.5);
    w.step_m * shutter * f_px / nearest
}

/// Motion blur's inputs: its two settings, and the water's motion when the frame has water.
pub type MotionInputs<'a> = (
    &'a CameraBlurSettings,
    &'a ObjectBlurSettings,
    Option<WaterMotion<'a>>,
);

/// What motion blur does this frame.
pub struct MotionPlan {
    /// The drawables the object velocity pass draws.
    pub moving: Vec<usize>,
    pub object: Option<object::ObjectPlan>,
    pub camera: Option<camera::CameraPlan>,
}

impl<'a> Effect<MotionInputs<'a>> for MotionBlur {
    type Plan = MotionPlan;

    /// Nothing when both blurs are off, or nothing moves enough.
    fn plan(
        &mut self,
        ctx: &FrameContext,
        &(cs, os, water): &MotionInputs<'a>,
    ) -> Option<MotionPlan> {
        let moving = moving(ctx, os, cs.shutter);
        let object = object_plan(ctx, os, cs.shutter, &moving);
        let v = &ctx.view;
        let water = water.filter(|_| cs.water);
        let wpx = water.map_or(0.0, |w| water_px(ctx, &w, cs.shutter));
        let camera = camera::plan(cs, v.view, v.prev_view, v.proj, v.near, ctx.size, wpx);
        (object.is_some() || camera.is_some()).then_some(MotionPlan {
            moving,
            object,
            camera,
        })
    }

    /// The object velocity pass (when objects move), then camera blur and object blur (mask,
    /// dilation, gather) on the HDR colour in place.
    fn record(
        &mut self,
        ctx: &FrameContext,
        rec: &mut Recorder,
        &(cs, os, water): &MotionInputs<'a>,
        p: MotionPlan,
    ) {
        let g = ctx.gpu_scene;
        if p.object.is_some() {
            rec.scope(names::OBJECT_BLUR_VELOCITY, |enc, stats, tg| {
                let mut pass =
                    self.object
                        .begin_velocity_pass(ctx.gpu, enc, &tg.depth_view, cs.shutter, os);
                pass.set_bind_group(0, g.frame_bind(), &[]);
                for &di in &p.moving {
                    g.draw(&mut pass, di, stats, names::OBJECT_BLUR_VELOCITY);
                }
                stats.ran(names::OBJECT_BLUR_VELOCITY);
            });
        }
        MotionBlur::record(
            self,
            ctx.gpu,
            rec.profiler,
            rec.encoder,
            rec.stats,
            cs,
            os,
            p.camera.as_ref(),
            p.object.as_ref(),
            rec.targets,
            ctx.view.near,
            water.filter(|_| cs.water).map(|w| w.view),
        );
    }
}
