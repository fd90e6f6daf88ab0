//! Dynamic surface interaction (issue 14, part 1): a small wave field that objects push, added
//! to the FFT ocean. The seed lists "dynamic surface interaction" among its things for the
//! future.
//!
//! **The method** is Tessendorf's iWave ("Interactive Water Surfaces", Game Programming Gems
//! 4, 2004): the linearised deep-water equation
//!
//! ```text
//! ∂²h/∂t² + α ∂h/∂t = −g √(−∇²) h − p/ρ-ish forcing
//! ```
//!
//! whose operator `√(−∇²)` has the Fourier symbol |k|, so every wavelength travels at its
//! deep-water speed (ω² = g|k|, the dispersion of the FFT ocean too). Dispersion is what gives
//! a moving boat its Kelvin wake (a wedge of half-angle asin(1/3) = 19.47° whatever the
//! speed); the plain wave equation would give a Mach cone instead. iWave applies the operator
//! as a 13×13 convolution; here it is applied exactly, in Fourier space (rustfft's scalar
//! planner: the same bits on every machine), which costs two 2-D FFTs a step.
//!
//! The time step is Tessendorf's:
//! `h⁺ = h (2 − αΔt)/(1 + αΔt) − h⁻/(1 + αΔt) − g Δt² (|k| h) / (1 + αΔt) + Δt² f`,
//! at a fixed Δt ([`WakeField::step_s`]) sub-stepped from any frame delta
//! ([`WakeField::advance`]), so the field is stable and the same at every frame rate.
//! Borders absorb (Cerjan et al., "A nonreflecting boundary condition for discrete acoustic
//! and elastic wave equations", Geophysics 1985): over the outer `border` cells both time
//! levels are scaled by exp(−`border_damping`·Δt·s²) each step, s rising from 0 to 1 toward
//! the edge, so a wave leaving the grid does not come back through the periodic FFT
//! domain. The grid follows a point (the camera) in whole cells ([`WakeField::recentre`]).
//!
//! **Forcing.** A [`Pusher`] is a body in the water: a Gaussian pressure patch of its radius
//! that presses the surface down by an amount set by its draft, moving with the body. A boat
//! is one or two pushers along its hull; a dropped crate is one that appears.
//!
//! **Reading it.** [`WakeField::sample`] gives the height and slope (bilinear); a [`Disturbed`]
//! adds them to any [`WaterSurface`], so the physics and the renderer see the same water.

use crate::physics::{SurfaceSample, WaterSurface};
use rustfft::num_complex::Complex;
use rustfft::{Fft, FftPlannerScalar};
use std::sync::Arc;

/// A body pushing the water this step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pusher {
    /// World x, z of its centre, metres.
    pub x: f32,
    pub z: f32,
    /// Radius of its pressure patch (the Gaussian's σ is half of it), metres.
    pub radius: f32,
    /// How hard it presses, m/s² at the centre (about g · draft / radius for a hull).
    pub strength: f32,
}

/// The interactive wave field.
pub struct WakeField {
    nx: usize,
    nz: usize,
    /// Cell size, metres.
    pub dx: f32,
    /// World x, z of cell (0, 0).
    pub origin: [f32; 2],
    h: Vec<f32>,
    prev: Vec<f32>,
    alpha: Vec<f32>,
    /// The absorbing layer's factor per step (1 inside).
    taper: Vec<f32>,
    /// |k| of each FFT bin (rad/m), with a Gaussian roll-off near the grid's Nyquist.
    symbol: Vec<f32>,
    row: Arc<dyn Fft<f32>>,
    row_inv: Arc<dyn Fft<f32>>,
    col: Arc<dyn Fft<f32>>,
    col_inv: Arc<dyn Fft<f32>>,
    scratch: Vec<Complex<f32>>,
    buf: Vec<Complex<f32>>,
    /// Fixed step, seconds.
    pub step_s: f32,
    /// Simulated time not yet stepped (carried between frames), seconds.
    carry: f64,
    /// Gravity, m/s².
    pub gravity: f32,
}

impl WakeField {
    /// A field of `nx` × `nz` cells of `dx` metres centred on (`cx`, `cz`), damped by `damping`
    /// (1/s) inside and up to `border_damping` over `border` cells at its edges.
    pub fn new(
        nx: usize,
        nz: usize,
        dx: f32,
        (cx, cz): (f32, f32),
        damping: f32,
        (border, border_damping): (usize, f32),
    ) -> WakeField {
        let mut planner = FftPlannerScalar::<f32>::new();
        let k_of = |i: usize, n: usize| {
            let m = if i <= n / 2 {
                i as f32
            } else {
                i as f32 - n as f32
            };
            std::f32::consts::TAU * m / (n as f32 * dx)
        };
        let nyquist = std::f32::consts::PI / dx;
        let mut symbol = vec![0.0; nx * nz];
        for j in 0..nz {
            for i in 0..nx {
                let (kx, kz) = (k_of(i, nx), k_of(j, nz));
                let k = (kx * kx + kz * kz).sqrt();
                // Roll off only the shortest waves (a grid cannot carry them faithfully), as
                // iWave's kernel does with its exp(−σk²), but steeply, so that the dispersion
                // stays the deep-water one below 60 % of the grid's Nyquist.
                let r = k / (0.8 * nyquist);
                symbol[j * nx + i] = k * (-(r * r * r * r * r * r * r * r)).exp();
            }
        }
        let alpha = vec![damping; nx * nz];
        // Cerjan et al.'s absorbing layer ("A nonreflecting boundary condition for discrete
        // acoustic and elastic wave equations", Geophysics 1985): both time levels are scaled
        // down a little each step, more toward the edge. A damping term (α) that rises toward
        // the edge instead reflects most of the wave once it exceeds the wave's frequency
        // (measured: 75 % of a 4 m packet came back).
        let step_s = 1.0 / 60.0;
        let mut taper = vec![1.0f32; nx * nz];
        for j in 0..nz {
            for i in 0..nx {
                let d = i.min(nx - 1 - i).min(j).min(nz - 1 - j);
                if d < border {
                    let s = 1.0 - d as f32 / border as f32;
                    taper[j * nx + i] = (-border_damping * step_s * s * s).exp();
                }
            }
        }
        let n = nx.max(nz);
        WakeField {
            nx,
            nz,
            dx,
            origin: [cx - 0.5 * nx as f32 * dx, cz - 0.5 * nz as f32 * dx],
            h: vec![0.0; nx * nz],
            prev: vec![0.0; nx * nz],
            alpha,
            taper,
            symbol,
            row: planner.plan_fft_forward(nx),
            row_inv: planner.plan_fft_inverse(nx),
            col: planner.plan_fft_forward(nz),
            col_inv: planner.plan_fft_inverse(nz),
            scratch: vec![Complex::default(); n * 4],
            buf: vec![Complex::default(); nx * nz],
            step_s,
            carry: 0.0,
            gravity: 9.81,
        }
    }

    pub fn size(&self) -> (usize, usize) {
        (self.nx, self.nz)
    }

    /// The heights, row-major (x fastest).
    pub fn heights(&self) -> &[f32] {
        &self.h
    }

    /// Set the heights now and one step ago (row-major, the grid's size), e.g. to start from
    /// a given wave.
    pub fn set_state(&mut self, h: &[f32], prev: &[f32]) {
        assert_eq!(h.len(), self.h.len());
        assert_eq!(prev.len(), self.prev.len());
        self.h.copy_from_slice(h);
        self.prev.copy_from_slice(prev);
    }

    /// √(−∇²) h, by FFT.
    fn vertical_derivative(&mut self) {
        let (nx, nz) = (self.nx, self.nz);
        for (b, &h) in self.buf.iter_mut().zip(&self.h) {
            *b = Complex::new(h, 0.0);
        }
        for r in self.buf.chunks_exact_mut(nx) {
            self.row.process_with_scratch(r, &mut self.scratch);
        }
        let mut column = vec![Complex::default(); nz];
        for i in 0..nx {
            for j in 0..nz {
                column[j] = self.buf[j * nx + i];
            }
            self.col
                .process_with_scratch(&mut column, &mut self.scratch);
            for j in 0..nz {
                column[j] *= self.symbol[j * nx + i];
            }
            self.col_inv
                .process_with_scratch(&mut column, &mut self.scratch);
            for j in 0..nz {
                self.buf[j * nx + i] = column[j];
            }
        }
        for r in self.buf.chunks_exact_mut(nx) {
            self.row_inv.process_with_scratch(r, &mut self.scratch);
        }
        let norm = 1.0 / (nx * nz) as f32;
        for b in &mut self.buf {
            *b *= norm;
        }
    }

    /// One fixed step with `pushers` pressing.
    pub fn step(&mut self, pushers: &[Pusher]) {
        let dt = self.step_s;
        self.vertical_derivative();
        let g = self.gravity;
        let (nx, nz) = (self.nx, self.nz);
        let mut force = vec![0.0f32; nx * nz];
        for p in pushers {
            let sigma = (0.5 * p.radius).max(self.dx * 0.5);
            let reach = (3.0 * sigma / self.dx).ceil() as i64;
            let ci = ((p.x - self.origin[0]) / self.dx).round() as i64;
            let cj = ((p.z - self.origin[1]) / self.dx).round() as i64;
            for j in (cj - reach).max(0)..(cj + reach + 1).min(nz as i64) {
                for i in (ci - reach).max(0)..(ci + reach + 1).min(nx as i64) {
                    let x = self.origin[0] + i as f32 * self.dx - p.x;
                    let z = self.origin[1] + j as f32 * self.dx - p.z;
                    let w = (-(x * x + z * z) / (2.0 * sigma * sigma)).exp();
                    force[j as usize * nx + i as usize] -= p.strength * w;
                }
            }
        }
        let mut sum = 0.0f64;
        for c in 0..nx * nz {
            let a = self.alpha[c] * dt;
            let next = (self.h[c] * (2.0 - a) - self.prev[c] - g * dt * dt * self.buf[c].re
                + dt * dt * force[c])
                / (1.0 + a);
            self.prev[c] = self.h[c];
            self.h[c] = next;
            sum += f64::from(next);
        }
        // The mean level has no restoring force (|k| = 0): the water a body pushes aside goes
        // to the open sea beyond the grid, so the field keeps a zero mean.
        let mean = (sum / (nx * nz) as f64) as f32;
        for c in 0..nx * nz {
            self.h[c] = (self.h[c] - mean) * self.taper[c];
            self.prev[c] *= self.taper[c];
        }
    }

    /// Advance by a frame of `dt` seconds in fixed steps (the rest carried), with `pushers`
    /// where they are this frame. Returns the steps taken.
    pub fn advance(&mut self, dt: f32, pushers: &[Pusher]) -> u32 {
        self.carry += f64::from(dt.max(0.0));
        let step = f64::from(self.step_s);
        let mut n = 0;
        // A hair of slack: frames of 1/120 s must make exactly one 1/60 s step every two.
        while self.carry + 1e-7 >= step {
            self.step(pushers);
            self.carry -= step;
            n += 1;
        }
        n
    }

    /// Move the grid by whole cells so that (`x`, `z`) is near its centre; cells that come in
    /// are still water.
    pub fn recentre(&mut self, x: f32, z: f32) {
        let (nx, nz) = (self.nx as i64, self.nz as i64);
        let si = ((x - self.origin[0]) / self.dx - 0.5 * nx as f32).round() as i64;
        let sj = ((z - self.origin[1]) / self.dx - 0.5 * nz as f32).round() as i64;
        if si == 0 && sj == 0 {
            return;
        }
        let shift = |v: &[f32]| {
            let mut out = vec![0.0; v.len()];
            for j in 0..nz {
                for i in 0..nx {
                    let (a, b) = (i + si, j + sj);
                    if (0..nx).contains(&a) && (0..nz).contains(&b) {
                        out[(j * nx + i) as usize] = v[(b * nx + a) as usize];
                    }
                }
            }
            out
        };
        self.h = shift(&self.h);
        self.prev = shift(&self.prev);
        self.origin[0] += si as f32 * self.dx;
        self.origin[1] += sj as f32 * self.dx;
    }

    /// Height (m) and slope (∂h/∂x, ∂h/∂z) at world (x, z), bilinear; zero outside the grid.
    pub fn sample(&self, x: f32, z: f32) -> (f32, [f32; 2]) {
        sample_grid(&self.h, (self.nx, self.nz), self.dx, self.origin, (x, z))
    }
}

/// A field of small heights over the sea (a wake field): height (m) and slope (∂h/∂x,
/// ∂h/∂z) at world (x, z), zero where it has none.
pub trait HeightField: Sync {
    fn height_slope(&self, x: f32, z: f32) -> (f32, [f32; 2]);
}

impl HeightField for WakeField {
    fn height_slope(&self, x: f32, z: f32) -> (f32, [f32; 2]) {
        self.sample(x, z)
    }
}

/// Height and slope of a row-major grid (x fastest) of `nx` × `nz` cells of `dx` metres, cell
/// (0, 0) at world `origin`, bilinear; zero outside the grid.
pub fn sample_grid(
    h: &[f32],
    (nx, nz): (usize, usize),
    dx: f32,
    origin: [f32; 2],
    (x, z): (f32, f32),
) -> (f32, [f32; 2]) {
    let fx = (x - origin[0]) / dx;
    let fz = (z - origin[1]) / dx;
    if !(fx >= 0.0 && fz >= 0.0 && fx < (nx - 1) as f32 && fz < (nz - 1) as f32) {
        return (0.0, [0.0; 2]);
    }
    let (i, j) = (fx as usize, fz as usize);
    let (u, v) = (fx - i as f32, fz - j as f32);
    let at = |a: usize, b: usize| h[b * nx + a];
    let (h00, h10, h01, h11) = (at(i, j), at(i + 1, j), at(i, j + 1), at(i + 1, j + 1));
    let hh = (h00 * (1.0 - u) + h10 * u) * (1.0 - v) + (h01 * (1.0 - u) + h11 * u) * v;
    let sx = ((h10 - h00) * (1.0 - v) + (h11 - h01) * v) / dx;
    let sz = ((h01 - h00) * (1.0 - u) + (h11 - h10) * u) / dx;
    (hh, [sx, sz])
}

/// A surface plus a wave field: heights add, normals tilt by the field's slope.
pub struct Disturbed<'a> {
    pub base: &'a dyn WaterSurface,
    pub field: &'a dyn HeightField,
}

impl WaterSurface for Disturbed<'_> {
    fn sample(&self, x: f32, z: f32) -> SurfaceSample {
        let mut s = self.base.sample(x, z);
        let (h, [sx, sz]) = self.field.height_slope(x, z);
        s.position[1] += h;
        let n = s.normal;
        let (nx, nz) = (n[0] - sx * n[1], n[2] - sz * n[1]);
        let len = (nx * nx + n[1] * n[1] + nz * nz).sqrt();
        s.normal = [nx / len, n[1] / len, nz / len];
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A boat-sized pusher crossing a still sea along +x at `speed` for `seconds`, the grid
    /// following it (the boat stays a quarter of the grid from its front edge), its push
    /// ramped up over the first 3 s so that no starting ring spoils the wake.
    fn wake(speed: f32, seconds: f32) -> (WakeField, f32) {
        let mut f = WakeField::new(512, 256, 0.15, (0.0, 0.0), 0.02, (20, 6.0));
        let lead = 512.0 * 0.15 * 0.25;
        let dt = 1.0 / 30.0;
        let mut x = 0.0f32;
        let mut t = 0.0f32;
        while t < seconds {
            let ramp = (t / 3.0).min(1.0);
            let p = Pusher {
                x,
                z: 0.0,
                radius: 1.0,
                strength: 3.0 * ramp * ramp * (3.0 - 2.0 * ramp),
            };
            f.advance(dt, &[p]);
            x += speed * dt;
            t += dt;
            f.recentre(x - lead, 0.0);
        }
        (f, x)
    }

    /// The half-angle by the shared measure ([`crate::kelvin`]), 4 to 20 m behind, the
    /// absorbing border (20 cells) left out.
    fn wake_angle(f: &WakeField, boat_x: f32, speed: f32) -> f32 {
        let (nx, nz) = f.size();
        let g = crate::kelvin::Grid {
            h: f.heights(),
            nx,
            nz,
            dx: f.dx,
            origin: f.origin,
        };
        crate::kelvin::wake_angle(&g, boat_x, speed, f.gravity, 20, (4.0, 20.0))
    }

    /// Kelvin's half-angle, asin(1/3) = 19.47°, whatever the speed, within 2°, at 2 and
    /// 3 m/s (the island's boat makes about 3.3). At 1.5 m/s this pusher (σ = 0.5 m) is too
    /// wide to raise the short divergent waves that mark the wedge's edge (their wavenumber
    /// at the cusp, 1.5 g/U² = 6.5 rad/m, is damped to 0.5 % by its spectrum), and the edge
    /// measures 16.8° (docs/INTERACTION.md).
    #[test]
    fn a_moving_boat_leaves_the_kelvin_wedge() {
        let kelvin = (1.0f32 / 3.0).asin().to_degrees();
        for speed in [2.0f32, 3.0] {
            let (f, x) = wake(speed, 40.0);
            let angle = wake_angle(&f, x, speed);
            eprintln!("speed {speed} m/s: wake half-angle {angle:.2} deg");
            assert!(
                (angle - kelvin).abs() < 2.0,
                "speed {speed}: {angle:.2} deg against {kelvin:.2}"
            );
        }
    }

    #[test]
    fn stable_and_the_same_at_any_frame_rate() {
        let run = |fps: u32| {
            let mut f = WakeField::new(64, 64, 0.25, (0.0, 0.0), 0.05, (8, 6.0));
            let p = [Pusher {
                x: 0.5,
                z: -0.3,
                radius: 1.0,
                strength: 5.0,
            }];
            for _ in 0..(3 * fps) {
                f.advance(1.0 / fps as f32, &p);
            }
            f.heights().to_vec()
        };
        let (a, b) = (run(24), run(120));
        assert_eq!(a, b, "24 and 120 fps take the same fixed steps");
        assert!(a.iter().all(|v| v.is_finite() && v.abs() < 2.0));
        // A 0.5 s frame (a hitch) is sub-stepped, not one unstable step.
        let mut f = WakeField::new(64, 64, 0.25, (0.0, 0.0), 0.05, (8, 6.0));
        let p = [Pusher {
            x: 0.0,
            z: 0.0,
            radius: 1.0,
            strength: 5.0,
        }];
        assert_eq!(f.advance(0.5, &p), 30);
        assert!(f.heights().iter().all(|v| v.is_finite() && v.abs() < 2.0));
    }

    /// A wave packet (λ = 4 m) running toward the +x edge of a 64 m grid: with the sponge
    /// border, after the time it takes to reach the edge and come back (the FFT domain is
    /// periodic: without the sponge it would re-enter from the other side), under 3 % of its
    /// energy is left inside; without the sponge, nearly all of it.
    #[test]
    fn the_borders_absorb() {
        let left = |border_damping: f32| {
            let n = 256;
            let mut f = WakeField::new(n, n, 0.25, (0.0, 0.0), 0.0, (32, border_damping));
            let k = std::f32::consts::TAU / 4.0;
            let omega = (f.gravity * k).sqrt();
            let cg = 0.5 * omega / k;
            let (w, dt) = (6.0f32, f.step_s);
            let wave = |x: f32, t: f32| {
                let e = x - cg * t;
                (-(e * e) / (2.0 * w * w)).exp() * (k * x - omega * t).cos() * 0.1
            };
            let (mut h, mut prev) = (vec![0.0; n * n], vec![0.0; n * n]);
            for j in 0..n {
                for i in 0..n {
                    let x = f.origin[0] + i as f32 * f.dx;
                    h[j * n + i] = wave(x, 0.0);
                    prev[j * n + i] = wave(x, -dt);
                }
            }
            f.set_state(&h, &prev);
            let inside = |f: &WakeField| -> f32 {
                let h = f.heights();
                (0..n * n)
                    .filter(|&c| (c % n).min(n - 1 - c % n) >= 32)
                    .map(|c| h[c] * h[c])
                    .sum()
            };
            let start = inside(&f);
            // Edge at +32 m, back round to the centre: 64 m at the group speed.
            let steps = (64.0 / cg / dt) as usize;
            for _ in 0..steps {
                f.step(&[]);
            }
            inside(&f) / start
        };
        let (with, without) = (left(8.0), left(0.0));
        eprintln!("energy left inside: {with:.2e} with the sponge, {without:.4} without");
        assert!(
            without > 0.5,
            "the measure must see a wave that comes back: {without}"
        );
        assert!(
            with < 0.03,
            "{with} of the energy comes back: the borders reflect"
        );
    }

    #[test]
    fn the_field_adds_to_the_ocean_for_physics() {
        struct Still;
        impl WaterSurface for Still {
            fn sample(&self, x: f32, z: f32) -> SurfaceSample {
                SurfaceSample {
                    position: [x, 0.25, z],
                    normal: [0.0, 1.0, 0.0],
                    jacobian: 1.0,
                    grid_point: [x, z],
                    velocity: None,
                    residual: 0.0,
                    iterations: 0,
                }
            }
        }
        let mut f = WakeField::new(64, 64, 0.25, (10.0, -4.0), 0.05, (8, 6.0));
        let p = [Pusher {
            x: 10.0,
            z: -4.0,
            radius: 1.0,
            strength: 8.0,
        }];
        for _ in 0..20 {
            f.step(&p);
        }
        let d = Disturbed {
            base: &Still,
            field: &f,
        };
        let (h, _) = f.sample(10.0, -4.0);
        assert!(h < -0.01, "the pusher presses the water down: {h}");
        assert!((d.height_at(10.0, -4.0) - (0.25 + h)).abs() < 1e-6);
        // The slope tilts the normal: off centre it leans away from the hollow.
        let n = d.normal_at(11.0, -4.0);
        assert!(n[0] < -1e-3 || n[0] > 1e-3, "{n:?}");
        // Far outside the grid the ocean is untouched.
        assert_eq!(d.height_at(100.0, 100.0), 0.25);
    }
}
