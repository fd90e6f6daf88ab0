//! The CPU twin of `fxaa.wgsl`: the same FXAA 3.11 quality algorithm, tap for tap, on an
//! [`Image`] of display-encoded values. Tests compare it with the GPU pass.

use super::{AntialiasingSettings, STEPS};
pub use crate::post::grade::cpu::Image;

fn luma(c: [f32; 4]) -> f32 {
    0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]
}

fn mix(a: [f32; 4], b: [f32; 4], t: f32) -> [f32; 4] {
    std::array::from_fn(|i| a[i] * (1.0 - t) + b[i] * t)
}

/// `bilinear_load` of `shaders/common.wgsl` at `p` (pixels, texel centres at +0.5), with the
/// shader's arithmetic (uv = p / size, then back to texels).
fn tap(img: &Image, p: [f32; 2]) -> [f32; 4] {
    let size = [img.width as f32, img.height as f32];
    let x = [
        p[0] / size[0] * size[0] - 0.5,
        p[1] / size[1] * size[1] - 0.5,
    ];
    let x0 = [x[0].floor(), x[1].floor()];
    let f = [x[0] - x0[0], x[1] - x0[1]];
    let (i, j) = (x0[0] as i64, x0[1] as i64);
    let a = img.get(i, j);
    let b = img.get(i + 1, j);
    let c = img.get(i, j + 1);
    let d = img.get(i + 1, j + 1);
    mix(mix(a, b, f[0]), mix(c, d, f[0]), f[1])
}

fn lum(img: &Image, p: [f32; 2]) -> f32 {
    luma(tap(img, p))
}

/// FXAA of pixel (x, y).
pub fn fxaa_pixel(img: &Image, x: u32, y: u32, s: &AntialiasingSettings) -> [f32; 4] {
    let pos_m = [x as f32 + 0.5, y as f32 + 0.5];
    let at = |dx: f32, dy: f32| lum(img, [pos_m[0] + dx, pos_m[1] + dy]);
    let rgby_m = tap(img, pos_m);
    let luma_m = luma(rgby_m);
    let mut luma_s = at(0.0, 1.0);
    let luma_e = at(1.0, 0.0);
    let mut luma_n = at(0.0, -1.0);
    let luma_w = at(-1.0, 0.0);
    let range_max = luma_n.max(luma_w).max(luma_e.max(luma_s.max(luma_m)));
    let range_min = luma_n.min(luma_w).min(luma_e.min(luma_s.min(luma_m)));
    let range = range_max - range_min;
    if range < s.edge_threshold_min.max(range_max * s.edge_threshold) {
        return rgby_m;
    }
    let luma_nw = at(-1.0, -1.0);
    let luma_se = at(1.0, 1.0);
    let luma_ne = at(1.0, -1.0);
    let luma_sw = at(-1.0, 1.0);

    let luma_ns = luma_n + luma_s;
    let luma_we = luma_w + luma_e;
    let subpix_rcp_range = 1.0 / range;
    let subpix_nswe = luma_ns + luma_we;
    let edge_horz1 = -2.0 * luma_m + luma_ns;
    let edge_vert1 = -2.0 * luma_m + luma_we;
    let luma_nese = luma_ne + luma_se;
    let luma_nwne = luma_nw + luma_ne;
    let edge_horz2 = -2.0 * luma_e + luma_nese;
    let edge_vert2 = -2.0 * luma_n + luma_nwne;
    let luma_nwsw = luma_nw + luma_sw;
    let luma_swse = luma_sw + luma_se;
    let edge_horz4 = edge_horz1.abs() * 2.0 + edge_horz2.abs();
    let edge_vert4 = edge_vert1.abs() * 2.0 + edge_vert2.abs();
    let edge_horz3 = -2.0 * luma_w + luma_nwsw;
    let edge_vert3 = -2.0 * luma_s + luma_swse;
    let edge_horz = edge_horz3.abs() + edge_horz4;
    let edge_vert = edge_vert3.abs() + edge_vert4;

    let subpix_nwswnese = luma_nwsw + luma_nese;
    let horz_span = edge_horz >= edge_vert;
    let subpix_a = subpix_nswe * 2.0 + subpix_nwswnese;
    if !horz_span {
        luma_n = luma_w;
        luma_s = luma_e;
    }
    let subpix_b = subpix_a * (1.0 / 12.0) - luma_m;
    let gradient_n = luma_n - luma_m;
    let gradient_s = luma_s - luma_m;
    let mut luma_nn = luma_n + luma_m;
    let luma_ss = luma_s + luma_m;
    let pair_n = gradient_n.abs() >= gradient_s.abs();
    let gradient = gradient_n.abs().max(gradient_s.abs());
    let length_sign = if pair_n { -1.0 } else { 1.0 };
    let subpix_c = (subpix_b.abs() * subpix_rcp_range).clamp(0.0, 1.0);

    let mut pos_b = pos_m;
    let off = if horz_span { [1.0, 0.0] } else { [0.0, 1.0] };
    if horz_span {
        pos_b[1] += length_sign * 0.5;
    } else {
        pos_b[0] += length_sign * 0.5;
    }
    let step = |p: [f32; 2], k: f32| [p[0] + off[0] * k, p[1] + off[1] * k];
    let mut pos_n = step(pos_b, -STEPS[0]);
    let mut pos_p = step(pos_b, STEPS[0]);
    let subpix_d = -2.0 * subpix_c + 3.0;
    let subpix_e = subpix_c * subpix_c;
    if !pair_n {
        luma_nn = luma_ss;
    }
    let gradient_scaled = gradient * (1.0 / 4.0);
    let luma_mm = luma_m - luma_nn * 0.5;
    let subpix_f = subpix_d * subpix_e;
    let luma_m_lt_zero = luma_mm < 0.0;
    let mut luma_end_n = lum(img, pos_n) - luma_nn * 0.5;
    let mut luma_end_p = lum(img, pos_p) - luma_nn * 0.5;
    let mut done_n = luma_end_n.abs() >= gradient_scaled;
    let mut done_p = luma_end_p.abs() >= gradient_scaled;
    if !done_n {
        pos_n = step(pos_n, -STEPS[1]);
    }
    if !done_p {
        pos_p = step(pos_p, STEPS[1]);
    }
    for &k in &STEPS[2..] {
        if done_n && done_p {
            break;
        }
        if !done_n {
            luma_end_n = lum(img, pos_n) - luma_nn * 0.5;
            done_n = luma_end_n.abs() >= gradient_scaled;
        }
        if !done_p {
            luma_end_p = lum(img, pos_p) - luma_nn * 0.5;
            done_p = luma_end_p.abs() >= gradient_scaled;
        }
        if !done_n {
            pos_n = step(pos_n, -k);
        }
        if !done_p {
            pos_p = step(pos_p, k);
        }
    }
    let (dst_n, dst_p) = if horz_span {
        (pos_m[0] - pos_n[0], pos_p[0] - pos_m[0])
    } else {
        (pos_m[1] - pos_n[1], pos_p[1] - pos_m[1])
    };
    let good_span_n = (luma_end_n < 0.0) != luma_m_lt_zero;
    let good_span_p = (luma_end_p < 0.0) != luma_m_lt_zero;
    let span_length = dst_p + dst_n;
    let direction_n = dst_n < dst_p;
    let dst = dst_n.min(dst_p);
    let good_span = if direction_n {
        good_span_n
    } else {
        good_span_p
    };
    let subpix_g = subpix_f * subpix_f;
    let pixel_offset = dst * (-1.0 / span_length) + 0.5;
    let subpix_h = subpix_g * s.subpix;
    let pixel_offset_good = if good_span { pixel_offset } else { 0.0 };
    let offset = pixel_offset_good.max(subpix_h);
    let mut pos = pos_m;
    if horz_span {
        pos[1] += offset * length_sign;
    } else {
        pos[0] += offset * length_sign;
    }
    let c = tap(img, pos);
    [c[0], c[1], c[2], rgby_m[3]]
}

/// FXAA of a whole image.
pub fn fxaa(img: &Image, s: &AntialiasingSettings) -> Image {
    let mut out = Vec::with_capacity(img.pixels.len());
    for y in 0..img.height {
        for x in 0..img.width {
            out.push(fxaa_pixel(img, x, y, s));
        }
    }
    Image::new(img.width, img.height, out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fxaa_on() -> AntialiasingSettings {
        AntialiasingSettings {
            mode: super::super::Antialiasing::Fxaa,
            ..Default::default()
        }
    }

    /// A flat image and a smooth ramp are left alone (no edge above the threshold).
    #[test]
    fn flat_and_smooth_images_are_kept() {
        let flat = Image::new(8, 8, vec![[0.4, 0.5, 0.6, 1.0]; 64]);
        assert_eq!(fxaa(&flat, &fxaa_on()), flat);
        let ramp = Image::new(
            16,
            4,
            (0..64).map(|i| [(i % 16) as f32 / 64.0; 4]).collect(),
        );
        assert_eq!(fxaa(&ramp, &fxaa_on()), ramp);
    }

    fn transpose(img: &Image) -> Image {
        let (w, h) = (img.width, img.height);
        let px = (0..w * h)
            .map(|i| img.pixels[((i % h) * w + i / h) as usize])
            .collect();
        Image::new(h, w, px)
    }

    /// FXAA has no preferred axis: a near-horizontal and the same edge turned near-vertical
    /// give the same result, turned.
    #[test]
    fn horizontal_and_vertical_edges_are_treated_alike() {
        let (w, h) = (40u32, 24u32);
        let px = (0..w * h)
            .map(|i| {
                let (x, y) = ((i % w) as f32 + 0.5, (i / w) as f32 + 0.5);
                let v = if y > 6.0 + x * 0.3 {
                    0.1
                } else if y > 3.0 + x * 0.12 {
                    0.5
                } else {
                    0.9
                };
                [v, v * 0.8, v * 0.6, 1.0]
            })
            .collect();
        let a = Image::new(w, h, px);
        let fa = transpose(&fxaa(&a, &fxaa_on()));
        let fb = fxaa(&transpose(&a), &fxaa_on());
        let worst = fa
            .pixels
            .iter()
            .flatten()
            .zip(fb.pixels.iter().flatten())
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f32::max);
        assert!(worst < 1e-4, "turned results differ by {worst}");
    }

    /// A stair-stepped edge (black below a line of slope 1/4) gets intermediate values along
    /// the steps, and nothing far from the edge changes.
    #[test]
    fn a_staircase_is_smoothed() {
        let (w, h) = (32u32, 16u32);
        let px = (0..w * h)
            .map(|i| {
                let (x, y) = ((i % w) as f32, (i / w) as f32);
                if y > 4.0 + x / 4.0 {
                    [0.0, 0.0, 0.0, 1.0]
                } else {
                    [1.0; 4]
                }
            })
            .collect();
        let img = Image::new(w, h, px);
        let out = fxaa(&img, &fxaa_on());
        let mid = out
            .pixels
            .iter()
            .filter(|p| p[0] > 0.05 && p[0] < 0.95)
            .count();
        assert!(mid > 20, "{mid} blended pixels");
        for (a, b) in img.pixels.iter().zip(&out.pixels).take(w as usize * 3) {
            assert_eq!(a, b);
        }
    }
}
