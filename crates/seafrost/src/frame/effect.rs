//! The interface of an effect of the frame: from the frame context and its own settings it
//! first decides whether it has anything to do (`plan`), then records that plan. The
//! schedule runs it with [`run`]: a `None` plan records nothing and the node counts as
//! skipped. The seed's "if no movement skip camera motion blur entirely" is a plan that says
//! no.
//!
//! Effects with several nodes in the schedule (the sky, the shadows, the water, the end of
//! the frame) expose one record method per node instead.

use super::{FrameContext, Recorder};

pub trait Effect<S: ?Sized> {
    /// What the effect found to do this frame.
    type Plan;
    /// `None`: nothing to do this frame (switched off, nothing moves, the sun is off screen).
    fn plan(&mut self, ctx: &FrameContext, settings: &S) -> Option<Self::Plan>;
    /// Record the planned passes.
    fn record(&mut self, ctx: &FrameContext, rec: &mut Recorder, settings: &S, plan: Self::Plan);
}

/// Plan `effect`, and record it when it has something to do; false when it recorded nothing.
pub fn run<S: ?Sized, E: Effect<S>>(
    effect: &mut E,
    ctx: &FrameContext,
    rec: &mut Recorder,
    settings: &S,
) -> bool {
    match effect.plan(ctx, settings) {
        Some(plan) => {
            effect.record(ctx, rec, settings, plan);
            true
        }
        None => false,
    }
}
