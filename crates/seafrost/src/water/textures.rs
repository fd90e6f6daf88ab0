//! Textures the water makes for itself: the filtered surface (normal, J, height) with mips,
//! the four detail normal layers (baked once from a small second simulation), and foam.

use crate::gpu::Gpu;
use crate::gpu::util::f32_to_half;
use seafrost_ocean::{Ocean, OceanFrame, OceanParams};

fn mip_chain(n: u32, base: Vec<[f32; 4]>) -> Vec<(u32, Vec<[f32; 4]>)> {
    let mut levels = vec![(n, base)];
    while levels.last().unwrap().0 > 1 {
        let (s, prev) = levels.last().unwrap();
        let (s, h) = (*s, s / 2);
        let mut next = vec![[0.0f32; 4]; (h * h) as usize];
        for y in 0..h {
            for x in 0..h {
                let mut acc = [0.0f32; 4];
                for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                    let t = prev[((y * 2 + dy) * s + x * 2 + dx) as usize];
                    for c in 0..4 {
                        acc[c] += t[c] * 0.25;
                    }
                }
                next[(y * h + x) as usize] = acc;
            }
        }
        levels.push((h, next));
    }
    levels
}

fn upload_half_mips(gpu: &Gpu, tex: &wgpu::Texture, levels: &[(u32, Vec<[f32; 4]>)]) {
    for (mip, (s, data)) in levels.iter().enumerate() {
        if mip as u32 >= tex.mip_level_count() {
            break;
        }
        let bytes: Vec<u8> = data
            .iter()
            .flat_map(|t| t.iter().flat_map(|v| f32_to_half(*v).to_le_bytes()))
            .collect();
        gpu.queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture: tex,
                mip_level: mip as u32,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            &bytes,
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(s * 8),
                rows_per_image: Some(*s),
            },
            wgpu::Extent3d {
                width: *s,
                height: *s,
                depth_or_array_layers: 1,
            },
        );
    }
}

/// `[nx, J, nz, h]` of the frame with a box-filtered mip chain (Rgba16Float), for the
/// fragment shader: distant water is shaded from the filtered surface, not aliased texels.
/// Upload an `n`×`n` Rgba32Float displacement frame ([λDx, h, λDz, J] per texel) at row
/// `row` of `tex` (0: this frame's, `n`: the previous frame's).
pub fn upload_displacement(gpu: &Gpu, tex: &wgpu::Texture, bytes: &[u8], n: u32, row: u32) {
    gpu.queue.write_texture(
        wgpu::TexelCopyTextureInfo {
            texture: tex,
            mip_level: 0,
            origin: wgpu::Origin3d { x: 0, y: row, z: 0 },
            aspect: wgpu::TextureAspect::All,
        },
        bytes,
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(n * 16),
            rows_per_image: Some(n),
        },
        wgpu::Extent3d {
            width: n,
            height: n,
            depth_or_array_layers: 1,
        },
    );
}

/// The farthest any texel's displaced point moved between two displacement frames (m):
/// max |(Dx, h, Dz)_b − (Dx, h, Dz)_a|. Camera blur's plan turns it into pixels.
pub fn largest_step(a: &[[f32; 4]], b: &[[f32; 4]]) -> f32 {
    a.iter()
        .zip(b)
        .map(|(p, q)| (q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2) + (q[2] - p[2]).powi(2))
        .fold(0.0f32, f32::max)
        .sqrt()
}

/// The mean phase velocity (m/s, world xz) of the waves' slope pattern: each wave's phase
/// velocity ω/k along its direction, weighted by its share of the slope variance, k²S(k),
/// over the simulation's modes. The shading follows the slopes (glints, the reflection), so
/// this is how fast the pattern the eye sees drifts, on top of the surface's own motion.
/// Opposite waves cancel; a spread of directions shortens it.
pub fn pattern_drift(p: &OceanParams) -> [f32; 2] {
    let s = seafrost_ocean::SpectrumModel::new(p);
    let n = p.size as i64;
    let dk = std::f64::consts::TAU / p.patch;
    let (mut vx, mut vz, mut w) = (0.0f64, 0.0f64, 0.0f64);
    for j in -n / 2..n / 2 {
        for i in -n / 2..n / 2 {
            let (kx, kz) = (i as f64 * dk, j as f64 * dk);
            let k = kx.hypot(kz);
            if k == 0.0 {
                continue;
            }
            let e = k * k * s.density(kx, kz);
            let c = s.omega(k) / k;
            vx += e * c * kx / k;
            vz += e * c * kz / k;
            w += e;
        }
    }
    if w > 0.0 {
        [(vx / w) as f32, (vz / w) as f32]
    } else {
        [0.0, 0.0]
    }
}

/// [`pattern_drift`] for a sum of sines: each wave's phase velocity weighted by its slope
/// variance (a k)²/2.
pub fn sines_drift(waves: &[seafrost_ocean::SineWave]) -> [f32; 2] {
    let (mut v, mut w) = ([0.0f32; 2], 0.0f32);
    for s in waves {
        let e = (s.amplitude * s.k).powi(2);
        let c = if s.k > 0.0 { s.omega / s.k } else { 0.0 };
        v[0] += e * c * s.dir[0];
        v[1] += e * c * s.dir[1];
        w += e;
    }
    if w > 0.0 {
        [v[0] / w, v[1] / w]
    } else {
        [0.0, 0.0]
    }
}

pub fn upload_surface_mips(gpu: &Gpu, tex: &wgpu::Texture, frame: &OceanFrame) {
    let n = frame.size() as u32;
    let base: Vec<[f32; 4]> = frame
        .displacement_j()
        .iter()
        .zip(frame.slopes())
        .map(|(d, s)| [s[2], d[3], s[3], d[1]])
        .collect();
    upload_half_mips(gpu, tex, &mip_chain(n, base));
}

/// A flat, still surface (slopes 0, J = 1, height 0) in every mip of `tex` (n × n).
pub fn upload_flat_surface(gpu: &Gpu, tex: &wgpu::Texture, n: u32) {
    let base = vec![[0.0f32, 1.0, 0.0, 0.0]; (n * n) as usize];
    upload_half_mips(gpu, tex, &mip_chain(n, base));
}

/// The detail normal layers' texture: slopes of a 16 m, 128² patch of the same kind of sea,
/// per unit of texture coordinate, normalised to unit RMS. Tiled at four scales and scrolled
/// in four directions, it breaks up the FFT patch's repetition at distance.
pub fn detail_normals(gpu: &Gpu, base: &OceanParams) -> Result<wgpu::TextureView, String> {
    let n = 128usize;
    let patch = 16.0;
    let p = OceanParams {
        size: n,
        patch,
        wind_speed: 4.0,
        wind_dir: base.wind_dir,
        choppiness: 0.0,
        seed: base.seed.wrapping_add(101),
        threads: 1,
        velocity: false,
        loop_period: None,
        ..base.clone()
    };
    let mut o = Ocean::new(p).map_err(|e| format!("water detail layers: {e}"))?;
    let f = o.step(0.0);
    let mut s: Vec<[f32; 4]> = f
        .slopes()
        .iter()
        .map(|s| [s[0] * patch as f32, s[1] * patch as f32, 0.0, 0.0])
        .collect();
    let rms = (s.iter().map(|v| v[0] * v[0] + v[1] * v[1]).sum::<f32>() / s.len() as f32)
        .sqrt()
        .max(1e-6);
    for v in &mut s {
        v[0] /= rms;
        v[1] /= rms;
    }
    let mips = 32 - (n as u32).leading_zeros();
    let tex = gpu.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("water.detail"),
        size: wgpu::Extent3d {
            width: n as u32,
            height: n as u32,
            depth_or_array_layers: 1,
        },
        mip_level_count: mips,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba16Float,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    upload_half_mips(gpu, &tex, &mip_chain(n as u32, s));
    Ok(tex.create_view(&wgpu::TextureViewDescriptor::default()))
}

fn hash2(x: u32, y: u32, seed: u32) -> f32 {
    let mut h =
        x.wrapping_mul(0x8da6_b343) ^ y.wrapping_mul(0xd816_3841) ^ seed.wrapping_mul(0xcb1a_b31f);
    h ^= h >> 13;
    h = h.wrapping_mul(0x5bd1_e995);
    h ^= h >> 15;
    (h & 0xffff) as f32 / 65535.0
}

/// A tileable foam pattern: the cell borders of periodic Worley noise (bubbles and streaks)
/// times a soft value-noise mask, 256², with mips.
pub fn foam_pattern(size: u32) -> Vec<u8> {
    let cells = 12u32;
    let mut out = vec![0u8; (size * size * 4) as usize];
    for y in 0..size {
        for x in 0..size {
            let u = x as f32 / size as f32 * cells as f32;
            let v = y as f32 / size as f32 * cells as f32;
            let (ci, cj) = (u.floor() as i32, v.floor() as i32);
            let (mut f1, mut f2) = (9.0f32, 9.0f32);
            for dj in -1..=1 {
                for di in -1..=1 {
                    let (i, j) = (ci + di, cj + dj);
                    let wi = i.rem_euclid(cells as i32) as u32;
                    let wj = j.rem_euclid(cells as i32) as u32;
                    let px = i as f32 + hash2(wi, wj, 1);
                    let py = j as f32 + hash2(wi, wj, 2);
                    let d = ((px - u).powi(2) + (py - v).powi(2)).sqrt();
                    if d < f1 {
                        f2 = f1;
                        f1 = d;
                    } else if d < f2 {
                        f2 = d;
                    }
                }
            }
            let edge = 1.0 - ((f2 - f1) / 0.25).clamp(0.0, 1.0);
            let bubble = (1.0 - f1 * 1.6).clamp(0.0, 1.0) * 0.35;
            let val = (edge * 0.85 + bubble).clamp(0.0, 1.0);
            let o = ((y * size + x) * 4) as usize;
            let b = (val * 255.0).round() as u8;
            out[o..o + 4].copy_from_slice(&[b, b, b, 255]);
        }
    }
    out
}

pub fn foam(gpu: &Gpu) -> wgpu::TextureView {
    let t = crate::scene::TextureData {
        name: "water.foam".into(),
        width: 256,
        height: 256,
        rgba8: foam_pattern(256),
        srgb: false,
    };
    crate::frame::gpu_scene::upload_texture(gpu, &t)
}

/// A tileable caustic pattern (Dave Hoskins' "Tileable Water Caustic" iteration, evaluated
/// once on the CPU at start-up), `size`², values in [0, 1].
pub fn caustic_pattern(size: u32) -> Vec<u8> {
    let tau = std::f32::consts::TAU;
    let mut out = vec![0u8; (size * size * 4) as usize];
    for y in 0..size {
        for x in 0..size {
            let pu = x as f32 / size as f32 * tau;
            let pv = y as f32 / size as f32 * tau;
            let (mut ix, mut iy) = (pu - 250.0, pv - 250.0);
            let (px, py) = (ix, iy);
            let mut c = 1.0f32;
            let inten = 0.005f32;
            let t = 1.3f32;
            for n in 0..5 {
                let tt = t * (1.0 - 3.5 / (n as f32 + 1.0));
                let nx = px + (tt - ix).cos() + (tt + iy).sin();
                let ny = py + (tt - iy).sin() + (tt + ix).cos();
                ix = nx;
                iy = ny;
                let a = px / ((ix + tt).sin() / inten);
                let b = py / ((iy + tt).cos() / inten);
                c += 1.0 / (a * a + b * b).sqrt();
            }
            c /= 5.0;
            c = 1.17 - c.powf(1.4);
            let v = c.abs().powf(8.0).clamp(0.0, 1.0);
            let o = ((y * size + x) * 4) as usize;
            let b = (v * 255.0).round() as u8;
            out[o..o + 4].copy_from_slice(&[b, b, b, 255]);
        }
    }
    out
}

/// Sample a few frames and take the largest height (cheap; done once).
pub(super) fn estimate_max_height(p: &OceanParams) -> f32 {
    let Ok(mut o) = Ocean::new(OceanParams {
        threads: 1,
        ..p.clone()
    }) else {
        return 1.0;
    };
    let mut m = 0.0f32;
    for i in 0..4 {
        let f = o.step(i as f64 * 1.7);
        for t in f.displacement_j() {
            m = m.max(t[1]);
        }
    }
    m.max(0.1)
}

#[cfg(test)]
mod tests {
    #[test]
    fn largest_step_is_the_longest_move_of_a_displaced_point() {
        let a = [[0.0, 0.0, 0.0, 1.0], [1.0, 2.0, 3.0, 0.5]];
        // The second point moves by (3, 4, 0) and its Jacobian changes (not a motion).
        let b = [[0.1, 0.0, 0.0, 0.2], [4.0, 6.0, 3.0, 1.0]];
        assert!((super::largest_step(&a, &b) - 5.0).abs() < 1e-6);
        assert_eq!(super::largest_step(&a, &a), 0.0);
    }

    #[test]
    fn the_slope_pattern_drifts_downwind_slower_than_its_fastest_waves() {
        // The default Phillips spectrum has as much energy against the wind as with it
        // (`against_wind` = 1): the pattern does not drift.
        let p = seafrost_ocean::OceanParams {
            wind_dir: [0.0, 1.0],
            ..Default::default()
        };
        let [x, z] = super::pattern_drift(&p);
        assert!(
            x.abs() < 0.01 && z.abs() < 0.01,
            "symmetric drift ({x}, {z})"
        );
        // JONSWAP's waves travel downwind (spreading within ±90°).
        let p = seafrost_ocean::OceanParams {
            spectrum: seafrost_ocean::Spectrum::jonswap(),
            ..p
        };
        let [x, z] = super::pattern_drift(&p);
        // Along the wind (+z), little across it (the spectrum is symmetric about the wind).
        assert!(z > 0.3 && x.abs() < 0.05 * z, "drift ({x}, {z})");
        // Slower than the longest simulated wave's phase speed √(g/k₁), k₁ = 2π/L.
        let c1 = (p.gravity * p.patch / std::f64::consts::TAU).sqrt() as f32;
        assert!(z < c1, "drift {z} against c₁ {c1}");
        eprintln!("drift {z} m/s, c₁ {c1} m/s");
        // One sine: its own phase velocity.
        let w = seafrost_ocean::SineWave {
            dir: [0.6, 0.8],
            k: 0.5,
            omega: (9.81f32 * 0.5).sqrt(),
            amplitude: 0.3,
            phase: 0.0,
            ..bytemuck::Zeroable::zeroed()
        };
        let v = super::sines_drift(&[w]);
        let c = w.omega / w.k;
        assert!(
            (v[0] - 0.6 * c).abs() < 1e-5 && (v[1] - 0.8 * c).abs() < 1e-5,
            "{v:?}"
        );
    }
}
