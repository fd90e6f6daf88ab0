//! Scope counts as small RGBA8 pictures for a viewer (CPU, no GPU and no UI dependency).
//!
//! Counts span several orders of magnitude (a sky fills thousands of pixels into a few bins, a
//! highlight a handful), so intensities are log-scaled: `t = ln(1 + n) / ln(1 + max)` with
//! `max` the largest count of that scope. A bin holding the maximum is at full brightness, an
//! empty one is black (graticule lines aside).

use super::cpu::cb_cr;
use super::{LEVELS, LUMA_BINS, PARADE_COLUMNS, ScopeCounts, VECTOR_SIZE};

/// A picture: `width × height` RGBA8, row-major, top row first, opaque.
#[derive(Clone, Debug, PartialEq)]
pub struct ScopeImage {
    pub width: u32,
    pub height: u32,
    pub rgba: Vec<u8>,
}

impl ScopeImage {
    fn black(width: usize, height: usize) -> ScopeImage {
        let mut rgba = vec![0u8; width * height * 4];
        for a in rgba.iter_mut().skip(3).step_by(4) {
            *a = 255;
        }
        ScopeImage {
            width: width as u32,
            height: height as u32,
            rgba,
        }
    }

    /// The RGBA of pixel (x, y); `None` outside.
    pub fn pixel(&self, x: u32, y: u32) -> Option<[u8; 4]> {
        if x >= self.width || y >= self.height {
            return None;
        }
        let i = (y as usize * self.width as usize + x as usize) * 4;
        self.rgba.get(i..i + 4).map(|p| [p[0], p[1], p[2], p[3]])
    }

    /// Add `rgb` (0..=1) times `t` to pixel (x, y), saturating; outside is ignored.
    fn add(&mut self, x: i64, y: i64, rgb: [f32; 3], t: f32) {
        if x < 0 || y < 0 || x >= self.width as i64 || y >= self.height as i64 {
            return;
        }
        let i = (y as usize * self.width as usize + x as usize) * 4;
        for (out, c) in self.rgba[i..i + 3].iter_mut().zip(rgb) {
            *out = (*out as f32 + c * t * 255.0).round().min(255.0) as u8;
        }
    }
}

/// The three pictures of [`scope_images`].
#[derive(Clone, Debug, PartialEq)]
pub struct ScopeImages {
    /// `LUMA_BINS × HISTOGRAM_HEIGHT`: one column per bin (black on the left), a bar from
    /// the bottom whose height is the log-scaled count.
    pub luma: ScopeImage,
    /// `3 · PARADE_COLUMNS × LEVELS`: red, green and blue side by side, each with image
    /// columns left to right and level 255 on the top row.
    pub parade: ScopeImage,
    /// `VECTOR_SIZE × VECTOR_SIZE`: Cb to the right, Cr up; a faint circle at |C| = 0.5, the
    /// axes, and boxes at the six 75 % colour-bar targets under the trace.
    pub vectorscope: ScopeImage,
}

/// Height of the luma histogram picture in pixels.
pub const HISTOGRAM_HEIGHT: usize = 128;

/// Trace colours of the parade's channels (blue lightened, as scopes do, to read on black).
const PARADE_COLOURS: [[f32; 3]; 3] = [[1.0, 0.25, 0.25], [0.25, 1.0, 0.25], [0.4, 0.55, 1.0]];
/// Graticule brightness.
const GRATICULE: f32 = 0.18;

/// `ln(1 + n) / ln(1 + max)` for every count (all 0 when `max` is 0).
fn log_scale(counts: &[u32]) -> impl Fn(u32) -> f32 {
    let max = counts.iter().copied().max().unwrap_or(0);
    let den = (max as f32).ln_1p();
    move |n| {
        if max == 0 {
            0.0
        } else {
            ((n as f32).ln_1p() / den).min(1.0)
        }
    }
}

/// Counts to pictures (see [`ScopeImages`] for each layout). Counts of the wrong length are
/// read as far as they go (missing bins are empty), never a panic.
pub fn scope_images(counts: &ScopeCounts) -> ScopeImages {
    ScopeImages {
        luma: luma_image(&counts.luma),
        parade: parade_image(&counts.parade),
        vectorscope: vector_image(&counts.vectorscope),
    }
}

fn luma_image(luma: &[u32]) -> ScopeImage {
    let mut img = ScopeImage::black(LUMA_BINS, HISTOGRAM_HEIGHT);
    let t = log_scale(luma);
    for (x, &n) in luma.iter().take(LUMA_BINS).enumerate() {
        if n == 0 {
            continue;
        }
        // At least one pixel tall for any non-empty bin.
        let bar = ((t(n) * HISTOGRAM_HEIGHT as f32).round() as usize).clamp(1, HISTOGRAM_HEIGHT);
        for y in HISTOGRAM_HEIGHT - bar..HISTOGRAM_HEIGHT {
            img.add(x as i64, y as i64, [0.9, 0.9, 0.9], 1.0);
        }
    }
    img
}

fn parade_image(parade: &[u32]) -> ScopeImage {
    let mut img = ScopeImage::black(3 * PARADE_COLUMNS, LEVELS);
    let t = log_scale(parade);
    for (channel, colour) in PARADE_COLOURS.into_iter().enumerate() {
        for level in 0..LEVELS {
            for col in 0..PARADE_COLUMNS {
                let i = ScopeCounts::parade_index(channel, col, level);
                let n = parade.get(i).copied().unwrap_or(0);
                if n > 0 {
                    let x = (channel * PARADE_COLUMNS + col) as i64;
                    let y = (LEVELS - 1 - level) as i64;
                    img.add(x, y, colour, t(n));
                }
            }
        }
    }
    img
}

/// The grid cell (column, row) of a (Cb, Cr) in [−0.5, 0.5], as a float position.
fn cell_of(cb: f32, cr: f32) -> (f32, f32) {
    let s = VECTOR_SIZE as f32;
    ((cb + 0.5) * s, (0.5 - cr) * s)
}

fn vector_image(vector: &[u32]) -> ScopeImage {
    let n = VECTOR_SIZE;
    let mut img = ScopeImage::black(n, n);
    let grey = [1.0, 1.0, 1.0];
    // Axes and the circle |(Cb, Cr)| = 0.5 (the reach of the primaries' Cr or Cb).
    let c = n as f32 / 2.0;
    for i in 0..n as i64 {
        if i % 2 == 0 {
            img.add(i, n as i64 / 2, grey, GRATICULE * 0.5);
            img.add(n as i64 / 2, i, grey, GRATICULE * 0.5);
        }
    }
    let steps = 8 * n;
    for k in 0..steps {
        let a = k as f32 / steps as f32 * std::f32::consts::TAU;
        let (x, y) = (c + (c - 0.5) * a.cos(), c + (c - 0.5) * a.sin());
        img.add(x.floor() as i64, y.floor() as i64, grey, GRATICULE / 8.0);
    }
    // 75 % colour bars: R, Yl, G, Cy, B, Mg at 0.75 of full code, a small box each.
    for rgb in [
        [0.75, 0.0, 0.0],
        [0.75, 0.75, 0.0],
        [0.0, 0.75, 0.0],
        [0.0, 0.75, 0.75],
        [0.0, 0.0, 0.75],
        [0.75, 0.0, 0.75],
    ] {
        let (cb, cr) = cb_cr(rgb);
        let (x, y) = cell_of(cb, cr);
        let (x, y) = (x.floor() as i64, y.floor() as i64);
        let tint = rgb.map(|v| 0.35 + v);
        for d in -3..=3i64 {
            for (px, py) in [
                (x + d, y - 3),
                (x + d, y + 3),
                (x - 3, y + d),
                (x + 3, y + d),
            ] {
                img.add(px, py, tint, GRATICULE * 1.5);
            }
        }
    }
    let t = log_scale(vector);
    for row in 0..n {
        for col in 0..n {
            let count = vector.get(row * n + col).copied().unwrap_or(0);
            if count > 0 {
                img.add(col as i64, row as i64, [0.75, 1.0, 0.75], t(count));
            }
        }
    }
    img
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_bright_full_bins_and_black_empty_ones() {
        let mut c = ScopeCounts::zero();
        c.luma[10] = 1000;
        c.luma[200] = 1;
        c.parade[ScopeCounts::parade_index(2, 5, 250)] = 77;
        c.vectorscope[40 * VECTOR_SIZE + 90] = 5;
        let im = scope_images(&c);
        assert_eq!(
            (im.luma.width, im.luma.height),
            (LUMA_BINS as u32, HISTOGRAM_HEIGHT as u32)
        );
        assert_eq!(
            (im.parade.width, im.parade.height),
            (3 * PARADE_COLUMNS as u32, LEVELS as u32)
        );
        let v = VECTOR_SIZE as u32;
        assert_eq!((im.vectorscope.width, im.vectorscope.height), (v, v));
        for i in [&im.luma, &im.parade, &im.vectorscope] {
            assert_eq!(i.rgba.len(), (i.width * i.height * 4) as usize);
            assert!(i.rgba.iter().skip(3).step_by(4).all(|&a| a == 255));
        }
        let bright = |p: Option<[u8; 4]>| p.is_some_and(|p| p[..3].iter().any(|&v| v >= 220));
        let black = |p: Option<[u8; 4]>| p.is_some_and(|p| p[..3] == [0, 0, 0]);
        // The full luma bin is a bar to the top; the 1-count bin is short; empty bins black.
        assert!(bright(im.luma.pixel(10, 0)));
        assert!(bright(im.luma.pixel(200, HISTOGRAM_HEIGHT as u32 - 1)));
        assert!(black(im.luma.pixel(200, 0)));
        assert!(black(im.luma.pixel(11, HISTOGRAM_HEIGHT as u32 - 1)));
        // Blue's column 5 at level 250: third panel, row 255 − 250.
        let x = 2 * PARADE_COLUMNS as u32 + 5;
        assert!(bright(im.parade.pixel(x, 5)));
        assert!(black(im.parade.pixel(x, 6)));
        assert!(black(im.parade.pixel(5, 5)));
        assert!(bright(im.vectorscope.pixel(90, 40)));
        // A corner: outside the circle, off the axes, no target there.
        assert!(black(im.vectorscope.pixel(1, 1)));
    }

    #[test]
    fn empty_and_short_counts_do_not_panic() {
        let im = scope_images(&ScopeCounts::zero());
        assert!(im.parade.rgba.chunks(4).all(|p| p[..3] == [0, 0, 0]));
        let short = ScopeCounts {
            luma: vec![3; 5],
            parade: vec![],
            vectorscope: vec![1],
        };
        let im = scope_images(&short);
        assert_eq!(im.parade.width, 3 * PARADE_COLUMNS as u32);
    }

    #[test]
    fn colour_bar_targets_sit_where_rec709_puts_them() {
        // 75 % red: Cb = −0.0859, Cr = 0.375.
        let (cb, cr) = cb_cr([0.75, 0.0, 0.0]);
        assert!((cb + 0.085_93).abs() < 1e-4 && (cr - 0.375).abs() < 1e-4);
        let (x, y) = cell_of(cb, cr);
        assert!((x - 53.0).abs() < 0.1 && (y - 16.0).abs() < 0.1);
    }
}
