//! The end of the frame in display terms: `post.bloom` (13-tap down / tent up chain),
//! `post.exposure` (luminance histogram → EV100, adapted over time), `post.tonemap` (ACES
//! fitted, Hable or Reinhard, then sRGB) into the output — or, when a colour grade applies,
//! into the 16-bit LDR target that `post.grade` reads.

use super::bloom::{Bloom, BloomSettings};
use super::exposure::{AutoExposure, ExposureSettings, ev100_to_exposure};
use super::grade::{GradePass, Look};
use super::tonemap::{Exposure, TonemapPass, Tonemapper};
use crate::frame::{FrameContext, Recorder, Slot, names};
use crate::gpu::Gpu;
use crate::gpu::formats::{LDR_FORMAT, OUTPUT_FORMAT};

pub struct Finish {
    pub bloom: Bloom,
    pub exposure: AutoExposure,
    tonemap: TonemapPass,
    /// Tonemapping into the LDR target when a grade follows.
    tonemap_ldr: TonemapPass,
    grade: GradePass,
    /// This frame's bloom result (mip view index), between `post.bloom` and `post.tonemap`.
    bloom_result: Option<usize>,
}

impl Finish {
    pub fn new(gpu: &Gpu, size: (u32, u32)) -> Finish {
        Finish {
            bloom: Bloom::new(gpu, size),
            exposure: AutoExposure::new(gpu),
            tonemap: TonemapPass::build(gpu, OUTPUT_FORMAT),
            tonemap_ldr: TonemapPass::build(gpu, LDR_FORMAT),
            grade: GradePass::build(gpu, OUTPUT_FORMAT),
            bloom_result: None,
        }
    }

    pub fn resize(&mut self, gpu: &Gpu, size: (u32, u32)) {
        self.bloom = Bloom::new(gpu, size);
    }

    /// `post.bloom`.
    pub fn record_bloom(
        &mut self,
        ctx: &FrameContext,
        rec: &mut Recorder,
        s: &BloomSettings,
    ) -> bool {
        self.bloom_result = None;
        if !s.enabled {
            return false;
        }
        let bloom = &self.bloom;
        let v = rec.scope(names::BLOOM, |enc, stats, tg| {
            let v = bloom.encode(ctx.gpu, enc, tg.hdr_current(), s.radius);
            stats.ran(names::BLOOM);
            stats.pass(names::BLOOM).draw_calls += bloom.passes();
            v
        });
        self.bloom_result = Some(v);
        true
    }

    /// `post.exposure` (auto exposure only).
    pub fn record_exposure(
        &self,
        ctx: &FrameContext,
        rec: &mut Recorder,
        s: &ExposureSettings,
    ) -> bool {
        if !s.auto {
            return false;
        }
        rec.scope(names::EXPOSURE, |enc, stats, tg| {
            self.exposure.encode(
                ctx.gpu,
                enc,
                tg.hdr_current(),
                ctx.size,
                s,
                ctx.input.dt,
                ctx.frames_rendered == 0,
            );
            stats.ran(names::EXPOSURE);
        });
        true
    }

    /// `post.tonemap`: into the LDR target when `graded`, else into the output.
    pub fn record_tonemap(
        &self,
        ctx: &FrameContext,
        rec: &mut Recorder,
        (bloom, exposure, op): (&BloomSettings, &ExposureSettings, Tonemapper),
        graded: bool,
    ) -> bool {
        let _ = ctx;
        let exp = if exposure.auto {
            Exposure::Auto
        } else {
            Exposure::Fixed(ev100_to_exposure(exposure.fixed_ev) * 2f32.powf(exposure.compensation))
        };
        let (pass, slot) = if graded {
            (&self.tonemap_ldr, Slot::Ldr)
        } else {
            (&self.tonemap, Slot::Output)
        };
        let bloom_in = self.bloom_result.map(|v| {
            (
                self.bloom.view(v),
                bloom.intensity,
                1.0 / self.bloom.levels() as f32,
            )
        });
        rec.scope(names::TONEMAP, |enc, stats, tg| {
            let target = tg.current(slot).expect("a colour slot").1;
            pass.encode(
                ctx.gpu,
                enc,
                tg.hdr_current(),
                bloom_in,
                exp,
                Some(self.exposure.buffer()),
                op,
                target,
            );
            stats.draw(names::TONEMAP, 1);
        });
        true
    }

    /// `post.grade`: the LDR image through `look` into the output (skipped for the identity).
    pub fn record_grade(
        &mut self,
        ctx: &FrameContext,
        rec: &mut Recorder,
        look: Option<&Look>,
    ) -> bool {
        let Some(look) = look else {
            return false;
        };
        let grade = &mut self.grade;
        rec.scope(names::GRADE, |enc, stats, tg| {
            let input = tg.current(Slot::Ldr).expect("ldr").1;
            let output = tg.current(Slot::Output).expect("output").1;
            let ran = grade.encode(
                ctx.gpu,
                enc,
                input,
                output,
                ctx.size,
                look,
                ctx.frames_rendered as u32,
                None,
            );
            if ran {
                stats.draw(names::GRADE, 1);
                stats.ran(names::GRADE);
            }
            ran
        })
    }
}
