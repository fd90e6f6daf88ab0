//! The drawn surface near the shore, for physics queries (`WaterNow`, the bodies' twin): the
//! deep-water waves faded toward the waterline plus the shore's swell, as `water.surface`'s
//! vertex stage builds it (`surface_point` in water_common.wgsl).
//!
//! The water pass moves every grid point p (world x, z) to
//! `X(p) = p + f(p) D(p) + S(p)` at height `f(p) h(p) + s(p)`, with D, h the waves'
//! displacement and height over p, f = smoothstep(0, `fft_depth`, depth) the hand-over and
//! S, s the swell's displacement and height ([`seafrost_ocean::ShoreWaves::sample`]). A physics
//! query asks for the height over a world point x, so X(p) = x must be solved for p. The waves
//! are only known through their own Eulerian samples (`WaterSurface::sample` at q gives the
//! grid point p(q) with p + D(p) = q, hence D(p) = q − p and h(p)), so the solve iterates on q:
//! from q = x, sample the waves at q, build X(p(q)), and move q by x − X(p(q)). Each step
//! removes the error but for the slopes of the displacements (well under 1 on a sea that does
//! not fold), so a few steps converge to millimetres (`tests/water/water_shore.rs` measures
//! it against the drawn points). The normal is the height's slope by central differences.
//!
//! Where the water is deeper than twice `fft_depth` the hand-over is the waves whole and no
//! swell (`super::hand_over`), and the query is the waves' own sample, to the bit.

use seafrost_ocean::shore::ShoreWaves;
use seafrost_ocean::{SurfaceSample, WaterSurface};

/// Steps of the solve for the grid point.
const SOLVE_STEPS: usize = 6;
/// Half the spacing of the normal's central differences, metres.
const NORMAL_STEP: f32 = 0.1;

/// The waves `base` with the shore's hand-over and swell (`shore` at the water's time `t`).
pub struct Shored<'a> {
    pub base: &'a dyn WaterSurface,
    pub shore: &'a ShoreWaves,
    /// Depth (m) below which the waves fade out toward the waterline (`[render.shore]`).
    pub fft_depth: f32,
    /// The water's time (the shader's phase).
    pub t: f64,
}

fn smoothstep(a: f32, b: f32, x: f32) -> f32 {
    let t = ((x - a) / (b - a).max(1e-3)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

impl Shored<'_> {
    /// Whether the shore changes nothing at x (deep water, or outside its grid).
    fn untouched(&self, x: f32, z: f32) -> bool {
        self.shore.depth(x, z) >= 2.0 * self.fft_depth
    }

    /// The drawn surface over the world point (x, z): its height, the waves' sample at the
    /// solved q (for the velocity and the Jacobian), the grid point and the hand-over there.
    fn solve(&self, x: f32, z: f32) -> (f32, SurfaceSample, [f32; 2], f32) {
        let mut q = [x, z];
        let mut out = None;
        for _ in 0..SOLVE_STEPS {
            let w = self.base.sample(q[0], q[1]);
            let p = w.grid_point;
            let d = [q[0] - p[0], q[1] - p[1]];
            let sw = self.shore.sample(p[0], p[1], self.t);
            let f = smoothstep(0.0, self.fft_depth, sw.depth);
            let xp = [
                p[0] + f * d[0] + sw.displacement[0],
                p[1] + f * d[1] + sw.displacement[1],
            ];
            let h = f * w.position[1] + sw.height;
            let e = [x - xp[0], z - xp[1]];
            q = [q[0] + e[0], q[1] + e[1]];
            out = Some((h, w, p, f));
            if e[0].abs() + e[1].abs() < 1e-4 {
                break;
            }
        }
        out.expect("at least one step")
    }
}

impl WaterSurface for Shored<'_> {
    fn sample(&self, x: f32, z: f32) -> SurfaceSample {
        if self.untouched(x, z) {
            return self.base.sample(x, z);
        }
        let (h, w, p, f) = self.solve(x, z);
        let e = NORMAL_STEP;
        let hx = self.solve(x + e, z).0 - self.solve(x - e, z).0;
        let hz = self.solve(x, z + e).0 - self.solve(x, z - e).0;
        let (sx, sz) = (hx / (2.0 * e), hz / (2.0 * e));
        let len = (sx * sx + 1.0 + sz * sz).sqrt();
        SurfaceSample {
            position: [x, h, z],
            normal: [-sx / len, 1.0 / len, -sz / len],
            jacobian: w.jacobian,
            grid_point: p,
            // The waves' orbital velocity, faded as they are (the swell's is left out).
            velocity: w.velocity.map(|v| v.map(|c| c * f)),
            residual: w.residual,
            iterations: w.iterations,
        }
    }

    fn height_at(&self, x: f32, z: f32) -> f32 {
        if self.untouched(x, z) {
            return self.base.height_at(x, z);
        }
        self.solve(x, z).0
    }
}
