//! The rollers' CPU side: the breaking crests of the shore's swell found each frame
//! ([`Crests::segments`]), and the CPU twin of the roller's cross-section ([`section`], the
//! GPU's is `roller_section` in `profile.wgsl`).
//!
//! **Finding the crests.** The swell is `Re(A(x) e^{−iωt})` with the complex amplitude
//! `A = a e^{iφ}` stored per texel. Its crests are where the phase `φ − ωt` is a whole turn:
//! the zero line of `g = Im(A e^{−iωt})` on the side where `h = Re(A e^{−iωt}) > 0`. The
//! zero line is traced by marching squares over the cells where the swell breaks (found once,
//! [`Crests::new`]): on each cell edge whose corners' `g` differ in sign, the crossing is
//! interpolated linearly from the corner with the lower index, so the two cells that share an
//! edge find the same point, bit for bit, and the segments join. Along an edge the shader's
//! bilinear filter is this same linear interpolation, so at a segment's ends the GPU's swell
//! has its crest (`g = 0`) exactly where the CPU put it.

use crate::water::shore::smoothstep;
use seafrost_ocean::shore::ShoreWaves;

/// The swell's breaking crests over the cells where it breaks.
#[derive(Clone, Debug)]
pub struct Crests {
    nx: usize,
    origin: [f32; 2],
    dx: f32,
    /// Index (`i + j·nx`) of each breaking cell's corner (0, 0).
    cells: Vec<u32>,
    /// Re A, Im A and breaking of every texel.
    texels: Vec<[f32; 3]>,
    /// The largest |A| at a corner of a breaking cell, m.
    max_amplitude: f32,
}

/// Cells whose corners all break less than this are left out.
pub const MIN_BREAKING: f32 = 0.01;

impl Crests {
    /// The cells of `waves` where some corner breaks by more than [`MIN_BREAKING`] and every
    /// corner is water.
    pub fn new(waves: &ShoreWaves) -> Crests {
        let (t0, t1) = waves.texels();
        let (nx, nz) = (waves.nx, waves.nz);
        let texels: Vec<[f32; 3]> = t0
            .iter()
            .zip(&t1)
            .map(|(a, b)| [a[0], a[1], b[3]])
            .collect();
        let mut cells = Vec::new();
        for j in 0..nz.saturating_sub(1) {
            for i in 0..nx.saturating_sub(1) {
                let c = [
                    i + j * nx,
                    i + 1 + j * nx,
                    i + (j + 1) * nx,
                    i + 1 + (j + 1) * nx,
                ];
                let breaks = c.iter().any(|&k| texels[k][2] > MIN_BREAKING);
                let wet = c.iter().all(|&k| t0[k][3] > 0.0);
                if breaks && wet {
                    cells.push((i + j * nx) as u32);
                }
            }
        }
        let corners = |&c: &u32| {
            let k = c as usize;
            [k, k + 1, k + nx, k + nx + 1]
        };
        let max_amplitude = cells
            .iter()
            .flat_map(corners)
            .map(|k| texels[k][0].hypot(texels[k][1]))
            .fold(0.0f32, f32::max);
        Crests {
            nx,
            origin: waves.origin,
            dx: waves.dx,
            cells,
            texels,
            max_amplitude,
        }
    }

    /// The largest local amplitude |A| of the swell where it breaks, m (the bilinear swell
    /// between texels is no larger).
    pub fn max_amplitude(&self) -> f32 {
        self.max_amplitude
    }

    /// Cells searched each frame.
    pub fn cells(&self) -> usize {
        self.cells.len()
    }

    /// The crest segments at the phase `(cos ωt, sin ωt)` (the shader's `Water::shore[1].xy`),
    /// each `[x0, z0, x1, z1]` in world metres, appended to `out` while those within `reach`
    /// m of `camera` (x, z) number fewer than `max`.
    pub fn segments(
        &self,
        (c, s): (f32, f32),
        camera: [f32; 2],
        reach: f32,
        max: usize,
        out: &mut Vec<[f32; 4]>,
    ) {
        let nx = self.nx;
        let g = |k: usize| {
            let t = self.texels[k];
            t[1] * c - t[0] * s
        };
        let h = |k: usize| {
            let t = self.texels[k];
            t[0] * c + t[1] * s
        };
        // the crossing on the edge from texel k0 to k1 (k0 < k1), if it is a crest
        let cross = |k0: usize, k1: usize| -> Option<[f32; 2]> {
            let (g0, g1) = (g(k0), g(k1));
            if (g0 > 0.0) == (g1 > 0.0) {
                return None;
            }
            let t = g0 / (g0 - g1);
            if h(k0) + t * (h(k1) - h(k0)) <= 0.0 {
                return None;
            }
            let (b0, b1) = (self.texels[k0][2], self.texels[k1][2]);
            if b0.max(b1) <= MIN_BREAKING {
                return None;
            }
            let at = |k: usize| {
                let (i, j) = (k % nx, k / nx);
                [
                    self.origin[0] + i as f32 * self.dx,
                    self.origin[1] + j as f32 * self.dx,
                ]
            };
            let (p0, p1) = (at(k0), at(k1));
            Some([p0[0] + t * (p1[0] - p0[0]), p0[1] + t * (p1[1] - p0[1])])
        };
        let reach2 = reach * reach;
        for &cell in &self.cells {
            if out.len() >= max {
                return;
            }
            let k = cell as usize;
            let (k00, k10, k01, k11) = (k, k + 1, k + nx, k + nx + 1);
            // bottom, right, top, left: around the cell
            let mut pts = [[0.0f32; 2]; 4];
            let mut n = 0;
            for (a, b) in [(k00, k10), (k10, k11), (k01, k11), (k00, k01)] {
                if let Some(p) = cross(a, b) {
                    pts[n] = p;
                    n += 1;
                }
            }
            // 2 crossings: one segment; 4 (a saddle): two, paired around the cell
            for pair in pts[..n - n % 2].chunks(2) {
                let (p, q) = (pair[0], pair[1]);
                let mid = [
                    0.5 * (p[0] + q[0]) - camera[0],
                    0.5 * (p[1] + q[1]) - camera[1],
                ];
                if mid[0] * mid[0] + mid[1] * mid[1] <= reach2 && out.len() < max {
                    out.push([p[0], p[1], q[0], q[1]]);
                }
            }
        }
    }
}

fn mix(a: f32, b: f32, t: f32) -> f32 {
    a * (1.0 - t) + b * t
}

/// How far any point of a roller's cross-section lies from its crest's surface point, at
/// most, for an amplitude up to `a` (m): [`section`]'s forward offset is at most lean·r and
/// its rise between −2r and r, with r ≤ size·a.
pub fn curl_reach(a: f32, size: f32, lean: f32) -> f32 {
    size * a.max(0.0) * (lean + 2.0)
}

/// The roller's cross-section at `s` ∈ [0, 1] (the GPU's `roller_section` in `profile.wgsl`,
/// where the shape is explained): the offset `[forward, up]` (m) from the crest's surface
/// point and the section's unit normal `[forward, up]`, for a crest of amplitude `a` (m)
/// breaking by `b` in water `depth` m deep.
pub fn section(s: f32, a: f32, b: f32, depth: f32, size: f32, lean: f32) -> [f32; 4] {
    use std::f32::consts::PI;
    let r = size * a.max(0.0) * smoothstep(0.0, 0.15, b) * smoothstep(0.05, 0.5, depth);
    let span = mix(1.2, 2.8, smoothstep(0.1, 0.9, b)) + 0.8;
    let th = -0.8 + s * span;
    let lift = 1.0 * r * (PI * s).sin();
    let x = lean * r * th.sin();
    let y = r * (th.cos() - 1.0) + lift;
    let dlift = 1.0 * r * PI * (PI * s).cos() / span;
    let tx = lean * r * th.cos();
    let ty = -r * th.sin() + dlift;
    let len = (tx * tx + ty * ty).sqrt();
    let n = if len > 1e-9 {
        [-ty / len, tx / len]
    } else {
        [0.0, 1.0]
    };
    [x, y, n[0], n[1]]
}

#[cfg(test)]
mod tests {
    use super::*;
    use seafrost_ocean::shore::{Bathymetry, Swell};

    /// [`curl_reach`] bounds every point of [`section`], over the settings' whole ranges.
    #[test]
    fn curl_reach_bounds_the_section() {
        let mut worst = 0.0f32;
        for size in [0.1, 1.0, 3.0] {
            for lean in [0.5, 1.6, 4.0] {
                for a in [0.0, 0.2, 1.0, 5.0] {
                    for b in [0.0, 0.1, 0.5, 1.0] {
                        for depth in [0.0, 0.3, 2.0] {
                            for i in 0..=64 {
                                let q = section(i as f32 / 64.0, a, b, depth, size, lean);
                                let d = q[0].hypot(q[1]);
                                let r = curl_reach(a, size, lean);
                                assert!(d <= r + 1e-5, "{d} > {r}");
                                if r > 0.0 {
                                    worst = worst.max(d / r);
                                }
                            }
                        }
                    }
                }
            }
        }
        // not loose either: the plunging lip reaches most of it
        assert!(worst > 0.7, "{worst}");
    }

    /// A swell from −x onto a 1:25 beach along z (land past x = 100 m).
    fn beach() -> ShoreWaves {
        let b = Bathymetry::from_fn((160, 40), 1.0, [-40.0, 0.0], |x, _| 0.04 * (100.0 - x));
        let swell = Swell {
            period: 7.0,
            direction: [1.0, 0.0],
            amplitude: 0.6,
            ..Default::default()
        };
        ShoreWaves::new(&b, &swell).unwrap()
    }

    fn phase(w: &ShoreWaves, t: f64) -> (f32, f32) {
        let wt = (w.omega * t).rem_euclid(std::f64::consts::TAU);
        (wt.cos() as f32, wt.sin() as f32)
    }

    /// The segments lie on the swell's crests where it breaks: at both ends the CPU's
    /// `ShoreWaves::sample` has its height at the local amplitude (the phase a whole turn),
    /// the segments run across the travel (along the beach), they join end to end, and the
    /// crest line moves toward the shore at the local phase speed, within 5 %.
    #[test]
    fn segments_are_breaking_crests_moving_ashore() {
        let w = beach();
        let crests = Crests::new(&w);
        assert!(crests.cells() > 100, "{} breaking cells", crests.cells());
        // one crest, tracked along the row z = 20 (where segments end on the cell edges)
        let mut track: Vec<f32> = Vec::new();
        for t in [0.0, 0.25, 0.5] {
            let mut segs = Vec::new();
            crests.segments(phase(&w, t), [60.0, 20.0], 1e4, usize::MAX, &mut segs);
            assert!(segs.len() >= 38, "t = {t}: {} segments", segs.len());
            let mut ends = std::collections::HashMap::new();
            for s in &segs {
                for p in [[s[0], s[1]], [s[2], s[3]]] {
                    let q = w.sample(p[0], p[1], t);
                    assert!(q.height > 0.0, "{p:?}: {q:?}");
                    assert!(q.breaking > 0.0, "{p:?}: not breaking");
                    *ends.entry((p[0].to_bits(), p[1].to_bits())).or_insert(0) += 1;
                }
                // across the travel: mostly along z
                assert!((s[3] - s[1]).abs() >= (s[2] - s[0]).abs() * 0.5, "{s:?}");
            }
            // on a straight beach the crest lines are chains: inner ends are shared
            let shared = ends.values().filter(|&&n| n == 2).count();
            assert!(shared * 10 >= ends.len() * 8, "{shared} of {}", ends.len());
            let on_row = segs
                .iter()
                .flat_map(|s| [[s[0], s[1]], [s[2], s[3]]])
                .filter(|p| p[1] == 20.0)
                .map(|p| p[0]);
            let prev = track.last().copied().unwrap_or(80.0);
            let x = on_row.min_by(|a, b| (a - prev).abs().total_cmp(&(b - prev).abs()));
            track.push(x.expect("a crest on the row"));
        }
        // at the phase speed ω/k(D) of the depth it is in (the crest is where φ − ωt is
        // constant, and ∇φ = k along x here)
        for i in 0..2 {
            let speed = (track[i + 1] - track[i]) / 0.25;
            let mid = 0.5 * (track[i] + track[i + 1]);
            let c = (w.omega / w.sample(mid, 20.0, 0.0).wavenumber as f64) as f32;
            eprintln!(
                "crest at x = {:.2} .. {:.2}: {speed:.3} m/s, ω/k {c:.3} m/s",
                track[i],
                track[i + 1]
            );
            assert!((speed / c - 1.0).abs() < 0.05, "{speed} m/s against {c}");
        }
    }

    /// The crest is where the height is the amplitude: at each end, the height is within
    /// 1 mm of |A| (bilinear) there.
    #[test]
    fn segment_ends_are_at_the_crest_height() {
        let w = beach();
        let crests = Crests::new(&w);
        let mut segs = Vec::new();
        let t = 2.3;
        crests.segments(phase(&w, t), [0.0; 2], 1e4, usize::MAX, &mut segs);
        let (t0, _) = w.texels();
        let amp = |x: f32, z: f32| {
            let f = [(x - w.origin[0]) / w.dx, (z - w.origin[1]) / w.dx];
            let i = (f[0].floor() as usize).min(w.nx - 2);
            let j = (f[1].floor() as usize).min(w.nz - 2);
            let (u, v) = (f[0] - i as f32, f[1] - j as f32);
            let at = |i: usize, j: usize| t0[i + j * w.nx];
            let mut re = 0.0;
            let mut im = 0.0;
            for (di, dj, wt) in [
                (0, 0, (1.0 - u) * (1.0 - v)),
                (1, 0, u * (1.0 - v)),
                (0, 1, (1.0 - u) * v),
                (1, 1, u * v),
            ] {
                re += at(i + di, j + dj)[0] * wt;
                im += at(i + di, j + dj)[1] * wt;
            }
            re.hypot(im)
        };
        let mut worst = 0.0f32;
        for s in &segs {
            for p in [[s[0], s[1]], [s[2], s[3]]] {
                let q = w.sample(p[0], p[1], t);
                worst = worst.max((q.height - amp(p[0], p[1])).abs());
            }
        }
        assert!(!segs.is_empty());
        assert!(worst < 1e-3, "height − |A| up to {worst} m");
    }

    /// The section starts under the crest's back, stands above the crest, and its tip falls
    /// in front; the curl grows with breaking; normals are unit length and point up on top.
    #[test]
    fn section_shape() {
        let (a, size, lean) = (0.8, 0.9, 1.5);
        let start = section(0.0, a, 1.0, 3.0, size, lean);
        let top = section(0.3, a, 1.0, 3.0, size, lean);
        let tip = section(1.0, a, 1.0, 3.0, size, lean);
        assert!(start[0] < 0.0 && start[1] < 0.0, "{start:?}");
        assert!(top[1] > 0.0 && top[3] > 0.9, "{top:?}");
        assert!(tip[0] > 0.0 && tip[1] < -0.5 * size * a, "{tip:?}");
        let weak = section(1.0, a, 0.2, 3.0, size, lean);
        assert!(weak[1].abs() < tip[1].abs());
        assert_eq!(section(0.5, a, 0.0, 3.0, size, lean)[..2], [0.0, 0.0]);
        assert_eq!(section(0.5, a, 1.0, 0.0, size, lean)[..2], [0.0, 0.0]);
        for i in 0..=20 {
            let q = section(i as f32 / 20.0, a, 0.7, 2.0, size, lean);
            assert!((q[2].hypot(q[3]) - 1.0).abs() < 1e-5);
        }
    }
}
