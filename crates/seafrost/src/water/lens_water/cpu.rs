//! The drops' states at a time since surfacing ([`drop_state`], computed here once per frame
//! and packed into the uniform), and the CPU twin of `lens_water.wgsl`, operation for
//! operation: the drop field (coverage, refraction offset and gain at a point), the wobble,
//! the draining sheet, and the whole pass on an [`Image`]. Tests compare it with the GPU.

use super::{BANDS, DROPS, LensUniform};
pub use crate::post::grade::cpu::Image;
use glam::{Vec2, Vec4};

/// lowbias32 (Wellons), as `hash` in the shader.
pub fn hash(v: u32) -> u32 {
    let mut x = v;
    x ^= x >> 16;
    x = x.wrapping_mul(0x7feb_352d);
    x ^= x >> 15;
    x = x.wrapping_mul(0x846c_a68b);
    x ^= x >> 16;
    x
}

/// Random number `k` (0..8) of drop `i`, in [0, 1) with 24 bits.
pub fn rnd(i: u32, k: u32) -> f32 {
    (hash(i.wrapping_mul(8).wrapping_add(k).wrapping_add(0x5eaf)) >> 8) as f32
        * (1.0 / 16_777_216.0)
}

/// WGSL's `smoothstep`.
pub fn smoothstep(e0: f32, e1: f32, x: f32) -> f32 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// x of a sliding drop's path at height `y`, as `path_x` in the shader.
pub fn path_x(x0: f32, y: f32, phase: f32) -> f32 {
    x0 + 0.006 * (y * 31.0 + phase).sin()
}

/// One drop at a time since surfacing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DropState {
    /// The head's centre, aspect units (x in [0, aspect], y down in [0, 1] on screen).
    pub center: Vec2,
    /// The head's radius (fraction of the image height); it shrinks as the drop dries.
    pub radius: f32,
    /// 1 when fresh, 0 once dried (at the latest after `droplet_seconds`).
    pub fade: f32,
    /// Where its path starts (x, aspect units) and the phase of its meander.
    pub x0: f32,
    pub phase: f32,
    /// A drop that slides down leaving a trail (the others creep).
    pub streak: bool,
    /// How far it has slid (aspect units).
    pub slid: f32,
}

impl DropState {
    /// The length of its trail above the head (0: none).
    pub fn trail(&self) -> f32 {
        if self.streak { self.slid.min(0.3) } else { 0.0 }
    }
}

/// Drop `i` after `t` seconds out of the water, with the drops' fade time `seconds`: a pure
/// function of the index (its hash) and the time.
pub fn drop_state(i: u32, t: f32, seconds: f32, aspect: f32) -> DropState {
    let r: [f32; 8] = std::array::from_fn(|k| rnd(i, k as u32));
    let life = seconds * (0.55 + 0.45 * r[7]);
    let fade = 1.0 - smoothstep(0.6 * life, life, t);
    let streak = r[3] < 0.35;
    let x0 = r[0] * aspect;
    let phase = r[5] * std::f32::consts::TAU;
    let y0 = r[1] * 1.1 - 0.1;
    let (speed, delay) = if streak {
        (0.2 + 0.35 * r[4], r[6] * 0.3 * seconds)
    } else {
        (0.015 * r[4], 0.0)
    };
    let slid = speed * (t - delay).max(0.0);
    let yh = y0 + slid;
    let radius = (0.014 + 0.04 * r[2] * r[2]) * (0.55 + 0.45 * fade);
    DropState {
        center: Vec2::new(path_x(x0, yh, phase), yh),
        radius,
        fade,
        x0,
        phase,
        streak,
        slid,
    }
}

/// The drops of a frame as the uniform holds them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Packed {
    /// Two vec4 per live drop: (centre, radius, fade), (path x0, phase, trail, 0).
    pub state: [[f32; 4]; 2 * DROPS as usize],
    /// Per vertical band, the bits of the drops that reach it (x: 0..31, y: 32..47).
    pub bands: [[u32; 4]; BANDS as usize],
    /// The number of live drops.
    pub count: u32,
}

/// The band of the screen that x (aspect units) falls in, as in the shader.
pub fn band_of(x: f32, aspect: f32) -> u32 {
    (x / aspect * BANDS as f32)
        .floor()
        .clamp(0.0, (BANDS - 1) as f32) as u32
}

/// The indices (into the packed drops) of the drops that reach `band`, ascending.
pub fn band_drops(u: &LensUniform, band: u32) -> impl Iterator<Item = u32> + '_ {
    (0..2u32).flat_map(move |word| {
        let mut m = u.bands[band as usize][word as usize];
        std::iter::from_fn(move || {
            (m != 0).then(|| {
                let i = word * 32 + m.trailing_zeros();
                m &= m - 1;
                i
            })
        })
    })
}

/// The drops still on the lens `t` seconds after surfacing, in index order, packed as the
/// uniform's `drop_state` and `bands`. A drop reaches the bands its head and trail (whose
/// path strays at most 0.012 from the head's x) may touch, with a margin of 1 % of a band.
pub fn pack_drops(t: f32, seconds: f32, aspect: f32) -> Packed {
    let mut out = Packed {
        state: [[0.0; 4]; 2 * DROPS as usize],
        bands: [[0; 4]; BANDS as usize],
        count: 0,
    };
    let mut n = 0usize;
    let band = |x: f32| {
        (x / aspect * BANDS as f32)
            .floor()
            .clamp(0.0, (BANDS - 1) as f32) as usize
    };
    for i in 0..DROPS {
        let d = drop_state(i, t, seconds, aspect);
        if d.fade <= 0.0 {
            continue;
        }
        out.state[2 * n] = [d.center.x, d.center.y, d.radius, d.fade];
        out.state[2 * n + 1] = [d.x0, d.phase, d.trail(), 0.0];
        let reach = d.radius + 0.012;
        let margin = 0.01 * aspect / BANDS as f32;
        for b in band(d.center.x - reach - margin)..=band(d.center.x + reach + margin) {
            out.bands[b][n / 32] |= 1 << (n % 32);
        }
        n += 1;
    }
    out.count = n as u32;
    out
}

/// The highlight of a light above and to the left on a cap whose normal leans by `q`
/// (`z² = 1 − |q|²`), in [0, 1]: `max(n·l, 0)^24`.
pub fn glint(q: Vec2, z2: f32) -> f32 {
    let n = q.extend(z2.max(0.0).sqrt());
    let l = glam::Vec3::new(-0.45, -0.6, 0.66);
    let d = n.dot(l).max(0.0);
    let d2 = d * d;
    let d4 = d2 * d2;
    let d8 = d4 * d4;
    d8 * d8 * d8
}

/// The drops at one point.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DropSample {
    /// How much of the pixel shows the drop's refracted image, [0, 1].
    pub coverage: f32,
    /// Where the drop looks, relative to the pixel, in uv.
    pub offset: Vec2,
    /// Factor on what it shows: the darkening towards its rim and the glint of a light
    /// above, [0.5, 2.5].
    pub gain: f32,
}

/// The drop field at `p` (aspect units: `(uv.x · aspect, uv.y)`) for the drops packed in
/// the uniform: the highest of the drops and trails there.
pub fn drop_field(p: Vec2, u: &LensUniform) -> DropSample {
    let (amount, aspect, px) = (u.drops[2], u.size[2], u.size[3]);
    let mut best_h = 0.0f32;
    let mut best = DropSample::default();
    for i in band_drops(u, band_of(p.x, aspect)) {
        let i = i as usize;
        let a = u.drop_state[2 * i];
        let b = u.drop_state[2 * i + 1];
        let (radius, fade) = (a[2], a[3]);
        let d = p - Vec2::new(a[0], a[1]);
        if d.x.abs() > radius + 0.012 || d.y > 1.25 * radius || d.y < -b[2].max(1.25 * radius) {
            continue;
        }
        let q = Vec2::new(p.x - a[0], (p.y - a[1]) * 0.8) / radius;
        let l2 = q.dot(q);
        if l2 < 1.0 {
            let h = (1.0 - l2).sqrt() * fade;
            if h > best_h {
                best_h = h;
                let l = l2.sqrt();
                let edge = ((1.0 - l) * radius / px).clamp(0.0, 1.0);
                let o = -q * radius * amount * (0.6 + 1.2 * l2);
                best = DropSample {
                    coverage: edge * fade,
                    offset: Vec2::new(o.x / aspect, o.y),
                    gain: (1.0 - 0.5 * smoothstep(0.4, 1.0, l)) * (1.0 + 1.5 * glint(q, 1.0 - l2)),
                };
            }
        }
        let len = b[2];
        if len > 0.0 && p.y < a[1] && p.y > a[1] - len {
            let s = (a[1] - p.y) / len;
            let w = radius * 0.4 * (1.0 - 0.7 * s);
            let qx = (p.x - path_x(b[0], p.y, b[1])) / w;
            if qx.abs() < 1.0 {
                let f = fade * fade * (1.0 - s);
                let h = 0.5 * (1.0 - qx * qx).sqrt() * f;
                if h > best_h {
                    best_h = h;
                    let edge = ((1.0 - qx.abs()) * w / px).clamp(0.0, 1.0);
                    let o = -qx * w * amount * (0.6 + 1.2 * qx * qx);
                    best = DropSample {
                        coverage: edge * f,
                        offset: Vec2::new(o / aspect, 0.0),
                        gain: (1.0 - 0.4 * smoothstep(0.4, 1.0, qx.abs()))
                            * (1.0 + 1.5 * glint(Vec2::new(qx, 0.0), 1.0 - qx * qx)),
                    };
                }
            }
        }
    }
    best
}

/// The wobble's direction field at `p` (aspect units) and `time`, components in [−1, 1].
pub fn wobble(p: Vec2, time: f32) -> Vec2 {
    let a = (p.y * 21.0 + time * 1.9).sin() + 0.6 * (p.x * 13.0 + p.y * 9.0 - time * 2.7).sin();
    let b = (p.x * 17.0 - time * 1.6).sin() + 0.6 * (p.y * 27.0 - p.x * 7.0 + time * 2.3).sin();
    Vec2::new(a, b) * (1.0 / 1.6)
}

/// How much of the draining sheet is left at `p`, `t` seconds after surfacing.
pub fn sheet(p: Vec2, t: f32, film: f32) -> f32 {
    if t >= film {
        return 0.0;
    }
    let k = t / film;
    let top = -0.1 + k * 1.3 + 0.04 * (p.x * 9.0 + 1.3).sin() + 0.02 * (p.x * 23.0).sin();
    smoothstep(top - 0.02, top + 0.02, p.y) * (1.0 - k)
}

/// `bilinear_load` of `shaders/common.wgsl` at `uv`.
pub fn bilinear(img: &Image, uv: Vec2) -> Vec4 {
    let x = uv * Vec2::new(img.width as f32, img.height as f32) - 0.5;
    let x0 = x.floor();
    let f = x - x0;
    let (i, j) = (x0.x as i64, x0.y as i64);
    let g = |a: i64, b: i64| Vec4::from(img.get(a, b));
    let top = g(i, j).lerp(g(i + 1, j), f.x);
    let bottom = g(i, j + 1).lerp(g(i + 1, j + 1), f.x);
    top.lerp(bottom, f.y)
}

/// The pass at pixel (x, y) of `img` (the image's size is the uniform's).
pub fn shade(img: &Image, u: &LensUniform, x: u32, y: u32) -> Vec4 {
    let size = Vec2::new(u.size[0], u.size[1]);
    let uv = Vec2::new(x as f32 + 0.5, y as f32 + 0.5) / size;
    let aspect = u.size[2];
    let p = Vec2::new(uv.x * aspect, uv.y);
    let t = u.drops[0];
    let mut amp = u.wobble[0];
    let mut field = DropSample::default();
    if t >= 0.0 {
        amp += 0.02 * sheet(p, t, u.drops[3]);
        field = drop_field(p, u);
    }
    let w = wobble(p, u.wobble[1]) * amp;
    let base = bilinear(img, uv + Vec2::new(w.x / aspect, w.y));
    if field.coverage <= 0.0 {
        return base;
    }
    let seen = bilinear(img, uv + field.offset) * field.gain;
    base.lerp(seen, field.coverage)
}

/// The whole pass on `img`.
pub fn apply(img: &Image, u: &LensUniform) -> Image {
    let mut pixels = Vec::with_capacity(img.pixels.len());
    for y in 0..img.height {
        for x in 0..img.width {
            pixels.push(shade(img, u, x, y).to_array());
        }
    }
    Image::new(img.width, img.height, pixels)
}

/// The drop field over a `w`×`h` image: coverage per pixel, top row first (for pictures
/// and tests).
pub fn coverage_map(u: &LensUniform) -> Vec<f32> {
    let (w, h) = (u.size[0] as u32, u.size[1] as u32);
    let aspect = u.size[2];
    let mut out = Vec::with_capacity((w * h) as usize);
    for y in 0..h {
        for x in 0..w {
            let uv = Vec2::new(x as f32 + 0.5, y as f32 + 0.5) / Vec2::new(u.size[0], u.size[1]);
            let p = Vec2::new(uv.x * aspect, uv.y);
            let t = u.drops[0];
            let c = if t >= 0.0 {
                drop_field(p, u).coverage
            } else {
                0.0
            };
            out.push(c);
        }
    }
    out
}
