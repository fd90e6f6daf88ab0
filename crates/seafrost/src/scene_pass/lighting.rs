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

/// Geometric specular anti-aliasing, the CPU twin of `filtered_roughness` in lighting.wgsl
/// (Tokuyoshi & Kaplanyan, "Improved Geometric Specular Antialiasing", I3D 2019, isotropic
/// form): `2σ²(|∂n/∂x|² + |∂n/∂y|²)`, twice the variance of the normal over the pixel (α² is
/// twice the slope variance), scaled by `strength` and clamped at κ = 0.18, is added to
/// α² = roughness⁴. σ² = 1/12 is a box pixel's variance, the filter `--supersample` averages
/// with (the paper's Gaussian, σ² = 1/(2π), is about twice as wide). Returns the filtered
/// perceptual roughness (≥ the input; equal where the normal does not change).
pub fn filtered_roughness(roughness: f32, dndx: Vec3, dndy: Vec3, strength: f32) -> f32 {
    const SIGMA2: f32 = 1.0 / 12.0;
    const KAPPA: f32 = 0.18;
    let a = roughness * roughness;
    let kernel = 2.0 * SIGMA2 * (dndx.length_squared() + dndy.length_squared()) * strength;
    let a2 = (a * a + kernel.min(KAPPA)).clamp(0.0, 1.0);
    a2.sqrt().sqrt()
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
    fn specular_filter_widens_only_where_the_normal_changes() {
        let z = Vec3::ZERO;
        // No change of the normal across the pixel: the roughness is the material's.
        for r in [0.02f32, 0.1, 0.5, 1.0] {
            assert!((filtered_roughness(r, z, z, 1.0) - r).abs() < 1e-6);
        }
        // Strength 0 is off.
        let d = Vec3::new(0.3, 0.0, 0.1);
        assert!((filtered_roughness(0.1, d, d, 0.0) - 0.1).abs() < 1e-6);
        // More change, rougher, up to the clamp κ = 0.18 on α²: roughness 0.18^(1/4).
        let mut last = 0.0;
        for k in 1..20 {
            let r = filtered_roughness(0.05, d * k as f32 * 0.1, z, 1.0);
            assert!(r >= last - 1e-7, "not monotone at {k}");
            last = r;
        }
        let cap = 0.18f32.sqrt().sqrt();
        assert!((filtered_roughness(0.02, d * 100.0, d * 100.0, 1.0) - cap).abs() < 1e-4);
        // The added α² is 2σ²|∂n|² with σ² = 1/12: |∂n/∂x| = 0.1 adds 0.01/6.
        let a2 = filtered_roughness(0.0, Vec3::new(0.1, 0.0, 0.0), z, 1.0).powi(4);
        assert!((a2 - 0.01 / 6.0).abs() < 1e-6, "{a2}");
        // Rough materials change less than smooth ones for the same change of the normal.
        let (smooth, rough) = (
            filtered_roughness(0.2, d, d, 1.0),
            filtered_roughness(0.8, d, d, 1.0),
        );
        assert!(rough - 0.8 < smooth - 0.2, "{smooth} {rough}");
    }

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
