//! `particles.draw`'s second target: how much of each pixel the particles cover,
//! 1 − Π(1 − α) over the sprites drawn there (blend `src + dst·(1 − src)` on an `R8Unorm`
//! target of the frame's size, cleared at each draw).
//!
//! TAA reads it as its reactive mask. Particles are not in the velocity prepass, so TAA would
//! reproject their pixels by what lies behind them and its clip would smear them; where they
//! cover a pixel the current frame takes over instead (Unreal's "responsive AA", FSR 2's
//! reactive mask). Measured on the island's flight in docs/QUALITY.md ("TAA").

use crate::gpu::Gpu;
use crate::gpu::util;

/// Format of the coverage target.
pub const COVERAGE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R8Unorm;

/// The coverage target's blend: `src + dst·(1 − src)` (the union of the sprites' alphas).
pub const COVERAGE_BLEND: wgpu::BlendComponent = wgpu::BlendComponent {
    src_factor: wgpu::BlendFactor::One,
    dst_factor: wgpu::BlendFactor::OneMinusSrc,
    operation: wgpu::BlendOperation::Add,
};

/// The coverage target, made at the frame's size on first use, and whether this frame drew it.
#[derive(Default)]
pub struct Coverage {
    target: Option<(wgpu::Texture, wgpu::TextureView)>,
    drawn: bool,
}

impl Coverage {
    /// The target at `size` (re-made when the size changed), marked drawn this frame.
    pub fn begin(&mut self, gpu: &Gpu, size: (u32, u32)) -> &wgpu::TextureView {
        let fits = self
            .target
            .as_ref()
            .is_some_and(|(t, _)| (t.width(), t.height()) == (size.0.max(1), size.1.max(1)));
        if !fits {
            let t = util::render_target(
                gpu,
                "particles.coverage",
                size,
                COVERAGE_FORMAT,
                wgpu::TextureUsages::COPY_SRC,
            );
            let v = t.create_view(&wgpu::TextureViewDescriptor::default());
            self.target = Some((t, v));
        }
        self.drawn = true;
        &self.target.as_ref().expect("made above").1
    }

    /// A frame without particles: nothing is covered.
    pub fn skip(&mut self) {
        self.drawn = false;
    }

    /// This frame's coverage, when particles were drawn.
    pub fn view(&self) -> Option<&wgpu::TextureView> {
        self.target.as_ref().filter(|_| self.drawn).map(|t| &t.1)
    }

    /// The texture of [`Coverage::view`] (tests read it back).
    pub fn texture(&self) -> Option<&wgpu::Texture> {
        self.target.as_ref().filter(|_| self.drawn).map(|t| &t.0)
    }
}
