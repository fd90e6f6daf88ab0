//! The CPU twin of `taa.wgsl`: the resolve of one pixel (Karis weighting, YCoCg variance clip,
//! blend) and the sharpening of one pixel. Keep in sync with taa.wgsl.

/// Rec. 709 luma (`seafrost::common::luma`).
pub fn luma(c: [f32; 3]) -> f32 {
    0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]
}

/// Karis' reversible tonemap of the exposed colour, x / (1 + luma x).
pub fn to_weighted(c: [f32; 3], e: f32) -> [f32; 3] {
    let x = c.map(|v| v.max(0.0) * e);
    let k = 1.0 + luma(x);
    x.map(|v| v / k)
}

/// The inverse of [`to_weighted`].
pub fn from_weighted(t: [f32; 3], e: f32) -> [f32; 3] {
    let k = (1.0 - luma(t)).max(1e-4);
    t.map(|v| v / k / e)
}

pub fn rgb_to_ycocg(c: [f32; 3]) -> [f32; 3] {
    [
        0.25 * c[0] + 0.5 * c[1] + 0.25 * c[2],
        0.5 * c[0] - 0.5 * c[2],
        -0.25 * c[0] + 0.5 * c[1] - 0.25 * c[2],
    ]
}

pub fn ycocg_to_rgb(y: [f32; 3]) -> [f32; 3] {
    let t = y[0] - y[2];
    [t + y[1], y[0] + y[2], t - y[1]]
}

/// Move `h` toward the centre of the box [lo, hi] until it is inside.
pub fn clip_to_box(h: [f32; 3], lo: [f32; 3], hi: [f32; 3]) -> [f32; 3] {
    let c: [f32; 3] = std::array::from_fn(|i| 0.5 * (hi[i] + lo[i]));
    let v: [f32; 3] = std::array::from_fn(|i| h[i] - c[i]);
    let m = (0..3)
        .map(|i| (v[i] / (0.5 * (hi[i] - lo[i]) + 1e-6)).abs())
        .fold(0.0f32, f32::max);
    if m > 1.0 {
        std::array::from_fn(|i| c[i] + v[i] / m)
    } else {
        h
    }
}

/// The current frame at the pixel's centre from its 3×3 samples (row by row), each shown at
/// its pixel's centre minus `jitter` (pixels), weighted by exp(−k d²).
pub fn reconstruct(n: &[[f32; 3]; 9], jitter: [f32; 2], k: f32) -> [f32; 3] {
    let mut sum = [0.0f32; 3];
    let mut wsum = 0.0;
    for (i, c) in n.iter().enumerate() {
        let dx = (i % 3) as f32 - 1.0 - jitter[0];
        let dy = (i / 3) as f32 - 1.0 - jitter[1];
        let w = (-k * (dx * dx + dy * dy)).exp();
        for j in 0..3 {
            sum[j] += c[j] * w;
        }
        wsum += w;
    }
    sum.map(|v| v / wsum)
}

/// The resolve of one pixel in the weighted YCoCg space: `n` the 3×3 neighbourhood (row by
/// row, `n[4]` the pixel), `h` the reprojected history, `alpha` the current frame's weight,
/// `gamma` the variance clip width (σ), `c` the current frame at the centre ([`reconstruct`]).
pub fn resolve(n: &[[f32; 3]; 9], h: [f32; 3], alpha: f32, gamma: f32, c: [f32; 3]) -> [f32; 3] {
    let mut m1 = [0.0f32; 3];
    let mut m2 = [0.0f32; 3];
    let mut lo = n[0];
    let mut hi = n[0];
    for c in n {
        for i in 0..3 {
            m1[i] += c[i];
            m2[i] += c[i] * c[i];
            lo[i] = lo[i].min(c[i]);
            hi[i] = hi[i].max(c[i]);
        }
    }
    let mean = m1.map(|v| v / 9.0);
    let sigma: [f32; 3] =
        std::array::from_fn(|i| (m2[i] / 9.0 - mean[i] * mean[i]).max(0.0).sqrt());
    let blo: [f32; 3] = std::array::from_fn(|i| lo[i].max(mean[i] - gamma * sigma[i]));
    let bhi: [f32; 3] = std::array::from_fn(|i| hi[i].min(mean[i] + gamma * sigma[i]));
    let hc = clip_to_box(h, blo, bhi);
    std::array::from_fn(|i| hc[i] + (c[i] - hc[i]) * alpha)
}

/// A linear RGB image, row by row.
pub struct Image {
    pub width: u32,
    pub height: u32,
    pub rgb: Vec<[f32; 3]>,
}

impl Image {
    /// The pixel at (x, y), clamped to the edge.
    pub fn at(&self, x: i32, y: i32) -> [f32; 3] {
        let x = x.clamp(0, self.width as i32 - 1) as usize;
        let y = y.clamp(0, self.height as i32 - 1) as usize;
        self.rgb[y * self.width as usize + x]
    }
}

/// The current frame's weight `alpha` raised where the particles cover `coverage` of the
/// pixel, by the reactive mask's `strength` (`taa.wgsl`, after the disocclusion test); the
/// water's coverage and `water_reactive` go through it once more after that.
pub fn reactive_alpha(alpha: f32, coverage: f32, strength: f32) -> f32 {
    let r = (coverage * strength).clamp(0.0, 1.0);
    alpha + (1.0 - alpha) * r
}

/// The most [`motion_alpha`] raises the current frame's weight to (`taa.wgsl`).
pub const MOTION_WEIGHT_MAX: f32 = 0.6;

/// The current frame's weight `alpha` (after the reactive masks) raised with the pixel's
/// speed (pixels a frame): at least `blend + response · speed`, up to [`MOTION_WEIGHT_MAX`].
pub fn motion_alpha(alpha: f32, blend: f32, response: f32, speed_px: f32) -> f32 {
    alpha.max((blend + response * speed_px).min(MOTION_WEIGHT_MAX))
}

/// The resolve of pixel (x, y) with the history read at the same pixel (no motion, no
/// disocclusion): linear HDR in and out, exposure `e`, this frame's `jitter` and the
/// reconstruction's falloff `k`.
pub fn resolve_still(
    current: &Image,
    history: &Image,
    (x, y): (i32, i32),
    (alpha, gamma, e): (f32, f32, f32),
    (jitter, k): ([f32; 2], f32),
) -> [f32; 3] {
    let n: [[f32; 3]; 9] = std::array::from_fn(|j| {
        let (dx, dy) = (j as i32 % 3 - 1, j as i32 / 3 - 1);
        rgb_to_ycocg(to_weighted(current.at(x + dx, y + dy), e))
    });
    let h = rgb_to_ycocg(to_weighted(history.at(x, y), e));
    let c = reconstruct(&n, jitter, k);
    from_weighted(ycocg_to_rgb(resolve(&n, h, alpha, gamma, c)), e)
}

/// The sharpening of pixel (x, y) of the resolved image: an unsharp mask of strength `s` over
/// the 4 neighbours in the weighted space, clamped to their range.
pub fn sharpen(img: &Image, (x, y): (i32, i32), s: f32, e: f32) -> [f32; 3] {
    let w = |dx, dy| to_weighted(img.at(x + dx, y + dy), e);
    let (c, a, b, d, f) = (w(0, 0), w(-1, 0), w(1, 0), w(0, -1), w(0, 1));
    let out: [f32; 3] = std::array::from_fn(|i| {
        let lo = c[i].min(a[i]).min(b[i]).min(d[i]).min(f[i]);
        let hi = c[i].max(a[i]).max(b[i]).max(d[i]).max(f[i]);
        let blur = (a[i] + b[i] + d[i] + f[i]) * 0.25;
        (c[i] + s * (c[i] - blur)).clamp(lo, hi)
    });
    from_weighted(out, e)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_weighting_and_ycocg_are_reversible() {
        for c in [
            [0.0, 0.0, 0.0],
            [1.0, 0.5, 0.25],
            [50.0, 40.0, 10.0],
            [0.01, 2.0, 0.3],
        ] {
            let back = from_weighted(to_weighted(c, 0.7), 0.7);
            let y = ycocg_to_rgb(rgb_to_ycocg(c));
            for i in 0..3 {
                assert!(
                    (back[i] - c[i]).abs() <= 1e-4 * (1.0 + c[i]),
                    "{c:?} {back:?}"
                );
                assert!((y[i] - c[i]).abs() <= 1e-5 * (1.0 + c[i]), "{c:?} {y:?}");
            }
        }
    }

    /// A history far outside the neighbourhood is pulled to the box; one inside is kept.
    #[test]
    fn the_history_is_clipped_to_the_neighbourhood() {
        let n = [[0.5, 0.0, 0.0]; 9];
        let r = resolve(&n, [0.9, 0.1, 0.0], 0.1, 1.0, n[4]);
        assert!((r[0] - 0.5).abs() < 1e-4 && r[1].abs() < 1e-4, "{r:?}");
        let mut n2 = [[0.4, 0.0, 0.0]; 9];
        n2[0] = [0.6, 0.0, 0.0];
        n2[8] = [0.2, 0.0, 0.0];
        let r = resolve(&n2, [0.41, 0.0, 0.0], 0.1, 1.0, n2[4]);
        assert!((r[0] - (0.41 * 0.9 + 0.4 * 0.1)).abs() < 1e-5, "{r:?}");
    }
}
