//! The vertical-derivative kernel: iWave's operator √(−∇²) (Fourier symbol |k|) as a radial
//! convolution over a disk of `radius` cells, so that it runs as a compute shader (the GPU
//! has no FFT here).
//!
//! Tessendorf ("Interactive Water Surfaces", Game Programming Gems 4, 2004) builds the taps
//! from the symbol's Hankel transform, G(r) = Σₙ qₙ² exp(−σqₙ²) J₀(qₙ r) / G₀, truncated at
//! P = 6 (13 × 13 taps). Measured against |k| (the design note in docs/INTERACTION.md), that
//! truncated kernel's symbol is far from it once its sum is made zero (a flat sea must feel
//! no force): S(κ)/κ is 0.15–0.46 over κ = 0.1–1 rad/cell at σ = 1, so short and long waves
//! travel at different fractions of their speed and the wake's angle is not Kelvin's. Here
//! the same taps (radially symmetric, over the disk r ≤ P) are instead *fitted*: their
//! weights minimise the squared error of the discrete symbol
//! `S(κ) = Σ w(i, j) cos(κₓ i + κ_z j)` against |κ| over the whole Brillouin zone (a lattice
//! of its triangle 0 ≤ κ_z ≤ κₓ ≤ π rad/cell), weighted 1 inside |κ| ≤ 1.4 rad/cell and 0.2
//! beyond, where the target rolls off gently ([`target`]), with S(0) = 0 enforced. Fitting the
//! zone's corners too keeps S ≥ 0 everywhere (a negative S is a growing mode: a fit over a
//! disk of directions alone left S = −90 in the corners; one toward a steeply rolled-off |κ|,
//! −0.2). The roll-off matters for the wake: where S/κ rises with κ, waves travel with a
//! group speed above half their phase speed and spread outside Kelvin's wedge (a fit to |κ|
//! itself overshot by 10 % at 1.5 rad/cell, and the wake measured 29°). For P = 6 (113 taps,
//! 20 weights) the symbol is within 4 % of |κ| for 0.6 ≤ |κ| ≤ 1.8 rad/cell (wavelengths of
//! 3.5 to 10.5 cells) in every direction (the test below); longer waves travel slower (a
//! finite kernel cannot carry |k|'s kink at 0: S ≈ 0.7 κ at 0.3 rad/cell), so the cell size
//! is chosen for the waves that matter (the boat's, docs/INTERACTION.md).
//! The fit runs once, in f64, deterministically; the taps are listed in a fixed order that
//! the GPU and the CPU twin both sum in.

/// The largest kernel radius, cells.
pub const MAX_RADIUS: u32 = 6;

/// One tap: offset (cells) and weight (per cell: the operator in world units is the sum / dx).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tap {
    pub di: i32,
    pub dj: i32,
    pub w: f32,
}

/// The symmetry classes (i ≥ j ≥ 0) inside the disk of `radius` cells.
fn classes(radius: i32) -> Vec<(i32, i32)> {
    let mut c = vec![];
    for i in 0..=radius {
        for j in 0..=i {
            if i * i + j * j <= radius * radius {
                c.push((i, j));
            }
        }
    }
    c
}

/// The members of a class: every sign and swap of (i, j), once each.
fn members((i, j): (i32, i32)) -> Vec<(i32, i32)> {
    let mut m: Vec<(i32, i32)> = vec![];
    for (a, b) in [(i, j), (j, i)] {
        for (sa, sb) in [(1, 1), (1, -1), (-1, 1), (-1, -1)] {
            let p = (sa * a, sb * b);
            if !m.contains(&p) {
                m.push(p);
            }
        }
    }
    m
}

/// The symbol fitted to: |κ| up to 1.4 rad/cell, then rolled off gently (a Gaussian of
/// 2 rad/cell), so that the shortest waves travel slower than deep water's rather than faster.
fn target(k: f64) -> f64 {
    let r = (k - 1.4).max(0.0) / 2.0;
    k * (-r * r).exp()
}

/// The fitted taps of a kernel of `radius` cells (2..=6), in row order (dj, then di).
pub fn taps(radius: u32) -> Vec<Tap> {
    let r = radius.clamp(2, MAX_RADIUS) as i32;
    let cls = classes(r);
    let m = cls.len();
    let mem: Vec<Vec<(i32, i32)>> = cls.iter().map(|&c| members(c)).collect();
    // Normal equations AᵀWA x = AᵀW b over the samples.
    let mut ata = vec![0.0f64; m * m];
    let mut atb = vec![0.0f64; m];
    let mut row = vec![0.0f64; m];
    let mut add = |row: &[f64], b: f64, w: f64| {
        for p in 0..m {
            atb[p] += w * row[p] * b;
            for q in 0..m {
                ata[p * m + q] += w * row[p] * row[q];
            }
        }
    };
    // The zone's triangle 0 ≤ κ_z ≤ κₓ ≤ π (the rest by symmetry), on a 64-step lattice.
    let steps = 64;
    for a in 0..=steps {
        for b in 0..=a {
            let kx = a as f64 / steps as f64 * std::f64::consts::PI;
            let kz = b as f64 / steps as f64 * std::f64::consts::PI;
            let k = (kx * kx + kz * kz).sqrt();
            for (p, ms) in mem.iter().enumerate() {
                row[p] = ms
                    .iter()
                    .map(|&(a, b)| (kx * a as f64 + kz * b as f64).cos())
                    .sum();
            }
            let w = if a == 0 {
                1.0e4
            } else if k <= 1.4 {
                1.0
            } else {
                0.04
            };
            add(&row, target(k), w);
        }
    }
    let x = solve(ata, atb, m);
    let mut out = vec![];
    for dj in -r..=r {
        for di in -r..=r {
            let c = (di.abs().max(dj.abs()), di.abs().min(dj.abs()));
            if let Some(p) = cls.iter().position(|&q| q == c) {
                out.push(Tap {
                    di,
                    dj,
                    w: x[p] as f32,
                });
            }
        }
    }
    // The f32 weights sum to zero exactly enough: put the rounding on the centre tap.
    let sum: f64 = out.iter().map(|t| t.w as f64).sum();
    if let Some(c) = out.iter_mut().find(|t| t.di == 0 && t.dj == 0) {
        c.w = (c.w as f64 - sum) as f32;
    }
    out
}

/// Gaussian elimination with partial pivoting (the normal equations are small and well
/// posed).
fn solve(mut a: Vec<f64>, mut b: Vec<f64>, m: usize) -> Vec<f64> {
    for c in 0..m {
        let p = (c..m)
            .max_by(|&x, &y| a[x * m + c].abs().total_cmp(&a[y * m + c].abs()))
            .unwrap_or(c);
        if p != c {
            for k in 0..m {
                a.swap(c * m + k, p * m + k);
            }
            b.swap(c, p);
        }
        let d = a[c * m + c];
        for r in c + 1..m {
            let f = a[r * m + c] / d;
            for k in c..m {
                a[r * m + k] -= f * a[c * m + k];
            }
            b[r] -= f * b[c];
        }
    }
    let mut x = vec![0.0; m];
    for c in (0..m).rev() {
        let s: f64 = (c + 1..m).map(|k| a[c * m + k] * x[k]).sum();
        x[c] = (b[c] - s) / a[c * m + c];
    }
    x
}

/// The discrete symbol of `taps` at wave vector (kx, kz), rad/cell.
pub fn symbol(taps: &[Tap], kx: f32, kz: f32) -> f32 {
    taps.iter()
        .map(|t| t.w * (kx * t.di as f32 + kz * t.dj as f32).cos())
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The fitted kernel of radius 6 carries |κ| within 4 % over 0.6..=1.8 rad/cell in every
    /// direction, its sum is zero, and its symbol is nowhere negative (no growing mode).
    #[test]
    fn the_kernel_carries_the_deep_water_operator() {
        let t = taps(6);
        assert_eq!(t.len(), 113);
        let sum: f32 = t.iter().map(|t| t.w).sum();
        assert!(sum.abs() < 1e-6, "sum {sum}");
        let band = |t: &[Tap], lo: f32, hi: f32| {
            let mut worst = 0.0f32;
            for a in 0..24 {
                let th = a as f32 / 24.0 * std::f32::consts::TAU;
                let steps = ((hi - lo) / 0.025).round() as i32;
                for s in 0..=steps {
                    let k = lo + s as f32 * 0.025;
                    let e = (symbol(t, k * th.cos(), k * th.sin()) / k - 1.0).abs();
                    worst = worst.max(e);
                }
            }
            worst
        };
        let lowest = |t: &[Tap]| {
            let mut m = f32::MAX;
            for a in 0..=80 {
                for b in 0..=80 {
                    let k = |v: i32| (v as f32 / 40.0 - 1.0) * std::f32::consts::PI;
                    m = m.min(symbol(t, k(a), k(b)));
                }
            }
            m
        };
        let (worst, low) = (band(&t, 0.6, 1.8), lowest(&t));
        eprintln!("radius 6: worst |S/κ − 1| over 0.6..=1.8 rad/cell {worst:.4}, min S {low:.2e}");
        assert!(worst < 0.04, "{worst}");
        assert!(low > -1e-5, "a growing mode: S = {low}");
        // Fewer taps carry a narrower band: radius 4 (49 taps) within 5 % over 0.75..=1.25.
        let t4 = taps(4);
        let (worst4, low4) = (band(&t4, 0.75, 1.25), lowest(&t4));
        eprintln!(
            "radius 4: worst |S/κ − 1| over 0.75..=1.25 rad/cell {worst4:.4}, min S {low4:.2e}"
        );
        assert!(worst4 < 0.05, "{worst4}");
        assert!(low4 > -1e-5, "a growing mode: S = {low4}");
    }
}
