//! The CPU twin of `water.decals`: where each decal lies at a time ([`place`]), what it puts on
//! one point of the water ([`value`], the very arithmetic of `decals.wgsl`'s fragment stage),
//! and the whole map ([`raster`]). The tests compare the GPU's map with [`raster`].

use crate::scene::{DecalKind, WaterDecal};

/// One decal as a frame draws it (`Placed` in decals.wgsl): placed in time on the CPU.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Placed {
    /// Centre x, z; half width, half length (m).
    pub centre_half: [f32; 4],
    /// cos and sin of the turn; the amount (strength × fade); the soft edge's width.
    pub turn_amount: [f32; 4],
    /// Channel (0 foam, 1 oil); outline exponent (4: a rounded rectangle, 2: an ellipse);
    /// bounding radius (m); 0.
    pub shape: [f32; 4],
}

/// `x²(3 − 2x)` on `x` clamped to 0..=1 (the WGSL's `ease`).
pub fn ease(x: f32) -> f32 {
    let x = x.clamp(0.0, 1.0);
    x * x * (3.0 - 2.0 * x)
}

/// Decal `d` at scene time `t`, or None when it is not on the water then (before its start,
/// after its end, or faded to nothing).
pub fn place(d: &WaterDecal, t: f32) -> Option<Placed> {
    if !d.alive(t) {
        return None;
    }
    let age = t - d.start;
    let mut amount = d.strength;
    if d.fade > 0.0 {
        amount *= ease(age / d.fade);
        if d.lifetime > 0.0 {
            amount *= ease((d.lifetime - age) / d.fade);
        }
    }
    if amount <= 0.0 {
        return None;
    }
    let hx = 0.5 * (d.size[0] + d.growth * age);
    let hz = 0.5 * (d.size[1] + d.growth * age);
    let a = d.rotation_deg.to_radians();
    let (channel, power) = match d.kind {
        DecalKind::Foam => (0.0, 4.0),
        DecalKind::Oil => (1.0, 2.0),
    };
    Some(Placed {
        centre_half: [
            d.position[0] + d.velocity[0] * age,
            d.position[1] + d.velocity[1] * age,
            hx,
            hz,
        ],
        turn_amount: [a.cos(), a.sin(), amount, d.softness],
        shape: [channel, power, hx.hypot(hz), 0.0],
    })
}

/// What decal `p` puts on the water at world (x, z): its amount inside its outline, falling
/// to 0 across the soft edge. The outline is `e = (|u|ᵏ + |v|ᵏ)^(1/k) = 1` in the decal's
/// own axes scaled by its half sizes (k = 4 for foam, 2 for oil); the edge runs from
/// `e = 1 − softness` to `e = 1`.
pub fn value(p: &Placed, x: f32, z: f32) -> f32 {
    let [cx, cz, hx, hz] = p.centre_half;
    let [c, s, amount, soft] = p.turn_amount;
    let (dx, dz) = (x - cx, z - cz);
    let u = (c * dx + s * dz) / hx;
    let v = (c * dz - s * dx) / hz;
    let (u2, v2) = (u * u, v * v);
    let e = if p.shape[1] > 3.0 {
        (u2 * u2 + v2 * v2).sqrt().sqrt()
    } else {
        (u2 + v2).sqrt()
    };
    let inside = if soft > 0.0 {
        1.0 - ease((e - (1.0 - soft)) / soft.max(1e-6))
    } else if e < 1.0 {
        1.0
    } else {
        0.0
    };
    amount * inside
}

/// The map's window: texel (i, j)'s centre is at world `(origin + (i + ½, j + ½) · cell)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Window {
    pub origin: [f32; 2],
    pub cell: f32,
    pub cells: u32,
}

impl Window {
    /// `cells`² cells of `cell` m around `camera` (x, z), its origin on whole cells so that
    /// the map does not crawl as the camera moves.
    pub fn around(camera: [f32; 2], cell: f32, cells: u32) -> Window {
        let half = cells as f32 * 0.5;
        let snap = |v: f32| ((v / cell).floor() - half) * cell;
        Window {
            origin: [snap(camera[0]), snap(camera[1])],
            cell,
            cells,
        }
    }

    /// As the shaders take it: origin x, z (m), cell (m), cells per side.
    pub fn words(&self) -> [f32; 4] {
        [self.origin[0], self.origin[1], self.cell, self.cells as f32]
    }

    /// Whether a decal of bounding radius `r` at (x, z) reaches into the window.
    pub fn reaches(&self, x: f32, z: f32, r: f32) -> bool {
        let w = self.cells as f32 * self.cell;
        x + r >= self.origin[0]
            && x - r <= self.origin[0] + w
            && z + r >= self.origin[1]
            && z - r <= self.origin[1] + w
    }
}

/// The map: (foam, oil) of every texel, row j along +z, each the sum over the decals.
pub fn raster(placed: &[Placed], w: &Window) -> Vec<[f32; 2]> {
    let n = w.cells as usize;
    let mut out = vec![[0.0f32; 2]; n * n];
    for p in placed {
        let [cx, cz, _, _] = p.centre_half;
        let r = p.shape[2];
        let range = |c: f32, o: f32| {
            let lo = (((c - r - o) / w.cell).floor() as i64 - 1).clamp(0, n as i64) as usize;
            let hi = (((c + r - o) / w.cell).ceil() as i64 + 1).clamp(0, n as i64) as usize;
            lo..hi
        };
        let ch = if p.shape[0] > 0.5 { 1 } else { 0 };
        for j in range(cz, w.origin[1]) {
            for i in range(cx, w.origin[0]) {
                let x = w.origin[0] + (i as f32 + 0.5) * w.cell;
                let z = w.origin[1] + (j as f32 + 0.5) * w.cell;
                out[j * n + i][ch] += value(p, x, z);
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn decal() -> WaterDecal {
        WaterDecal {
            size: [8.0, 4.0],
            softness: 0.25,
            ..Default::default()
        }
    }

    #[test]
    fn the_outline_and_its_soft_edge() {
        let p = place(&decal(), 5.0).unwrap();
        assert_eq!(value(&p, 0.0, 0.0), 1.0);
        // inside the edge's start (e < 0.75) whole, past the outline nothing
        assert_eq!(value(&p, 2.9, 0.0), 1.0);
        assert_eq!(value(&p, 0.0, 1.45), 1.0);
        assert_eq!(value(&p, 4.01, 0.0), 0.0);
        assert_eq!(value(&p, 0.0, 2.01), 0.0);
        // halfway through the edge, half
        assert!((value(&p, 3.5, 0.0) - 0.5).abs() < 1e-6);
        // a rounded rectangle: the corner at (0.7, 0.7) of the half sizes is inside
        // ((0.7⁴ · 2)^¼ ≈ 0.83 < 1), an ellipse's would not be (0.99)
        assert!(value(&p, 2.8, 1.4) > 0.0);
        let oil = place(
            &WaterDecal {
                kind: DecalKind::Oil,
                softness: 0.0,
                ..decal()
            },
            5.0,
        )
        .unwrap();
        assert_eq!(oil.shape[0], 1.0);
        assert_eq!(value(&oil, 2.9, 1.4), 0.0);
        assert_eq!(value(&oil, 2.0, 1.0), 1.0);
    }

    #[test]
    fn turned_drifting_growing_and_fading() {
        let d = WaterDecal {
            rotation_deg: 90.0,
            velocity: [1.0, -0.5],
            growth: 0.2,
            start: 10.0,
            lifetime: 20.0,
            fade: 2.0,
            strength: 0.8,
            ..decal()
        };
        assert!(place(&d, 9.9).is_none());
        assert!(place(&d, 30.1).is_none());
        assert!(place(&d, 10.0).is_none(), "faded in from nothing");
        let p = place(&d, 20.0).unwrap();
        // 10 s later: moved by (10, −5), 2 m wider and longer, whole strength
        assert_eq!(&p.centre_half[..2], &[10.0, -5.0]);
        assert!((p.centre_half[2] - 5.0).abs() < 1e-6 && (p.centre_half[3] - 3.0).abs() < 1e-6);
        assert_eq!(p.turn_amount[2], 0.8);
        // turned 90°: its width (x) now lies along z
        assert!(value(&p, 10.0, -5.0 + 4.5) > 0.0);
        assert_eq!(value(&p, 10.0 + 4.5, -5.0), 0.0);
        // fading in and out
        let a = place(&d, 11.0).unwrap().turn_amount[2];
        assert!((a - 0.8 * 0.5).abs() < 1e-6, "{a}");
        let b = place(&d, 29.0).unwrap().turn_amount[2];
        assert!((b - 0.8 * 0.5).abs() < 1e-6, "{b}");
    }

    #[test]
    fn the_window_follows_the_camera_in_whole_cells() {
        let w = Window::around([10.3, -4.9], 0.5, 512);
        assert_eq!(w.origin, [10.0 - 128.0, -5.0 - 128.0]);
        assert!(w.reaches(200.0, 0.0, 80.0));
        assert!(!w.reaches(300.0, 0.0, 80.0));
        let p = place(&decal(), 5.0).unwrap();
        let small = Window::around([0.0, 0.0], 0.5, 32);
        let map = raster(&[p, p], &small);
        // two decals add; the centre texel (16, 16) at (0.25, 0.25)
        assert_eq!(map[16 * 32 + 16], [2.0, 0.0]);
        assert_eq!(map[0], [0.0, 0.0]);
    }
}
