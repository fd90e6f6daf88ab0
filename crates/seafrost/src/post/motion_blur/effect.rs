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

/// What motion blur does this frame.
pub struct MotionPlan {
    /// The drawables the object velocity pass draws.
    pub moving: Vec<usize>,
    pub object: Option<object::ObjectPlan>,
    pub camera: Option<camera::CameraPlan>,
}

impl<'a> Effect<(&'a CameraBlurSettings, &'a ObjectBlurSettings)> for MotionBlur {
    type Plan = MotionPlan;

    /// Nothing when both blurs are off, or nothing moves enough.
    fn plan(
        &mut self,
        ctx: &FrameContext,
        &(cs, os): &(&'a CameraBlurSettings, &'a ObjectBlurSettings),
    ) -> Option<MotionPlan> {
        let moving = moving(ctx, os, cs.shutter);
        let object = object_plan(ctx, os, cs.shutter, &moving);
        let v = &ctx.view;
        let camera = camera::plan(cs, v.view, v.prev_view, v.proj, v.near, ctx.size);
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
        &(cs, os): &(&'a CameraBlurSettings, &'a ObjectBlurSettings),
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
        );
    }
}
