//! Waves that feel the bottom (issue 14, part 3): a swell that slows, steepens, turns toward
//! the beach and breaks over a bathymetry. The seed lists "surface interaction with
//! shoreline" among its things for the future; the FFT ocean is deep water everywhere.
//!
//! **The model** is linear wave ray theory on a grid (e.g. Dean & Dalrymple, *Water Wave
//! Mechanics for Engineers and Scientists*, 1991, ch. 4), for one swell of angular frequency
//! ω, deep-water direction d₀ and amplitude a₀:
//!
//! * **Dispersion.** In water of depth D the wavenumber k solves `ω² = g k tanh(k D)`
//!   ([`wavenumber`], Newton from Eckart's approximation); the phase speed `c = ω/k` falls
//!   from `g/ω` in deep water toward `√(g D)` in shallow water.
//! * **Phase and refraction.** The phase φ obeys the eikonal equation `|∇φ| = k(x)`. Offshore,
//!   where the water is deep (`k D ≥ π`, k within 0.4 % of deep water's), the swell is the
//!   plane wave `φ = k₀ d₀·x` (on a grid with no deep water, the plane wave's trace along
//!   the edge the swell enters through); inshore φ is the viscosity solution, the first arrival by
//!   Fermat's principle, found by fast sweeping (Zhao, "A fast sweeping method for eikonal
//!   equations", *Math. Comp.* 2005) with Godunov's upwind update. Crests (contours of φ)
//!   therefore turn toward the shallows and wrap around headlands (Snell's law
//!   `sin θ / c = const` over straight, parallel contours); the wave travels along `∇φ / k`.
//! * **Shoaling.** Energy flux is conserved along a ray, so the amplitude grows as
//!   `K_s = √(c_g₀ / c_g)` with the group speed `c_g = c/2 · (1 + 2kD / sinh 2kD)`. The
//!   refraction coefficient (the widening or narrowing of the ray tube) is not modelled: on
//!   straight, parallel contours it stays within 10 % of 1 down to the breaking depth for
//!   incidence under 30°.
//! * **Breaking.** A wave breaks where its height reaches the depth-limited `H = γ D`
//!   (McCowan 1894, γ = 0.78); inside the surf zone the height stays at γD (the saturated
//!   surf zone of Thornton & Guza 1983) and [`ShoreSample::breaking`] says by how much the
//!   shoaled height exceeds it (the renderer's foam).
//!
//! The surface is a single Gerstner wave on that field: height `a cos(φ − ωt)` and a
//! horizontal displacement `−λ a sin(φ − ωt)` along the local direction, with Tessendorf's
//! choppiness λ clamped below the fold (`λ a k ≤ 0.9`).
//!
//! Not modelled: diffraction beyond what the first arrival gives, reflection off the beach,
//! wave setup, currents, and more than one frequency (the FFT ocean's spectrum stays deep-water
//! and is faded by the renderer where the shore field takes over).

use crate::error::{OceanError, check};

/// McCowan's breaker index: a wave breaks when its height reaches γ times the depth.
pub const BREAKER_INDEX: f64 = 0.78;

/// The wavenumber k (rad/m) of angular frequency `omega` (rad/s) in water `depth` m deep
/// under gravity `g`: the root of `ω² = g k tanh(k D)` (deep water: ω²/g). Newton's method
/// from Eckart's approximation `ω²/(g √tanh(ω²D/g))`, to a relative 1e-12.
pub fn wavenumber(omega: f64, depth: f64, g: f64) -> f64 {
    let k0 = omega * omega / g;
    if !(depth > 0.0) || !depth.is_finite() {
        return if depth.is_infinite() { k0 } else { f64::NAN };
    }
    if k0 * depth > 20.0 {
        return k0;
    }
    let mut k = k0 / libm::sqrt(libm::tanh(k0 * depth));
    for _ in 0..50 {
        let t = libm::tanh(k * depth);
        let f = g * k * t - omega * omega;
        let df = g * t + g * k * depth * (1.0 - t * t);
        let step = f / df;
        k -= step;
        if step.abs() <= 1e-12 * k {
            break;
        }
    }
    k
}

/// The group speed (m/s) of wavenumber `k` in water `depth` m deep (phase speed `omega/k`).
pub fn group_speed(omega: f64, k: f64, depth: f64) -> f64 {
    let c = omega / k;
    let kd = k * depth;
    if kd > 20.0 || depth.is_infinite() {
        return 0.5 * c;
    }
    0.5 * c * (1.0 + 2.0 * kd / libm::sinh(2.0 * kd))
}

/// Water depth on a regular grid: cell (i, j) is at world (x, z) = origin + (i, j)·dx;
/// positive below the sea level, zero or negative on land.
#[derive(Debug, Clone, PartialEq)]
pub struct Bathymetry {
    pub nx: usize,
    pub nz: usize,
    /// Cell size, metres.
    pub dx: f32,
    /// World x, z of cell (0, 0).
    pub origin: [f32; 2],
    /// Depth of each cell, row by row (index `j * nx + i`), metres.
    pub depth: Vec<f32>,
}

impl Bathymetry {
    /// A grid of `nx` × `nz` cells of `dx` m from `origin`, its depth from `depth(x, z)`.
    pub fn from_fn(
        (nx, nz): (usize, usize),
        dx: f32,
        origin: [f32; 2],
        depth: impl Fn(f32, f32) -> f32,
    ) -> Bathymetry {
        let mut d = Vec::with_capacity(nx * nz);
        for j in 0..nz {
            for i in 0..nx {
                d.push(depth(origin[0] + i as f32 * dx, origin[1] + j as f32 * dx));
            }
        }
        Bathymetry {
            nx,
            nz,
            dx,
            origin,
            depth: d,
        }
    }
}

/// The swell that comes in from deep water.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Swell {
    /// Period, seconds (> 0).
    pub period: f32,
    /// Direction of travel in deep water (x, z); normalised on use.
    pub direction: [f32; 2],
    /// Deep-water amplitude (half the height), metres.
    pub amplitude: f32,
    /// Gravity, m/s².
    pub gravity: f32,
    /// Horizontal (Gerstner) displacement, 0 (none) ..= 1 (to the fold).
    pub choppiness: f32,
}

impl Default for Swell {
    fn default() -> Self {
        Swell {
            period: 8.0,
            direction: [1.0, 0.0],
            amplitude: 0.4,
            gravity: 9.81,
            choppiness: 0.6,
        }
    }
}

/// The surface of the shore waves at one point and time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShoreSample {
    /// Height above the sea level, metres.
    pub height: f32,
    /// Horizontal displacement (x, z) of the surface point, metres.
    pub displacement: [f32; 2],
    /// ∂h/∂x, ∂h/∂z of the height field.
    pub slope: [f32; 2],
    /// How far the shoaled height exceeds the depth-limited one, 0 (not breaking) ..= 1.
    pub breaking: f32,
    /// Local wavenumber, rad/m (0 on land).
    pub wavenumber: f32,
    /// The water's depth there, metres (bilinear, as the shader's; 10⁶ outside the grid).
    pub depth: f32,
}

/// The swell's field over a bathymetry: phase, amplitude, direction and breaking per cell.
#[derive(Debug, Clone)]
pub struct ShoreWaves {
    pub nx: usize,
    pub nz: usize,
    pub dx: f32,
    pub origin: [f32; 2],
    /// ω, rad/s.
    pub omega: f64,
    /// The deep-water wavenumber k₀, rad/m.
    pub k0: f64,
    /// Phase φ of each cell (radians; NaN on land).
    pub phase: Vec<f64>,
    /// Amplitude a of each cell, metres (0 on land).
    pub amplitude: Vec<f32>,
    /// Unit direction of travel ∇φ/|∇φ| of each cell.
    pub direction: Vec<[f32; 2]>,
    /// Wavenumber k(D) of each cell (0 on land).
    pub k: Vec<f32>,
    /// Breaking fraction of each cell ([`ShoreSample::breaking`]).
    pub breaking: Vec<f32>,
    /// Depth of each cell, metres (the bathymetry's).
    pub depth: Vec<f32>,
    choppiness: f32,
    /// [`ShoreWaves::texels`], made once.
    texels: (Vec<[f32; 4]>, Vec<[f32; 4]>),
}

/// Shallowest depth the swell is computed in, metres: shallower cells count as land.
const MIN_DEPTH: f64 = 0.05;

impl ShoreWaves {
    /// Whether `other` holds the same field to the bit (NaN phases on land included): a
    /// field solved again from the same bathymetry and settings is.
    pub fn identical(&self, other: &ShoreWaves) -> bool {
        fn bits<T: Copy, B: PartialEq>(a: &[T], b: &[T], f: impl Fn(T) -> B) -> bool {
            a.len() == b.len() && a.iter().zip(b).all(|(&x, &y)| f(x) == f(y))
        }
        let pair = |v: [f32; 2]| v.map(f32::to_bits);
        (self.nx, self.nz) == (other.nx, other.nz)
            && self.dx.to_bits() == other.dx.to_bits()
            && pair(self.origin) == pair(other.origin)
            && self.omega.to_bits() == other.omega.to_bits()
            && self.k0.to_bits() == other.k0.to_bits()
            && self.choppiness.to_bits() == other.choppiness.to_bits()
            && bits(&self.phase, &other.phase, f64::to_bits)
            && bits(&self.amplitude, &other.amplitude, f32::to_bits)
            && bits(&self.direction, &other.direction, pair)
            && bits(&self.k, &other.k, f32::to_bits)
            && bits(&self.breaking, &other.breaking, f32::to_bits)
            && bits(&self.depth, &other.depth, f32::to_bits)
    }

    /// Solve the field of `swell` over `bathy`. Errors name the parameter out of range.
    pub fn new(bathy: &Bathymetry, swell: &Swell) -> Result<ShoreWaves, OceanError> {
        check(
            "shore.period",
            swell.period as f64,
            swell.period > 0.0 && swell.period <= 60.0,
            "must be in (0, 60] seconds",
        )?;
        check(
            "shore.amplitude",
            swell.amplitude as f64,
            swell.amplitude >= 0.0 && swell.amplitude <= 20.0,
            "must be in [0, 20] metres",
        )?;
        check(
            "shore.gravity",
            swell.gravity as f64,
            swell.gravity > 0.0,
            "must be > 0",
        )?;
        check(
            "shore.choppiness",
            swell.choppiness as f64,
            (0.0..=1.0).contains(&swell.choppiness),
            "must be in [0, 1]",
        )?;
        check(
            "shore.dx",
            bathy.dx as f64,
            bathy.dx > 0.0,
            "the cell size must be > 0",
        )?;
        let len = (swell.direction[0] as f64).hypot(swell.direction[1] as f64);
        check(
            "shore.direction",
            len,
            len > 1e-6,
            "the direction must not be zero",
        )?;
        let (nx, nz) = (bathy.nx, bathy.nz);
        if nx < 2 || nz < 2 || bathy.depth.len() != nx * nz {
            return Err(OceanError::InvalidParameter {
                name: "shore.bathymetry",
                value: bathy.depth.len() as f64,
                requirement: "needs at least 2 × 2 cells and nx · nz depths",
            });
        }
        let g = swell.gravity as f64;
        let omega = std::f64::consts::TAU / swell.period as f64;
        let k0 = omega * omega / g;
        let d0 = [
            swell.direction[0] as f64 / len,
            swell.direction[1] as f64 / len,
        ];
        let h = bathy.dx as f64;
        let n = nx * nz;
        let mut k = vec![0.0f64; n];
        let mut phase = vec![f64::INFINITY; n];
        let mut fixed = vec![false; n];
        for j in 0..nz {
            for i in 0..nx {
                let c = j * nx + i;
                let d = bathy.depth[c] as f64;
                if !(d >= MIN_DEPTH) {
                    continue;
                }
                k[c] = wavenumber(omega, d, g);
                if k[c] * d >= std::f64::consts::PI {
                    // deep water: the incoming plane wave
                    let x = bathy.origin[0] as f64 + i as f64 * h;
                    let z = bathy.origin[1] as f64 + j as f64 * h;
                    phase[c] = k0 * (d0[0] * x + d0[1] * z);
                    fixed[c] = true;
                }
            }
        }
        if !fixed.iter().any(|&f| f) {
            // No deep water on the grid: the swell enters through the edge it meets most
            // squarely, as the plane wave's trace along that edge (which Snell's law keeps:
            // the phase's derivative along straight contours is k₀ sin θ₀ at every depth).
            let cells: Vec<usize> = if d0[0].abs() >= d0[1].abs() {
                let i = if d0[0] > 0.0 { 0 } else { nx - 1 };
                (0..nz).map(|j| j * nx + i).collect()
            } else {
                let j = if d0[1] > 0.0 { 0 } else { nz - 1 };
                (0..nx).map(|i| j * nx + i).collect()
            };
            for c in cells {
                if k[c] > 0.0 {
                    let x = bathy.origin[0] as f64 + (c % nx) as f64 * h;
                    let z = bathy.origin[1] as f64 + (c / nx) as f64 * h;
                    phase[c] = k0 * (d0[0] * x + d0[1] * z);
                    fixed[c] = true;
                }
            }
        }
        if !fixed.iter().any(|&f| f) {
            return Err(OceanError::InvalidParameter {
                name: "shore.bathymetry",
                value: bathy.depth.iter().fold(0.0f32, |a, &b| a.max(b)) as f64,
                requirement: "needs water (deeper than 5 cm) on the edge the swell comes in through",
            });
        }
        sweep(&mut phase, &fixed, &k, (nx, nz), h);
        let mut out = ShoreWaves {
            nx,
            nz,
            dx: bathy.dx,
            origin: bathy.origin,
            omega,
            k0,
            phase,
            amplitude: vec![0.0; n],
            direction: vec![[0.0; 2]; n],
            k: k.iter().map(|&v| v as f32).collect(),
            breaking: vec![0.0; n],
            depth: bathy.depth.clone(),
            choppiness: swell.choppiness,
            texels: (Vec::new(), Vec::new()),
        };
        let cg0 = 0.5 * omega / k0;
        for j in 0..nz {
            for i in 0..nx {
                let c = j * nx + i;
                if !out.phase[c].is_finite() {
                    out.phase[c] = f64::NAN;
                    continue;
                }
                let d = bathy.depth[c] as f64;
                let ks = (cg0 / group_speed(omega, k[c], d)).sqrt();
                let a = swell.amplitude as f64 * ks;
                let limit = 0.5 * BREAKER_INDEX * d;
                out.amplitude[c] = a.min(limit) as f32;
                out.breaking[c] = if a > limit && a > 0.0 {
                    ((a - limit) / a).min(1.0) as f32
                } else {
                    0.0
                };
                let gx = out.gradient(i, j, 0);
                let gz = out.gradient(i, j, 1);
                let gl = gx.hypot(gz);
                out.direction[c] = if gl > 0.0 {
                    [(gx / gl) as f32, (gz / gl) as f32]
                } else {
                    [d0[0] as f32, d0[1] as f32]
                };
            }
        }
        out.texels = out.texels();
        Ok(out)
    }

    /// ∂φ/∂x (axis 0) or ∂φ/∂z (axis 1) at cell (i, j): central differences where both
    /// neighbours are wet, else one-sided.
    fn gradient(&self, i: usize, j: usize, axis: usize) -> f64 {
        let at = |i: usize, j: usize| self.phase[j * self.nx + i];
        let h = self.dx as f64;
        let (lo, hi) = if axis == 0 {
            (
                (i > 0).then(|| at(i - 1, j)),
                (i + 1 < self.nx).then(|| at(i + 1, j)),
            )
        } else {
            (
                (j > 0).then(|| at(i, j - 1)),
                (j + 1 < self.nz).then(|| at(i, j + 1)),
            )
        };
        let c = at(i, j);
        let ok = |v: Option<f64>| v.filter(|v| v.is_finite());
        match (ok(lo), ok(hi)) {
            (Some(a), Some(b)) => (b - a) / (2.0 * h),
            (Some(a), None) => (c - a) / h,
            (None, Some(b)) => (b - c) / h,
            (None, None) => 0.0,
        }
    }

    /// Scale every cell's amplitude by `f(depth, cells to the nearest edge)` (a renderer that
    /// blends the field into another sea fades it where that one takes over and toward the
    /// grid's edges); [`ShoreWaves::texels`] and [`ShoreWaves::sample`] follow.
    pub fn scale_amplitude(&mut self, f: impl Fn(f32, usize) -> f32) {
        for j in 0..self.nz {
            for i in 0..self.nx {
                let c = j * self.nx + i;
                let edge = i.min(j).min(self.nx - 1 - i).min(self.nz - 1 - j);
                self.amplitude[c] *= f(self.depth[c], edge).clamp(0.0, 1.0);
            }
        }
        self.texels = self.texels();
    }

    /// The field as two RGBA32F textures of `nx` × `nz` texels (row by row), what a shader
    /// samples bilinearly: `[Re A, Im A, λ, depth]` with the complex amplitude `A = a e^{iφ}`
    /// (0 on land) and the cell's choppiness λ (below the fold), and
    /// `[direction x, direction z, k, breaking]`. Interpolating A, not φ, needs no unwrapping
    /// and fades the waves into the land's zeros.
    pub fn texels(&self) -> (Vec<[f32; 4]>, Vec<[f32; 4]>) {
        let n = self.nx * self.nz;
        let mut t0 = Vec::with_capacity(n);
        let mut t1 = Vec::with_capacity(n);
        for c in 0..n {
            let a = self.amplitude[c] as f64;
            let (re, im) = if self.phase[c].is_finite() {
                (a * libm::cos(self.phase[c]), a * libm::sin(self.phase[c]))
            } else {
                (0.0, 0.0)
            };
            let ak = a * self.k[c] as f64;
            let lambda = if ak > 0.0 {
                (self.choppiness as f64).min(0.9 / ak)
            } else {
                0.0
            };
            t0.push([re as f32, im as f32, lambda as f32, self.depth[c]]);
            let d = self.direction[c];
            t1.push([d[0], d[1], self.k[c], self.breaking[c]]);
        }
        (t0, t1)
    }

    /// The still-water depth at world (x, z) alone, bilinear on the grid (1e6 off it): the
    /// same number as [`ShoreWaves::sample`]'s `depth`, to the bit, without the swell's phase
    /// (its sine and cosine) and the other fields.
    pub fn depth(&self, x: f32, z: f32) -> f32 {
        let fx = (x - self.origin[0]) / self.dx;
        let fz = (z - self.origin[1]) / self.dx;
        if !(fx >= 0.0 && fz >= 0.0) || fx > (self.nx - 1) as f32 || fz > (self.nz - 1) as f32 {
            return 1e6;
        }
        let (i0, j0) = (
            (fx as usize).min(self.nx - 2),
            (fz as usize).min(self.nz - 2),
        );
        let (u, v) = (fx - i0 as f32, fz - j0 as f32);
        let c = j0 * self.nx + i0;
        let t0 = &self.texels.0;
        let mut d = 0.0f32;
        for (c, w) in [
            (c, (1.0 - u) * (1.0 - v)),
            (c + 1, u * (1.0 - v)),
            (c + self.nx, (1.0 - u) * v),
            (c + self.nx + 1, u * v),
        ] {
            d += w * t0[c][3];
        }
        d
    }

    /// The surface at world (x, z) and time `t`: the [`ShoreWaves::texels`] sampled
    /// bilinearly (clamped to the grid's edge cells; still water outside the grid), then
    /// `h = Re(A e^{−iωt})`, a horizontal displacement `−λ Im(A e^{−iωt})` along the direction
    /// and the slope `−k Im(A e^{−iωt})` along it — the shader's arithmetic.
    pub fn sample(&self, x: f32, z: f32, t: f64) -> ShoreSample {
        let fx = (x - self.origin[0]) / self.dx;
        let fz = (z - self.origin[1]) / self.dx;
        if !(fx >= 0.0 && fz >= 0.0) || fx > (self.nx - 1) as f32 || fz > (self.nz - 1) as f32 {
            return ShoreSample {
                height: 0.0,
                displacement: [0.0; 2],
                slope: [0.0; 2],
                breaking: 0.0,
                wavenumber: 0.0,
                depth: 1e6,
            };
        }
        let (i0, j0) = (
            (fx as usize).min(self.nx - 2),
            (fz as usize).min(self.nz - 2),
        );
        let (u, v) = (fx - i0 as f32, fz - j0 as f32);
        let c = j0 * self.nx + i0;
        let corners = [
            (c, (1.0 - u) * (1.0 - v)),
            (c + 1, u * (1.0 - v)),
            (c + self.nx, (1.0 - u) * v),
            (c + self.nx + 1, u * v),
        ];
        let (t0, t1) = (&self.texels.0, &self.texels.1);
        let mut a = [0.0f32; 4];
        let mut b = [0.0f32; 4];
        for &(c, w) in &corners {
            for q in 0..4 {
                a[q] += w * t0[c][q];
                b[q] += w * t1[c][q];
            }
        }
        let wt = (self.omega * t).rem_euclid(std::f64::consts::TAU);
        let (sw, cw) = (libm::sin(wt) as f32, libm::cos(wt) as f32);
        // A e^{−iωt} = (re cos ωt + im sin ωt) + i (im cos ωt − re sin ωt)
        let re = a[0] * cw + a[1] * sw;
        let im = a[1] * cw - a[0] * sw;
        let dl = (b[0] * b[0] + b[1] * b[1]).sqrt().max(1e-6);
        let dir = [b[0] / dl, b[1] / dl];
        ShoreSample {
            height: re,
            displacement: [-a[2] * im * dir[0], -a[2] * im * dir[1]],
            slope: [-b[2] * im * dir[0], -b[2] * im * dir[1]],
            breaking: b[3],
            wavenumber: b[2],
            depth: a[3],
        }
    }
}

/// Fast sweeping (Zhao 2005) of `|∇φ| = k` on an `nx` × `nz` grid of spacing `h`: `fixed`
/// cells keep their φ; every other wet cell (k > 0) takes Godunov's upwind update from its
/// smallest x and z neighbours, over the four sweep orders, until nothing changes by more
/// than 1e-9 (at most 16 rounds of four sweeps). Land cells (k = 0) stay infinite.
fn sweep(phi: &mut [f64], fixed: &[bool], k: &[f64], (nx, nz): (usize, usize), h: f64) {
    for _round in 0..16 {
        let mut change = 0.0f64;
        for order in 0..4 {
            for jj in 0..nz {
                let j = if order & 2 == 0 { jj } else { nz - 1 - jj };
                for ii in 0..nx {
                    let i = if order & 1 == 0 { ii } else { nx - 1 - ii };
                    let c = j * nx + i;
                    if fixed[c] || k[c] <= 0.0 {
                        continue;
                    }
                    let a = f64::min(
                        if i > 0 { phi[c - 1] } else { f64::INFINITY },
                        if i + 1 < nx {
                            phi[c + 1]
                        } else {
                            f64::INFINITY
                        },
                    );
                    let b = f64::min(
                        if j > 0 { phi[c - nx] } else { f64::INFINITY },
                        if j + 1 < nz {
                            phi[c + nx]
                        } else {
                            f64::INFINITY
                        },
                    );
                    let f = k[c] * h;
                    let new = if !a.is_finite() && !b.is_finite() {
                        continue;
                    } else if (a - b).abs() >= f || !a.is_finite() || !b.is_finite() {
                        a.min(b) + f
                    } else {
                        0.5 * (a + b + (2.0 * f * f - (a - b) * (a - b)).sqrt())
                    };
                    if new < phi[c] {
                        change = change.max(if phi[c].is_finite() {
                            phi[c] - new
                        } else {
                            f64::INFINITY
                        });
                        phi[c] = new;
                    }
                }
            }
        }
        if change <= 1e-9 {
            break;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const G: f64 = 9.81;

    #[test]
    fn wavenumber_solves_the_dispersion() {
        let omega = std::f64::consts::TAU / 8.0;
        for d in [0.1, 0.5, 2.0, 10.0, 50.0, 500.0] {
            let k = wavenumber(omega, d, G);
            let r = G * k * libm::tanh(k * d) / (omega * omega);
            assert!((r - 1.0).abs() < 1e-10, "depth {d}: {r}");
        }
        // limits: deep water ω²/g, shallow water ω/√(gD)
        assert!((wavenumber(omega, 1e4, G) - omega * omega / G).abs() < 1e-12);
        let shallow = wavenumber(omega, 0.05, G);
        assert!((shallow / (omega / (G * 0.05).sqrt()) - 1.0).abs() < 0.01);
        assert!(wavenumber(omega, 0.0, G).is_nan());
    }

    /// A beach whose depth falls linearly from 20 m to 0 over 400 m along x.
    fn beach(dx: f32) -> Bathymetry {
        let n = (520.0 / dx) as usize;
        Bathymetry::from_fn((n, 8), dx, [-100.0, 0.0], |x, _| 20.0 - 0.05 * x.max(0.0))
    }

    /// A field solved again from the same bathymetry and swell is identical; another swell's
    /// or another bathymetry's is not.
    #[test]
    fn a_field_solved_twice_is_identical() {
        let a = ShoreWaves::new(&beach(1.0), &Swell::default()).unwrap();
        let b = ShoreWaves::new(&beach(1.0), &Swell::default()).unwrap();
        assert!(a.identical(&b) && b.identical(&a));
        let swell = Swell {
            period: Swell::default().period * 1.1,
            ..Swell::default()
        };
        assert!(!a.identical(&ShoreWaves::new(&beach(1.0), &swell).unwrap()));
        assert!(!a.identical(&ShoreWaves::new(&beach(0.5), &Swell::default()).unwrap()));
    }

    /// The depth-only lookup is the sample's depth to the bit, on the grid, at its edges and
    /// off it.
    #[test]
    fn depth_is_the_samples_depth() {
        let w = ShoreWaves::new(&beach(1.0), &Swell::default()).unwrap();
        let mut n = 0;
        for i in -20..560 {
            for j in -3..12 {
                let (x, z) = (-100.0 + i as f32 * 1.07, j as f32 * 0.93 - 0.5);
                for t in [0.0, 3.7] {
                    let s = w.sample(x, z, t).depth;
                    assert_eq!(w.depth(x, z).to_bits(), s.to_bits(), "at ({x}, {z})");
                    n += 1;
                }
            }
        }
        assert_eq!(n, 580 * 15 * 2);
    }

    /// The phase speed of the wave train, measured on the surface: a zero crossing of the
    /// height is tracked over 0.25 s at several depths, and its speed is the one
    /// `ω² = g k tanh(k D)` gives there, within 5 %.
    #[test]
    fn crests_slow_down_as_the_dispersion_predicts() {
        let swell = Swell {
            period: 8.0,
            amplitude: 0.3,
            ..Default::default()
        };
        let w = ShoreWaves::new(&beach(0.25), &swell).unwrap();
        let omega = w.omega;
        let mut worst = 0.0f64;
        for depth in [16.0f64, 8.0, 4.0, 2.0, 1.0] {
            let x0 = ((20.0 - depth) / 0.05) as f32;
            let k = wavenumber(omega, depth, G);
            let half = (std::f64::consts::PI / k) as f32;
            // The zero down-crossing (h from + to − along x) nearest `near`, interpolated
            // between samples 1 cm apart: where cos(φ − ωt) = 0, whatever the amplitude's
            // shoaling does to the crests' shape.
            let crossing = |t: f64, near: f32| -> f32 {
                let h = |x: f32| w.sample(x, 3.0 * w.dx, t).height;
                let mut best: Option<f32> = None;
                let mut x = near - half;
                while x <= near + half {
                    let (a, b) = (h(x), h(x + 0.01));
                    if a > 0.0 && b <= 0.0 {
                        let at = x + 0.01 * a / (a - b);
                        if best.is_none_or(|c| (at - near).abs() < (c - near).abs()) {
                            best = Some(at);
                        }
                    }
                    x += 0.01;
                }
                best.expect("a crossing within half a wavelength")
            };
            let crest = crossing;
            let dt = 0.25;
            let a = crest(0.0, x0);
            let b = crest(dt, a);
            let measured = (b - a) as f64 / dt;
            // at the depth where the crossing is (it can be half a wavelength from x0)
            let depth = 20.0 - 0.05 * 0.5 * (a + b) as f64;
            let predicted = omega / wavenumber(omega, depth, G);
            let err = (measured / predicted - 1.0).abs();
            assert!(err.is_finite());
            eprintln!(
                "depth {depth:>5.2} m: crossing speed {measured:.3} m/s, dispersion {predicted:.3} m/s ({:+.2} %)",
                100.0 * (measured / predicted - 1.0)
            );
            worst = worst.max(err);
        }
        assert!(worst < 0.05, "worst {:.2} %", 100.0 * worst);
    }

    /// Crests turn toward the beach: over straight, parallel depth contours a swell that comes
    /// in from deep water at 40° from the beach's normal leaves each depth at the angle of
    /// Snell's law, `sin θ = sin θ₀ · c(D)/c₀`, within 2° (first-order fast sweeping on 2 m
    /// cells). The grid is tall enough that the rays reaching the measured row entered it
    /// through the deep water (the swell's boundary), not through its lower edge.
    #[test]
    fn crests_turn_toward_the_beach_by_snells_law() {
        let th0 = 40f64.to_radians();
        let swell = Swell {
            period: 10.0,
            direction: [th0.cos() as f32, th0.sin() as f32],
            amplitude: 0.3,
            ..Default::default()
        };
        let b = Bathymetry::from_fn((560, 420), 2.0, [-100.0, -740.0], |x, _| {
            (100.0 - 0.1 * x.max(0.0)).max(-1.0)
        });
        let w = ShoreWaves::new(&b, &swell).unwrap();
        let c0 = w.omega / w.k0;
        let row = (740.0 / 2.0) as usize;
        let mut worst = 0.0f64;
        for depth in [40.0f64, 12.0, 6.0, 3.0, 1.5] {
            let i = (((100.0 - depth) / 0.1 + 100.0) / 2.0).round() as usize;
            let d = w.direction[row * w.nx + i];
            let got = (d[1] as f64).atan2(d[0] as f64).to_degrees();
            let c = w.omega / wavenumber(w.omega, depth, G);
            let want = (th0.sin() * c / c0).asin().to_degrees();
            eprintln!("depth {depth:>4} m: {got:.2}° (Snell {want:.2}°)");
            worst = worst.max((got - want).abs());
        }
        assert!(worst < 2.0, "worst {worst:.2}°");
    }

    /// Shoaling raises the amplitude by √(c_g₀/c_g) until the height reaches 0.78 D; beyond,
    /// the wave is breaking and its height is depth-limited.
    #[test]
    fn waves_shoal_then_break() {
        let swell = Swell {
            period: 8.0,
            amplitude: 0.5,
            ..Default::default()
        };
        let w = ShoreWaves::new(&beach(0.5), &swell).unwrap();
        let at = |depth: f64| {
            let x = ((20.0 - depth) / 0.05 + 100.0) / 0.5;
            4 * w.nx + x as usize
        };
        let cg0 = 0.5 * w.omega / w.k0;
        let deep = at(10.0);
        let kd = wavenumber(w.omega, 10.0, G);
        let ks = (cg0 / group_speed(w.omega, kd, 10.0)).sqrt();
        assert!((w.amplitude[deep] as f64 / (0.5 * ks) - 1.0).abs() < 1e-4);
        assert_eq!(w.breaking[deep], 0.0);
        let shallow = at(0.5);
        assert!((w.amplitude[shallow] as f64 - 0.5 * BREAKER_INDEX * 0.5).abs() < 1e-3);
        assert!(w.breaking[shallow] > 0.3, "{}", w.breaking[shallow]);
        // on land: still water
        let s = w.sample(450.0, 2.0, 3.0);
        assert_eq!(s.height, 0.0);
    }

    #[test]
    fn bad_input_names_the_parameter() {
        let b = beach(1.0);
        let bad = |s: Swell| match ShoreWaves::new(&b, &s) {
            Err(OceanError::InvalidParameter { name, .. }) => name,
            other => panic!("{other:?}"),
        };
        assert_eq!(
            bad(Swell {
                period: 0.0,
                ..Default::default()
            }),
            "shore.period"
        );
        assert_eq!(
            bad(Swell {
                direction: [0.0, 0.0],
                ..Default::default()
            }),
            "shore.direction"
        );
        assert_eq!(
            bad(Swell {
                amplitude: f32::NAN,
                ..Default::default()
            }),
            "shore.amplitude"
        );
        let land = Bathymetry::from_fn((8, 8), 1.0, [0.0, 0.0], |_, _| -0.5);
        assert!(matches!(
            ShoreWaves::new(&land, &Swell::default()),
            Err(OceanError::InvalidParameter {
                name: "shore.bathymetry",
                ..
            })
        ));
    }
}
