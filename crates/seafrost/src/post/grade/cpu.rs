//! The CPU reference of every grading operation, in the order and with the arithmetic of
//! `grade.wgsl`. Tests compare the GPU pass against it; `seafrost grade --export-cube` bakes
//! steps 2–8 with it.
//!
//! Every step takes and returns display-referred RGB and clamps its output to [0, 1]. A step
//! whose settings are the identity is skipped (not merely computed with identity values), on
//! the GPU as here, so that an identity step never rounds or clamps.

use super::{Adjust, Grain, Levels, Look, PhotoFilter, Selective};
use glam::{Vec3, Vec4};

/// Rec. 709 luma weights.
pub const LUMA: Vec3 = Vec3::new(0.2126, 0.7152, 0.0722);

/// An RGBA image with f32 channels, row-major, top row first.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    pub width: u32,
    pub height: u32,
    pub pixels: Vec<[f32; 4]>,
}

impl Image {
    pub fn new(width: u32, height: u32, pixels: Vec<[f32; 4]>) -> Image {
        assert_eq!(pixels.len(), (width * height) as usize, "pixel count");
        Image {
            width,
            height,
            pixels,
        }
    }

    /// From 8-bit RGBA, as v/255.
    pub fn from_rgba8(width: u32, height: u32, bytes: &[u8]) -> Image {
        let pixels = bytes
            .chunks_exact(4)
            .map(|p| {
                [
                    p[0] as f32 / 255.0,
                    p[1] as f32 / 255.0,
                    p[2] as f32 / 255.0,
                    p[3] as f32 / 255.0,
                ]
            })
            .collect();
        Image::new(width, height, pixels)
    }

    /// To 8-bit RGBA, rounding to nearest (values clamped to [0, 1]).
    pub fn to_rgba8(&self) -> Vec<u8> {
        self.pixels.iter().flat_map(|p| p.map(to_u8)).collect()
    }

    /// The pixel at (x, y) with clamp-to-edge addressing.
    pub fn get(&self, x: i64, y: i64) -> [f32; 4] {
        let x = x.clamp(0, self.width as i64 - 1) as usize;
        let y = y.clamp(0, self.height as i64 - 1) as usize;
        self.pixels[y * self.width as usize + x]
    }
}

/// A display value in [0, 1] to 8 bits, rounding to nearest.
pub fn to_u8(v: f32) -> u8 {
    (v.clamp(0.0, 1.0) * 255.0 + 0.5).floor() as u8
}

/// Rec. 709 luma.
pub fn luma(c: Vec3) -> f32 {
    LUMA.dot(c)
}

fn sat(c: Vec3) -> Vec3 {
    c.clamp(Vec3::ZERO, Vec3::ONE)
}

fn lerp3(a: Vec3, b: Vec3, t: f32) -> Vec3 {
    a + (b - a) * t
}

/// The RGB of pixel (x, y), clamp-to-edge, clamped to [0, 1] (grading works on display
/// values; a float input above 1 is treated as 1).
pub fn load(img: &Image, x: i64, y: i64) -> Vec3 {
    sat(Vec3::from_slice(&img.get(x, y)[..3]))
}

/// 3×3 binomial blur `[1 2 1]ᵀ[1 2 1]/16` at (x, y), clamp-to-edge.
pub fn blur3(img: &Image, x: u32, y: u32) -> Vec3 {
    let (x, y) = (x as i64, y as i64);
    let p = |dx: i64, dy: i64| load(img, x + dx, y + dy);
    let row = |dy: i64| p(-1, dy) + p(0, dy) * 2.0 + p(1, dy);
    (row(-1) + row(0) * 2.0 + row(1)) * (1.0 / 16.0)
}

/// Step 1, sharpening by extrapolation (Haeberli & Voorhies 1994):
/// `lerp(blur(c), c, 1 + amount)`.
pub fn sharpen(img: &Image, x: u32, y: u32, amount: f32) -> Vec3 {
    let c = load(img, x as i64, y as i64);
    let b = blur3(img, x, y);
    sat(lerp3(b, c, 1.0 + amount))
}

/// Step 2, levels.
pub fn levels(c: Vec3, l: &Levels) -> Vec3 {
    let inv_gamma = 1.0 / l.gamma;
    let mut x = sat((c - Vec3::splat(l.in_black)) / (l.in_white - l.in_black));
    if inv_gamma != 1.0 {
        x = Vec3::new(
            x.x.powf(inv_gamma),
            x.y.powf(inv_gamma),
            x.z.powf(inv_gamma),
        );
    }
    sat(Vec3::splat(l.out_black) + x * (l.out_white - l.out_black))
}

/// Step 3, brightness: `c·brightness`.
pub fn brightness(c: Vec3, b: f32) -> Vec3 {
    sat(c * b)
}

/// Step 4, contrast: `(c − 0.5)·contrast + 0.5`.
pub fn contrast(c: Vec3, k: f32) -> Vec3 {
    sat((c - Vec3::splat(0.5)) * k + Vec3::splat(0.5))
}

/// Step 5, saturation: `lerp(lum(c), c, saturation)`.
pub fn saturation(c: Vec3, s: f32) -> Vec3 {
    sat(lerp3(Vec3::splat(luma(c)), c, s))
}

/// Steps 3–5 as the settings give them, each skipped at its identity value.
pub fn adjust(c: Vec3, a: &Adjust) -> Vec3 {
    let mut c = c;
    if a.brightness != 1.0 {
        c = brightness(c, a.brightness);
    }
    if a.contrast != 1.0 {
        c = contrast(c, a.contrast);
    }
    if a.saturation != 1.0 {
        c = saturation(c, a.saturation);
    }
    c
}

/// RGB to CMYK: K = 1 − max(r, g, b), C = (1 − r − K)/(1 − K) (likewise M, Y); C = M = Y = 0
/// for black.
pub fn rgb_to_cmyk(c: Vec3) -> Vec4 {
    let k = 1.0 - c.max_element();
    if k >= 1.0 {
        return Vec4::new(0.0, 0.0, 0.0, 1.0);
    }
    let cmy = (Vec3::ONE - c - Vec3::splat(k)) / (1.0 - k);
    cmy.extend(k)
}

/// CMYK to RGB: r = (1 − C)(1 − K), likewise g, b.
pub fn cmyk_to_rgb(k: Vec4) -> Vec3 {
    (Vec3::ONE - k.truncate()) * (1.0 - k.w)
}

/// Step 6, the seed's selective colour correction in CMYK.
pub fn selective(c: Vec3, s: &Selective) -> Vec3 {
    let range = (1.0 - (c - Vec3::from_array(s.color)).length()).clamp(0.0, 1.0);
    let k = rgb_to_cmyk(c);
    let target = (k + Vec4::from_array(s.cmyk)).clamp(Vec4::splat(-1.0), Vec4::ONE);
    let k = k + (target - k) * range;
    sat(lerp3(c, cmyk_to_rgb(k), range))
}

/// Step 7, the seed's photo filter.
pub fn photo_filter(c: Vec3, p: &PhotoFilter) -> Vec3 {
    let lum = luma(c);
    let mut m = Vec3::from_array(p.color) * (2.0 * lum).clamp(0.0, 1.0);
    m = lerp3(m, Vec3::ONE, (lum - 0.5).clamp(0.0, 1.0) * 2.0);
    sat(lerp3(c, m, (lum * p.density).clamp(0.0, 1.0)))
}

/// The PCG hash (Jarzynski & Olano 2020, "Hash Functions for GPU Rendering"), in wrapping u32
/// arithmetic; grade.wgsl has the same.
pub fn pcg(v: u32) -> u32 {
    let state = v.wrapping_mul(747_796_405).wrapping_add(2_891_336_453);
    let word = ((state >> ((state >> 28) + 4)) ^ state).wrapping_mul(277_803_737);
    (word >> 22) ^ word
}

/// The grain noise at pixel (x, y) of `frame`: triangular in (−1, 1), mean 0, standard
/// deviation 1/√6. Exact in f32, so the GPU gives the same bits.
pub fn grain_noise(x: u32, y: u32, frame: u32, seed: u32) -> f32 {
    let h1 = pcg(x.wrapping_add(pcg(y.wrapping_add(pcg(frame.wrapping_add(pcg(seed)))))));
    let h2 = pcg(h1);
    let u1 = (h1 >> 8) as f32 * (1.0 / 16_777_216.0);
    let u2 = (h2 >> 8) as f32 * (1.0 / 16_777_216.0);
    u1 + u2 - 1.0
}

/// Step 9, grain: `c + amount·n·(1 − luma_weight·lum(c))`.
pub fn grain(c: Vec3, x: u32, y: u32, frame: u32, g: &Grain) -> Vec3 {
    let n = grain_noise(x, y, frame, g.seed);
    let w = 1.0 - g.luma_weight * luma(c);
    sat(c + Vec3::splat(g.amount * n * w))
}

/// Step 8, the look's LUT blended by `mix` (no-op without one).
pub fn lut(c: Vec3, look: &Look) -> Vec3 {
    match look.lut_cube() {
        None => c,
        Some((cube, mix)) => sat(lerp3(c, Vec3::from_array(cube.apply(c.to_array())), mix)),
    }
}

/// Steps 2–8: the point-wise part of a look, which a `.cube` LUT can hold.
pub fn grade_point(c: Vec3, look: &Look) -> Vec3 {
    let mut c = c;
    if !look.levels.is_identity() {
        c = levels(c, &look.levels);
    }
    c = adjust(c, &look.adjust);
    if !look.selective.is_identity() {
        c = selective(c, &look.selective);
    }
    if !look.photo_filter.is_identity() {
        c = photo_filter(c, &look.photo_filter);
    }
    lut(c, look)
}

/// Grade one pixel: every step, as the GPU pass does. Alpha is kept.
pub fn grade_pixel(img: &Image, x: u32, y: u32, look: &Look, frame: u32) -> [f32; 4] {
    grade_pixel_at(img, x, y, y, look, frame)
}

/// [`grade_pixel`] of a band of an image: `y` is the row in `img` (whose rows around it are
/// the sharpen's neighbours), `image_y` the row in the whole image (the grain's coordinate).
pub fn grade_pixel_at(
    img: &Image,
    x: u32,
    y: u32,
    image_y: u32,
    look: &Look,
    frame: u32,
) -> [f32; 4] {
    let p = img.get(x as i64, y as i64);
    let mut c = load(img, x as i64, y as i64);
    if !look.sharpen.is_identity() {
        c = sharpen(img, x, y, look.sharpen.amount);
    }
    c = grade_point(c, look);
    if !look.grain.is_identity() {
        c = grain(c, x, image_y, frame, &look.grain);
    }
    [c.x, c.y, c.z, p[3]]
}

/// Grade a whole image. An identity look returns the input unchanged.
pub fn grade_image(img: &Image, look: &Look, frame: u32) -> Image {
    if look.is_identity() {
        return img.clone();
    }
    let mut pixels = Vec::with_capacity(img.pixels.len());
    for y in 0..img.height {
        for x in 0..img.width {
            pixels.push(grade_pixel(img, x, y, look, frame));
        }
    }
    Image::new(img.width, img.height, pixels)
}

/// Bake steps 2–8 of a look into a 3D LUT of `size`³ entries.
pub fn bake_cube(look: &Look, size: usize, title: Option<String>) -> super::Cube {
    let lut = super::Lut3d::bake(size, |c| grade_point(Vec3::from_array(c), look).to_array());
    super::Cube::from_3d(title, lut)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cmyk_round_trip() {
        for c in [
            Vec3::new(0.2, 0.5, 0.9),
            Vec3::ZERO,
            Vec3::ONE,
            Vec3::new(1.0, 0.0, 0.3),
        ] {
            let back = cmyk_to_rgb(rgb_to_cmyk(c));
            assert!((back - c).abs().max_element() < 1e-6, "{c} -> {back}");
        }
    }

    #[test]
    fn noise_is_centred() {
        let n = 256 * 256;
        let mut s = 0.0f64;
        let mut s2 = 0.0f64;
        for i in 0..n {
            let v = grain_noise(i % 256, i / 256, 3, 7) as f64;
            assert!(v > -1.0 && v < 1.0);
            s += v;
            s2 += v * v;
        }
        let mean = s / n as f64;
        let sd = (s2 / n as f64 - mean * mean).sqrt();
        assert!(mean.abs() < 0.005, "{mean}");
        assert!((sd - 1.0 / 6f64.sqrt()).abs() < 0.005, "{sd}");
    }

    #[test]
    fn to_u8_rounds_to_nearest() {
        assert_eq!(to_u8(0.5 / 255.0 - 1e-4), 0);
        assert_eq!(to_u8(0.5 / 255.0 + 1e-4), 1);
        assert_eq!(to_u8(1.0), 255);
        assert_eq!(to_u8(-1.0), 0);
    }
}
