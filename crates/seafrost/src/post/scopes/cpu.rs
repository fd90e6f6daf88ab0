//! The CPU twin of `scopes.wgsl`: the same bins from the same integer arithmetic.
//!
//! Every bin is computed from the 8-bit code values (0..=255) with integers only, so the GPU
//! (which reads each texel as a float `v / 255` and turns it back into its code with
//! `round(v * 255)`, exact for every code) and this file agree to the count. The rules:
//!
//! * **Luma** `Y' = 0.2126 R' + 0.7152 G' + 0.0722 B'` (Rec. 709, on the encoded values).
//!   With `n = 2126 R + 7152 G + 722 B` (codes; the weights sum to exactly 10000),
//!   `bin = (n + 5000) / 10000` (integer division): `Y' · 255` rounded half up, so the bin is
//!   luma as an 8-bit code value and a grey of code `v` lands in bin `v`.
//! * **Parade**: the level of a channel is its code; pixel column `x` of an image `width` wide
//!   goes to bucket `x · PARADE_COLUMNS / width` (integer division, floor).
//! * **Vectorscope** (Rec. 709 colour differences): `Cb = (B' − Y') / 1.8556`,
//!   `Cr = (R' − Y') / 1.5748`, each in [−0.5, 0.5]. A cell is `floor((C + 0.5) · VECTOR_SIZE)`,
//!   clamped to `VECTOR_SIZE − 1` (only C = +0.5 exactly, pure blue's Cb or pure red's Cr, is
//!   clamped). In integers: `Cb + 0.5 = (2 (10000 B − n) + 18556 · 255) / (2 · 18556 · 255)`,
//!   likewise Cr with 15748. Columns run with Cb (left = −0.5), rows with −Cr (row 0 = +0.5,
//!   red up, as a vectorscope is drawn).

use super::{LEVELS, LUMA_BINS, PARADE_COLUMNS, ScopeCounts, VECTOR_SIZE};

/// Rec. 709 luma weights, in units of 1/10000 (they sum to 10000).
pub const LUMA_WEIGHTS: [u32; 3] = [2126, 7152, 722];
/// `2 (1 − Kb)` and `2 (1 − Kr)` of Rec. 709, in units of 1/10000: Cb and Cr divide by them.
const CB_SCALE: u32 = 18556;
const CR_SCALE: u32 = 15748;

/// `n = 2126 R + 7152 G + 722 B`: luma times 10000 · 255.
fn luma_x10000(r: u8, g: u8, b: u8) -> u32 {
    LUMA_WEIGHTS[0] * r as u32 + LUMA_WEIGHTS[1] * g as u32 + LUMA_WEIGHTS[2] * b as u32
}

/// The luma histogram bin of one pixel: `Y' · 255` rounded half up (0..=255).
pub fn luma_bin(r: u8, g: u8, b: u8) -> usize {
    ((luma_x10000(r, g, b) + 5000) / 10000) as usize
}

/// The parade bucket of pixel column `x` in an image `width` wide (`width > 0`, `x < width`).
pub fn parade_column(x: u32, width: u32) -> usize {
    (x as u64 * PARADE_COLUMNS as u64 / width.max(1) as u64) as usize
}

/// `floor((c + 0.5) · VECTOR_SIZE)` for a colour difference `c = d / (scale · 255)`, where
/// `d = 10000 · code − n` (so |d| ≤ scale · 255 / 2), clamped to the grid.
fn vector_bucket(d: i32, scale: u32) -> usize {
    let den = 2 * scale as i64 * 255;
    let num = 2 * d as i64 + scale as i64 * 255;
    ((num * VECTOR_SIZE as i64 / den).clamp(0, VECTOR_SIZE as i64 - 1)) as usize
}

/// The vectorscope cell of one pixel: (column from Cb, row from −Cr).
pub fn vector_cell(r: u8, g: u8, b: u8) -> (usize, usize) {
    let n = luma_x10000(r, g, b) as i32;
    let col = vector_bucket(10000 * b as i32 - n, CB_SCALE);
    let up = vector_bucket(10000 * r as i32 - n, CR_SCALE);
    (col, VECTOR_SIZE - 1 - up)
}

/// Rec. 709 (Cb, Cr) of encoded R'G'B' in [0, 1], in floating point (for drawing targets).
pub fn cb_cr(rgb: [f32; 3]) -> (f32, f32) {
    let w = LUMA_WEIGHTS.map(|k| k as f32 / 10000.0);
    let y = w[0] * rgb[0] + w[1] * rgb[1] + w[2] * rgb[2];
    (
        (rgb[2] - y) / (CB_SCALE as f32 / 10000.0),
        (rgb[0] - y) / (CR_SCALE as f32 / 10000.0),
    )
}

/// The three scopes of an 8-bit RGBA image (row-major, top row first, 4 bytes a pixel; alpha
/// is ignored): the CPU twin of [`super::Scopes`].
///
/// Never panics: a zero width or height gives empty counts; a buffer shorter than
/// `width · height · 4` bytes counts the whole pixels it holds, and bytes beyond the image are
/// ignored.
pub fn cpu_scopes(rgba8: &[u8], width: u32, height: u32) -> ScopeCounts {
    let mut out = ScopeCounts::zero();
    if width == 0 || height == 0 {
        return out;
    }
    let pixels = width as usize * height as usize;
    for (i, p) in rgba8.chunks_exact(4).take(pixels).enumerate() {
        let (r, g, b) = (p[0], p[1], p[2]);
        let x = (i % width as usize) as u32;
        out.luma[luma_bin(r, g, b)] += 1;
        let col = parade_column(x, width);
        for (channel, level) in [r, g, b].into_iter().enumerate() {
            out.parade[ScopeCounts::parade_index(channel, col, level as usize)] += 1;
        }
        let (u, v) = vector_cell(r, g, b);
        out.vectorscope[v * VECTOR_SIZE + u] += 1;
    }
    debug_assert_eq!(out.luma.len(), LUMA_BINS);
    debug_assert_eq!(out.parade.len(), 3 * PARADE_COLUMNS * LEVELS);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn greys_land_in_their_own_luma_bin() {
        for v in 0..=255u8 {
            assert_eq!(luma_bin(v, v, v), v as usize);
            // A grey has no colour: the centre of the vectorscope.
            assert_eq!(vector_cell(v, v, v), (VECTOR_SIZE / 2, VECTOR_SIZE / 2 - 1));
        }
    }

    #[test]
    fn primaries_follow_rec709() {
        // Y' of the primaries: 0.2126, 0.7152, 0.0722, rounded to codes.
        assert_eq!(luma_bin(255, 0, 0), 54);
        assert_eq!(luma_bin(0, 255, 0), 182);
        assert_eq!(luma_bin(0, 0, 255), 18);
        // Red: Cb = −0.2126/1.8556 = −0.1146, Cr = +0.5 (the top row).
        assert_eq!(vector_cell(255, 0, 0), (49, 0));
        // Blue: Cb = +0.5 (the right column), Cr = −0.0722/1.5748 = −0.0458.
        assert_eq!(vector_cell(0, 0, 255), (127, 69));
        let (cb, cr) = cb_cr([1.0, 0.0, 0.0]);
        assert!((cb + 0.114_57).abs() < 1e-4 && (cr - 0.5).abs() < 1e-6);
    }

    #[test]
    fn every_cell_stays_in_the_grid() {
        for r in (0..=255u8).step_by(5) {
            for g in (0..=255u8).step_by(5) {
                for b in (0..=255u8).step_by(5) {
                    let (u, v) = vector_cell(r, g, b);
                    assert!(u < VECTOR_SIZE && v < VECTOR_SIZE);
                    assert!(luma_bin(r, g, b) < LUMA_BINS);
                }
            }
        }
        assert_eq!(parade_column(0, 1), 0);
        assert_eq!(parade_column(316, 317), PARADE_COLUMNS - 1);
    }

    #[test]
    fn bad_sizes_do_not_panic() {
        assert_eq!(cpu_scopes(&[1, 2, 3, 4], 0, 5).total(), 0);
        // Two pixels of a 2×2 image: only those are counted.
        assert_eq!(cpu_scopes(&[9; 9], 2, 2).total(), 2);
    }
}
