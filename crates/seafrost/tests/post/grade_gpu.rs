//! The grading pass on the GPU against the CPU reference (`post::grade::cpu`), operation by
//! operation, on procedural test images: max error ≤ 1/255 per channel. Also: the identity
//! look records nothing, 8-bit output rounds to nearest, grain statistics, and LUT upload
//! paths (f32 and f16 3D tables, 1D shapers).
//!
//! Runs on whatever `WGPU_BACKEND` selects; CI runs it on Vulkan (lavapipe) and GL (llvmpipe).

use crate::common::{assert_no_gpu_errors, gpu};
use seafrost::gpu::{Gpu, readback};
use seafrost::post::grade::{
    Adjust, Cube, GradePass, Grain, Levels, Look, LookLut, Lut1d, Lut3d, PhotoFilter, Selective,
    Sharpen, cpu,
};

const W: u32 = 96;
const H: u32 = 64;

/// A test image: hue/value sweeps on top, greys in the middle, hashed noise below, all on the
/// 8-bit grid (and on the 1/256 grid for float inputs, which f16 holds exactly).
fn test_pixels(w: u32, h: u32, levels: f32) -> Vec<[f32; 4]> {
    let mut px = Vec::with_capacity((w * h) as usize);
    for y in 0..h {
        for x in 0..w {
            let q = |v: f32| (v.clamp(0.0, 1.0) * levels).round() / levels;
            let c = if y < h / 2 {
                // Hue around the wheel in x, value and saturation in y.
                let hue = x as f32 / w as f32 * 6.0;
                let v = 1.0 - (y as f32 / (h / 2) as f32) * 0.8;
                let s = 0.3 + 0.7 * ((x * 7 + y * 3) % 11) as f32 / 10.0;
                let f = |k: f32| {
                    let t = ((hue + k) % 6.0 - 3.0).abs() - 1.0;
                    v * (1.0 - s + s * t.clamp(0.0, 1.0))
                };
                [f(0.0), f(4.0), f(2.0)]
            } else if y < h / 2 + 4 {
                let g = x as f32 / (w - 1) as f32;
                [g, g, g]
            } else {
                let n = |k: u32| (cpu::pcg(x + 1000 * y + k) % 1024) as f32 / 1023.0;
                [n(1), n(2), n(3)]
            };
            let a = ((x + y) % 5) as f32 / 4.0;
            px.push([q(c[0]), q(c[1]), q(c[2]), q(a)]);
        }
    }
    px
}

/// Rgba32Float where the adapter can render to it (not on wgpu's GL backend), else Rgba16Float.
fn float_target(gpu: &Gpu) -> wgpu::TextureFormat {
    let f = wgpu::TextureFormat::Rgba32Float;
    if gpu
        .adapter
        .get_texture_format_features(f)
        .allowed_usages
        .contains(wgpu::TextureUsages::RENDER_ATTACHMENT)
    {
        f
    } else {
        wgpu::TextureFormat::Rgba16Float
    }
}

fn texture(
    gpu: &Gpu,
    format: wgpu::TextureFormat,
    w: u32,
    h: u32,
    usage: wgpu::TextureUsages,
) -> wgpu::Texture {
    gpu.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("grade test"),
        size: wgpu::Extent3d {
            width: w,
            height: h,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage,
        view_formats: &[],
    })
}

/// Upload `px` as `format` (Rgba8Unorm, Rgba16Float or Rgba32Float).
fn upload(
    gpu: &Gpu,
    format: wgpu::TextureFormat,
    w: u32,
    h: u32,
    px: &[[f32; 4]],
) -> wgpu::Texture {
    let t = texture(
        gpu,
        format,
        w,
        h,
        wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
    );
    let (bytes, bpp): (Vec<u8>, u32) = match format {
        wgpu::TextureFormat::Rgba8Unorm => (px.iter().flat_map(|p| p.map(cpu::to_u8)).collect(), 4),
        wgpu::TextureFormat::Rgba16Float => (
            px.iter()
                .flatten()
                .flat_map(|&v| f16_exact(v).to_le_bytes())
                .collect(),
            8,
        ),
        wgpu::TextureFormat::Rgba32Float => (
            px.iter().flatten().flat_map(|v| v.to_le_bytes()).collect(),
            16,
        ),
        f => panic!("no upload for {f:?}"),
    };
    gpu.queue.write_texture(
        t.as_image_copy(),
        &bytes,
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(w * bpp),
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

/// f32 to f16 for values that f16 holds exactly (k/256 in [0, 1]); panics otherwise.
fn f16_exact(v: f32) -> u16 {
    if v == 0.0 {
        return 0;
    }
    let bits = v.to_bits();
    let exp = ((bits >> 23) & 0xff) as i32 - 127 + 15;
    let mant = bits & 0x7f_ffff;
    assert!(
        exp > 0 && exp < 31 && mant & 0x1fff == 0,
        "{v} is not exact in f16"
    );
    ((exp as u16) << 10) | (mant >> 13) as u16
}

/// Grade `px` on the GPU and read the result back as f32 RGBA.
fn grade_gpu(
    gpu: &Gpu,
    pass: &mut GradePass,
    in_format: wgpu::TextureFormat,
    (w, h): (u32, u32),
    px: &[[f32; 4]],
    look: &Look,
    frame: u32,
) -> Option<Vec<[f32; 4]>> {
    let input = upload(gpu, in_format, w, h, px);
    let out_format = pass.output_format();
    let output = texture(
        gpu,
        out_format,
        w,
        h,
        wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
    );
    let mut enc = gpu.device.create_command_encoder(&Default::default());
    let recorded = pass
        .record(
            gpu,
            &mut enc,
            &input.create_view(&Default::default()),
            &output.create_view(&Default::default()),
            (w, h),
            look,
            frame,
        )
        .expect("accepted textures");
    gpu.queue.submit([enc.finish()]);
    assert_no_gpu_errors(gpu);
    if !recorded {
        return None;
    }
    let out = match out_format {
        wgpu::TextureFormat::Rgba8Unorm | wgpu::TextureFormat::Rgba8UnormSrgb => {
            let b = readback::read_rgba8(gpu, &output).expect("read back");
            cpu::Image::from_rgba8(w, h, &b).pixels
        }
        _ => readback::read_rgba_f32(gpu, &output).expect("read back"),
    };
    assert_no_gpu_errors(gpu);
    Some(out)
}

/// The max abs difference over RGB and alpha between GPU and CPU, and where.
fn max_error(gpu_px: &[[f32; 4]], cpu_px: &[[f32; 4]], quantize: bool) -> (f32, usize) {
    let mut worst = (0.0f32, 0usize);
    for (i, (g, c)) in gpu_px.iter().zip(cpu_px).enumerate() {
        for ch in 0..4 {
            let c = if quantize {
                cpu::to_u8(c[ch]) as f32 / 255.0
            } else {
                c[ch]
            };
            let e = (g[ch] - c).abs();
            if e > worst.0 || e.is_nan() {
                worst = (e, i);
            }
        }
    }
    worst
}

fn look_with(f: impl FnOnce(&mut Look)) -> Look {
    let mut l = Look::default();
    f(&mut l);
    l.validate().expect("test look is valid");
    l
}

/// One look per operation (and a few combinations), with a name.
fn operation_looks() -> Vec<(&'static str, Look)> {
    let warp = Lut3d::bake(17, |c| {
        [c[0] * c[0], (c[1] + 0.2 * c[2]).min(1.0), 1.0 - 0.8 * c[2]]
    });
    let shaper = Lut1d {
        size: 64,
        domain_min: [0.0; 3],
        domain_max: [1.0; 3],
        table: (0..64)
            .map(|i| (i as f32 / 63.0).sqrt())
            .map(|v| [v, v * v, v])
            .collect(),
    };
    let big = Lut3d::bake(80, |c| [c[2], c[0], c[1]]);
    vec![
        (
            "sharpen",
            look_with(|l| l.sharpen = Sharpen { amount: 1.5 }),
        ),
        (
            "soften",
            look_with(|l| l.sharpen = Sharpen { amount: -0.7 }),
        ),
        (
            "levels",
            look_with(|l| {
                l.levels = Levels {
                    in_black: 0.1,
                    in_white: 0.85,
                    gamma: 1.4,
                    out_black: 0.05,
                    out_white: 0.95,
                }
            }),
        ),
        ("levels-gamma-low", look_with(|l| l.levels.gamma = 0.45)),
        (
            "levels-invert",
            look_with(|l| {
                l.levels = Levels {
                    out_black: 1.0,
                    out_white: 0.0,
                    ..Levels::default()
                }
            }),
        ),
        (
            "brightness",
            look_with(|l| {
                l.adjust = Adjust {
                    brightness: 1.3,
                    ..Adjust::default()
                }
            }),
        ),
        (
            "contrast",
            look_with(|l| {
                l.adjust = Adjust {
                    contrast: 1.6,
                    ..Adjust::default()
                }
            }),
        ),
        (
            "saturation-up",
            look_with(|l| {
                l.adjust = Adjust {
                    saturation: 1.8,
                    ..Adjust::default()
                }
            }),
        ),
        (
            "saturation-down",
            look_with(|l| {
                l.adjust = Adjust {
                    saturation: 0.3,
                    ..Adjust::default()
                }
            }),
        ),
        (
            "selective",
            look_with(|l| {
                l.selective = Selective {
                    color: [0.9, 0.2, 0.1],
                    cmyk: [-0.3, 0.4, 0.2, 0.1],
                }
            }),
        ),
        (
            "selective-extreme",
            look_with(|l| {
                l.selective = Selective {
                    color: [0.5, 0.5, 0.5],
                    cmyk: [1.0, -1.0, 1.0, -1.0],
                }
            }),
        ),
        (
            "photo-filter",
            look_with(|l| {
                l.photo_filter = PhotoFilter {
                    color: [1.0, 0.5, 0.2],
                    density: 1.5,
                }
            }),
        ),
        (
            "grain",
            look_with(|l| {
                l.grain = Grain {
                    amount: 0.2,
                    seed: 7,
                    luma_weight: 0.0,
                }
            }),
        ),
        (
            "grain-luma",
            look_with(|l| {
                l.grain = Grain {
                    amount: 0.3,
                    seed: 9,
                    luma_weight: 0.8,
                }
            }),
        ),
        (
            "lut3d",
            look_with(|l| l.lut = Some(LookLut::from_cube(Cube::from_3d(None, warp.clone())))),
        ),
        (
            "lut3d-mix-domain",
            look_with(|l| {
                let mut t = warp.clone();
                t.domain_min = [0.1, 0.0, 0.0];
                t.domain_max = [0.9, 1.0, 1.2];
                l.lut = Some(LookLut {
                    mix: 0.6,
                    ..LookLut::from_cube(Cube::from_3d(None, t))
                });
            }),
        ),
        (
            "lut3d-f16",
            look_with(|l| l.lut = Some(LookLut::from_cube(Cube::from_3d(None, big)))),
        ),
        (
            "lut1d",
            look_with(|l| {
                l.lut = Some(LookLut::from_cube(Cube {
                    title: None,
                    shaper: Some(shaper.clone()),
                    lut3d: None,
                }))
            }),
        ),
        (
            "shaper+3d",
            look_with(|l| {
                l.lut = Some(LookLut::from_cube(Cube {
                    title: None,
                    shaper: Some(shaper.clone()),
                    lut3d: Some(warp.clone()),
                }))
            }),
        ),
        ("all", {
            let mut l = look_with(|l| {
                l.sharpen.amount = 0.8;
                l.levels = Levels {
                    in_black: 0.05,
                    in_white: 0.9,
                    gamma: 1.2,
                    out_black: 0.02,
                    out_white: 0.98,
                };
                l.adjust = Adjust {
                    brightness: 1.1,
                    contrast: 1.2,
                    saturation: 0.8,
                };
                l.selective = Selective {
                    color: [0.3, 0.6, 0.2],
                    cmyk: [0.2, 0.0, -0.2, 0.0],
                };
                l.photo_filter = PhotoFilter {
                    color: [0.3, 0.6, 0.9],
                    density: 0.5,
                };
                l.grain = Grain {
                    amount: 0.05,
                    seed: 3,
                    luma_weight: 0.5,
                };
            });
            l.lut = Some(LookLut {
                mix: 0.5,
                ..LookLut::from_cube(Cube::from_3d(None, Lut3d::bake(9, |c| [c[1], c[2], c[0]])))
            });
            l
        }),
    ]
}

fn compare_all(
    in_format: wgpu::TextureFormat,
    out_format: Option<wgpu::TextureFormat>,
    levels: f32,
) {
    let gpu = gpu();
    let out_format = out_format.unwrap_or_else(|| float_target(&gpu));
    let px = test_pixels(W, H, levels);
    let img = cpu::Image::new(W, H, px.clone());
    let mut pass = GradePass::new(&gpu, out_format).expect("an accepted format");
    let quantize = out_format == wgpu::TextureFormat::Rgba8Unorm;
    let mut failures = Vec::new();
    for (name, look) in operation_looks() {
        for frame in [0, 5] {
            let want = cpu::grade_image(&img, &look, frame);
            let got = grade_gpu(&gpu, &mut pass, in_format, (W, H), &px, &look, frame)
                .expect("not identity");
            let (err, at) = max_error(&got, &want.pixels, quantize);
            eprintln!(
                "{in_format:?} -> {out_format:?} {name:18} frame {frame}: max error {:.3}/255",
                err * 255.0
            );
            // 1/255 plus float slack for the f16 output's own rounding (≤ 1/2048).
            let limit = 1.0 / 255.0
                + if out_format == wgpu::TextureFormat::Rgba16Float {
                    1.0 / 2048.0
                } else {
                    1e-6
                };
            if err > limit || err.is_nan() {
                failures.push(format!(
                    "{name} frame {frame}: error {:.3}/255 at pixel ({}, {}): gpu {:?} cpu {:?} input {:?}",
                    err * 255.0,
                    at as u32 % W,
                    at as u32 / W,
                    got[at],
                    want.pixels[at],
                    px[at]
                ));
            }
        }
    }
    assert!(
        failures.is_empty(),
        "GPU differs from the CPU reference:\n{}",
        failures.join("\n")
    );
}

#[test]
fn gpu_matches_cpu_rgba8_in_rgba8_out() {
    compare_all(
        wgpu::TextureFormat::Rgba8Unorm,
        Some(wgpu::TextureFormat::Rgba8Unorm),
        255.0,
    );
}

#[test]
fn gpu_matches_cpu_f16_in_f16_out() {
    compare_all(
        wgpu::TextureFormat::Rgba16Float,
        Some(wgpu::TextureFormat::Rgba16Float),
        256.0,
    );
}

#[test]
fn gpu_matches_cpu_rgba8_in_float_out() {
    compare_all(wgpu::TextureFormat::Rgba8Unorm, None, 255.0);
}

#[test]
fn srgb_target_stores_display_values() {
    let gpu = gpu();
    let px = test_pixels(W, H, 255.0);
    let img = cpu::Image::new(W, H, px.clone());
    let mut pass =
        GradePass::new(&gpu, wgpu::TextureFormat::Rgba8UnormSrgb).expect("an accepted format");
    let look = look_with(|l| l.adjust.contrast = 1.3);
    let got = grade_gpu(
        &gpu,
        &mut pass,
        wgpu::TextureFormat::Rgba8Unorm,
        (W, H),
        &px,
        &look,
        0,
    )
    .unwrap();
    let want = cpu::grade_image(&img, &look, 0);
    let (err, _) = max_error(&got, &want.pixels, true);
    assert!(
        err <= 1.0 / 255.0 + 1e-6,
        "sRGB target: error {}/255",
        err * 255.0
    );
}

#[test]
fn identity_look_records_nothing() {
    let gpu = gpu();
    let mut pass =
        GradePass::new(&gpu, wgpu::TextureFormat::Rgba8Unorm).expect("an accepted format");
    let px = test_pixels(W, H, 255.0);
    let mut look = Look::default();
    assert!(
        grade_gpu(
            &gpu,
            &mut pass,
            wgpu::TextureFormat::Rgba8Unorm,
            (W, H),
            &px,
            &look,
            0
        )
        .is_none()
    );
    // A seed without an amount, a colour without cmyk, a LUT at mix 0 are still the identity.
    look.grain.seed = 99;
    look.selective.color = [0.1, 0.2, 0.3];
    look.photo_filter.color = [0.0, 1.0, 0.0];
    look.lut = Some(LookLut {
        mix: 0.0,
        ..LookLut::from_cube(Cube::from_3d(None, Lut3d::identity(2)))
    });
    assert!(look.is_identity());
    assert!(
        grade_gpu(
            &gpu,
            &mut pass,
            wgpu::TextureFormat::Rgba8Unorm,
            (W, H),
            &px,
            &look,
            3
        )
        .is_none()
    );
    // The CPU reference returns the input bit for bit.
    let img = cpu::Image::new(W, H, px);
    assert_eq!(cpu::grade_image(&img, &look, 0), img);
}

/// Rgba8Unorm writes round to nearest: values 0.02 of a step either side of each half step
/// land on the nearer code, on this backend.
#[test]
fn rgba8_output_rounds_to_nearest() {
    let gpu = gpu();
    let (w, h) = (256u32, 2u32);
    let mut px = Vec::new();
    for row in 0..h {
        for k in 0..w {
            let d = if row == 0 { -0.02 } else { 0.02 };
            let v = ((k as f32 + 0.5 + d) / 255.0).min(1.0);
            px.push([v, v, v, 1.0]);
        }
    }
    // A nearly-identity look (brightness 1 + 1e-6), so the pass runs and changes nothing that
    // matters.
    let look = look_with(|l| l.adjust.brightness = 1.000_001);
    let mut pass =
        GradePass::new(&gpu, wgpu::TextureFormat::Rgba8Unorm).expect("an accepted format");
    let input = upload(&gpu, wgpu::TextureFormat::Rgba32Float, w, h, &px);
    let output = texture(
        &gpu,
        wgpu::TextureFormat::Rgba8Unorm,
        w,
        h,
        wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
    );
    let mut enc = gpu.device.create_command_encoder(&Default::default());
    assert!(
        pass.record(
            &gpu,
            &mut enc,
            &input.create_view(&Default::default()),
            &output.create_view(&Default::default()),
            (w, h),
            &look,
            0
        )
        .expect("accepted textures")
    );
    gpu.queue.submit([enc.finish()]);
    let got = readback::read_rgba8(&gpu, &output).unwrap();
    assert_no_gpu_errors(&gpu);
    let mut wrong = Vec::new();
    for (i, p) in px.iter().enumerate() {
        let want = cpu::to_u8(p[0] * 1.000_001);
        if got[i * 4] != want {
            wrong.push(format!(
                "{:.5}/255 -> {} (nearest {want})",
                p[0] * 255.0,
                got[i * 4]
            ));
        }
    }
    assert!(
        wrong.is_empty(),
        "{} ({:?}) does not round to nearest:\n{}",
        gpu.info.name,
        gpu.info.backend,
        wrong.join("\n")
    );
}

fn mean_sd(v: impl Iterator<Item = f32>) -> (f64, f64) {
    let (mut n, mut s, mut s2) = (0f64, 0f64, 0f64);
    for x in v {
        n += 1.0;
        s += x as f64;
        s2 += (x as f64) * (x as f64);
    }
    let m = s / n;
    (m, (s2 / n - m * m).max(0.0).sqrt())
}

#[test]
fn grain_statistics() {
    let gpu = gpu();
    let (w, h) = (256u32, 256u32);
    let grey = |v: f32| vec![[v, v, v, 1.0]; (w * h) as usize];
    let mut pass = GradePass::new(&gpu, float_target(&gpu)).expect("an accepted format");
    let f32in = wgpu::TextureFormat::Rgba32Float;
    let mut last_sd = 0.0;
    for amount in [0.02f32, 0.05, 0.1, 0.2] {
        let look = look_with(|l| {
            l.grain = Grain {
                amount,
                seed: 11,
                luma_weight: 0.0,
            }
        });
        let out = grade_gpu(&gpu, &mut pass, f32in, (w, h), &grey(0.5), &look, 1).unwrap();
        let (m, sd) = mean_sd(out.iter().map(|p| p[0]));
        let expect_sd = amount as f64 / 6f64.sqrt();
        eprintln!("grain amount {amount}: mean {m:.5}, sd {sd:.5} (expected {expect_sd:.5})");
        // Mean: 65 536 samples of sd ≤ 0.082 give a standard error ≤ 0.0003.
        assert!(
            (m - 0.5).abs() < 0.002,
            "amount {amount}: mean {m} drifts from 0.5"
        );
        assert!(
            (sd / expect_sd - 1.0).abs() < 0.05,
            "amount {amount}: sd {sd}, expected {expect_sd}"
        );
        assert!(
            sd > last_sd * 1.5,
            "sd must grow with amount: {sd} after {last_sd}"
        );
        last_sd = sd;
        // Grey stays grey: the same noise on all three channels.
        assert!(out.iter().all(|p| p[0] == p[1] && p[1] == p[2]));
    }
    // New each frame, the same for the same seed and frame, different for another seed.
    let look = look_with(|l| {
        l.grain = Grain {
            amount: 0.1,
            seed: 11,
            luma_weight: 0.0,
        }
    });
    let a = grade_gpu(&gpu, &mut pass, f32in, (w, h), &grey(0.5), &look, 1).unwrap();
    let b = grade_gpu(&gpu, &mut pass, f32in, (w, h), &grey(0.5), &look, 1).unwrap();
    let c = grade_gpu(&gpu, &mut pass, f32in, (w, h), &grey(0.5), &look, 2).unwrap();
    let other = look_with(|l| {
        l.grain = Grain {
            amount: 0.1,
            seed: 12,
            luma_weight: 0.0,
        }
    });
    let d = grade_gpu(&gpu, &mut pass, f32in, (w, h), &grey(0.5), &other, 1).unwrap();
    assert_eq!(a, b, "deterministic for seed and frame");
    let differ = |x: &[[f32; 4]], y: &[[f32; 4]]| x.iter().zip(y).filter(|(p, q)| p != q).count();
    assert!(
        differ(&a, &c) > (w * h) as usize * 9 / 10,
        "frame 2 must differ from frame 1"
    );
    assert!(
        differ(&a, &d) > (w * h) as usize * 9 / 10,
        "seed 12 must differ from seed 11"
    );
    // Frames are uncorrelated.
    let (_, sd_diff) = mean_sd(a.iter().zip(&c).map(|(p, q)| p[0] - q[0]));
    let (_, sd_a) = mean_sd(a.iter().map(|p| p[0]));
    assert!(
        (sd_diff / (sd_a * 2f64.sqrt()) - 1.0).abs() < 0.05,
        "frames correlate: {sd_diff} vs {sd_a}"
    );
    // Weighted by luma: less grain in highlights (w = 1 - 0.8·lum).
    let look = look_with(|l| {
        l.grain = Grain {
            amount: 0.1,
            seed: 5,
            luma_weight: 0.8,
        }
    });
    let dark = grade_gpu(&gpu, &mut pass, f32in, (w, h), &grey(0.2), &look, 0).unwrap();
    let bright = grade_gpu(&gpu, &mut pass, f32in, (w, h), &grey(0.8), &look, 0).unwrap();
    let (md, sdd) = mean_sd(dark.iter().map(|p| p[0]));
    let (mb, sdb) = mean_sd(bright.iter().map(|p| p[0]));
    let ratio = sdb / sdd;
    let expect = (1.0 - 0.8 * 0.8) / (1.0 - 0.8 * 0.2);
    eprintln!(
        "luma-weighted grain: dark sd {sdd:.5}, bright sd {sdb:.5}, ratio {ratio:.3} (expected {expect:.3})"
    );
    assert!((ratio / expect - 1.0).abs() < 0.05);
    assert!(
        (md - 0.2).abs() < 0.002 && (mb - 0.8).abs() < 0.002,
        "means {md} {mb}"
    );
}

/// The pass handles changing looks, LUTs and inputs between frames (bind groups and LUT
/// textures are rebuilt only when needed), and a graded region smaller than the target.
#[test]
fn pass_reuse_and_subregion() {
    let gpu = gpu();
    let target = float_target(&gpu);
    let slack = if target == wgpu::TextureFormat::Rgba16Float {
        1.0 / 2048.0
    } else {
        0.0
    };
    let mut pass = GradePass::new(&gpu, target).expect("an accepted format");
    let looks = operation_looks();
    let px = test_pixels(W, H, 255.0);
    let img = cpu::Image::new(W, H, px.clone());
    for (name, look) in looks.iter().chain(looks.iter().rev()) {
        let got = grade_gpu(
            &gpu,
            &mut pass,
            wgpu::TextureFormat::Rgba8Unorm,
            (W, H),
            &px,
            look,
            0,
        )
        .unwrap();
        let want = cpu::grade_image(&img, look, 0);
        let (err, _) = max_error(&got, &want.pixels, false);
        assert!(
            err <= 1.0 / 255.0 + slack,
            "{name} after reuse: {}/255",
            err * 255.0
        );
    }
    // Grade only the top-left 40×30 of a 96×64 target; the rest keeps what was there.
    let look = look_with(|l| l.adjust.contrast = 2.0);
    let input = upload(&gpu, wgpu::TextureFormat::Rgba8Unorm, W, H, &px);
    let output = texture(
        &gpu,
        target,
        W,
        H,
        wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
    );
    let mut enc = gpu.device.create_command_encoder(&Default::default());
    assert!(
        pass.record(
            &gpu,
            &mut enc,
            &input.create_view(&Default::default()),
            &output.create_view(&Default::default()),
            (40, 30),
            &look,
            0
        )
        .expect("accepted textures")
    );
    gpu.queue.submit([enc.finish()]);
    let got = readback::read_rgba_f32(&gpu, &output).unwrap();
    assert_no_gpu_errors(&gpu);
    for y in 0..H {
        for x in 0..W {
            let g = got[(y * W + x) as usize];
            if x < 40 && y < 30 {
                let want = cpu::adjust(cpu::load(&img, x as i64, y as i64), &look.adjust);
                assert!((g[0] - want.x).abs() <= 1.0 / 255.0 + slack, "({x},{y})");
            } else {
                assert_eq!(g, [0.0; 4], "({x},{y}) outside the region was written");
            }
        }
    }
}

/// A timed pass on a 1920×1080 frame works (the numbers themselves are in grade_perf.rs).
#[test]
fn timestamps_if_supported() {
    let gpu = gpu();
    if !gpu.has_timestamps() {
        eprintln!("adapter has no timestamp queries; skipped");
        return;
    }
    let (w, h) = (320, 180);
    let mut pass =
        GradePass::new(&gpu, wgpu::TextureFormat::Rgba8Unorm).expect("an accepted format");
    let input = upload(
        &gpu,
        wgpu::TextureFormat::Rgba16Float,
        w,
        h,
        &vec![[0.5, 0.25, 0.125, 1.0]; (w * h) as usize],
    );
    let output = texture(
        &gpu,
        wgpu::TextureFormat::Rgba8Unorm,
        w,
        h,
        wgpu::TextureUsages::RENDER_ATTACHMENT,
    );
    let qs = gpu.device.create_query_set(&wgpu::QuerySetDescriptor {
        label: None,
        ty: wgpu::QueryType::Timestamp,
        count: 2,
    });
    let mut enc = gpu.device.create_command_encoder(&Default::default());
    let look = look_with(|l| l.adjust.saturation = 1.2);
    assert!(
        pass.record_timed(
            &gpu,
            &mut enc,
            &input.create_view(&Default::default()),
            &output.create_view(&Default::default()),
            (w, h),
            &look,
            0,
            Some(wgpu::RenderPassTimestampWrites {
                query_set: &qs,
                beginning_of_pass_write_index: Some(0),
                end_of_pass_write_index: Some(1)
            }),
        )
        .expect("accepted textures")
    );
    gpu.queue.submit([enc.finish()]);
    assert_no_gpu_errors(&gpu);
}

/// A malformed cube built in code (the parser never makes one) fails validation, and the pass
/// leaves it out instead of uploading a short table.
#[test]
fn malformed_lut_in_code_is_left_out() {
    let gpu = gpu();
    let bad = Lut3d {
        size: 4,
        domain_min: [0.0; 3],
        domain_max: [1.0; 3],
        table: vec![[0.5; 3]; 10],
    };
    let mut look = Look::default();
    look.adjust.contrast = 1.4;
    look.lut = Some(LookLut::from_cube(Cube::from_3d(None, bad)));
    assert!(look.validate().is_err());
    let px = test_pixels(W, H, 255.0);
    let mut pass =
        GradePass::new(&gpu, wgpu::TextureFormat::Rgba8Unorm).expect("an accepted format");
    let got = grade_gpu(
        &gpu,
        &mut pass,
        wgpu::TextureFormat::Rgba8Unorm,
        (W, H),
        &px,
        &look,
        0,
    )
    .unwrap();
    let mut without = look.clone();
    without.lut = None;
    let want = cpu::grade_image(&cpu::Image::new(W, H, px), &without, 0);
    let (err, _) = max_error(&got, &want.pixels, true);
    assert!(err <= 1.0 / 255.0 + 1e-6);
}
