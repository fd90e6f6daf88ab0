//! The camera blur's gather on the GPU (`fs_gather` in camera_blur.wgsl) against its CPU twin
//! (`post::motion_blur::cpu::camera_gather_pass`), on chosen blur vectors: every length from
//! a still pixel to 14 px, every direction, masked pixels, the first and a later iterative
//! pass, with and without jitter. This is where the kernel's variance correction
//! (`kernel_mix`: the bilinear taps' own footprint taken back out of short blurs) is checked
//! on the GPU; its property (a box's variance) is the CPU unit test
//! `short_blurs_have_a_box_variance_not_the_bilinear_taps_extra`.

use crate::common;

use glam::Mat4;
use seafrost::gpu::formats::HDR_FORMAT;
use seafrost::gpu::readback;
use seafrost::post::motion_blur::CameraBlurSettings;
use seafrost::post::motion_blur::camera::{CameraBlur, CameraPlan};
use seafrost::post::motion_blur::cpu::{self, BlurTexel, Image};

const W: u32 = 48;
const H: u32 = 32;

/// A deterministic HDR pattern with edges and texture (values 0..4).
fn source() -> Image {
    let mut seed = 0x9e37_79b9u32;
    let px = (0..W * H)
        .map(|i| {
            let (x, y) = (i % W, i / W);
            seed = seed.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            let n = (seed >> 8) as f32 / (1u32 << 24) as f32;
            let checker = ((x / 5 + y / 3) % 2) as f32;
            [checker * 3.0 + n, n * 0.5, (x as f32 / W as f32) * 4.0, 1.0]
        })
        .collect();
    Image::new(W, H, px)
}

/// Blur vectors: length 0..14 px over the image (a still pixel among them), direction turning
/// with the pixel, and a masked 4×4 block (pull 0) in the middle.
fn blur() -> Vec<BlurTexel> {
    (0..W * H)
        .map(|i| {
            let (x, y) = (i % W, i / W);
            // Off the integers, where ceil() of a rounded length would pick another tap count.
            let len = if i % 29 == 0 {
                0.0
            } else {
                (i % 29) as f32 * 0.5 - 0.13
            };
            let a = (i % 17) as f32 * 0.37 + y as f32 * 0.11;
            let masked = (22..26).contains(&x) && (14..18).contains(&y);
            BlurTexel {
                v: [len * a.cos() / W as f32, len * a.sin() / H as f32],
                pull: if masked { 0.0 } else { 1.0 },
            }
        })
        .collect()
}

#[test]
fn camera_gather_matches_its_cpu_twin() {
    let gpu = common::gpu();
    let src = source();
    let blur = blur();
    let src_tex = common::float_texture(&gpu, "twin.src", W, H, &src.pixels);
    let vel: Vec<[f32; 4]> = blur
        .iter()
        .map(|b| [b.v[0], b.v[1], b.pull, 10.0])
        .collect();
    let vel_tex = common::float_texture(&gpu, "twin.velocity", W, H, &vel);
    let dst = gpu.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("twin.dst"),
        size: wgpu::Extent3d {
            width: W,
            height: H,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: HDR_FORMAT,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    let cb = CameraBlur::new(&gpu, (W, H));
    let plan = CameraPlan {
        reproj: Mat4::IDENTITY,
        estimate_px: 14.0,
        passes: 2,
        taps: 8,
        virtual_taps: 64,
    };
    let mut worst = 0.0f32;
    let mut changed = 0;
    for (pass, jitter) in [(0u32, false), (0, true), (1, false), (1, true)] {
        let s = CameraBlurSettings {
            jitter: if jitter { 1.0 } else { 0.0 },
            ..Default::default()
        };
        let mut enc = gpu.device.create_command_encoder(&Default::default());
        cb.record_gather_with(
            &gpu,
            &mut enc,
            &s,
            &plan,
            0.1,
            pass,
            &vel_tex.create_view(&Default::default()),
            &src_tex.create_view(&Default::default()),
            &dst.create_view(&Default::default()),
        );
        gpu.queue.submit([enc.finish()]);
        let got = readback::read_rgba_f32(&gpu, &dst).unwrap();
        let span = if pass == 0 { 1.0 } else { 1.0 / 8.0 };
        let want = cpu::camera_gather_pass(&src, &blur, 8, span, pass, jitter);
        for (i, (g, w)) in got.iter().zip(&want.pixels).enumerate() {
            if (0..3).any(|c| (w[c] - src.pixels[i][c]).abs() > 1e-3) {
                changed += 1;
            }
            for c in 0..3 {
                // The target is FP16: 2⁻¹¹ relative, plus the jitter's noise function, whose
                // fract() of a large product differs in the last bits between CPU and GPU.
                let err = (g[c] - w[c]).abs() / (1.0 + w[c].abs());
                worst = worst.max(err);
                assert!(
                    err < 4e-3,
                    "pass {pass} jitter {jitter}, pixel ({}, {}) channel {c}: GPU {} CPU {}",
                    i as u32 % W,
                    i as u32 / W,
                    g[c],
                    w[c]
                );
            }
        }
    }
    common::assert_no_gpu_errors(&gpu);
    // The vectors must blur most pixels, or the comparison says little.
    assert!(
        changed > (W * H) as usize * 2,
        "only {changed} pixels blurred"
    );
    eprintln!(
        "camera gather, GPU against CPU: worst relative error {worst:.2e}, {changed} blurred pixel-passes"
    );
}
