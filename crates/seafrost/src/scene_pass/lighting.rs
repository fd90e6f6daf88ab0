//! CPU twins of `shaders/lighting.wgsl`: point-light falloff and the three shading models.
//! Tests render the WGSL versions and compare against these.

use glam::Vec3;
use std::f32::consts::PI;

/// Inverse-square falloff windowed to zero at `radius` (Karis 2013).
pub fn point_falloff(dist2: f32, radius: f32) -> f32 {
    let r = dist2 / (radius * radius);
    let w = (1.0 - r * r).clamp(0.0, 1.0);
    w * w / dist2.max(1e-4)
}

pub fn d_ggx(noh: f32, a: f32) -> f32 {
    let a2 = a * a;
    let d = noh * noh * (a2 - 1.0) + 1.0;
    a2 / (PI * d * d)
}

pub fn v_smith(nov: f32, nol: f32, a: f32) -> f32 {
    let a2 = a * a;
    let gv = nol * (nov * nov * (1.0 - a2) + a2).sqrt();
    let gl = nov * (nol * nol * (1.0 - a2) + a2).sqrt();
    0.5 / (gv + gl).max(1e-5)
}

pub fn f_schlick(f0: Vec3, voh: f32) -> Vec3 {
    f0 + (Vec3::ONE - f0) * (1.0 - voh).powf(5.0)
}

/// Mirror of WGSL `Surface`.
#[derive(Clone, Copy, Debug)]
pub struct Surface {
    pub albedo: Vec3,
    pub normal: Vec3,
    pub roughness: f32,
    pub metallic: f32,
    pub f0: f32,
    /// 0 Blinn-Phong, 1 GGX, 2 foliage
    pub model: u32,
    pub translucency: f32,
    pub wrap: f32,
}

/// Outgoing radiance toward `v` for unit irradiance from `l` (mirror of WGSL `shade`).
pub fn shade(s: &Surface, v: Vec3, l: Vec3) -> Vec3 {
    let n = s.normal;
    let nol_raw = n.dot(l);
    let h = (v + l).normalize();
    let nov = n.dot(v).max(1e-4);
    let noh = n.dot(h).max(0.0);
    let voh = v.dot(h).max(0.0);
    if s.model == 2 {
        let w = s.wrap;
        let diffuse = ((nol_raw + w) / ((1.0 + w) * (1.0 + w))).max(0.0);
        let back = (-nol_raw).max(0.0) * s.translucency;
        let a = (s.roughness * s.roughness).max(0.002);
        let spec = d_ggx(noh, a) * v_smith(nov, nol_raw.max(0.0), a) * 0.04 * nol_raw.max(0.0);
        return s.albedo / PI * (diffuse * (1.0 - s.translucency * 0.5) + back) + Vec3::splat(spec);
    }
    let nol = nol_raw.max(0.0);
    if nol <= 0.0 {
        return Vec3::ZERO;
    }
    let a = (s.roughness * s.roughness).max(0.002);
    if s.model == 0 {
        let e = (2.0 / (a * a) - 2.0).max(1.0);
        let spec = (e + 8.0) / (8.0 * PI) * noh.powf(e);
        let f = f_schlick(Vec3::splat(s.f0), voh);
        return (s.albedo / PI + f * spec) * nol;
    }
    let f0 = Vec3::splat(s.f0).lerp(s.albedo, s.metallic);
    let f = f_schlick(f0, voh);
    let spec = f * (d_ggx(noh, a) * v_smith(nov, nol, a));
    let diffuse = (1.0 - s.metallic) * s.albedo / PI * (Vec3::ONE - f);
    (diffuse + spec) * nol
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn falloff_reaches_zero_at_radius_and_is_inverse_square_near() {
        assert_eq!(point_falloff(100.0, 10.0), 0.0);
        let a = point_falloff(1.0, 100.0);
        let b = point_falloff(4.0, 100.0);
        assert!((a / b - 4.0).abs() < 1e-3);
    }

    #[test]
    fn ggx_white_furnace_is_bounded() {
        // Energy of the GGX lobe integrated over the hemisphere never exceeds 1.
        let n = Vec3::Y;
        for rough in [0.1f32, 0.5, 1.0] {
            let s = Surface {
                albedo: Vec3::ZERO,
                normal: n,
                roughness: rough,
                metallic: 1.0,
                f0: 1.0,
                model: 1,
                translucency: 0.0,
                wrap: 0.0,
            };
            let v = Vec3::new(0.5, 0.8, 0.0).normalize();
            let mut sum = 0.0;
            let k = 128;
            for i in 0..k {
                for j in 0..k {
                    let u = (i as f32 + 0.5) / k as f32;
                    let p = (j as f32 + 0.5) / k as f32 * std::f32::consts::TAU;
                    let ct = u; // uniform in cos θ
                    let st = (1.0 - ct * ct).sqrt();
                    let l = Vec3::new(st * p.cos(), ct, st * p.sin());
                    sum += shade(&s, v, l).x * std::f32::consts::TAU / (k * k) as f32;
                }
            }
            assert!(sum <= 1.02, "rough {rough}: albedo {sum}");
        }
    }
}
