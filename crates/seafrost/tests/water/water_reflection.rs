//! The water's planar reflection (`seafrost::water::reflection`).
//!
//! * `reflection_updates_static_and_moving_camera`: through `counters.reflection_updates`, a
//!   still camera re-renders the reflection on at most 1 frame in 4 (and at least once in 8:
//!   the boat still moves in it), a fast camera on every frame.
//! * `reflection_draw_calls_are_a_fifth_of_the_main_view`: over samples of the island's
//!   fly-through at 30 fps, the reflection's draw calls total at most 20 % of `scene.opaque`'s
//!   (the seed: 300 against 2000), and it does run.
//! * `reflection_changes_the_water`: the reflection on vs off changes the water's pixels and
//!   not the sky at the top of the picture.
//! * `vertical_blur_matches_the_cpu_reference` and `visibility_mask_matches_the_cpu_reference`:
//!   the two GPU kernels against their CPU twins.

use crate::common;

use glam::Vec3;
use seafrost::gpu::readback;
use seafrost::render::{FrameInput, RenderSettings, Renderer};
use seafrost::scene::CameraPose;
use seafrost::water::reflection::{self, Reflection, VisibilityPass};

const SMALL: (u32, u32) = (160, 90);

fn counter(r: &Renderer, name: &str) -> f64 {
    r.stats
        .counters
        .iter()
        .find(|(k, _)| k == name)
        .map(|(_, v)| *v)
        .unwrap_or(0.0)
}

fn draws(r: &Renderer, pass: &str) -> u64 {
    r.stats
        .passes
        .iter()
        .find(|p| p.name == pass)
        .map(|p| p.draw_calls as u64)
        .unwrap_or(0)
}

#[test]
fn reflection_updates_static_and_moving_camera() {
    let gpu = common::gpu();
    let seafrost::scene_file::Loaded { scene, settings } = seafrost::scene_file::island::island();
    // Still camera (the scene still animates: the boat, the waves).
    let mut r = Renderer::new(&gpu, &scene, SMALL, settings.clone()).expect("renderer");
    let mut updates = Vec::new();
    for i in 0..24u64 {
        let input = FrameInput::from_scene(&scene, 0.0, i, 30.0, true);
        r.render(&gpu, &scene, &input).expect("render");
        if counter(&r, "reflection_updates") > 0.0 {
            updates.push(i);
        }
    }
    common::assert_no_gpu_errors(&gpu);
    eprintln!("still camera: updates on frames {updates:?}");
    assert!(
        updates.windows(2).all(|w| w[1] - w[0] >= 4),
        "more than 1 update in 4 frames: {updates:?}"
    );
    assert!(
        updates.len() >= 3,
        "the still camera's reflection is never refreshed: {updates:?}"
    );

    // Fast camera: 2 m and 4° per frame.
    let mut r = Renderer::new(&gpu, &scene, SMALL, settings).expect("renderer");
    let mut n = 0;
    let pose = |i: u64| {
        let a = (i as f32 * 4.0).to_radians();
        let position = Vec3::new(-60.0 + i as f32 * 2.0, 8.0, 140.0);
        CameraPose {
            position,
            target: position + Vec3::new(a.sin(), -0.15, -a.cos()) * 50.0,
            roll: 0.0,
        }
    };
    for i in 0..12u64 {
        let input = FrameInput {
            time: i as f32 / 30.0,
            dt: 1.0 / 30.0,
            camera: pose(i),
            prev_camera: pose(i.saturating_sub(1)),
            frame_index: i,
        };
        r.render(&gpu, &scene, &input).expect("render");
        if counter(&r, "reflection_updates") > 0.0 {
            n += 1;
        }
    }
    common::assert_no_gpu_errors(&gpu);
    assert_eq!(
        n, 12,
        "a fast camera must refresh the reflection on every frame"
    );
}

#[test]
fn reflection_draw_calls_are_a_fifth_of_the_main_view() {
    let gpu = common::gpu();
    let seafrost::scene_file::Loaded { scene, settings } = seafrost::scene_file::island::island();
    let mut r = Renderer::new(&gpu, &scene, SMALL, settings).expect("renderer");
    let (mut refl, mut opaque, mut ran) = (0u64, 0u64, 0);
    for start in [0.0f32, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 35.0] {
        for i in 0..8u64 {
            let input = FrameInput::from_scene(&scene, start, i, 30.0, false);
            r.render(&gpu, &scene, &input).expect("render");
            refl += draws(&r, "water.reflection");
            opaque += draws(&r, "scene.opaque");
            ran += (counter(&r, "reflection_updates") > 0.0) as u32;
        }
    }
    common::assert_no_gpu_errors(&gpu);
    let ratio = refl as f64 / opaque as f64;
    eprintln!(
        "reflection {refl} draws, scene.opaque {opaque} draws over 64 frames: {:.1} %; reflection rendered on {ran} frames",
        ratio * 100.0
    );
    assert!(ran >= 16, "the reflection ran on only {ran} of 64 frames");
    assert!(
        ratio <= 0.20,
        "reflection draw calls are {:.1} % of the main view's",
        ratio * 100.0
    );
}

#[test]
fn reflection_changes_the_water() {
    let gpu = common::gpu();
    let scene = seafrost::testbed::harbour();
    let on = common::image_settings();
    let mut off = on.clone();
    off.water.reflection = false;
    let a = common::render_scene(&gpu, &scene, on, 0.0, (common::W, common::H));
    let ha = common::read_hdr(&gpu, &a);
    let b = common::render_scene(&gpu, &scene, off, 0.0, (common::W, common::H));
    let hb = common::read_hdr(&gpu, &b);
    common::save_rgb8(
        &common::output_dir().join("reflection_on.png"),
        common::W,
        common::H,
        &common::read_output_rgb8(&gpu, &a),
    );
    common::save_rgb8(
        &common::output_dir().join("reflection_off.png"),
        common::W,
        common::H,
        &common::read_output_rgb8(&gpu, &b),
    );
    // The top quarter is sky and must not change; below, the water does.
    let w = common::W as usize;
    let h = common::H as usize;
    let mut changed_water = 0;
    for (i, (p, q)) in ha.iter().zip(&hb).enumerate() {
        let d = (0..3)
            .map(|c| (p[c] - q[c]).abs() / (q[c].abs() + 1e-3))
            .fold(0.0f32, f32::max);
        if i / w < h / 4 {
            assert!(
                p == q,
                "a sky pixel ({}, {}) changed with the reflection",
                i % w,
                i / w
            );
        } else if d > 0.02 {
            changed_water += 1;
        }
    }
    eprintln!("reflection changed {changed_water} water pixels");
    assert!(
        changed_water > (w * h) / 20,
        "the reflection changed only {changed_water} water pixels"
    );
}

#[test]
fn vertical_blur_matches_the_cpu_reference() {
    let gpu = common::gpu();
    let (w, h) = (24u32, 40u32);
    let mut refl = Reflection::new(
        &gpu,
        (w, h),
        wgpu::TextureFormat::Rgba16Float,
        wgpu::TextureFormat::Depth32Float,
        1024,
    );
    refl.ensure_size(
        &gpu,
        (w, h),
        wgpu::TextureFormat::Rgba16Float,
        wgpu::TextureFormat::Depth32Float,
    );
    // Stripes, a gradient and a bright spot (HDR), exactly representable in f16.
    let src: Vec<[f32; 4]> = (0..w * h)
        .map(|i| {
            let (x, y) = (i % w, i / w);
            let spot = if x == 7 && y == 20 { 64.0 } else { 0.0 };
            [
                ((y / 3) % 2) as f32 + spot,
                y as f32 / 8.0,
                (x % 5) as f32 * 0.25,
                1.0,
            ]
        })
        .collect();
    let halves: Vec<u16> = src
        .iter()
        .flat_map(|c| c.map(seafrost::render::util::f32_to_half))
        .collect();
    gpu.queue.write_texture(
        wgpu::TexelCopyTextureInfo {
            texture: refl.color_texture(),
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
    for sigma in [0.0f32, 1.5, 3.0] {
        let mut enc = gpu.device.create_command_encoder(&Default::default());
        refl.record_blur(&gpu, &mut enc, sigma);
        gpu.queue.submit([enc.finish()]);
        let got = readback::read_rgba_f32(&gpu, refl.blurred_texture()).expect("read");
        let want = reflection::blur_reference(&src, w as usize, h as usize, sigma);
        let mut worst = 0.0f32;
        for (g, e) in got.iter().zip(&want) {
            for c in 0..4 {
                // f16 output rounding plus the rasterizer's filtering precision.
                worst = worst.max((g[c] - e[c]).abs() / (1.0 + e[c].abs()));
            }
        }
        eprintln!("sigma {sigma}: worst relative error {worst:.2e}");
        assert!(
            worst < 4e-3,
            "vertical blur σ = {sigma} differs from the CPU reference by {worst}"
        );
    }
    common::assert_no_gpu_errors(&gpu);
}

#[test]
fn visibility_mask_matches_the_cpu_reference() {
    let gpu = common::gpu();
    let size = (70u32, 37u32); // partial tiles on both axes
    let n = (size.0 * size.1) as usize;
    let before: Vec<f32> = (0..n)
        .map(|i| {
            if i % 11 == 0 {
                0.0
            } else {
                0.001 * (i % 97) as f32
            }
        })
        .collect();
    // The water wrote its depth in a wedge and in scattered pixels.
    let after: Vec<f32> = (0..n)
        .map(|i| {
            let (x, y) = ((i as u32) % size.0, (i as u32) / size.0);
            if y > 20 + x / 4 || (i % 13 == 0 && x < 40) {
                before[i] + 0.25
            } else {
                before[i]
            }
        })
        .collect();
    let before_bits: Vec<u32> = before.iter().map(|v| v.to_bits()).collect();
    let tex = |label, format: wgpu::TextureFormat, bytes: &[u8]| {
        let t = gpu.device.create_texture(&wgpu::TextureDescriptor {
            label: Some(label),
            size: wgpu::Extent3d {
                width: size.0,
                height: size.1,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        });
        gpu.queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture: &t,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            bytes,
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(size.0 * 4),
                rows_per_image: Some(size.1),
            },
            wgpu::Extent3d {
                width: size.0,
                height: size.1,
                depth_or_array_layers: 1,
            },
        );
        t.create_view(&Default::default())
    };
    let a = tex(
        "after",
        wgpu::TextureFormat::R32Float,
        bytemuck::cast_slice(&after),
    );
    let b = tex(
        "before",
        wgpu::TextureFormat::R32Uint,
        bytemuck::cast_slice(&before_bits),
    );
    let mut pass = VisibilityPass::new(&gpu, (1, 1));
    let mut enc = gpu.device.create_command_encoder(&Default::default());
    pass.record(&gpu, &mut enc, &a, &b, size);
    gpu.queue.submit([enc.finish()]);
    let (tx, ty) = reflection::tile_grid(size);
    let got: Vec<u32> = readback::read_buffer_f32(&gpu, pass.tiles(), (tx * ty) as usize)
        .expect("read")
        .iter()
        .map(|v| v.to_bits())
        .collect();
    let want = reflection::visibility_reference(&after, &before_bits, size);
    assert_eq!(got, want);
    assert!(want.contains(&0) && want.iter().any(|&c| c > 0));
    common::assert_no_gpu_errors(&gpu);
}

/// Settings out of range are errors naming the setting.
#[test]
fn reflection_settings_out_of_range_are_errors() {
    for (name, f) in [
        (
            "reflection_scale",
            Box::new(|s: &mut RenderSettings| s.water.reflection_scale = 2.0)
                as Box<dyn Fn(&mut RenderSettings)>,
        ),
        (
            "reflection_blur",
            Box::new(|s: &mut RenderSettings| s.water.reflection_blur = -1.0),
        ),
        (
            "reflection_max_age",
            Box::new(|s: &mut RenderSettings| s.water.reflection_max_age = f32::NAN),
        ),
        (
            "reflection_min_size",
            Box::new(|s: &mut RenderSettings| s.water.reflection_min_size = 0.9),
        ),
    ] {
        let mut s = RenderSettings::default();
        f(&mut s);
        let e = s.validate().expect_err(name);
        assert!(e.contains(name), "{e}");
    }
}
