//! The water between two simulated instants: a linear blend of two [`WaterSurface`]s, so that
//! the bodies' fixed step (1/120 s) can run on ocean frames computed at a coarser fixed
//! cadence (1/30 s, see [`super::bodies`]). Each sample is the surface above the same (x, z)
//! on both frames, blended: heights, normals (renormalised), Jacobians and velocities.

use seafrost_ocean::{SurfaceSample, WaterSurface};

/// `(1 − w) · a + w · b`, w in [0, 1].
pub struct Blend<'a> {
    pub a: &'a dyn WaterSurface,
    pub b: &'a dyn WaterSurface,
    pub w: f32,
}

fn lerp3(a: [f32; 3], b: [f32; 3], w: f32) -> [f32; 3] {
    [
        a[0] + (b[0] - a[0]) * w,
        a[1] + (b[1] - a[1]) * w,
        a[2] + (b[2] - a[2]) * w,
    ]
}

impl WaterSurface for Blend<'_> {
    fn sample(&self, x: f32, z: f32) -> SurfaceSample {
        let (a, b, w) = (self.a.sample(x, z), self.b.sample(x, z), self.w);
        let n = lerp3(a.normal, b.normal, w);
        let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt().max(1e-12);
        SurfaceSample {
            position: lerp3(a.position, b.position, w),
            normal: n.map(|c| c / len),
            jacobian: a.jacobian + (b.jacobian - a.jacobian) * w,
            grid_point: [
                a.grid_point[0] + (b.grid_point[0] - a.grid_point[0]) * w,
                a.grid_point[1] + (b.grid_point[1] - a.grid_point[1]) * w,
            ],
            velocity: match (a.velocity, b.velocity) {
                (Some(va), Some(vb)) => Some(lerp3(va, vb, w)),
                _ => None,
            },
            residual: a.residual.max(b.residual),
            iterations: a.iterations.max(b.iterations),
        }
    }

    fn height_at(&self, x: f32, z: f32) -> f32 {
        let (a, b) = (self.a.height_at(x, z), self.b.height_at(x, z));
        a + (b - a) * self.w
    }

    fn velocity_at(&self, x: f32, z: f32) -> Option<[f32; 3]> {
        match (self.a.velocity_at(x, z), self.b.velocity_at(x, z)) {
            (Some(va), Some(vb)) => Some(lerp3(va, vb, self.w)),
            _ => None,
        }
    }
}
