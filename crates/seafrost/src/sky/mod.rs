//! Procedural atmospheric sky that follows the sun.
//!
//! Single scattering of Rayleigh and Mie in a spherical atmosphere (Nishita et al. 1993,
//! "Display of the Earth taking into account atmospheric scattering"; parameters as in
//! Scratchapixel's "Simulating the Colors of the Sky"). Each frame, `fs_lut` fills a small
//! latitude-longitude radiance table, which the background (`fs_sky`), the fog and surface
//! reflections sample; the CPU twin [`atmosphere`] integrates the hemisphere ambient and the
//! sun's transmitted colour once per frame.

use glam::Vec3;

crate::settings_struct! {
    /// `[render.sky]`.
    #[derive(Clone, Debug, PartialEq)]
    pub struct SkySettings in "sky" {
        /// Rayleigh scattering scale (1 = Earth).
        pub rayleigh: f32 = 1.0 => "Rayleigh", range(0.0, 10.0);
        /// Mie scattering scale (haze; 1 = clear day).
        pub mie: f32 = 1.0 => "Mie (haze)", range(0.0, 100.0), log(1e-6);
        /// Scale of sky light used as ambient on surfaces.
        pub ambient: f32 = 1.0 => "sky ambient", range(0.0, 10.0);
        /// Distance fog density (1/m) along the view ray, tinted by the sky.
        pub fog_density: f32 = 0.0015 => "fog density (1/m)", range(0.0, 1.0), log(1e-5);
    }
}

/// The viewer's section (`seafrost view`), drawn from the schema.
impl crate::schema::Panel for SkySettings {
    const TITLE: &'static str = "Sky";
    const ROWS: &'static [crate::schema::Row] = &[crate::schema::Row::Keys(&[
        "rayleigh",
        "mie",
        "ambient",
        "fog_density",
    ])];
}

pub const WGSL: &str = include_str!("sky.wgsl");
/// Size of the radiance table (latitude-longitude).
pub const LUT_SIZE: (u32, u32) = (128, 64);

const EARTH_R: f32 = 6360e3;
const ATMOS_R: f32 = 6420e3;
const H_R: f32 = 7994.0;
const H_M: f32 = 1200.0;
const BETA_R: Vec3 = Vec3::new(5.8e-6, 13.5e-6, 33.1e-6);
const BETA_M: f32 = 21e-6;
const MIE_G: f32 = 0.76;

fn ray_sphere_far(o: Vec3, d: Vec3, r: f32) -> f32 {
    let b = o.dot(d);
    let c = o.dot(o) - r * r;
    let disc = b * b - c;
    if disc < 0.0 { -1.0 } else { -b + disc.sqrt() }
}

/// Sky radiance toward the viewer along `dir`, for unit sun illuminance (CPU twin of
/// `atmosphere` in sky.wgsl, same sample counts).
pub fn atmosphere(dir: Vec3, sun: Vec3, rayleigh: f32, mie: f32) -> Vec3 {
    let o = Vec3::new(0.0, EARTH_R + 1.0, 0.0);
    let t_max = ray_sphere_far(o, dir, ATMOS_R);
    let (steps, light_steps) = (16, 8);
    let seg = t_max / steps as f32;
    let mu = dir.dot(sun);
    let pi = std::f32::consts::PI;
    let phase_r = 3.0 / (16.0 * pi) * (1.0 + mu * mu);
    let g = MIE_G;
    let phase_m = 3.0 / (8.0 * pi) * ((1.0 - g * g) * (1.0 + mu * mu))
        / ((2.0 + g * g) * (1.0 + g * g - 2.0 * g * mu).powf(1.5));
    let br = BETA_R * rayleigh;
    let bm = BETA_M * mie;
    let (mut sum_r, mut sum_m) = (Vec3::ZERO, Vec3::ZERO);
    let (mut od_r, mut od_m) = (0.0, 0.0);
    for i in 0..steps {
        let p = o + dir * (seg * (i as f32 + 0.5));
        let h = p.length() - EARTH_R;
        let hr = (-h / H_R).exp() * seg;
        let hm = (-h / H_M).exp() * seg;
        od_r += hr;
        od_m += hm;
        let tl = ray_sphere_far(p, sun, ATMOS_R);
        let lseg = tl / light_steps as f32;
        let (mut lr, mut lm) = (0.0, 0.0);
        let mut blocked = false;
        for j in 0..light_steps {
            let q = p + sun * (lseg * (j as f32 + 0.5));
            let hq = q.length() - EARTH_R;
            if hq < 0.0 {
                blocked = true;
                break;
            }
            lr += (-hq / H_R).exp() * lseg;
            lm += (-hq / H_M).exp() * lseg;
        }
        if !blocked {
            let tau = br * (od_r + lr) + Vec3::splat(bm * 1.1 * (od_m + lm));
            let att = Vec3::new((-tau.x).exp(), (-tau.y).exp(), (-tau.z).exp());
            sum_r += att * hr;
            sum_m += att * hm;
        }
    }
    sum_r * br * phase_r + sum_m * bm * phase_m
}

/// Fraction of sunlight that reaches sea level from direction `sun` (zero below the horizon,
/// with a soft fade over the last degree so that sunsets do not pop).
pub fn sun_transmittance(sun: Vec3, rayleigh: f32, mie: f32) -> Vec3 {
    let o = Vec3::new(0.0, EARTH_R + 1.0, 0.0);
    let t = ray_sphere_far(o, sun, ATMOS_R);
    let n = 32;
    let seg = t / n as f32;
    let (mut od_r, mut od_m) = (0.0, 0.0);
    for i in 0..n {
        let p = o + sun * (seg * (i as f32 + 0.5));
        let h = p.length() - EARTH_R;
        if h < 0.0 {
            return Vec3::ZERO;
        }
        od_r += (-h / H_R).exp() * seg;
        od_m += (-h / H_M).exp() * seg;
    }
    let tau = BETA_R * rayleigh * od_r + Vec3::splat(BETA_M * mie * 1.1 * od_m);
    let fade = ((sun.y + 0.01) / 0.03).clamp(0.0, 1.0);
    Vec3::new((-tau.x).exp(), (-tau.y).exp(), (-tau.z).exp()) * fade
}

/// Irradiance-like averages of the sky for a surface facing up, sideways, and down: the
/// hemisphere ambient used by the lighting pass. Divided by π, so that a white Lambert
/// surface facing up reflects `albedo · up`.
pub fn ambient_hemisphere(sun: Vec3, rayleigh: f32, mie: f32, ground_albedo: Vec3) -> [Vec3; 3] {
    // Cosine-weighted average radiance over the upper hemisphere, and toward the horizon.
    let mut up = Vec3::ZERO;
    let mut wsum = 0.0;
    let mut horizon = Vec3::ZERO;
    let rings = 4;
    let segs = 8;
    for r in 0..rings {
        let el = (r as f32 + 0.5) / rings as f32 * std::f32::consts::FRAC_PI_2;
        for s in 0..segs {
            let az = s as f32 / segs as f32 * std::f32::consts::TAU;
            let d = Vec3::new(el.cos() * az.sin(), el.sin(), -el.cos() * az.cos());
            let l = atmosphere(d, sun, rayleigh, mie);
            let w = el.sin() * el.cos();
            up += l * w;
            wsum += w;
            if r == 0 {
                horizon += l;
            }
        }
    }
    up /= wsum;
    horizon /= segs as f32;
    // Sunlight bounced by the ground, for surfaces facing down.
    let down = (up * 0.5 + horizon * 0.5) * ground_albedo
        + ground_albedo * sun_transmittance(sun, rayleigh, mie) * sun.y.max(0.0)
            / std::f32::consts::PI;
    [up, (up + horizon) * 0.5, down]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sky_is_blue_at_noon_and_red_at_sunset_horizon() {
        let noon = Vec3::new(0.0, 1.0, 0.2).normalize();
        let z = atmosphere(Vec3::Y, noon, 1.0, 1.0);
        assert!(z.z > z.x, "zenith at noon should be blue: {z}");
        let t_noon = sun_transmittance(noon, 1.0, 1.0);
        let low = Vec3::new(0.0, 0.03, 1.0).normalize();
        let t_low = sun_transmittance(low, 1.0, 1.0);
        assert!(
            t_low.x / t_low.z > t_noon.x / t_noon.z * 2.0,
            "low sun should redden: {t_low} vs {t_noon}"
        );
        assert_eq!(
            sun_transmittance(Vec3::new(0.0, -0.2, 1.0).normalize(), 1.0, 1.0),
            Vec3::ZERO
        );
    }
}

mod pass;
pub use pass::{SkyPass, sky_wgsl};
