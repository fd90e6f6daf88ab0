//! The supersampled ground truth (`seafrost render --supersample N`): the frame rendered at N×
//! the width and height, box-filtered down ([`crate::post::supersample`]), and graded at the
//! requested size.
//!
//! Where the filter runs: on the tonemapped display image (the renderer's 16-bit LDR target,
//! [`Renderer::set_keep_ldr`]), before the grade. The renderer runs
//! every pass at one size (its targets, the bloom chain, the exposure histogram), so a filter
//! in linear HDR before tonemapping would need a second post chain at the small size; the
//! resolve after tonemapping averages what each sub-sample would show, so one hot sub-sample
//! (a sun glint at luminance 50) cannot make its whole pixel white, which an HDR mean does.
//! The grade runs after the filter, at the requested size, because its sharpening (a 3×3
//! neighbourhood) and its grain (a value per pixel) are in pixels: at N× they would act on
//! details N times finer and be averaged away. `.exr` output is the mean of the N× HDR image.
//!
//! Settings in pixels scale with N ([`RenderSettings::supersampled`]), so the reference looks
//! like the 1× frame, only sharper. Everything else is in fractions of the image already:
//! bloom (a mip chain of 6 halvings whenever the small image's shorter side is at least 128
//! pixels), the blur lengths (× height), the sun shafts (taps in uv; their divisor is a
//! fraction of the image), the water reflection (half resolution), the exposure histogram (a
//! stride).

use super::renderer::{RenderError, Renderer};
use super::settings::RenderSettings;
use crate::frame::{FrameInput, Slot};
use crate::gpu::Gpu;
use crate::gpu::formats::{LDR_FORMAT, OUTPUT_FORMAT};
use crate::gpu::util;
use crate::post::grade::GradePass;
use crate::post::supersample::DownsamplePass;
use crate::scene::Scene;

impl RenderSettings {
    /// These settings for a render at `n`× the width and height: the settings in pixels times
    /// `n` (camera blur's `skip_below_px`, object blur's `threshold_px`, the glitter's
    /// `glitter_min_pixels`), no anti-aliasing (the supersampled image is the reference) and
    /// no grade (it runs after the filter, see the module doc).
    pub fn supersampled(&self, n: u32) -> RenderSettings {
        let k = n.max(1) as f32;
        let mut s = self.clone();
        s.camera_blur.skip_below_px *= k;
        s.object_blur.threshold_px *= k;
        s.frost.glitter_min_pixels *= k;
        s.antialiasing.mode = crate::post::fxaa::Antialiasing::Off;
        s.grade.enabled = false;
        s
    }
}

/// A renderer at N× and the filter to the requested size.
pub struct Supersampled {
    /// The renderer at `n`× the size.
    pub renderer: Renderer,
    n: u32,
    size: (u32, u32),
    /// The settings the frame's look comes from (the renderer's have the grade off).
    settings: RenderSettings,
    down: DownsamplePass,
    down_ldr: DownsamplePass,
    grade: GradePass,
    /// The filtered image before grading (16-bit, display-encoded).
    ldr: wgpu::Texture,
    /// The result.
    output: wgpu::Texture,
    frames: u64,
}

impl Supersampled {
    /// A renderer at `n`× `size` (n in 1..=[`crate::limits::MAX_SUPERSAMPLE`]); fails like
    /// [`Renderer::new`] when the large size is beyond the device's textures.
    pub fn new(
        gpu: &Gpu,
        scene: &Scene,
        size: (u32, u32),
        settings: RenderSettings,
        n: u32,
    ) -> Result<Supersampled, RenderError> {
        if !(1..=crate::limits::MAX_SUPERSAMPLE).contains(&n) {
            return Err(RenderError::Settings(format!(
                "supersample = {n} is out of range [1, {}]",
                crate::limits::MAX_SUPERSAMPLE
            )));
        }
        let big = (size.0 * n, size.1 * n);
        let mut renderer = Renderer::new(gpu, scene, big, settings.supersampled(n))?;
        renderer.set_keep_ldr(true);
        let src = wgpu::TextureUsages::COPY_SRC;
        Ok(Supersampled {
            renderer,
            n,
            size,
            settings,
            down: DownsamplePass::build(gpu, OUTPUT_FORMAT),
            down_ldr: DownsamplePass::build(gpu, LDR_FORMAT),
            grade: GradePass::build(gpu, OUTPUT_FORMAT),
            ldr: util::render_target(gpu, "supersample.ldr", size, LDR_FORMAT, src),
            output: util::render_target(gpu, "supersample.output", size, OUTPUT_FORMAT, src),
            frames: 0,
        })
    }

    pub fn factor(&self) -> u32 {
        self.n
    }

    /// Render one frame at N× and filter it into [`Supersampled::output`].
    pub fn render(
        &mut self,
        gpu: &Gpu,
        scene: &Scene,
        input: &FrameInput,
    ) -> Result<(), RenderError> {
        self.renderer.render(gpu, scene, input)?;
        self.resolve(gpu, scene, input.time)
    }

    /// [`Renderer::render_motion_reference`] at N×, filtered.
    pub fn render_motion_reference(
        &mut self,
        gpu: &Gpu,
        scene: &Scene,
        subframes: &[FrameInput],
    ) -> Result<(), RenderError> {
        self.renderer
            .render_motion_reference(gpu, scene, subframes)?;
        let t = subframes.get(subframes.len() / 2).map_or(0.0, |f| f.time);
        self.resolve(gpu, scene, t)
    }

    /// The box filter of the renderer's output, then the look of the hour at `time`.
    fn resolve(&mut self, gpu: &Gpu, scene: &Scene, time: f32) -> Result<(), RenderError> {
        let look = self.settings.grade.effective(scene.sun.hour_at(time));
        gpu.scoped(|| {
            let mut enc = gpu
                .device
                .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                    label: Some("supersample"),
                });
            let input = self
                .renderer
                .targets()
                .current(Slot::Ldr)
                .expect("the LDR pair")
                .1
                .clone();
            let out = self
                .output
                .create_view(&wgpu::TextureViewDescriptor::default());
            match &look {
                Some(look) => {
                    let ldr = self
                        .ldr
                        .create_view(&wgpu::TextureViewDescriptor::default());
                    self.down_ldr
                        .encode(gpu, &mut enc, &input, &ldr, self.n, true);
                    let frame = self.frames as u32;
                    self.grade
                        .encode(gpu, &mut enc, &ldr, &out, self.size, look, frame, None);
                }
                None => self.down.encode(gpu, &mut enc, &input, &out, self.n, true),
            }
            gpu.queue.submit([enc.finish()]);
        });
        self.frames += 1;
        gpu.check_errors()?;
        Ok(())
    }

    /// The filtered (and graded) image, `Rgba8Unorm` of the requested size.
    pub fn output(&self) -> &wgpu::Texture {
        &self.output
    }

    /// The N× HDR image, box-filtered on the CPU (linear, exposure not applied).
    pub fn hdr_pixels(&self, gpu: &Gpu) -> Result<Vec<[f32; 4]>, crate::gpu::GpuError> {
        let px = crate::gpu::readback::read_rgba_f32(gpu, self.renderer.hdr())?;
        Ok(crate::post::supersample::downsample_cpu(
            &px, self.size, self.n, false,
        ))
    }
}
