//! The sun shafts as an effect of the frame: plan from the frame context's camera and sun,
//! then the mask, radial passes and compose on the HDR colour in place.

use super::{ShaftsPlan, SunShafts, SunShaftsSettings, plan};
use crate::frame::{Effect, FrameContext, Recorder, names};

impl Effect<SunShaftsSettings> for SunShafts {
    type Plan = ShaftsPlan;

    /// Nothing when disabled, the sun is down or off screen.
    fn plan(&mut self, ctx: &FrameContext, s: &SunShaftsSettings) -> Option<ShaftsPlan> {
        // The resolution divisor is a setting that may change between frames.
        self.resize(ctx.gpu, ctx.size, s.downsample);
        let v = &ctx.view;
        plan(s, v.view_proj, v.forward, ctx.sun.dir, ctx.sun.lit, v.near)
    }

    /// `post.sun_shafts`.
    fn record(
        &mut self,
        ctx: &FrameContext,
        rec: &mut Recorder,
        s: &SunShaftsSettings,
        sp: ShaftsPlan,
    ) {
        rec.scope(names::SUN_SHAFTS, |enc, stats, tg| {
            let n = self.encode(ctx.gpu, enc, s, &sp, tg.hdr_current(), &tg.depth_view);
            stats.ran(names::SUN_SHAFTS);
            stats.pass(names::SUN_SHAFTS).draw_calls += n;
        });
    }
}
