//! The discrete scheme, once in Rust: the CPU twin of `interaction.wgsl`. Both take the same
//! [`StepParams`] (one record per fixed step) and the same [`Tap`]s, and sum in the same
//! order; the physics reads the twin, the water surface pass the GPU's field.
//!
//! One step (Tessendorf 2004, iWave's leapfrog, its damping α centred):
//! `h⁺ = (2h − (1 − a) h⁻ − gΔt² (G ∗ h)/dx + Δt² f) / (1 + a)`, a = αΔt/2,
//! G the fitted kernel ([`super::kernel`]), cells outside the grid still water, f the
//! pushers' Gaussian pressure patches (pressing down) plus a uniform term that makes their
//! total zero (the water a body pushes aside goes to the open sea: the mean level has no
//! restoring force). Then both levels are scaled by Cerjan et al.'s taper ("A nonreflecting
//! boundary condition for discrete acoustic and elastic wave equations", Geophysics 1985):
//! exp(−`border_damping`·Δt·s²) over the outer `border` cells, s rising from 0 to 1 toward
//! the edge. The centred damping a(h⁺ − h⁻) takes a|h⁺ − h⁻|² from the scheme's discrete
//! energy each step ([`Field::energy`]) and adds none; iWave's own form, h(2 − αΔt)/(1 + αΔt)
//! − h⁻/(1 + αΔt), does not: a ring's energy rose by 3 % over its first steps with it
//! (the ring test). A step may also move the grid by whole cells (`shift`): it reads the old grid at
//! (i + shift) and writes the new one at i, cells that come in being still water.

use super::kernel::Tap;

/// Pushers per step (the GPU record's fixed array).
pub const MAX_PUSHERS: usize = 16;

/// One fixed step's inputs. Keep in sync with `struct Step` in interaction.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct StepParams {
    /// Cells per side, shift i, shift j (old cell read = new cell + shift), pushers.
    pub grid: [i32; 4],
    /// αΔt/2, gΔt²/dx, Δt², taps.
    pub coef: [f32; 4],
    /// Border cells, border damping·Δt, the uniform force that zeroes the pushers' total
    /// (m/s²), unused.
    pub border: [f32; 4],
    /// Pushers: centre (cells from cell (0, 0) of the new grid), σ (cells), strength (m/s²).
    pub pushers: [[f32; 4]; MAX_PUSHERS],
}

impl StepParams {
    /// The record of one step of `s` on its grid moved by `shift` cells (old cell read = new
    /// cell + shift), with `taps` kernel taps and `pushers` ([x, z, σ, strength], cells; at
    /// most [`MAX_PUSHERS`] are kept).
    pub fn new(
        s: &super::InteractionSettings,
        taps: usize,
        shift: [i32; 2],
        pushers: &[[f32; 4]],
    ) -> StepParams {
        let n = s.grid_cells() as i32;
        let dt = s.step;
        let list = &pushers[..pushers.len().min(MAX_PUSHERS)];
        let mut p = StepParams {
            grid: [n, shift[0], shift[1], list.len() as i32],
            coef: [
                0.5 * s.damping * dt,
                9.81 * dt * dt / s.cell_size,
                dt * dt,
                taps as f32,
            ],
            border: [
                s.border as f32,
                s.border_damping * dt,
                mean_correction(list, n),
                0.0,
            ],
            ..Default::default()
        };
        p.pushers[..list.len()].copy_from_slice(list);
        p
    }
}

/// The pressure weight of a pusher `p` ([x, z, σ, strength], cells) at cell (i, j): a
/// Gaussian of σ less a quarter of one of 2σ (the same volume: the patch presses with no net
/// force), cut at 6σ (interaction.wgsl's `push_weight`).
///
/// Why no net force: the kernel cannot carry |k| at the longest waves (its symbol goes as κ²
/// there, [`super::kernel`]), so a net push spreads as a static hollow over the whole grid,
/// like a Poisson solution (measured: a plain Gaussian's hollow reached the grid's edges and
/// widened the wake's measured half-angle to 29°). The difference of Gaussians has no k = 0
/// part and keeps the disturbance near the body; the wake's waves (kσ ≈ 0.5–0.75 for the
/// boat) keep 30–55 % of a plain Gaussian's forcing.
pub fn push_weight(p: [f32; 4], i: i32, j: i32) -> f32 {
    let (x, z) = (i as f32 - p[0], j as f32 - p[1]);
    let r2 = x * x + z * z;
    let s2 = p[2] * p[2];
    if r2 < 36.0 * s2 {
        (-r2 / (2.0 * s2)).exp() - 0.25 * (-r2 / (8.0 * s2)).exp()
    } else {
        0.0
    }
}

/// The uniform term that makes the pushers' total force over an `n`² grid zero.
pub fn mean_correction(pushers: &[[f32; 4]], n: i32) -> f32 {
    let mut total = 0.0f64;
    for p in pushers {
        let reach = (6.0 * p[2]).ceil() as i32 + 1;
        let (ci, cj) = (p[0].round() as i32, p[1].round() as i32);
        for j in (cj - reach).max(0)..(cj + reach + 1).min(n) {
            for i in (ci - reach).max(0)..(ci + reach + 1).min(n) {
                total += f64::from(p[3] * push_weight(*p, i, j));
            }
        }
    }
    (total / f64::from(n * n)) as f32
}

/// The field: two time levels of `n`² heights (row-major, x fastest), m.
#[derive(Clone, Debug)]
pub struct Field {
    pub n: usize,
    /// [h, h one step before] per cell: the GPU buffer's layout.
    pub cells: Vec<[f32; 2]>,
    scratch: Vec<[f32; 2]>,
    /// The step's work buffers: the old heights padded by the kernel's radius on every side
    /// (zeros outside the old grid), and the convolution and force per cell.
    padded: Vec<f32>,
    conv: Vec<f32>,
    force: Vec<f32>,
}

impl PartialEq for Field {
    fn eq(&self, o: &Field) -> bool {
        self.n == o.n && self.cells == o.cells
    }
}

impl Field {
    pub fn new(n: usize) -> Field {
        Field {
            n,
            cells: vec![[0.0; 2]; n * n],
            scratch: vec![[0.0; 2]; n * n],
            padded: vec![],
            conv: vec![],
            force: vec![],
        }
    }

    /// Still water.
    pub fn clear(&mut self) {
        self.cells.fill([0.0; 2]);
    }

    /// Heights now, row-major.
    pub fn heights(&self) -> Vec<f32> {
        self.cells.iter().map(|c| c[0]).collect()
    }

    /// The largest |h| of both levels.
    pub fn max_abs(&self) -> f32 {
        self.cells
            .iter()
            .fold(0.0f32, |m, c| m.max(c[0].abs()).max(c[1].abs()))
    }

    /// The scheme's discrete energy, in units of Δt²: ½ Σ (h − h⁻)² + ½ gΔt²/dx Σ h (G ∗ h⁻),
    /// the quantity the undamped leapfrog step keeps exactly (for a symmetric G with a
    /// symbol ≥ 0, [`super::kernel`]); damping and the borders only take from it.
    pub fn energy(&self, taps: &[Tap], g_dt2_dx: f32) -> f64 {
        let n = self.n as i32;
        let mut e = 0.0f64;
        for j in 0..n {
            for i in 0..n {
                let c = self.cells[(j * n + i) as usize];
                let v = self.convolve(taps, i, j, 1);
                let d = f64::from(c[0] - c[1]);
                e += d * d + f64::from(g_dt2_dx) * f64::from(c[0]) * f64::from(v);
            }
        }
        0.5 * e
    }

    /// G ∗ h at old cell (i, j), of the level `level` (0 now, 1 a step before).
    fn convolve(&self, taps: &[Tap], i: i32, j: i32, level: usize) -> f32 {
        let n = self.n as i32;
        let mut v = 0.0f32;
        for t in taps {
            let (a, b) = (i + t.di, j + t.dj);
            let h = if a >= 0 && b >= 0 && a < n && b < n {
                self.cells[(b * n + a) as usize][level]
            } else {
                0.0
            };
            v += t.w * h;
        }
        v
    }

    /// One fixed step (the module doc), exactly as interaction.wgsl's `step_field`: the same
    /// sums in the same order, so the same floats as [`Field::step_naive`] (tested to the bit).
    ///
    /// Laid out for the CPU rather than cell by cell: the old heights are copied once, shifted,
    /// into a grid padded by the kernel's radius (zeros where the old grid has no cell), so the
    /// convolution is one multiply-add over whole rows per tap, in tap order, with no bounds
    /// checks; each pusher adds its force over its own 6σ box, in pusher order (elsewhere it
    /// adds exactly 0); the taper's exp runs on the border cells only (elsewhere it is
    /// exactly 1). About 7× faster than the cell-by-cell form (docs/PERFORMANCE.md).
    pub fn step(&mut self, taps: &[Tap], s: &StepParams) {
        let n = self.n;
        let ni = n as i32;
        let r = taps
            .iter()
            .map(|t| t.di.abs().max(t.dj.abs()))
            .max()
            .unwrap_or(0);
        let w = n + 2 * r as usize;
        let (si, sj) = (s.grid[1], s.grid[2]);
        let pushers = &s.pushers[..(s.grid[3].clamp(0, MAX_PUSHERS as i32) as usize)];
        let [a, g, dt2, _] = s.coef;
        let [border, bdt, mean, _] = s.border;
        // The old level 0 at (i + si, j + sj) for i, j in −r..n + r.
        self.padded.clear();
        self.padded.resize(w * w, 0.0);
        for pj in 0..w {
            let oj = pj as i32 - r + sj;
            if oj < 0 || oj >= ni {
                continue;
            }
            let i0 = (r - si).max(0);
            let i1 = (ni + r - si).min(w as i32);
            if i0 >= i1 {
                continue;
            }
            let row = &self.cells[oj as usize * n..(oj as usize + 1) * n];
            let dst = &mut self.padded[pj * w + i0 as usize..pj * w + i1 as usize];
            let src = &row[(i0 - r + si) as usize..(i1 - r + si) as usize];
            for (d, c) in dst.iter_mut().zip(src) {
                *d = c[0];
            }
        }
        // G ∗ h, tap by tap over whole rows.
        self.conv.clear();
        self.conv.resize(n * n, 0.0);
        for t in taps {
            let off = |j: usize| ((j as i32 + r + t.dj) as usize) * w + (r + t.di) as usize;
            for j in 0..n {
                let src = &self.padded[off(j)..off(j) + n];
                let dst = &mut self.conv[j * n..(j + 1) * n];
                for (d, h) in dst.iter_mut().zip(src) {
                    *d += t.w * h;
                }
            }
        }
        // The force: the uniform term, less each pusher's patch over its box.
        self.force.clear();
        self.force.resize(n * n, mean);
        for p in pushers {
            let reach = (6.0 * p[2]).ceil() as i32 + 1;
            let (ci, cj) = (p[0].round() as i32, p[1].round() as i32);
            for j in (cj - reach).max(0)..(cj + reach + 1).min(ni) {
                for i in (ci - reach).max(0)..(ci + reach + 1).min(ni) {
                    self.force[(j * ni + i) as usize] -= p[3] * push_weight(*p, i, j);
                }
            }
        }
        let (sx, sy) = (si, sj);
        for j in 0..ni {
            for i in 0..ni {
                let c = (j * ni + i) as usize;
                let here = [self.padded[((j + r) as usize) * w + (i + r) as usize], {
                    let (oi, oj) = (i + sx, j + sy);
                    if oi >= 0 && oj >= 0 && oi < ni && oj < ni {
                        self.cells[(oj * ni + oi) as usize][1]
                    } else {
                        0.0
                    }
                }];
                let next = (2.0 * here[0] - (1.0 - a) * here[1] - g * self.conv[c]
                    + dt2 * self.force[c])
                    / (1.0 + a);
                let d = i.min(ni - 1 - i).min(j).min(ni - 1 - j);
                let e = (1.0 - d as f32 / border).max(0.0);
                let taper = if e > 0.0 { (-bdt * e * e).exp() } else { 1.0 };
                self.scratch[c] = [next * taper, here[0] * taper];
            }
        }
        std::mem::swap(&mut self.cells, &mut self.scratch);
    }

    /// The step cell by cell, as interaction.wgsl runs it (the reference [`Field::step`] is
    /// tested against, bit for bit).
    pub fn step_naive(&mut self, taps: &[Tap], s: &StepParams) {
        let n = self.n as i32;
        let (si, sj) = (s.grid[1], s.grid[2]);
        let pushers = &s.pushers[..(s.grid[3].clamp(0, MAX_PUSHERS as i32) as usize)];
        let [a, g, dt2, _] = s.coef;
        let [border, bdt, mean, _] = s.border;
        for j in 0..n {
            for i in 0..n {
                let (oi, oj) = (i + si, j + sj);
                let v = self.convolve(taps, oi, oj, 0);
                let here = if oi >= 0 && oj >= 0 && oi < n && oj < n {
                    self.cells[(oj * n + oi) as usize]
                } else {
                    [0.0; 2]
                };
                let mut f = mean;
                for p in pushers {
                    f -= p[3] * push_weight(*p, i, j);
                }
                let next = (2.0 * here[0] - (1.0 - a) * here[1] - g * v + dt2 * f) / (1.0 + a);
                let d = i.min(n - 1 - i).min(j).min(n - 1 - j);
                let e = (1.0 - d as f32 / border).max(0.0);
                let taper = (-bdt * e * e).exp();
                self.scratch[(j * n + i) as usize] = [next * taper, here[0] * taper];
            }
        }
        std::mem::swap(&mut self.cells, &mut self.scratch);
    }
}
