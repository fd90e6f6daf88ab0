//! The swash's CPU side: the shoreline's phase carried up the beach ([`shoreline`], once per
//! field) and the CPU twins of `level.wgsl` ([`level`], [`wetness`], [`foam`]).

use crate::water::shore::smoothstep;
use seafrost_ocean::shore::ShoreWaves;

/// Fraction of the period that the uprush takes (`UPRUSH` in level.wgsl).
pub const UPRUSH: f32 = 0.3;
/// Depths (m) of the water cells whose swell is carried up the beach: where it breaks.
pub const SOURCE_DEPTHS: (f32, f32) = (0.4, 1.5);

/// `swash_level`: the sheet's edge at progress `q` over the run-up height.
pub fn level(q: f32) -> f32 {
    if q < UPRUSH {
        (0.5 * std::f32::consts::PI * (q / UPRUSH).clamp(0.0, 1.0)).sin()
    } else {
        let b = (1.0 - q) / (1.0 - UPRUSH);
        b * b
    }
}

/// `swash_inside`: 1 inside the run-up, fading over its top 15 % and below the sea.
pub fn inside(l: f32) -> f32 {
    (1.0 - smoothstep(0.85, 1.0, l)) * smoothstep(-0.3, 0.0, l)
}

/// `swash_wetness`: how wet a point at level `l` is at progress `q`.
pub fn wetness(l: f32, q: f32, dry: f32, damp: f32) -> f32 {
    let lc = l.clamp(0.0, 1.0);
    let q_in = UPRUSH * lc.asin() / (0.5 * std::f32::consts::PI);
    let q_out = 1.0 - (1.0 - UPRUSH) * lc.sqrt();
    let covered = q >= q_in && q <= q_out;
    let since = if q < q_in { q + 1.0 - q_out } else { q - q_out };
    let w = if covered {
        1.0
    } else {
        (-since / dry.max(1e-3)).exp().max(damp)
    };
    w * inside(l)
}

/// `swash_foam`: the foam at level `l` at progress `q`.
pub fn foam(l: f32, q: f32) -> f32 {
    let behind = level(q) - l;
    let band = smoothstep(0.0, 0.02, behind) * (1.0 - smoothstep(0.03, 0.14, behind));
    let strength = if q < UPRUSH {
        1.0
    } else {
        1.0 + (0.35 - 1.0) * (q - UPRUSH) / (1.0 - UPRUSH)
    };
    band * strength * inside(l)
}

/// The swell's complex amplitude where it breaks, carried up onto the beach: for every cell of
/// `waves`' grid within `reach` cells (4-neighbour steps) of a water cell between
/// [`SOURCE_DEPTHS`], `[Re A, Im A, 0, 1]` of the nearest such cell (the first reached,
/// breadth first); `[0; 4]` elsewhere. Cells deeper than the sources are left out (the swash
/// is on the beach). The shader reads the phase of `A e^{−iωt}` there as the swash's cycle.
pub fn shoreline(waves: &ShoreWaves, reach: usize) -> Vec<[f32; 4]> {
    let (nx, nz) = (waves.nx, waves.nz);
    let (t0, _) = waves.texels();
    let mut out = vec![[0.0f32; 4]; nx * nz];
    let mut dist = vec![usize::MAX; nx * nz];
    let mut queue = std::collections::VecDeque::new();
    for (c, t) in t0.iter().enumerate() {
        let d = t[3];
        if d >= SOURCE_DEPTHS.0 && d <= SOURCE_DEPTHS.1 && (t[0] != 0.0 || t[1] != 0.0) {
            out[c] = [t[0], t[1], 0.0, 1.0];
            dist[c] = 0;
            queue.push_back(c);
        }
    }
    // (then smoothed, below)
    while let Some(c) = queue.pop_front() {
        if dist[c] >= reach {
            continue;
        }
        let (i, j) = (c % nx, c / nx);
        let mut next = [None; 4];
        if i > 0 {
            next[0] = Some(c - 1);
        }
        if i + 1 < nx {
            next[1] = Some(c + 1);
        }
        if j > 0 {
            next[2] = Some(c - nx);
        }
        if j + 1 < nz {
            next[3] = Some(c + nx);
        }
        for n in next.into_iter().flatten() {
            // toward the beach only: shallower than the sources, or land
            if dist[n] == usize::MAX && t0[n][3] < SOURCE_DEPTHS.0 {
                dist[n] = dist[c] + 1;
                out[n] = out[c];
                queue.push_back(n);
            }
        }
    }
    // Neighbouring stretches of beach reached from different breaking cells differ in
    // phase: a box blur of A over the valid cells (radius 3, twice) softens the steps.
    for _ in 0..2 {
        out = blur(&out, nx, nz, 3);
    }
    out
}

/// `texels`' `[Re A, Im A]` averaged over the valid cells (w = 1) within `r` cells along x,
/// then along z; invalid cells stay 0.
fn blur(texels: &[[f32; 4]], nx: usize, nz: usize, r: usize) -> Vec<[f32; 4]> {
    let pass = |src: &[[f32; 4]], along_x: bool| {
        let mut dst = src.to_vec();
        for j in 0..nz {
            for i in 0..nx {
                let c = i + j * nx;
                if src[c][3] == 0.0 {
                    continue;
                }
                let (mut re, mut im, mut n) = (0.0, 0.0, 0.0);
                let (k, len) = if along_x { (i, nx) } else { (j, nz) };
                for m in k.saturating_sub(r)..(k + r + 1).min(len) {
                    let e = if along_x { m + j * nx } else { i + m * nx };
                    if src[e][3] > 0.0 {
                        re += src[e][0];
                        im += src[e][1];
                        n += 1.0;
                    }
                }
                dst[c][0] = re / n;
                dst[c][1] = im / n;
            }
        }
        dst
    };
    let x = pass(texels, true);
    pass(&x, false)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The cycle: the edge rises to the top in the uprush and falls back; a point is covered
    /// (wetness 1) while the edge is above it and dries after; the top of the run-up is dry;
    /// the foam rides just behind the edge.
    #[test]
    fn the_cycle() {
        assert_eq!(level(0.0), 0.0);
        assert!((level(UPRUSH) - 1.0).abs() < 1e-6);
        assert!(level(0.65) < level(0.5) && level(0.99) < 0.01);
        for i in 0..100 {
            let q = i as f32 / 100.0;
            for l in [0.1f32, 0.4, 0.7] {
                let w = wetness(l, q, 0.5, 0.3);
                if level(q) > l + 1e-3 {
                    assert!(w >= 0.99 * (1.0 - smoothstep(0.85, 1.0, l)), "{l} {q} {w}");
                } else {
                    assert!(w < 1.0 && w >= 0.3 * inside(l) - 1e-6, "{l} {q} {w}");
                }
            }
            assert_eq!(wetness(1.2, q, 0.5, 0.3), 0.0);
        }
        // drying: just after the backwash left it, wetter than later
        assert!(wetness(0.5, 0.62, 0.5, 0.0) > wetness(0.5, 0.9, 0.5, 0.0));
        // foam behind the edge, not ahead of it
        let q = 0.2;
        let e = level(q);
        assert!(foam(e - 0.05, q) > 0.5 && foam(e + 0.02, q) == 0.0);
    }
}
