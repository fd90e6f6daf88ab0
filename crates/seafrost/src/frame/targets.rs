//! The frame's size-dependent targets, and the slots the schedule names them by.
//!
//! A colour image that passes read and write in turn (the HDR scene colour, the tonemapped
//! image, the display output) is a ping-pong pair: a pass reads the current texture, writes
//! the other one, and the schedule swaps them ([`Targets::swap`]). The second texture of a
//! pair is created on first use, so frames whose passes all work in place pay nothing.

use crate::gpu::Gpu;
use crate::gpu::formats::*;
use crate::gpu::util;

/// A target the schedule's nodes declare they read or write.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Slot {
    /// Linear HDR scene colour (ping-pong pair).
    Hdr,
    /// Reversed-z depth of the main view.
    Depth,
    /// World normal and roughness.
    Normal,
    /// Object id.
    Id,
    /// Screen velocity of the prepass (camera and objects).
    Velocity,
    /// Skinned vertex buffers of this frame and the previous one.
    Skinned,
    /// The sky's radiance table.
    SkyLut,
    /// Sun cascades and point-light cube faces.
    ShadowMaps,
    /// The planar reflection (half resolution, blurred).
    Reflection,
    /// The water's copies of depth and colour, and the visible-water tile mask.
    WaterCopies,
    /// Object-blur velocity, mask and dilation targets.
    ObjectVelocity,
    /// The particles' coverage of each pixel (`particles.draw`'s second target, TAA's
    /// reactive mask).
    ParticleCoverage,
    /// The tonemapped image before grading (ping-pong pair).
    Ldr,
    /// The display-referred output (ping-pong pair).
    Output,
}

/// One texture and its default view.
pub struct Target {
    pub texture: wgpu::Texture,
    pub view: wgpu::TextureView,
}

impl Target {
    fn new(gpu: &Gpu, label: &str, size: (u32, u32), format: wgpu::TextureFormat) -> Target {
        let extra = wgpu::TextureUsages::COPY_SRC | wgpu::TextureUsages::COPY_DST;
        let texture = util::render_target(gpu, label, size, format, extra);
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        Target { texture, view }
    }
}

/// Size-dependent render targets. The named fields are the first texture of each pair; read
/// the current one through [`Targets::current`].
pub struct Targets {
    pub size: (u32, u32),
    pub hdr: wgpu::Texture,
    pub hdr_view: wgpu::TextureView,
    pub depth: wgpu::Texture,
    pub depth_view: wgpu::TextureView,
    pub normal: wgpu::Texture,
    pub normal_view: wgpu::TextureView,
    pub id: wgpu::Texture,
    pub id_view: wgpu::TextureView,
    pub velocity: wgpu::Texture,
    pub velocity_view: wgpu::TextureView,
    pub output: wgpu::Texture,
    pub output_view: wgpu::TextureView,
    /// The tonemapped image before grading (display-referred, sRGB-encoded values), when a
    /// grade runs.
    pub ldr: wgpu::Texture,
    pub ldr_view: wgpu::TextureView,
    /// Second textures of the pairs (Hdr, Ldr, Output), created on first use.
    alternates: [Option<Target>; 3],
    /// Which texture of each pair is current: false = the named field.
    swapped: [bool; 3],
}

fn pair_index(slot: Slot) -> Option<usize> {
    match slot {
        Slot::Hdr => Some(0),
        Slot::Ldr => Some(1),
        Slot::Output => Some(2),
        _ => None,
    }
}

impl Targets {
    pub fn new(gpu: &Gpu, size: (u32, u32)) -> Targets {
        let src = wgpu::TextureUsages::COPY_SRC;
        let mk = |label, format, extra| {
            let t = util::render_target(gpu, label, size, format, extra);
            let v = t.create_view(&wgpu::TextureViewDescriptor::default());
            (t, v)
        };
        let (hdr, hdr_view) = mk("hdr", HDR_FORMAT, src | wgpu::TextureUsages::COPY_DST);
        let (depth, depth_view) = mk("depth", DEPTH_FORMAT, src);
        let (normal, normal_view) = mk("normal", NORMAL_FORMAT, src);
        let (id, id_view) = mk("object_id", ID_FORMAT, src);
        let (velocity, velocity_view) = mk("velocity", VELOCITY_FORMAT, src);
        let (output, output_view) = mk("output", OUTPUT_FORMAT, src);
        let (ldr, ldr_view) = mk("ldr", LDR_FORMAT, src);
        Targets {
            size,
            hdr,
            hdr_view,
            depth,
            depth_view,
            normal,
            normal_view,
            id,
            id_view,
            velocity,
            velocity_view,
            output,
            output_view,
            ldr,
            ldr_view,
            alternates: [None, None, None],
            swapped: [false; 3],
        }
    }

    /// The format of a colour slot's textures.
    pub fn format(slot: Slot) -> Option<wgpu::TextureFormat> {
        match slot {
            Slot::Hdr => Some(HDR_FORMAT),
            Slot::Ldr => Some(LDR_FORMAT),
            Slot::Output => Some(OUTPUT_FORMAT),
            Slot::Depth => Some(DEPTH_FORMAT),
            Slot::Normal => Some(NORMAL_FORMAT),
            Slot::Id => Some(ID_FORMAT),
            Slot::Velocity => Some(VELOCITY_FORMAT),
            _ => None,
        }
    }

    fn first(&self, i: usize) -> (&wgpu::Texture, &wgpu::TextureView) {
        match i {
            0 => (&self.hdr, &self.hdr_view),
            1 => (&self.ldr, &self.ldr_view),
            _ => (&self.output, &self.output_view),
        }
    }

    /// The current texture of a slot (for pairs, the one the last pass wrote).
    pub fn current(&self, slot: Slot) -> Option<(&wgpu::Texture, &wgpu::TextureView)> {
        match slot {
            Slot::Depth => Some((&self.depth, &self.depth_view)),
            Slot::Normal => Some((&self.normal, &self.normal_view)),
            Slot::Id => Some((&self.id, &self.id_view)),
            Slot::Velocity => Some((&self.velocity, &self.velocity_view)),
            _ => {
                let i = pair_index(slot)?;
                match (&self.alternates[i], self.swapped[i]) {
                    (Some(t), true) => Some((&t.texture, &t.view)),
                    _ => Some(self.first(i)),
                }
            }
        }
    }

    /// The current HDR colour view.
    pub fn hdr_current(&self) -> &wgpu::TextureView {
        self.current(Slot::Hdr).expect("a pair").1
    }

    /// The (read, write) views of a pair, creating its second texture on first use. `None` for
    /// slots that are not pairs. Call [`Targets::swap`] once the pass has written.
    pub fn pair(
        &mut self,
        gpu: &Gpu,
        slot: Slot,
    ) -> Option<(&wgpu::TextureView, &wgpu::TextureView)> {
        self.ensure_pair(gpu, slot);
        self.pair_views(slot)
    }

    /// Create the second texture of a pair if it does not exist yet (then
    /// [`Targets::pair_views`] borrows both without `&mut`).
    pub fn ensure_pair(&mut self, gpu: &Gpu, slot: Slot) {
        let Some(i) = pair_index(slot) else { return };
        if self.alternates[i].is_none()
            && let Some(format) = Self::format(slot)
        {
            self.alternates[i] = Some(Target::new(gpu, "pingpong", self.size, format));
        }
    }

    /// The (read, write) views of a pair whose second texture exists
    /// ([`Targets::ensure_pair`]); `None` otherwise or for slots that are not pairs.
    pub fn pair_views(&self, slot: Slot) -> Option<(&wgpu::TextureView, &wgpu::TextureView)> {
        let i = pair_index(slot)?;
        let alt = &self.alternates[i].as_ref()?.view;
        let first = self.first(i).1;
        Some(if self.swapped[i] {
            (alt, first)
        } else {
            (first, alt)
        })
    }

    /// After a pass wrote the second view of [`Targets::pair`]: it becomes the current one.
    pub fn swap(&mut self, slot: Slot) {
        if let Some(i) = pair_index(slot) {
            self.swapped[i] = !self.swapped[i];
        }
    }

    /// Start a frame with every pair on its first texture (the scene passes draw there).
    pub fn reset_pairs(&mut self) {
        self.swapped = [false; 3];
    }

    /// Start the display part again ([`crate::render::Renderer::redisplay`]): the LDR and
    /// output pairs on their first texture, the HDR pair where the last pass left it.
    pub fn reset_display_pairs(&mut self) {
        for slot in [Slot::Ldr, Slot::Output] {
            if let Some(i) = pair_index(slot) {
                self.swapped[i] = false;
            }
        }
    }
}
