//! `post.lens_water`: the GPU pass against its CPU twin on a known image, drops that appear
//! on leaving the water and fade to nothing, stability, and the skip when the camera never
//! went below.

use crate::common;

use glam::Vec3;
use seafrost::frame::names;
use seafrost::gpu::{Gpu, readback};
use seafrost::render::{FrameInput, RenderSettings, Renderer};
use seafrost::scene::{CameraPose, Scene};
use seafrost::water::lens_water::{LensUniform, LensWater, cpu};
use seafrost::water::underwater::UnderwaterSettings;

const SIZE: (u32, u32) = (320, 180);

/// A known HDR image: a uv ramp in red and green (offsets show as shifts of the ramp), a soft
/// checker in blue (the drops' magnified image shows as bigger squares), up to 2.
fn known_image(w: u32, h: u32) -> Vec<[f32; 4]> {
    let mut px = Vec::with_capacity((w * h) as usize);
    for y in 0..h {
        for x in 0..w {
            let (u, v) = ((x as f32 + 0.5) / w as f32, (y as f32 + 0.5) / h as f32);
            let c = ((u * 24.0).sin() * (v * 14.0).sin() * 4.0).tanh() * 0.5 + 0.5;
            let f = |a: f32| readback::half_to_f32(seafrost::render::util::f32_to_half(a));
            px.push([f(2.0 * u), f(2.0 * v), f(c), 1.0]);
        }
    }
    px
}

fn hdr_texture(gpu: &Gpu, w: u32, h: u32, data: &[[f32; 4]]) -> wgpu::Texture {
    let tex = seafrost::render::util::render_target(
        gpu,
        "test.lens.input",
        (w, h),
        wgpu::TextureFormat::Rgba16Float,
        wgpu::TextureUsages::COPY_DST | wgpu::TextureUsages::COPY_SRC,
    );
    let halves: Vec<u16> = data
        .iter()
        .flat_map(|p| p.map(seafrost::render::util::f32_to_half))
        .collect();
    gpu.queue.write_texture(
        wgpu::TexelCopyTextureInfo {
            texture: &tex,
            mip_level: 0,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::All,
        },
        bytemuck::cast_slice(&halves),
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(w * 8),
            rows_per_image: Some(h),
        },
        wgpu::Extent3d {
            width: w,
            height: h,
            depth_or_array_layers: 1,
        },
    );
    tex
}

/// Run the pass alone on `input` with uniform `u`, read the result back.
fn gpu_pass(gpu: &Gpu, pass: &LensWater, input: &wgpu::Texture, u: &LensUniform) -> Vec<[f32; 4]> {
    let (w, h) = (u.size[0] as u32, u.size[1] as u32);
    let out = seafrost::render::util::render_target(
        gpu,
        "test.lens.output",
        (w, h),
        wgpu::TextureFormat::Rgba16Float,
        wgpu::TextureUsages::COPY_SRC,
    );
    let mut enc = gpu
        .device
        .create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("test"),
        });
    pass.record_views(
        gpu,
        &mut enc,
        u,
        &input.create_view(&Default::default()),
        &out.create_view(&Default::default()),
    );
    gpu.queue.submit([enc.finish()]);
    let px = readback::read_rgba_f32(gpu, &out).expect("read back the pass");
    common::assert_no_gpu_errors(gpu);
    px
}

/// The GPU pass matches the CPU twin (drop field, refraction, rim, sheet, wobble) pixel by
/// pixel on the known image. Thresholds: a mean absolute error under 2e-3 (values up to 2;
/// the f16 target rounds at 1e-3) and at most 0.3 % of the pixels off by more than 0.05 —
/// a drop's rim or the boundary between two overlapping drops that the two sides place a
/// fraction of a pixel apart.
#[test]
fn gpu_pass_matches_cpu_twin() {
    let gpu = common::gpu();
    let (w, h) = SIZE;
    let data = known_image(w, h);
    let img = cpu::Image::new(w, h, data.clone());
    let input = hdr_texture(&gpu, w, h, &data);
    let pass = LensWater::new(&gpu);
    let s = UnderwaterSettings::default();
    let cases = [
        ("sheet and fresh drops", Some(0.12), 0.0),
        ("streaks sliding", Some(1.3), 0.0),
        ("inside, wobble", None, 0.01),
    ];
    for (what, since, distortion) in cases {
        let u = LensUniform::new(SIZE, &s, since, distortion, 3.7);
        let g = gpu_pass(&gpu, &pass, &input, &u);
        let c = cpu::apply(&img, &u);
        let mut sum = 0.0f64;
        let mut over = 0usize;
        let mut changed = 0usize;
        for ((a, b), o) in g.iter().zip(&c.pixels).zip(&data) {
            let e = (0..3).map(|i| (a[i] - b[i]).abs()).fold(0.0, f32::max);
            sum += e as f64;
            if e > 0.05 {
                over += 1;
            }
            if (0..3).any(|i| (b[i] - o[i]).abs() > 0.02) {
                changed += 1;
            }
        }
        let n = g.len();
        let mean = sum / n as f64;
        eprintln!(
            "{what}: mean |gpu − cpu| {mean:.2e}, {over} pixels over 0.05, {:.1} % of the image changed",
            100.0 * changed as f64 / n as f64
        );
        assert!(mean < 2e-3, "{what}: mean error {mean}");
        assert!(over * 1000 <= n * 3, "{what}: {over} of {n} pixels off");
        assert!(
            changed * 50 > n,
            "{what}: the pass changed only {changed} pixels"
        );
    }
}

/// The harbour with the water settings made deterministic between two renderers: fixed
/// exposure (its adaptation would carry the drops into later frames), no camera blur (the
/// camera jumps out of the water).
fn settings(droplets: bool) -> RenderSettings {
    let mut s = RenderSettings::default();
    s.exposure.auto = false;
    s.exposure.fixed_ev = 2.0;
    s.camera_blur.enabled = false;
    s.object_blur.enabled = false;
    s.underwater.droplets = droplets;
    s.underwater.droplet_seconds = 1.0;
    s
}

fn pose(y: f32) -> CameraPose {
    seafrost::testbed::look(Vec3::new(0.0, y, 0.0), Vec3::new(0.0, y - 1.2, -14.0))
}

/// One frame at `time` with the eye at height `y`.
fn frame(gpu: &Gpu, r: &mut Renderer, scene: &Scene, time: f32, y: f32) -> Vec<u8> {
    let input = FrameInput {
        time,
        dt: 0.1,
        camera: pose(y),
        prev_camera: pose(y),
        frame_index: (time * 10.0).round() as u64,
    };
    r.render(gpu, scene, &input)
        .unwrap_or_else(|e| panic!("render: {e}"));
    common::assert_no_gpu_errors(gpu);
    common::read_output_rgb8(gpu, r)
}

fn ran(r: &Renderer, name: &str) -> bool {
    r.stats.passes.iter().any(|p| p.name == name && p.ran)
}

/// Under the water at t = 1.0 and 1.1 (the wobble runs), then out of it: the frames `since`
/// seconds after surfacing (at t = 1.1 + since) (and whether the pass ran in each).
fn surface(gpu: &Gpu, scene: &Scene, droplets: bool, since: &[f32]) -> Vec<(Vec<u8>, bool)> {
    let mut r = Renderer::new(gpu, scene, SIZE, settings(droplets)).expect("renderer");
    for t in [1.0, 1.1] {
        frame(gpu, &mut r, scene, t, -1.2);
        assert!(r.stats.skipped.iter().all(|n| n != names::LENS_WATER));
        assert!(ran(&r, names::LENS_WATER), "the wobble runs below");
    }
    since
        .iter()
        .map(|&t| {
            let img = frame(gpu, &mut r, scene, 1.1 + t, 2.2);
            (img, ran(&r, names::LENS_WATER))
        })
        .collect()
}

/// Leaving the water: the drops change the frame clearly right after, are stable (a second
/// renderer through the same frames gives the same bytes), and after `droplet_seconds` the
/// pass is skipped and the frame is the plain one, byte for byte.
#[test]
fn droplets_appear_and_fade_to_nothing() {
    let gpu = common::gpu();
    let scene = seafrost::testbed::harbour();
    let since = [0.1, 0.4, 1.1];
    let wet = surface(&gpu, &scene, true, &since);
    let dry = surface(&gpu, &scene, false, &since);
    let again = surface(&gpu, &scene, true, &since[..1]);
    let (w, h) = SIZE;
    let differ = |a: &[u8], b: &[u8]| {
        a.chunks_exact(3)
            .zip(b.chunks_exact(3))
            .filter(|(p, q)| (0..3).any(|i| p[i].abs_diff(q[i]) > 8))
            .count() as f32
            / (w * h) as f32
    };
    for (i, t) in since.iter().enumerate() {
        let (a, ran_wet) = &wet[i];
        let (b, ran_dry) = &dry[i];
        let d = differ(a, b);
        let (_, flip) = common::flip_compare(w, h, b, a);
        eprintln!(
            "{t:.1} s after surfacing: {:.1} % of pixels differ by > 8 levels, FLIP mean {:.4}, ran {ran_wet}",
            d * 100.0,
            flip.mean
        );
        assert!(!ran_dry, "no droplets: the pass is skipped above the water");
        if *t < 1.0 {
            assert!(*ran_wet);
            assert!(
                d > 0.01 && flip.mean > 0.005,
                "{t} s: only {:.2} % of pixels differ, FLIP mean {}",
                d * 100.0,
                flip.mean
            );
        } else {
            assert!(!ran_wet, "{t} s: the drops are gone, the pass is skipped");
            assert_eq!(a, b, "{t} s: the frame differs from the plain one");
        }
    }
    assert_eq!(
        wet[0].0, again[0].0,
        "two renders of the same moment differ"
    );
    if std::env::var_os("SEAFROST_LENS_PNG").is_some() {
        let out = common::output_dir();
        for (i, t) in since.iter().enumerate() {
            let p = out.join(format!("lens_water_{t:.1}s.png"));
            common::save_rgb8(&p, w, h, &wet[i].0);
            eprintln!("wrote {}", p.display());
        }
    }
}

/// A camera that never went below: the pass records nothing, in every frame.
#[test]
fn skipped_when_the_camera_never_went_below() {
    let gpu = common::gpu();
    let scene = seafrost::testbed::harbour();
    let mut r = Renderer::new(&gpu, &scene, SIZE, settings(true)).expect("renderer");
    for t in [0.0, 0.1, 0.2] {
        frame(&gpu, &mut r, &scene, t, 2.2);
        assert!(
            r.stats.skipped.iter().any(|n| n == names::LENS_WATER),
            "t = {t}: skipped {:?}",
            r.stats.skipped
        );
        assert!(!ran(&r, names::LENS_WATER));
    }
}

/// `SEAFROST_LENS_T=1.2 cargo test --workspace --test water lens_water::picture -- --ignored`:
/// 640×360 frames of the harbour below the water and `SEAFROST_LENS_T` seconds (default 0.4)
/// after surfacing, in `target/test-output/` (`docs/images/underwater_droplets.png` is the
/// one at 1.2 s), and a rough cost of the pass.
#[test]
#[ignore]
fn picture() {
    let gpu = common::gpu();
    let scene = seafrost::testbed::harbour();
    let size = (640, 360);
    let mut s = settings(true);
    s.underwater.droplet_seconds = 3.0;
    s.exposure.auto = true;
    let mut r = Renderer::new(&gpu, &scene, size, s).expect("renderer");
    let t0: f32 = std::env::var("SEAFROST_LENS_T")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(0.4);
    frame(&gpu, &mut r, &scene, 0.9, -1.2);
    let below = frame(&gpu, &mut r, &scene, 1.0, -1.2);
    let p = common::output_dir().join("lens_water_picture_below.png");
    common::save_rgb8(&p, size.0, size.1, &below);
    let img = frame(&gpu, &mut r, &scene, 1.0 + t0, 2.2);
    let p = common::output_dir().join(format!("lens_water_picture_{t0:.2}s.png"));
    common::save_rgb8(&p, size.0, size.1, &img);
    eprintln!("wrote {}", p.display());
    // The pass alone at this size, wall time of a submit and readback (a rough cost).
    let data = known_image(size.0, size.1);
    let input = hdr_texture(&gpu, size.0, size.1, &data);
    let pass = LensWater::new(&gpu);
    let us = UnderwaterSettings::default();
    for (what, since, amp) in [("wobble only", None, 0.003), ("drops", Some(t0), 0.0)] {
        let u = LensUniform::new(size, &us, since, amp, 1.0);
        gpu_pass(&gpu, &pass, &input, &u);
        let start = std::time::Instant::now();
        for _ in 0..5 {
            gpu_pass(&gpu, &pass, &input, &u);
        }
        let ms = start.elapsed().as_secs_f64() * 1e3 / 5.0;
        eprintln!("{what}: {ms:.1} ms per pass + readback at {size:?}");
    }
}
