//! CPU references of the motion-blur kernels, for tests: the camera blur gather (bilinear
//! taps with the mask pull-back, as camera_blur.wgsl), the ideal line blur it approximates,
//! and image metrics.

/// A linear RGBA float image, row-major, top row first.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    pub width: u32,
    pub height: u32,
    pub pixels: Vec<[f32; 4]>,
}

impl Image {
    pub fn new(width: u32, height: u32, pixels: Vec<[f32; 4]>) -> Image {
        assert_eq!(pixels.len(), (width * height) as usize);
        Image {
            width,
            height,
            pixels,
        }
    }
    pub fn at(&self, x: i32, y: i32) -> [f32; 4] {
        let x = x.clamp(0, self.width as i32 - 1) as u32;
        let y = y.clamp(0, self.height as i32 - 1) as u32;
        self.pixels[(y * self.width + x) as usize]
    }
    /// Bilinear sample at `uv` (texel centres at (i + ½)/size), clamp to edge, as a GPU
    /// linear sampler does.
    pub fn bilinear(&self, u: f32, v: f32) -> [f32; 4] {
        let x = u * self.width as f32 - 0.5;
        let y = v * self.height as f32 - 0.5;
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let (x0, y0) = (x0 as i32, y0 as i32);
        let a = self.at(x0, y0);
        let b = self.at(x0 + 1, y0);
        let c = self.at(x0, y0 + 1);
        let d = self.at(x0 + 1, y0 + 1);
        let mut o = [0.0; 4];
        for i in 0..4 {
            let top = a[i] + (b[i] - a[i]) * fx;
            let bot = c[i] + (d[i] - c[i]) * fx;
            o[i] = top + (bot - top) * fy;
        }
        o
    }
}

/// Per-pixel camera blur input: blur vector (uv) and pull mask, as camera blur's velocity
/// target (xy, z).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BlurTexel {
    pub v: [f32; 2],
    pub pull: f32,
}

/// One camera blur gather pass (CPU twin of `fs_gather` in camera_blur.wgsl): up to `taps`
/// taps over `span` of each pixel's blur vector, about one per pixel of that span and at
/// least two (a later pass, `pass` > 0, leaves pixels whose span is at most a pixel alone),
/// each pulled back by the mask at the tap, the mean mixed with the centre to a box's variance
/// ([`kernel_mix`]). `jitter`: taps at slice midpoints (false) or, where they are capped at
/// `taps` and so over a pixel apart, offset by interleaved gradient noise seeded by the pass
/// (true).
pub fn camera_gather_pass(
    src: &Image,
    blur: &[BlurTexel],
    taps: u32,
    span: f32,
    pass: u32,
    jitter: bool,
) -> Image {
    gather(src, blur, taps, span, pass, jitter, true)
}

#[allow(clippy::too_many_arguments)]
fn gather(
    src: &Image,
    blur: &[BlurTexel],
    taps: u32,
    span: f32,
    pass: u32,
    jitter: bool,
    adaptive: bool,
) -> Image {
    let (w, h) = (src.width, src.height);
    let mut out = Vec::with_capacity(src.pixels.len());
    for y in 0..h {
        for x in 0..w {
            let i = (y * w + x) as usize;
            let c = src.pixels[i];
            let b = blur[i];
            if b.pull == 0.0 || (b.v[0] == 0.0 && b.v[1] == 0.0) {
                out.push(c);
                continue;
            }
            let len = (b.v[0] * w as f32).hypot(b.v[1] * h as f32) * span;
            if adaptive && pass > 0 && len <= 1.0 {
                out.push(c);
                continue;
            }
            let n = if adaptive {
                len.ceil().clamp(2.0, taps as f32) as u32
            } else {
                taps
            };
            let j = if jitter && (!adaptive || len > taps as f32) {
                super::ign(
                    x as f32 + pass as f32 * 5.588_238,
                    y as f32 + pass as f32 * 3.129_371,
                )
            } else {
                0.5
            };
            let (u0, v0) = ((x as f32 + 0.5) / w as f32, (y as f32 + 0.5) / h as f32);
            let vpx = [b.v[0] * w as f32, b.v[1] * h as f32];
            let vl = vpx[0].hypot(vpx[1]).max(1e-6);
            let dir = [vpx[0] / vl, vpx[1] / vl];
            let mut acc = [0.0f32; 3];
            let (mut comb, mut foot) = (0.0f32, 0.0f32);
            for k in 0..n {
                let s = span * ((k as f32 + j) / n as f32 - 0.5);
                let (qu, qv) = (u0 + b.v[0] * s, v0 + b.v[1] * s);
                let qx = ((qu * w as f32).floor() as i32).clamp(0, w as i32 - 1);
                let qy = ((qv * h as f32).floor() as i32).clamp(0, h as i32 - 1);
                let pull = blur[(qy as u32 * w + qx as u32) as usize].pull;
                let t = src.bilinear(u0 + b.v[0] * s * pull, v0 + b.v[1] * s * pull);
                for ch in 0..3 {
                    acc[ch] += t[ch];
                }
                let o = [vpx[0] * s * pull, vpx[1] * s * pull];
                let along = o[0] * dir[0] + o[1] * dir[1];
                comb += along * along;
                for a in 0..2 {
                    let f = o[a] - o[a].floor();
                    foot += dir[a] * dir[a] * f * (1.0 - f);
                }
            }
            let m = if adaptive {
                kernel_mix(comb, foot, len, n, taps as f32)
            } else {
                1.0
            };
            let mut o = [0.0f32; 4];
            for ch in 0..3 {
                o[ch] = c[ch] + (acc[ch] / n as f32 - c[ch]) * m;
            }
            o[3] = c[3];
            out.push(o);
        }
    }
    Image::new(w, h, out)
}

/// How much of a gather pass's mean to keep (the rest is the centre pixel) so that its kernel's
/// variance along the blur is a box's (CPU twin of `kernel_mix` in camera_blur.wgsl, which
/// explains it). `comb`: the sum over the `n` taps of their offsets² along the blur (px²);
/// `foot`: the sum of their bilinear footprints' variances along it; `len`: the pass's span
/// in pixels; `taps`: the most taps a pass takes.
pub fn kernel_mix(comb: f32, foot: f32, len: f32, n: u32, taps: f32) -> f32 {
    let v = (comb + foot) / n as f32;
    let target = if len <= taps {
        len * len / 12.0
    } else {
        comb / n as f32
    };
    if v > target {
        (target / v.max(1e-12)).clamp(0.0, 1.0)
    } else {
        1.0
    }
}

/// The iterative camera blur: `passes` passes of up to `taps` taps, pass k over 1/taps^k of
/// the vector (taps^passes virtual taps).
pub fn camera_blur_iterative(
    src: &Image,
    blur: &[BlurTexel],
    taps: u32,
    passes: u32,
    jitter: bool,
) -> Image {
    let mut img = src.clone();
    for p in 0..passes {
        let span = if passes > 1 {
            1.0 / (taps as f32).powi(p as i32)
        } else {
            1.0
        };
        img = camera_gather_pass(&img, blur, taps, span, p, jitter);
    }
    img
}

/// The ideal centred line blur (no mask): the mean of `n` bilinear taps spread evenly over
/// each pixel's blur vector. With large `n` this is the continuous box filter the gathers
/// approximate.
pub fn line_blur(src: &Image, blur: &[BlurTexel], n: u32) -> Image {
    let flat: Vec<BlurTexel> = blur.iter().map(|b| BlurTexel { pull: 1.0, ..*b }).collect();
    gather(src, &flat, n, 1.0, 0, false, false)
}

/// Peak signal-to-noise ratio (dB) of two RGB8 images, over the three channels (peak 255).
/// Identical images give `f64::INFINITY`.
pub fn psnr_rgb8(a: &[u8], b: &[u8]) -> f64 {
    assert_eq!(a.len(), b.len());
    let mse = a
        .iter()
        .zip(b)
        .map(|(x, y)| (*x as f64 - *y as f64).powi(2))
        .sum::<f64>()
        / a.len().max(1) as f64;
    if mse == 0.0 {
        f64::INFINITY
    } else {
        10.0 * (255.0f64 * 255.0 / mse).log10()
    }
}

/// Root-mean-square difference of two float images over RGB.
pub fn rms(a: &Image, b: &Image) -> f32 {
    let n = a.pixels.len().max(1) as f32 * 3.0;
    let s: f32 = a
        .pixels
        .iter()
        .zip(&b.pixels)
        .map(|(p, q)| (0..3).map(|c| (p[c] - q[c]).powi(2)).sum::<f32>())
        .sum();
    (s / n).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn stripes(w: u32, h: u32) -> Image {
        let px = (0..w * h)
            .map(|i| {
                if (i % w) / 3 % 2 == 0 {
                    [1.0, 0.5, 0.25, 1.0]
                } else {
                    [0.0, 0.0, 0.0, 1.0]
                }
            })
            .collect();
        Image::new(w, h, px)
    }

    #[test]
    fn zero_blur_is_identity() {
        let img = stripes(16, 8);
        let blur = vec![
            BlurTexel {
                v: [0.0, 0.0],
                pull: 1.0
            };
            128
        ];
        assert_eq!(camera_blur_iterative(&img, &blur, 8, 3, true), img);
    }

    #[test]
    fn iterative_approaches_the_line_blur_better_than_one_pass_of_its_taps() {
        let (w, h) = (96, 8);
        let img = stripes(w, h);
        // A 40-pixel horizontal blur.
        let blur = vec![
            BlurTexel {
                v: [40.0 / w as f32, 0.0],
                pull: 1.0
            };
            (w * h) as usize
        ];
        let ideal = line_blur(&img, &blur, 4096);
        let one_pass_8 = camera_blur_iterative(&img, &blur, 8, 1, false);
        let two_pass = camera_blur_iterative(&img, &blur, 8, 2, false);
        let single_64 = camera_gather_pass(&img, &blur, 64, 1.0, 0, false);
        let (e8, e64i, e64) = (
            rms(&one_pass_8, &ideal),
            rms(&two_pass, &ideal),
            rms(&single_64, &ideal),
        );
        assert!(e64i < e8 * 0.5, "8→64 {e64i} vs 8 {e8}");
        assert!(e64 < e8 * 0.5, "64 {e64} vs 8 {e8}");
        // With uniform velocity 8 × 8 iterative taps are 64 evenly spaced ones, up to the
        // bilinear re-interpolation of the intermediate image (and the edge clamp).
        let interior = |img: &Image| -> Vec<[f32; 4]> {
            (0..h)
                .flat_map(|y| (45..51).map(move |x| (x, y)))
                .map(|(x, y)| img.at(x, y as i32))
                .collect()
        };
        for (a, b) in interior(&two_pass).iter().zip(interior(&single_64)) {
            assert!((a[0] - b[0]).abs() < 5e-3, "{a:?} vs {b:?}");
        }
    }

    /// The second moment about the centre pixel, along `dir`, of the gather's kernel at the
    /// middle pixel of a `w`×`h` image blurred by `v_px` pixels: the gather is linear and the
    /// bilinear taps reproduce linear and (per texel) quadratic images, so it is
    /// out(X²) − 2 p out(X) + p² with X the pixel's coordinate along `dir`.
    fn kernel_variance(v_px: [f32; 2], taps: u32, jitter: bool) -> (f32, [f32; 2]) {
        let (w, h) = (41u32, 41u32);
        let l = v_px[0].hypot(v_px[1]);
        let dir = [v_px[0] / l, v_px[1] / l];
        let coord = |x: u32, y: u32| x as f32 * dir[0] + y as f32 * dir[1];
        let img = |f: &dyn Fn(f32) -> f32| {
            let px = (0..w * h)
                .map(|i| {
                    let c = f(coord(i % w, i / w));
                    [c, 0.0, 0.0, 1.0]
                })
                .collect();
            Image::new(w, h, px)
        };
        let blur = vec![
            BlurTexel {
                v: [v_px[0] / w as f32, v_px[1] / h as f32],
                pull: 1.0,
            };
            (w * h) as usize
        ];
        let mid = (w / 2) as i32;
        let p = coord(w / 2, h / 2);
        let m1 = camera_gather_pass(&img(&|x| x - p), &blur, taps, 1.0, 0, jitter).at(mid, mid)[0];
        let m2 = camera_gather_pass(&img(&|x| (x - p) * (x - p)), &blur, taps, 1.0, 0, jitter)
            .at(mid, mid)[0];
        (m2, [m1, l])
    }

    #[test]
    fn short_blurs_have_a_box_variance_not_the_bilinear_taps_extra() {
        // A box of length L has variance L²/12. Bilinear taps between texels add their own
        // footprint (2.5× that at L = 1.2 px before this); the gather takes it back out, so
        // where its kernel was wider it is the box's, to rounding, on the axes and on a
        // diagonal alike (across the blur, a diagonal's footprint still spreads: not removed).
        for dir in [[1.0f32, 0.0], [0.0, 1.0], [0.6, 0.8]] {
            for &l in &[0.3f32, 0.8, 1.2, 1.5, 2.0, 2.7, 3.0, 4.5, 6.3, 8.0] {
                let (var, [mean, len]) = kernel_variance([dir[0] * l, dir[1] * l], 8, false);
                let box_var = len * len / 12.0;
                assert!(mean.abs() < 1e-4, "L {l} {dir:?}: centred, mean {mean}");
                // Where the taps' own kernel is narrower than the box (a comb of n taps lacks
                // 1/n² of it), it is left alone: at most the box, and not far below it.
                assert!(
                    var <= box_var * 1.0001 + 1e-5 && var >= 0.85 * box_var,
                    "L {l} {dir:?}: variance {var} against a box's {box_var}"
                );
            }
        }
        // With a tap per pixel the taps are not jittered (there is no banding to hide): the
        // same kernel with jitter on.
        for &l in &[0.7f32, 1.3, 2.2, 5.0] {
            let (a, _) = kernel_variance([l, 0.0], 8, true);
            let (b, _) = kernel_variance([l, 0.0], 8, false);
            assert_eq!(a, b, "L {l}");
        }
    }

    #[test]
    fn masked_taps_are_pulled_to_the_centre() {
        // A first-person block (pull 0) at x in 8..12: pixels beside it must not see its colour.
        let (w, h) = (24, 1);
        let px = (0..w)
            .map(|x| {
                if (8..12).contains(&x) {
                    [10.0, 0.0, 0.0, 1.0]
                } else {
                    [0.0, 1.0, 0.0, 1.0]
                }
            })
            .collect();
        let img = Image::new(w, h, px);
        let blur: Vec<BlurTexel> = (0..w)
            .map(|x| {
                if (8..12).contains(&x) {
                    BlurTexel {
                        v: [0.0, 0.0],
                        pull: 0.0,
                    }
                } else {
                    BlurTexel {
                        v: [12.0 / w as f32, 0.0],
                        pull: 1.0,
                    }
                }
            })
            .collect();
        let out = camera_blur_iterative(&img, &blur, 8, 1, false);
        let unmasked = line_blur(&img, &blur, 8);
        let mut worst_unmasked = 0.0f32;
        for x in 0..w as i32 {
            let p = out.at(x, 0);
            if (8..12).contains(&x) {
                assert_eq!(p, img.at(x, 0));
            } else {
                // What is left is the bilinear bleed of taps within half a texel of the block
                // edge: at most two of the 8 taps, each with at most half the block's colour.
                assert!(p[0] <= 10.0 * 0.5 * 2.0 / 8.0 + 1e-5, "x={x}: {p:?}");
                worst_unmasked = worst_unmasked.max(unmasked.at(x, 0)[0]);
            }
        }
        assert!(
            worst_unmasked > 3.0,
            "without the pull-back the block smears: {worst_unmasked}"
        );
    }

    #[test]
    fn psnr_basics() {
        assert!(psnr_rgb8(&[1, 2, 3], &[1, 2, 3]).is_infinite());
        let p = psnr_rgb8(&[0; 30], &[1; 30]);
        assert!((p - 48.13).abs() < 0.01, "{p}");
    }
}
