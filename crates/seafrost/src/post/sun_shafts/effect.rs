//! The sun shafts as an effect of the frame: plan from the frame context's camera and sun,
//! then the mask, radial passes and compose on the HDR colour in place.

use super::{SunShafts, SunShaftsSettings, plan};
use crate::frame::{FrameContext, Recorder, names};

impl SunShafts {
    /// `post.sun_shafts`. Records nothing when disabled, the sun is down or off screen.
    pub fn record_frame(
        &mut self,
        ctx: &FrameContext,
        rec: &mut Recorder,
        s: &SunShaftsSettings,
    ) -> bool {
        // The resolution divisor is a setting that may change between frames.
        self.resize(ctx.gpu, ctx.size, s.downsample);
        let v = &ctx.view;
        let Some(sp) = plan(s, v.view_proj, v.forward, ctx.sun.dir, ctx.sun.lit, v.near) else {
            return false;
        };
        rec.scope(names::SUN_SHAFTS, |enc, stats, tg| {
            let n = self.record(ctx.gpu, enc, s, &sp, tg.hdr_current(), &tg.depth_view);
            stats.ran(names::SUN_SHAFTS);
            stats.pass(names::SUN_SHAFTS).draw_calls += n;
        });
        true
    }
}
