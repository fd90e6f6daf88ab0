//! Measuring a wake on a height field: the Kelvin half-angle of the wedge behind a body that
//! moved along +x (shared by the tests of [`crate::WakeField`] and of the renderer's GPU wave
//! field and its CPU twin, `seafrost::water::interaction`).
//!
//! On each cross-section `d` metres behind the body, the envelope is |h| maximised over a
//! wavelength (2π U²/g) along the track and mirrored across it; the wake's edge is the
//! outermost point where the envelope is still half its largest value on that section; the
//! half-angle is the atan of the least-squares slope of edge against distance behind, over
//! `range` metres behind. Kelvin's answer for deep water is asin(1/3) = 19.47° at any speed.

/// A row-major height grid (x fastest) of `nx` × `nz` cells of `dx` metres, cell (0, 0) at
/// world `origin`; the track runs along +x at the grid's middle row (`nz / 2`).
pub struct Grid<'a> {
    pub h: &'a [f32],
    pub nx: usize,
    pub nz: usize,
    pub dx: f32,
    pub origin: [f32; 2],
}

/// Envelope rows: for each cross-section behind the body (at world x `body_x`, speed
/// `speed`), its distance behind and the envelope from the track outwards. `skip` cells at the
/// grid's edges (its absorbing border) are left out.
pub fn sections(
    g: &Grid,
    body_x: f32,
    speed: f32,
    gravity: f32,
    skip: usize,
) -> Vec<(f32, Vec<f32>)> {
    let (nx, nz, h) = (g.nx, g.nz, g.h);
    let jc = nz / 2;
    let lambda = std::f32::consts::TAU * speed * speed / gravity;
    let half = (0.5 * lambda / g.dx).ceil() as i64;
    let mut out = vec![];
    for i in 0..nx {
        let x = g.origin[0] + i as f32 * g.dx;
        let d = body_x - x;
        if d < 2.0 || i < skip + 4 {
            continue;
        }
        let env: Vec<f32> = (jc..nz - skip)
            .map(|j| {
                let mut m = 0.0f32;
                for di in -half..=half {
                    let ii = (i as i64 + di).clamp(0, nx as i64 - 1) as usize;
                    m = m
                        .max(h[j * nx + ii].abs())
                        .max(h[(2 * jc - j) * nx + ii].abs());
                }
                m
            })
            .collect();
        out.push((d, env));
    }
    out
}

/// The wake's half-angle in degrees (see the module doc), over `range` metres behind.
pub fn wake_angle(
    g: &Grid,
    body_x: f32,
    speed: f32,
    gravity: f32,
    skip: usize,
    range: (f32, f32),
) -> f32 {
    let (mut sdd, mut sdy) = (0.0f32, 0.0f32);
    for (d, env) in sections(g, body_x, speed, gravity, skip) {
        if !(range.0..=range.1).contains(&d) {
            continue;
        }
        let peak = env.iter().cloned().fold(0.0, f32::max);
        let edge = env.iter().rposition(|&e| e >= 0.5 * peak).unwrap_or(0);
        let y = edge as f32 * g.dx;
        sdd += d * d;
        sdy += d * y;
    }
    (sdy / sdd).atan().to_degrees()
}
