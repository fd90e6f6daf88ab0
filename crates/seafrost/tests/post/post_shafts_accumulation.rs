//! Sun shaft accumulation: the GPU radial passes (`fs_radial`, run on their own through
//! `SunShafts::record_radial`) on a test image match the CPU reference
//! (`post::sun_shafts::cpu::radial_blur`) texel by texel, for the seed's 3 iterative passes of
//! 8 taps and for one pass of 512. Both are also compared with the continuous radial integral
//! they approximate, which shows what the iterative trick buys.

use crate::common;

use glam::{Mat4, Vec2, Vec3};
use seafrost::gpu::readback;
use seafrost::post::motion_blur::cpu::rms;
use seafrost::post::sun_shafts::{
    self, ShaftsPlan, SunOnScreen, SunShafts, SunShaftsSettings, cpu,
};
use seafrost::render::util::f32_to_half;

const LW: u32 = 80;
const LH: u32 = 45;

/// A bright sun disc at (56, 12), a dark vertical bar crossing it, a horizon line, and a
/// little structured noise, as the mask pass would produce (RGB shafts source, A mask).
fn test_image() -> cpu::Image {
    let px = (0..LW * LH)
        .map(|i| {
            let (x, y) = ((i % LW) as f32 + 0.5, (i / LW) as f32 + 0.5);
            let d = ((x - 56.0).powi(2) + (y - 12.0).powi(2)).sqrt();
            let bar = (x - 52.0).abs() < 1.5 && y < 30.0;
            let ground = y > 34.0;
            let noise = ((x * 12.9898 + y * 78.233).sin() * 43758.547).fract().abs() * 0.2;
            let sun = if d < 7.0 { 6.0 } else { 0.3 + noise };
            let mask = if bar || ground { 0.0 } else { 1.0 };
            let v = sun * mask;
            [v, v * 0.85, v * 0.6, mask]
        })
        .collect();
    cpu::Image::new(LW, LH, px)
}

/// Round to FP16, as the upload does.
fn halves(img: &cpu::Image) -> cpu::Image {
    let h = |v: f32| seafrost::gpu::readback::half_to_f32(f32_to_half(v));
    cpu::Image::new(
        img.width,
        img.height,
        img.pixels.iter().map(|p| p.map(h)).collect(),
    )
}

fn run_gpu(img: &cpu::Image, s: &SunShaftsSettings, sun: Vec2) -> cpu::Image {
    let gpu = common::gpu();
    let shafts = SunShafts::new(&gpu, (LW * 4, LH * 4), 4);
    assert_eq!(shafts.low_size(), (LW, LH));
    let bytes: Vec<u8> = img
        .pixels
        .iter()
        .flat_map(|p| p.iter().flat_map(|&v| f32_to_half(v).to_le_bytes()))
        .collect();
    gpu.queue.write_texture(
        shafts.target(0).as_image_copy(),
        &bytes,
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(LW * 8),
            rows_per_image: Some(LH),
        },
        wgpu::Extent3d {
            width: LW,
            height: LH,
            depth_or_array_layers: 1,
        },
    );
    let (passes, taps) = if s.iterative {
        (s.passes, s.samples)
    } else {
        (1, s.samples.pow(s.passes))
    };
    let plan = ShaftsPlan {
        sun: SunOnScreen { uv: sun, fade: 1.0 },
        sun_dir: Vec3::Y,
        inv_view_proj: Mat4::IDENTITY,
        near: 0.1,
        passes,
        taps,
    };
    let mut enc = gpu.device.create_command_encoder(&Default::default());
    shafts.record_radial(&gpu, &mut enc, s, &plan);
    gpu.queue.submit([enc.finish()]);
    common::assert_no_gpu_errors(&gpu);
    let out = readback::read_rgba_f32(&gpu, shafts.target(SunShafts::result_index(&plan))).unwrap();
    cpu::Image::new(LW, LH, out)
}

fn compare(gpu: &cpu::Image, cpu_ref: &cpu::Image) -> f32 {
    let peak = cpu_ref.pixels.iter().map(|p| p[0]).fold(0.0, f32::max);
    let mut worst: f32 = 0.0;
    for (a, b) in gpu.pixels.iter().zip(&cpu_ref.pixels) {
        for c in 0..4 {
            worst = worst.max((a[c] - b[c]).abs() / peak.max(1.0));
        }
    }
    worst
}

#[test]
fn gpu_radial_accumulation_matches_the_cpu_reference() {
    let img = halves(&test_image());
    let sun = Vec2::new(56.0 / LW as f32, 12.0 / LH as f32);
    let ideal = cpu::radial_integral(&img, sun, 0.9, 0.2, 8192);
    for iterative in [true, false] {
        let s = SunShaftsSettings {
            density: 0.9,
            decay: 0.2,
            iterative,
            ..Default::default()
        };
        let gpu_out = run_gpu(&img, &s, sun);
        let cpu_out = cpu::radial_blur(
            &img, sun, s.density, s.decay, s.samples, s.passes, iterative,
        );
        let worst = compare(&gpu_out, &cpu_out);
        let (eg, ec) = (rms(&gpu_out, &ideal), rms(&cpu_out, &ideal));
        eprintln!(
            "{}: GPU vs CPU largest difference {:.2e} of the peak; RMS vs the integral: GPU {eg:.4}, CPU {ec:.4}",
            if iterative {
                "3 × 8 iterative"
            } else {
                "1 × 512"
            },
            worst
        );
        // FP16 intermediates between passes: a few 1e-3 relative.
        assert!(worst < 5e-3, "GPU and CPU differ by {worst} of the peak");
    }
    // The 8-tap single pass, for scale: the iteration must be far closer to the integral.
    let one = cpu::radial_blur(&img, sun, 0.9, 0.2, 8, 1, true);
    let three = cpu::radial_blur(&img, sun, 0.9, 0.2, 8, 3, true);
    assert!(rms(&three, &ideal) < 0.5 * rms(&one, &ideal));
    let _ = sun_shafts::FORMAT;
}
