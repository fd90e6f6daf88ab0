//! The video scopes (`post::scopes`) on the GPU against their CPU twin (`cpu_scopes`): a
//! gradient-and-noise pattern, a rendered courtyard frame and odd sizes must give the same
//! counts in every bin (the binning is integer arithmetic on the 8-bit codes, so no tolerance
//! is allowed). Also known answers (a grey, pure red, the totals), the non-blocking readback
//! against the blocking one, and the refusal of textures the scopes cannot read.
//!
//! Runs on whatever `WGPU_BACKEND` selects; CI runs it on Vulkan (lavapipe) and GL (llvmpipe).

use crate::common::{assert_no_gpu_errors, gpu, image_settings, render_scene};
use seafrost::gpu::{Gpu, readback};
use seafrost::post::scopes::{
    LEVELS, PARADE_COLUMNS, ScopeCounts, Scopes, ScopesError, VECTOR_SIZE, cpu_scopes,
};

/// A texture of `format` holding the tightly packed texels `rgba`.
fn texture(
    gpu: &Gpu,
    (w, h): (u32, u32),
    rgba: &[u8],
    format: wgpu::TextureFormat,
    usage: wgpu::TextureUsages,
) -> wgpu::Texture {
    let size = wgpu::Extent3d {
        width: w,
        height: h,
        depth_or_array_layers: 1,
    };
    let tex = gpu.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("scopes.test"),
        size,
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: usage | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    gpu.queue.write_texture(
        wgpu::TexelCopyTextureInfo {
            texture: &tex,
            mip_level: 0,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::All,
        },
        rgba,
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(w * format.block_copy_size(None).unwrap_or(4)),
            rows_per_image: Some(h),
        },
        size,
    );
    tex
}

fn rgba8_texture(gpu: &Gpu, size: (u32, u32), rgba: &[u8]) -> wgpu::Texture {
    texture(
        gpu,
        size,
        rgba,
        wgpu::TextureFormat::Rgba8Unorm,
        wgpu::TextureUsages::TEXTURE_BINDING,
    )
}

/// Record, submit and read the scopes of `tex` (blocking).
fn gpu_scopes(gpu: &Gpu, scopes: &Scopes, tex: &wgpu::Texture) -> ScopeCounts {
    let mut enc = gpu.device.create_command_encoder(&Default::default());
    scopes
        .record(gpu, &mut enc, tex)
        .unwrap_or_else(|e| panic!("record: {e}"));
    gpu.queue.submit([enc.finish()]);
    let counts = scopes.read(gpu).unwrap_or_else(|e| panic!("read: {e}"));
    assert_no_gpu_errors(gpu);
    counts
}

/// A hash for the noise.
fn hash(mut x: u32) -> u32 {
    x = x.wrapping_mul(747_796_405).wrapping_add(2_891_336_453);
    let w = ((x >> ((x >> 28) + 4)) ^ x).wrapping_mul(277_803_737);
    (w >> 22) ^ w
}

/// Gradients (R in x, G in y, B against both) with noise over the lower half, a band of greys,
/// and the extremes 0 and 255 on the borders.
fn pattern(w: u32, h: u32) -> Vec<u8> {
    let mut px = Vec::with_capacity((w * h * 4) as usize);
    for y in 0..h {
        for x in 0..w {
            let fx = x as f32 / (w.max(2) - 1) as f32;
            let fy = y as f32 / (h.max(2) - 1) as f32;
            let mut c = [fx * 255.0, fy * 255.0, (1.0 - 0.5 * (fx + fy)) * 255.0];
            if y > h / 2 {
                let n = hash(x + 4096 * y);
                for (k, v) in c.iter_mut().enumerate() {
                    *v += ((n >> (8 * k)) & 0xff) as f32 / 255.0 * 120.0 - 60.0;
                }
            }
            if y % 37 < 3 {
                c = [fx * 255.0; 3];
            }
            if x == 0 || y == 0 {
                c = [0.0; 3];
            }
            if x + 1 == w || y + 1 == h {
                c = [255.0; 3];
            }
            px.extend(c.map(|v| v.round().clamp(0.0, 255.0) as u8));
            px.push((x % 256) as u8);
        }
    }
    px
}

/// Compare two scopes bin by bin: the number of differing bins, the largest difference and
/// the first difference, per scope.
fn diff(name: &str, gpu: &[u32], cpu: &[u32]) -> (usize, u32, Option<String>) {
    assert_eq!(gpu.len(), cpu.len(), "{name}: lengths");
    let mut count = 0;
    let mut max = 0;
    let mut first = None;
    for (i, (&g, &c)) in gpu.iter().zip(cpu).enumerate() {
        if g != c {
            count += 1;
            max = max.max(g.abs_diff(c));
            first.get_or_insert_with(|| format!("{name}[{i}]: gpu {g}, cpu {c}"));
        }
    }
    (count, max, first)
}

/// Fail (with the first mismatch and the largest difference) unless every bin is equal.
fn assert_counts_equal(what: &str, gpu: &ScopeCounts, cpu: &ScopeCounts) {
    let parts = [
        diff("luma", &gpu.luma, &cpu.luma),
        diff("parade", &gpu.parade, &cpu.parade),
        diff("vectorscope", &gpu.vectorscope, &cpu.vectorscope),
    ];
    let bad: Vec<String> = parts
        .iter()
        .filter(|(n, _, _)| *n > 0)
        .map(|(n, max, first)| {
            format!(
                "{n} bins differ, max difference {max}, first {}",
                first.as_deref().unwrap_or("?")
            )
        })
        .collect();
    assert!(bad.is_empty(), "{what}: GPU vs CPU: {}", bad.join("; "));
}

fn assert_totals(counts: &ScopeCounts, pixels: u64) {
    let sum = |v: &[u32]| v.iter().map(|&n| n as u64).sum::<u64>();
    assert_eq!(sum(&counts.luma), pixels, "luma total");
    assert_eq!(sum(&counts.parade), 3 * pixels, "parade total");
    assert_eq!(sum(&counts.vectorscope), pixels, "vectorscope total");
}

#[test]
fn gpu_matches_cpu_on_a_pattern() {
    let gpu = gpu();
    let scopes = Scopes::new(&gpu);
    let (w, h) = (320, 180);
    let px = pattern(w, h);
    let got = gpu_scopes(&gpu, &scopes, &rgba8_texture(&gpu, (w, h), &px));
    let want = cpu_scopes(&px, w, h);
    assert_totals(&want, (w * h) as u64);
    // The pattern spreads: many bins of each scope are used.
    assert!(want.luma.iter().filter(|&&n| n > 0).count() > 200);
    assert!(want.vectorscope.iter().filter(|&&n| n > 0).count() > 1000);
    assert_counts_equal("pattern 320×180", &got, &want);
}

#[test]
fn gpu_matches_cpu_on_a_rendered_courtyard() {
    let gpu = gpu();
    let scene = seafrost::testbed::courtyard(2);
    let (w, h) = (crate::common::W, crate::common::H);
    let r = render_scene(&gpu, &scene, image_settings(), 1.0, (w, h));
    let px = readback::read_rgba8(&gpu, r.output()).expect("read the output");
    let scopes = Scopes::new(&gpu);
    let got = gpu_scopes(&gpu, &scopes, r.output());
    let want = cpu_scopes(&px, w, h);
    assert_totals(&got, (w * h) as u64);
    assert_counts_equal("courtyard", &got, &want);
}

#[test]
fn odd_sizes_match_the_cpu() {
    let gpu = gpu();
    let scopes = Scopes::new(&gpu);
    // Partial tiles on both sides, one pixel, one row and one column past a tile.
    for (w, h) in [(317, 179), (1, 1), (33, 1), (1, 65)] {
        let px = pattern(w, h);
        let got = gpu_scopes(&gpu, &scopes, &rgba8_texture(&gpu, (w, h), &px));
        let want = cpu_scopes(&px, w, h);
        assert_totals(&got, (w * h) as u64);
        assert_counts_equal(&format!("{w}×{h}"), &got, &want);
    }
}

#[test]
fn known_answers() {
    let gpu = gpu();
    let scopes = Scopes::new(&gpu);
    let (w, h) = (70, 40);
    let n = w * h;
    let solid = |c: [u8; 4]| c.repeat(n as usize);

    // A uniform grey of code 128: every pixel in luma bin 128, every channel at level 128,
    // the vectorscope's neutral cell (column 64 from Cb = 0, row 63 from Cr = 0).
    let grey = gpu_scopes(
        &gpu,
        &scopes,
        &rgba8_texture(&gpu, (w, h), &solid([128; 4])),
    );
    assert_eq!(grey.luma[128], n);
    assert_totals(&grey, n as u64);
    for ch in 0..3 {
        let at_128: u32 = (0..PARADE_COLUMNS)
            .map(|c| grey.parade[ScopeCounts::parade_index(ch, c, 128)])
            .sum();
        assert_eq!(at_128, n, "channel {ch} at level 128");
    }
    assert_eq!(grey.vectorscope[63 * VECTOR_SIZE + 64], n);

    // Pure red: luma 0.2126 · 255 = 54.2 → bin 54; Cb = −0.2126 / 1.8556 = −0.1146 → column
    // floor(0.3854 · 128) = 49; Cr = +0.5 → the top row. Green and blue at level 0.
    let red = gpu_scopes(
        &gpu,
        &scopes,
        &rgba8_texture(&gpu, (w, h), &solid([255, 0, 0, 255])),
    );
    assert_eq!(red.luma[54], n);
    assert_eq!(red.vectorscope[49], n, "red at (Cb −0.115, Cr +0.5)");
    let level = |c: &ScopeCounts, ch, lv| -> u32 {
        (0..PARADE_COLUMNS)
            .map(|col| c.parade[ScopeCounts::parade_index(ch, col, lv)])
            .sum()
    };
    assert_eq!(level(&red, 0, LEVELS - 1), n);
    assert_eq!(level(&red, 1, 0), n);
    assert_eq!(level(&red, 2, 0), n);
    // The image's 70 columns spread over the parade's 256 buckets: 70 buckets of 40 pixels.
    let used = (0..PARADE_COLUMNS)
        .filter(|&c| red.parade[ScopeCounts::parade_index(0, c, 255)] > 0)
        .count();
    assert_eq!(used, w as usize);
    // Recording again clears: the second image's counts do not add to the first's.
    assert_totals(&red, n as u64);
}

#[test]
fn non_blocking_read_matches_blocking() {
    let gpu = gpu();
    let mut scopes = Scopes::new(&gpu);
    assert!(scopes.try_take(&gpu).is_none(), "nothing requested yet");
    let (w, h) = (160, 90);
    let px = pattern(w, h);
    let tex = rgba8_texture(&gpu, (w, h), &px);
    let blocking = gpu_scopes(&gpu, &scopes, &tex);
    assert!(scopes.request_read(&gpu), "a free staging buffer");
    // A second request while the first is in flight (or untaken) is skipped, not an error.
    assert!(!scopes.request_read(&gpu));
    let start = std::time::Instant::now();
    let taken = loop {
        if let Some(c) = scopes.try_take(&gpu) {
            break c;
        }
        assert!(
            start.elapsed().as_secs() < 30,
            "the non-blocking readback never arrived"
        );
        std::thread::sleep(std::time::Duration::from_millis(1));
    };
    assert!(!scopes.read_pending());
    assert_counts_equal("try_take vs read", &taken, &blocking);
    assert!(scopes.try_take(&gpu).is_none(), "taken once");
    // Free again: the next request goes through.
    assert!(scopes.request_read(&gpu));
    gpu.wait();
    assert!(scopes.try_take(&gpu).is_some());
    assert_no_gpu_errors(&gpu);
}

#[test]
fn unreadable_textures_are_refused_without_gpu_errors() {
    let gpu = gpu();
    let scopes = Scopes::new(&gpu);
    let binding = wgpu::TextureUsages::TEXTURE_BINDING;
    let cases = [
        (wgpu::TextureFormat::Rgba8UnormSrgb, binding, 4),
        (wgpu::TextureFormat::Rgba16Float, binding, 8),
        (wgpu::TextureFormat::R32Float, binding, 4),
        // The right format without TEXTURE_BINDING.
        (
            wgpu::TextureFormat::Rgba8Unorm,
            wgpu::TextureUsages::COPY_SRC,
            4,
        ),
    ];
    for (format, usage, bpp) in cases {
        let tex = texture(&gpu, (8, 8), &vec![0u8; 64 * bpp], format, usage);
        let mut enc = gpu.device.create_command_encoder(&Default::default());
        let err = scopes
            .record(&gpu, &mut enc, &tex)
            .expect_err("an unreadable texture");
        match (&err, format) {
            (ScopesError::Format(f), _) => assert_eq!(*f, format),
            (ScopesError::Texture(_), wgpu::TextureFormat::Rgba8Unorm) => {}
            _ => panic!("{format:?}: unexpected error {err}"),
        }
        assert!(!err.to_string().is_empty());
        gpu.queue.submit([enc.finish()]);
    }
    assert_no_gpu_errors(&gpu);
}
