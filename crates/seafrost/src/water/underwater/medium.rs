//! The water as a participating medium: the CPU twin of `underwater/medium.wgsl`.
//!
//! Along a view ray inside the water (length `s`, starting `d0` metres below the surface and
//! going down by `dy` metres per metre, `dy < 0` going up) the radiance of what the ray hits,
//! `L0`, becomes
//!
//! ```text
//! L = L0 · T + L_in,      T = exp(−c·s)
//! L_in = ∫₀ˢ c·σ · E(d0 + dy·t) · exp(−c·t) dt,   E(d) = E0 · exp(−Kd·d)
//!      = c·σ · E0 · exp(−Kd·d0) · (1 − exp(−(c + Kd·dy)·s)) / (c + Kd·dy)
//! ```
//!
//! per RGB channel, with `c` the extinction coefficient (absorption + scattering, 1/m), `σ` the
//! in-scatter colour (the single-scattering albedo `b/c` over 4π, the isotropic phase
//! function, for the Jerlov presets; the water's "deep colour" for `scene`), `E0` the light that enters at the surface (sky ambient plus a
//! quarter of the sun's illuminance × its elevation, as the surface shader's deep colour) and
//! `Kd` the diffuse attenuation of that light with depth (`Kd ≈ (a + b_b)/μ̄d`, Kirk 1984, with
//! `b_b = 0.02·b` and `μ̄d = 0.8`; for `scene` the extinction). A horizontal ray (`dy = 0`)
//! converges with distance to `σ·E(d0)`: the "water colour" darkens with depth. For `c + Kd·dy`
//! near 0 the limit `c·σ·E(d0)·s` is used.
//!
//! This is the single-scattering model of Premože & Ashikhmin, "Rendering natural waters"
//! (2001), with an isotropic phase function and the downwelling light approximated by one
//! exponential; see `docs/WATER.md`, "Underwater".

use glam::Vec3;

/// The medium's coefficients, per linear RGB channel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Medium {
    /// Extinction `c = a + b` (1/m).
    pub extinction: Vec3,
    /// In-scatter colour `σ` (× the light `E`).
    pub inscatter: Vec3,
    /// Diffuse attenuation of the light with depth (1/m).
    pub kd: Vec3,
}

/// Kirk's factor between the attenuation of downwelling light and `a + b_b`.
pub const MU_D: f32 = 0.8;
/// Backscatter fraction `b_b / b` of ocean water (Petzold's average particle phase function).
pub const BACKSCATTER: f32 = 0.02;

impl Medium {
    /// From absorption `a` and scattering `b` (1/m), with an isotropic phase function:
    /// `σ = (b/c)/(4π)` (the radiance scattered per unit irradiance).
    pub fn from_ab(a: Vec3, b: Vec3) -> Medium {
        let c = a + b;
        Medium {
            extinction: c,
            inscatter: b / c.max(Vec3::splat(1e-6)) / (4.0 * std::f32::consts::PI),
            kd: (a + b * BACKSCATTER) / MU_D,
        }
    }

    /// Transmittance over `s` metres.
    pub fn transmittance(&self, s: f32) -> Vec3 {
        (-self.extinction * s).exp()
    }

    /// Light scattered toward the viewer along `s` metres from `d0` below the surface, going
    /// down by `dy` per metre, lit by `e0` at the surface.
    pub fn inscatter(&self, e0: Vec3, d0: f32, dy: f32, s: f32) -> Vec3 {
        let d0 = d0.max(0.0);
        let c = self.extinction.to_array();
        let kd = self.kd.to_array();
        let mut out = [0.0f32; 3];
        for i in 0..3 {
            let k = c[i] + kd[i] * dy;
            let start = c[i] * (-kd[i] * d0).exp();
            out[i] = if k.abs() < 1e-4 {
                start * s
            } else {
                start * (1.0 - (-k * s).exp()) / k
            };
        }
        Vec3::from(out) * self.inscatter * e0
    }

    /// What a ray sees after `s` metres of water: `l0` attenuated plus the in-scatter.
    pub fn apply(&self, l0: Vec3, e0: Vec3, d0: f32, dy: f32, s: f32) -> Vec3 {
        l0 * self.transmittance(s) + self.inscatter(e0, d0, dy, s)
    }

    /// The colour a long horizontal ray converges to at depth `d0`.
    pub fn horizon(&self, e0: Vec3, d0: f32) -> Vec3 {
        self.inscatter * e0 * (-self.kd * d0.max(0.0)).exp()
    }
}

/// The light entering the water, as the surface shader's deep colour has it: the sky's
/// ambient (× its scale) plus a quarter of the sun's illuminance × its elevation.
pub fn surface_light(
    ambient_up: Vec3,
    ambient_scale: f32,
    sun_color: Vec3,
    sun_dir: Vec3,
    lit: bool,
) -> Vec3 {
    let sun = if lit {
        sun_color * sun_dir.y.max(0.0) * 0.25
    } else {
        Vec3::ZERO
    };
    ambient_up * ambient_scale + sun
}

#[cfg(test)]
mod tests {
    use super::*;

    fn m() -> Medium {
        Medium::from_ab(Vec3::new(0.45, 0.07, 0.02), Vec3::new(0.01, 0.02, 0.04))
    }

    #[test]
    fn horizontal_rays_converge_to_the_horizon_colour() {
        let m = m();
        let e0 = Vec3::new(2.0, 3.0, 4.0);
        let far = m.apply(Vec3::new(5.0, 5.0, 5.0), e0, 3.0, 0.0, 2000.0);
        let h = m.horizon(e0, 3.0);
        assert!((far - h).abs().max_element() < 1e-4, "{far} vs {h}");
        // Deeper is darker.
        assert!(m.horizon(e0, 10.0).max_element() < h.max_element());
    }

    #[test]
    fn closed_form_matches_a_riemann_sum() {
        let m = m();
        let e0 = Vec3::splat(3.0);
        for &(d0, dy, s) in &[
            (2.0, 0.5, 30.0),
            (10.0, -0.7, 12.0),
            (0.0, 0.0, 50.0),
            (4.0, 1.0, 5.0),
        ] {
            let n = 20000;
            let mut sum = Vec3::ZERO;
            for k in 0..n {
                let t = (k as f32 + 0.5) / n as f32 * s;
                let e = e0 * (-m.kd * (d0 + dy * t).max(0.0)).exp();
                sum += m.extinction * m.inscatter * e * (-m.extinction * t).exp() * (s / n as f32);
            }
            let c = m.inscatter(e0, d0, dy, s);
            assert!(
                (sum - c).abs().max_element() < 1e-3 * (1.0 + c.max_element()),
                "{d0} {dy} {s}: {sum} vs {c}"
            );
        }
    }
}
