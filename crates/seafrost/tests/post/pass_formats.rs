//! A public pass given a texture it cannot use (a format it does not take, a missing usage, the
//! wrong size) returns a `TextureError` that names the pass, the texture and what it takes —
//! never a panic, never a wgpu validation error — and records nothing. One test per family:
//! sun shafts; tonemap and grade; bloom, exposure, FXAA and the supersampling filter. The
//! formats each pass takes are listed in docs/ARCHITECTURE.md ("Passes on your textures").

use crate::common;
use glam::{Mat4, Vec3};
use seafrost::gpu::Gpu;
use seafrost::gpu::formats::TextureError;
use seafrost::gpu::util;
use seafrost::post::bloom::Bloom;
use seafrost::post::exposure::{AutoExposure, ExposureSettings};
use seafrost::post::fxaa::{AntialiasingSettings, FxaaPass};
use seafrost::post::grade::{GradePass, Look};
use seafrost::post::sun_shafts::{self, SunShafts, SunShaftsSettings};
use seafrost::post::supersample::DownsamplePass;
use seafrost::post::tonemap::{Exposure, TonemapPass, Tonemapper};
use wgpu::TextureFormat as F;
use wgpu::TextureUsages as U;

const SIZE: (u32, u32) = (64, 36);

fn texture(gpu: &Gpu, size: (u32, u32), format: F, usage: U) -> wgpu::TextureView {
    gpu.device
        .create_texture(&wgpu::TextureDescriptor {
            label: Some("pass_formats"),
            size: wgpu::Extent3d {
                width: size.0,
                height: size.1,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage,
            view_formats: &[],
        })
        .create_view(&Default::default())
}

/// A texture the passes can both read and render into.
fn target(gpu: &Gpu, format: F) -> wgpu::TextureView {
    util::render_target(gpu, "pass_formats", SIZE, format, U::empty())
        .create_view(&Default::default())
}

/// `r` is a `TextureError` whose message has every one of `words`.
#[track_caller]
fn refused<T>(r: Result<T, TextureError>, words: &[&str]) -> TextureError {
    let Err(e) = r else {
        panic!("accepted; expected an error with {words:?}");
    };
    let msg = e.to_string();
    for w in words {
        assert!(msg.contains(w), "{w:?} not in: {msg}");
    }
    e
}

/// Submit what was recorded (nothing, after refusals) and check that wgpu saw no error.
fn no_wgpu_errors(gpu: &Gpu, enc: wgpu::CommandEncoder) {
    gpu.queue.submit([enc.finish()]);
    common::assert_no_gpu_errors(gpu);
}

#[test]
fn sun_shafts_take_rgba16float_colour_and_depth32float_only() {
    let gpu = common::gpu();
    let s = SunShaftsSettings::default();
    let shafts = SunShafts::new(&gpu, SIZE, s.downsample);
    let proj = seafrost::camera::projection(60.0, SIZE.0 as f32 / SIZE.1 as f32, 0.1);
    let view_proj = proj * Mat4::look_at_rh(Vec3::ZERO, Vec3::NEG_Z, Vec3::Y);
    let sun = Vec3::new(0.1, 0.1, -1.0).normalize();
    let plan = sun_shafts::plan(&s, view_proj, Vec3::NEG_Z, sun, true, 0.1).expect("on screen");
    let (hdr, depth) = (target(&gpu, F::Rgba16Float), target(&gpu, F::Depth32Float));
    let mut enc = gpu.device.create_command_encoder(&Default::default());
    let mut record = |hdr: &wgpu::TextureView, depth: &wgpu::TextureView| {
        shafts.record(&gpu, &mut enc, &s, &plan, hdr, depth)
    };
    refused(
        record(&target(&gpu, F::Rgba8Unorm), &depth),
        &[
            "post.sun_shafts",
            "HDR colour",
            "Rgba8Unorm",
            "Rgba16Float only",
        ],
    );
    refused(
        record(
            &texture(&gpu, SIZE, F::Rgba32Float, U::TEXTURE_BINDING),
            &depth,
        ),
        &["Rgba32Float", "Rgba16Float only"],
    );
    refused(
        record(&hdr, &target(&gpu, F::Depth24Plus)),
        &["depth", "Depth24Plus", "Depth32Float only"],
    );
    let sampled_only = texture(&gpu, SIZE, F::Rgba16Float, U::TEXTURE_BINDING);
    let e = refused(record(&sampled_only, &depth), &["RENDER_ATTACHMENT"]);
    assert!(matches!(e, TextureError::Usage { .. }), "{e:?}");
    let small = texture(&gpu, (32, 18), F::Depth32Float, U::TEXTURE_BINDING);
    refused(record(&hdr, &small), &["depth", "64x36", "32x18"]);
    assert_eq!(
        record(&hdr, &depth),
        Ok(5),
        "mask, 3 radial passes, compose"
    );
    no_wgpu_errors(&gpu, enc);
}

#[test]
fn tonemap_and_grade_refuse_what_they_cannot_read_or_write() {
    let gpu = common::gpu();
    for (format, words) in [
        (
            F::Depth32Float,
            &["post.tonemap", "output", "Depth32Float"][..],
        ),
        (F::R32Uint, &["R32Uint", "renderable float"][..]),
        (F::Rgba8UnormSrgb, &["Rgba8UnormSrgb", "not an sRGB"][..]),
    ] {
        refused(TonemapPass::new(&gpu, format), words);
    }
    let tonemap = TonemapPass::new(&gpu, F::Rgba8Unorm).expect("Rgba8Unorm");
    let (hdr, out) = (target(&gpu, F::Rgba16Float), target(&gpu, F::Rgba8Unorm));
    let mut enc = gpu.device.create_command_encoder(&Default::default());
    let mut tonemap_into = |hdr: &wgpu::TextureView, out: &wgpu::TextureView| {
        let fixed = Exposure::Fixed(1.0);
        tonemap.record(
            &gpu,
            &mut enc,
            hdr,
            None,
            fixed,
            None,
            Tonemapper::AcesFitted,
            out,
        )
    };
    refused(
        tonemap_into(&target(&gpu, F::R32Uint), &out),
        &["HDR input", "R32Uint", "filterable float"],
    );
    refused(
        tonemap_into(&hdr, &target(&gpu, F::Rgba16Float)),
        &[
            "output",
            "Rgba16Float",
            "Rgba8Unorm, the format it was made for",
        ],
    );
    assert_eq!(tonemap_into(&hdr, &out), Ok(()));

    refused(
        GradePass::new(&gpu, F::Depth24Plus),
        &["post.grade", "Depth24Plus"],
    );
    GradePass::new(&gpu, F::Rgba8UnormSrgb).expect("the grade writes sRGB targets too");
    let mut grade = GradePass::new(&gpu, F::Rgba8Unorm).expect("Rgba8Unorm");
    let mut look = Look::default();
    look.adjust.saturation = 1.3;
    for (input, words) in [
        (
            F::Rgba8UnormSrgb,
            &["post.grade", "input", "Rgba8UnormSrgb", "not an sRGB"][..],
        ),
        (F::R32Uint, &["R32Uint", "read as float"][..]),
    ] {
        let input = target(&gpu, input);
        refused(
            grade.record(&gpu, &mut enc, &input, &out, SIZE, &look, 0),
            words,
        );
    }
    let ldr = target(&gpu, F::Rgba16Float);
    assert_eq!(
        grade.record(&gpu, &mut enc, &ldr, &out, SIZE, &look, 0),
        Ok(true)
    );
    no_wgpu_errors(&gpu, enc);
}

#[test]
fn bloom_exposure_fxaa_and_the_downsample_refuse_what_they_cannot_use() {
    let gpu = common::gpu();
    let mut enc = gpu.device.create_command_encoder(&Default::default());
    let hdr = target(&gpu, F::Rgba16Float);

    let bloom = Bloom::new(&gpu, SIZE);
    refused(
        bloom.record(&gpu, &mut enc, &target(&gpu, F::R32Uint), 1.0),
        &["post.bloom", "HDR input", "R32Uint"],
    );
    let half = texture(&gpu, (32, 18), F::Rgba16Float, U::TEXTURE_BINDING);
    refused(
        bloom.record(&gpu, &mut enc, &half, 1.0),
        &["64x36", "32x18"],
    );
    assert_eq!(bloom.record(&gpu, &mut enc, &hdr, 1.0), Ok(0));

    let exposure = AutoExposure::new(&gpu);
    let s = ExposureSettings::default();
    refused(
        exposure.record(
            &gpu,
            &mut enc,
            &target(&gpu, F::Rg32Uint),
            SIZE,
            &s,
            0.0,
            true,
        ),
        &["post.exposure", "Rg32Uint"],
    );
    assert_eq!(
        exposure.record(&gpu, &mut enc, &hdr, SIZE, &s, 0.0, true),
        Ok(())
    );

    refused(
        FxaaPass::new(&gpu, F::Bgra8UnormSrgb),
        &["post.fxaa", "Bgra8UnormSrgb"],
    );
    let fxaa = FxaaPass::new(&gpu, F::Rgba8Unorm).expect("Rgba8Unorm");
    let aa = AntialiasingSettings::default();
    let out = target(&gpu, F::Rgba8Unorm);
    let srgb = target(&gpu, F::Rgba8UnormSrgb);
    refused(
        fxaa.record_into(&gpu, &mut enc, &srgb, &out, SIZE, &aa),
        &["input", "not an sRGB"],
    );
    refused(
        fxaa.record_into(&gpu, &mut enc, &hdr, &out, (32, 18), &aa),
        &["input", "32x18", "64x36"],
    );
    let ldr = target(&gpu, F::Rgba8Unorm);
    assert_eq!(
        fxaa.record_into(&gpu, &mut enc, &ldr, &out, SIZE, &aa),
        Ok(())
    );

    refused(
        DownsamplePass::new(&gpu, F::R8Uint),
        &["supersample.downsample", "R8Uint"],
    );
    let down = DownsamplePass::new(&gpu, F::Rgba8Unorm).expect("Rgba8Unorm");
    let small = util::render_target(&gpu, "small", (32, 18), F::Rgba8Unorm, U::empty());
    let small = small.create_view(&Default::default());
    refused(
        down.record(&gpu, &mut enc, &ldr, &small, 3, true),
        &["input", "96x54", "64x36"],
    );
    assert_eq!(down.record(&gpu, &mut enc, &ldr, &small, 2, true), Ok(()));
    no_wgpu_errors(&gpu, enc);
}
