//! One simulated frame: the packed FP32 arrays the renderer uploads, and the physics queries
//! that sample them exactly as the renderer does.
//!
//! # Layout
//!
//! Texel (i, j) — column i, row j, array index `j * N + i` — is the grid point at world
//! x = i·L/N, z = j·L/N; the patch repeats with period L in x and z.
//!
//! * [`OceanFrame::displacement_j`]: `[λ·Dx, h, λ·Dz, J]` in metres (J dimensionless).
//!   The grid point p is drawn at world position (p.x + λDx, h, p.z + λDz).
//! * [`OceanFrame::slopes`]: `[∂h/∂x, ∂h/∂z, nx, nz]`. (∂h/∂x, ∂h/∂z) are the height slopes
//!   along the grid. (nx, J, nz), with J from `displacement_j.w`, is the exact unnormalised
//!   normal ∂P/∂z × ∂P/∂x of the displaced surface P(p); for λ = 0 it is (−∂h/∂x, 1, −∂h/∂z).
//! * [`OceanFrame::velocity`] (if enabled): `[vx, vy, vz, 0]`, the velocity of the surface
//!   point drawn from grid point p, m/s.
//!
//! # The filter
//!
//! Every query samples these arrays with **bilinear filtering and periodic (repeat)
//! wrapping**, in f32, in this exact form (u = x·N/L, v = z·N/L, i0 = ⌊u⌋, fx = u − i0,
//! likewise j0, fz; indices taken mod N):
//!
//! ```text
//! value = mix(mix(T[i0,j0], T[i0+1,j0], fx), mix(T[i0,j0+1], T[i0+1,j0+1], fx), fz)
//! mix(a, b, t) = a·(1 − t) + b·t
//! ```
//!
//! A GPU that samples the same Rgba32Float textures with linear filtering and repeat
//! addressing must use the normalised coordinate `uv = (x/L + 0.5/N, z/L + 0.5/N)` (texel
//! centres sit at half-texel offsets). Hardware filtering quantises fx, fz to ~8 bits and
//! `Rgba32Float` filtering needs the `FLOAT32_FILTERABLE` feature in wgpu, so a vertex
//! shader that must match physics to the millimetre should do the four `textureLoad`s and the
//! `mix` above itself.
//!
//! # Queries
//!
//! The rendered surface is parametric: grid point p is drawn at p + λD(p). To find what lies
//! above a world point q = (x, z), the queries solve p + λD(p) = q for p — a fixed-point
//! step p ← q − λD(p), then Newton steps with the bilinear Jacobian (falling back to
//! the plain fixed-point step near folds) until the residual is below 10 µm or 8 iterations
//! have run — and then sample height, normal and velocity at p. All queries take `&self`;
//! `OceanFrame` is `Send + Sync`, so any number of threads may query one frame at once.

use crate::physics::{SurfaceSample, WaterSurface};

/// Residual at which the inversion stops, metres.
pub const INVERSION_TOLERANCE: f64 = 1e-5;
/// Most Newton / fixed-point iterations of the inversion.
pub const INVERSION_MAX_ITERS: u32 = 8;

/// The output of one [`crate::Ocean::step`]. See the [module docs](self) for the layout and
/// the filter.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct OceanFrame {
    pub(crate) n: usize,
    pub(crate) patch: f64,
    pub(crate) choppiness: f64,
    pub(crate) time: f64,
    pub(crate) displacement_j: Vec<[f32; 4]>,
    pub(crate) slopes: Vec<[f32; 4]>,
    pub(crate) velocity: Option<Vec<[f32; 4]>>,
}

impl OceanFrame {
    pub(crate) fn empty(n: usize, patch: f64, choppiness: f64, velocity: bool) -> Self {
        let mut f = Self::default();
        f.reset(n, patch, choppiness, velocity);
        f
    }

    /// Makes the buffers match the grid (allocates only if they do not).
    pub(crate) fn reset(&mut self, n: usize, patch: f64, choppiness: f64, velocity: bool) {
        self.n = n;
        self.patch = patch;
        self.choppiness = choppiness;
        let len = n * n;
        self.displacement_j.resize(len, [0.0; 4]);
        self.slopes.resize(len, [0.0; 4]);
        if velocity {
            self.velocity
                .get_or_insert_with(Vec::new)
                .resize(len, [0.0; 4]);
        } else {
            self.velocity = None;
        }
    }

    /// Grid size N.
    pub fn size(&self) -> usize {
        self.n
    }
    /// Patch size L in metres.
    pub fn patch(&self) -> f64 {
        self.patch
    }
    /// The choppiness λ the displacement is scaled by.
    pub fn choppiness(&self) -> f64 {
        self.choppiness
    }
    /// Simulated time in seconds.
    pub fn time(&self) -> f64 {
        self.time
    }
    /// `[λDx, h, λDz, J]` per texel, row-major (`j * N + i`). For an Rgba32Float texture.
    pub fn displacement_j(&self) -> &[[f32; 4]] {
        &self.displacement_j
    }
    /// `[∂h/∂x, ∂h/∂z, nx, nz]` per texel, row-major. For an Rgba32Float texture.
    pub fn slopes(&self) -> &[[f32; 4]] {
        &self.slopes
    }
    /// `[vx, vy, vz, 0]` per texel if velocities were enabled
    /// ([`crate::OceanParams::velocity`]).
    pub fn velocity(&self) -> Option<&[[f32; 4]]> {
        self.velocity.as_deref()
    }
    /// `displacement_j` as bytes, ready for `queue.write_texture` (bytes per row = 16·N).
    pub fn displacement_j_bytes(&self) -> &[u8] {
        bytemuck::cast_slice(&self.displacement_j)
    }
    /// `slopes` as bytes (bytes per row = 16·N).
    pub fn slopes_bytes(&self) -> &[u8] {
        bytemuck::cast_slice(&self.slopes)
    }

    /// Texel (i, j) of `displacement_j` (indices wrap).
    pub fn texel(&self, i: i64, j: i64) -> [f32; 4] {
        let m = self.n as i64 - 1;
        self.displacement_j[((j & m) as usize) * self.n + (i & m) as usize]
    }

    /// The forward map, as the vertex shader draws it: the surface point of world grid point
    /// (px, pz), i.e. (px + λDx(p), h(p), pz + λDz(p)) with the bilinear filter.
    pub fn displaced_point(&self, px: f32, pz: f32) -> [f32; 3] {
        let (u, v) = self.to_texel(px, pz);
        let d = self.bilinear(&self.displacement_j, u, v);
        [px + d[0], d[1], pz + d[2]]
    }

    /// Bilinear, periodic sample of `displacement_j` at world grid point (px, pz), without
    /// inversion: `[λDx, h, λDz, J]`.
    pub fn sample_grid(&self, px: f32, pz: f32) -> [f32; 4] {
        let (u, v) = self.to_texel(px, pz);
        self.bilinear(&self.displacement_j, u, v)
    }

    /// Bilinear, periodic sample of a packed array at texel coordinates (u, v).
    #[inline]
    fn bilinear(&self, field: &[[f32; 4]], u: f64, v: f64) -> [f32; 4] {
        let (c, fx, fz) = self.cell(u, v);
        let t = [field[c[0]], field[c[1]], field[c[2]], field[c[3]]];
        let mut out = [0.0f32; 4];
        for k in 0..4 {
            let a = mix(t[0][k], t[1][k], fx);
            let b = mix(t[2][k], t[3][k], fx);
            out[k] = mix(a, b, fz);
        }
        out
    }

    /// Indices of the four texels around (u, v) — (i0,j0), (i0+1,j0), (i0,j0+1),
    /// (i0+1,j0+1) — and the fractions.
    #[inline]
    fn cell(&self, u: f64, v: f64) -> ([usize; 4], f32, f32) {
        let n = self.n;
        let m = n as i64 - 1;
        // (`trig::floor`: no library call on baseline x86-64, which has no `roundsd`.)
        let (uf, vf) = (crate::trig::floor(u), crate::trig::floor(v));
        // `as` saturates (NaN → 0), and the mask keeps every index in range.
        let (i0, j0) = (uf as i64, vf as i64);
        let (fx, fz) = ((u - uf) as f32, (v - vf) as f32);
        let (i0u, i1u) = ((i0 & m) as usize, ((i0 + 1) & m) as usize);
        let (r0, r1) = (((j0 & m) as usize) * n, (((j0 + 1) & m) as usize) * n);
        ([r0 + i0u, r0 + i1u, r1 + i0u, r1 + i1u], fx, fz)
    }

    /// Solves p + λD(p) = q in texel units. Returns (p, residual in texels, iterations).
    #[inline]
    fn invert(&self, qu: f64, qv: f64) -> (f64, f64, f64, u32) {
        let d = &self.displacement_j;
        let scale = self.n as f64 / self.patch;
        let tol = INVERSION_TOLERANCE * scale;
        // First a fixed-point step from p = q.
        let s = self.bilinear(d, qu, qv);
        let (mut pu, mut pv) = (qu - s[0] as f64 * scale, qv - s[2] as f64 * scale);
        let mut res = f64::INFINITY;
        let mut it = 1;
        while it <= INVERSION_MAX_ITERS {
            let (c, fx, fz) = self.cell(pu, pv);
            let t = [d[c[0]], d[c[1]], d[c[2]], d[c[3]]];
            // Displacement (x and z channels) and its bilinear derivatives, in texels.
            let mut dd = [0.0f64; 2];
            let mut du = [0.0f64; 2];
            let mut dv = [0.0f64; 2];
            for (o, ch) in [0usize, 2].into_iter().enumerate() {
                let a = mix(t[0][ch], t[1][ch], fx);
                let b = mix(t[2][ch], t[3][ch], fx);
                dd[o] = mix(a, b, fz) as f64 * scale;
                du[o] = mix(t[1][ch] - t[0][ch], t[3][ch] - t[2][ch], fz) as f64 * scale;
                dv[o] = (b - a) as f64 * scale;
            }
            let rx = pu + dd[0] - qu;
            let rz = pv + dd[1] - qv;
            res = (rx * rx + rz * rz).sqrt();
            if !(res > tol) {
                break;
            }
            let (m00, m01, m10, m11) = (1.0 + du[0], dv[0], du[1], 1.0 + dv[1]);
            let det = m00 * m11 - m01 * m10;
            if det > 0.05 {
                pu -= (m11 * rx - m01 * rz) / det;
                pv -= (m00 * rz - m10 * rx) / det;
            } else {
                // Near a fold: plain fixed-point step.
                pu -= rx;
                pv -= rz;
            }
            it += 1;
        }
        (pu, pv, res, it.min(INVERSION_MAX_ITERS))
    }

    /// Wrapped texel coordinates of world (x, z).
    #[inline]
    fn to_texel(&self, x: f32, z: f32) -> (f64, f64) {
        let n = self.n as f64;
        let s = n / self.patch;
        ((x as f64 * s).rem_euclid(n), (z as f64 * s).rem_euclid(n))
    }
}

#[inline(always)]
fn mix(a: f32, b: f32, t: f32) -> f32 {
    a * (1.0 - t) + b * t
}

impl WaterSurface for OceanFrame {
    fn sample(&self, x: f32, z: f32) -> SurfaceSample {
        let (qu, qv) = self.to_texel(x, z);
        let (pu, pv, res, iterations) = self.invert(qu, qv);
        let d = self.bilinear(&self.displacement_j, pu, pv);
        let s = self.bilinear(&self.slopes, pu, pv);
        let nrm = normalize([s[2], d[3], s[3]]);
        let texel = self.patch / self.n as f64;
        let velocity = self.velocity.as_deref().map(|v| {
            let v = self.bilinear(v, pu, pv);
            [v[0], v[1], v[2]]
        });
        SurfaceSample {
            position: [x, d[1], z],
            normal: nrm,
            jacobian: d[3],
            grid_point: [
                (x as f64 + (pu - qu) * texel) as f32,
                (z as f64 + (pv - qv) * texel) as f32,
            ],
            velocity,
            residual: (res * texel) as f32,
            iterations,
        }
    }

    fn height_at(&self, x: f32, z: f32) -> f32 {
        let (qu, qv) = self.to_texel(x, z);
        let (pu, pv, _, _) = self.invert(qu, qv);
        self.bilinear(&self.displacement_j, pu, pv)[1]
    }
}

/// Normalised vector (NaN in → NaN out; zero stays zero).
pub(crate) fn normalize(v: [f32; 3]) -> [f32; 3] {
    let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    if l > 0.0 {
        [v[0] / l, v[1] / l, v[2] / l]
    } else {
        v
    }
}
