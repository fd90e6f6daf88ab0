//! Anti-aliasing: FXAA against its CPU twin, the supersampled ground truth's box filter
//! against its CPU reference, and FXAA measured against the supersampled image.

use crate::common::{self, flip_compare};
use seafrost::gpu::{Gpu, readback, util};
use seafrost::post::fxaa::{Antialiasing, AntialiasingSettings, FxaaPass, cpu};
use seafrost::post::supersample::{DownsamplePass, downsample_cpu};
use seafrost::render::{FrameInput, RenderSettings, Supersampled};

const RGBA8: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

fn upload(gpu: &Gpu, (w, h): (u32, u32), bytes: &[u8]) -> wgpu::Texture {
    let t = util::render_target(
        gpu,
        "test input",
        (w, h),
        RGBA8,
        wgpu::TextureUsages::COPY_DST,
    );
    gpu.queue.write_texture(
        t.as_image_copy(),
        bytes,
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(w * 4),
            rows_per_image: Some(h),
        },
        wgpu::Extent3d {
            width: w,
            height: h,
            depth_or_array_layers: 1,
        },
    );
    t
}

fn view(t: &wgpu::Texture) -> wgpu::TextureView {
    t.create_view(&wgpu::TextureViewDescriptor::default())
}

/// Run `f` into a new RGBA8 target of `size` and read it back.
fn run_into(
    gpu: &Gpu,
    size: (u32, u32),
    f: impl FnOnce(&mut wgpu::CommandEncoder, &wgpu::TextureView),
) -> Vec<u8> {
    let out = util::render_target(
        gpu,
        "test output",
        size,
        RGBA8,
        wgpu::TextureUsages::COPY_SRC,
    );
    let mut enc = gpu.device.create_command_encoder(&Default::default());
    f(&mut enc, &view(&out));
    gpu.queue.submit([enc.finish()]);
    let px = readback::read_rgba8(gpu, &out).expect("read back");
    common::assert_no_gpu_errors(gpu);
    px
}

/// Hard edges of every kind: a shallow and a steep slope, a disc, a one-pixel line, a
/// checkerboard and a lone pixel, in colours (alpha 1).
fn hard_edges(w: u32, h: u32) -> Vec<u8> {
    let mut px = Vec::with_capacity((w * h * 4) as usize);
    for y in 0..h {
        for x in 0..w {
            let (fx, fy) = (x as f32 + 0.5, y as f32 + 0.5);
            let c: [u8; 3] = if fy > 20.0 + fx * 0.2 && fx < 40.0 {
                [20, 30, 200]
            } else if (fx - 52.0).powi(2) + (fy - 12.0).powi(2) < 64.0 {
                [240, 220, 30]
            } else if fx > 44.0 && fy > 30.0 + (fx - 44.0) * 3.0 {
                [255, 255, 255]
            } else if y == 5 && x < 30 {
                [250, 250, 250]
            } else if x >= 56 && y >= 36 && (x + y) % 2 == 0 {
                [200, 40, 40]
            } else if (x, y) == (10, 40) {
                [255, 255, 255]
            } else {
                [35, 60, 35]
            };
            px.extend_from_slice(&[c[0], c[1], c[2], 255]);
        }
    }
    px
}

/// `post.fxaa` on the GPU against `post::fxaa::cpu` on a 64×48 image of hard edges, with the
/// defaults and with the most sensitive parameters.
///
/// Every channel is within one 8-bit level but for a few pixels: FXAA's end test,
/// `|luma_end| >= gradient / 4`, is an exact tie where a search tap lies on a pixel boundary
/// half over a hard corner (then `luma_end` is exactly a quarter of the gradient), and the
/// GPU's rounding (its division, fused multiply-adds) and the CPU's break the tie differently,
/// ending the edge one step apart. On lavapipe that is no pixel with the defaults and 24 of
/// 3072 with the sensitive parameters (the even rows along the blue block's right side, one
/// pixel per step of its slope); on llvmpipe (GL) 4 and 28. At most 1.5 % of the pixels
/// (46) may differ by more than one level.
#[test]
fn fxaa_gpu_matches_the_cpu_twin() {
    let gpu = common::gpu();
    let (w, h) = (64, 48);
    let bytes = hard_edges(w, h);
    let input = upload(&gpu, (w, h), &bytes);
    let pass = FxaaPass::new(&gpu, RGBA8).expect("an accepted format");
    let img = cpu::Image::from_rgba8(w, h, &bytes);
    let tuned = AntialiasingSettings {
        mode: Antialiasing::Fxaa,
        subpix: 1.0,
        edge_threshold: 0.063,
        edge_threshold_min: 0.0,
        ..Default::default()
    };
    let ties = (w * h) as usize * 15 / 1000;
    for (s, ties) in [
        (
            AntialiasingSettings {
                mode: Antialiasing::Fxaa,
                ..Default::default()
            },
            ties,
        ),
        (tuned, ties),
    ] {
        let got = run_into(&gpu, (w, h), |enc, out| {
            pass.record_into(&gpu, enc, &view(&input), out, (w, h), &s)
                .expect("accepted textures")
        });
        let want = cpu::fxaa(&img, &s).to_rgba8();
        let changed = want.iter().zip(&bytes).filter(|(a, b)| a != b).count();
        assert!(
            changed > 200,
            "FXAA changed only {changed} channels: nothing to compare"
        );
        let worst = got
            .iter()
            .zip(&want)
            .map(|(a, b)| a.abs_diff(*b))
            .max()
            .unwrap();
        let off = got.iter().zip(&want).filter(|(a, b)| a != b).count();
        let mut beyond = 0;
        for (i, (g, c)) in got.chunks(4).zip(want.chunks(4)).enumerate() {
            if g.iter().zip(c).any(|(a, b)| a.abs_diff(*b) > 1) {
                eprintln!(
                    "  ({}, {}): gpu {g:?} cpu {c:?}",
                    i as u32 % w,
                    i as u32 / w
                );
                beyond += 1;
            }
        }
        eprintln!(
            "fxaa {s:?}: {changed} channels changed, {off} differ from the twin, worst {worst}, \
             {beyond} pixels by more than one level"
        );
        assert!(
            beyond <= ties,
            "{beyond} pixels of GPU and CPU FXAA differ by more than one level (worst {worst}); at most {ties} ties"
        );
    }
}

/// The supersampled image's box filter on the GPU against `downsample_cpu`: 4× and 3× of an
/// image of hash noise and hard edges, averaged in linear light, within one level.
#[test]
fn downsample_gpu_matches_the_cpu_reference() {
    let gpu = common::gpu();
    let (w, h) = (24, 16);
    for n in [4u32, 3] {
        let (bw, bh) = (w * n, h * n);
        let mut bytes = hard_edges(bw, bh);
        let mut s = 0x9e37_79b9u32;
        for (i, b) in bytes.iter_mut().enumerate() {
            s = s.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            if i % 4 != 3 && i % 3 == 0 {
                *b = (s >> 24) as u8;
            }
        }
        let input = upload(&gpu, (bw, bh), &bytes);
        let pass = DownsamplePass::new(&gpu, RGBA8).expect("an accepted format");
        let got = run_into(&gpu, (w, h), |enc, out| {
            pass.record(&gpu, enc, &view(&input), out, n, true)
                .expect("accepted textures")
        });
        let big = cpu::Image::from_rgba8(bw, bh, &bytes);
        let want = cpu::Image::new(w, h, downsample_cpu(&big.pixels, (w, h), n, true)).to_rgba8();
        let worst = got
            .iter()
            .zip(&want)
            .map(|(a, b)| a.abs_diff(*b))
            .max()
            .unwrap();
        assert!(
            worst <= 1,
            "{n}×: GPU and CPU box filters differ by {worst} levels"
        );
    }
}

fn rgb(rgba: &[u8]) -> Vec<u8> {
    rgba.chunks_exact(4)
        .flat_map(|p| [p[0], p[1], p[2]])
        .collect()
}

fn supersampled(
    gpu: &Gpu,
    scene: &seafrost::scene::Scene,
    settings: RenderSettings,
    t: f32,
    size: (u32, u32),
    n: u32,
) -> Vec<u8> {
    let mut s = Supersampled::new(gpu, scene, size, settings, n).unwrap_or_else(|e| panic!("{e}"));
    let input = FrameInput::from_scene(scene, t, 0, 30.0, false);
    s.render(gpu, scene, &input)
        .unwrap_or_else(|e| panic!("{e}"));
    common::assert_no_gpu_errors(gpu);
    rgb(&readback::read_rgba8(gpu, s.output()).expect("read back"))
}

/// `Supersampled` at 1× is the plain frame: the box filter is the identity and the grade that
/// runs after it (the island's day-cycle look) is the renderer's own. They differ only by the
/// sRGB decode/encode round trip of the filter through the 16-bit target: FLIP mean 0.0027,
/// worst one 8-bit level, on both backends.
#[test]
fn supersample_1_is_the_plain_frame() {
    let gpu = common::gpu();
    let island = seafrost::scene_file::island::island();
    let (w, h) = (160, 90);
    let plain = common::render_scene(&gpu, &island.scene, island.settings.clone(), 15.0, (w, h));
    let plain = common::read_output_rgb8(&gpu, &plain);
    let one = supersampled(
        &gpu,
        &island.scene,
        island.settings.clone(),
        15.0,
        (w, h),
        1,
    );
    let (_, stats) = flip_compare(w, h, &plain, &one);
    let worst = plain
        .iter()
        .zip(&one)
        .map(|(a, b)| a.abs_diff(*b))
        .max()
        .unwrap();
    eprintln!(
        "supersample 1 against the plain frame: FLIP mean {:.5}, worst {worst} levels",
        stats.mean
    );
    assert!(
        stats.mean < 0.005 && worst <= 1,
        "FLIP {stats:?}, worst {worst}"
    );
}

/// FXAA brings the harbour at 160×90, t = 2 s, nearer its 4× supersampled image than no
/// anti-aliasing: FLIP mean 0.0768 against 0.0784 on lavapipe (docs/QUALITY.md,
/// "Anti-aliasing", which also lists the shots where FXAA is farther: the courtyard).
#[test]
fn fxaa_is_nearer_the_supersampled_image_than_off() {
    let gpu = common::gpu();
    let scene = seafrost::testbed::harbour();
    let (w, h) = (160, 90);
    let t = 2.0;
    let off = RenderSettings::default();
    let mut fxaa = RenderSettings::default();
    fxaa.antialiasing.mode = Antialiasing::Fxaa;
    let reference = supersampled(&gpu, &scene, off.clone(), t, (w, h), 4);
    let render = |s: RenderSettings| {
        let r = common::render_scene(&gpu, &scene, s, t, (w, h));
        common::read_output_rgb8(&gpu, &r)
    };
    let (_, e_off) = flip_compare(w, h, &reference, &render(off));
    let (_, e_fxaa) = flip_compare(w, h, &reference, &render(fxaa));
    eprintln!(
        "harbour {w}x{h} t={t}: FLIP against 4x supersampled: off {:.5}, fxaa {:.5}",
        e_off.mean, e_fxaa.mean
    );
    assert!(
        e_fxaa.mean < e_off.mean,
        "fxaa {e_fxaa:?} against off {e_off:?}"
    );
}

/// With FXAA on, [`seafrost::render::Renderer::output`] stays the texture it was before the
/// frame (the viewer binds it once), and it holds the filtered image.
#[test]
fn fxaa_keeps_the_output_texture() {
    let gpu = common::gpu();
    let scene = seafrost::testbed::harbour();
    let (w, h) = (64, 36);
    let mut fxaa = RenderSettings::default();
    fxaa.antialiasing.mode = Antialiasing::Fxaa;
    let mut r = seafrost::render::Renderer::new(&gpu, &scene, (w, h), fxaa).unwrap();
    let before = r.output().clone();
    let input = FrameInput::from_scene(&scene, 2.0, 0, 30.0, false);
    for _ in 0..2 {
        r.render(&gpu, &scene, &input).unwrap();
        assert!(
            *r.output() == before,
            "post.fxaa moved the output to another texture"
        );
    }
    common::assert_no_gpu_errors(&gpu);
    let with = common::read_output_rgb8(&gpu, &r);
    r.settings.antialiasing.mode = Antialiasing::Off;
    r.render(&gpu, &scene, &input).unwrap();
    let without = common::read_output_rgb8(&gpu, &r);
    assert_ne!(with, without, "the output does not hold FXAA's image");
}
