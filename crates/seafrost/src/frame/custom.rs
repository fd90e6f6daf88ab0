//! Passes from outside the crate. A program that uses seafrost's renderer can insert its own
//! pass after any node of the frame's schedule (`Renderer::insert_pass`, e.g. after
//! `post.tonemap`). The pass reads the image as that node left it and writes the other
//! texture of the image's ping-pong pair; the schedule then makes its output current. See
//! `crates/seafrost/examples/custom_pass.rs`.

use super::{FrameContext, Slot};

/// The image a custom pass works on.
pub struct PassIo<'a> {
    /// Which image: `Hdr` (linear scene colour), `Ldr` (tonemapped, before the grade) or
    /// `Output` (display-referred, after the grade).
    pub slot: Slot,
    /// The image as the schedule left it.
    pub input: &'a wgpu::TextureView,
    /// Where the pass writes the new image (every pixel).
    pub output: &'a wgpu::TextureView,
    pub format: wgpu::TextureFormat,
    pub size: (u32, u32),
}

/// A pass inserted into the schedule from outside the crate.
pub trait CustomPass {
    /// Its name: its GPU timing scope and its row in the frame statistics and `bench`.
    fn name(&self) -> &str;
    /// Record the pass. Return false to skip it this frame (then `io.output` is ignored and
    /// the image stays as it was).
    fn record(
        &mut self,
        ctx: &FrameContext,
        encoder: &mut wgpu::CommandEncoder,
        io: &PassIo,
    ) -> bool;
}
