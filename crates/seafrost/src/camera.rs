//! Camera matrices, frustum culling and the sun's cascade fitting.

use glam::{Mat4, Vec3, Vec4, Vec4Swizzles};

/// Reversed-z perspective with an infinite far plane: device depth = near / view distance.
/// Best use of Depth32Float precision across a sea that reaches the horizon.
pub fn projection(fov_y_deg: f32, aspect: f32, near: f32) -> Mat4 {
    Mat4::perspective_infinite_reverse_rh(fov_y_deg.to_radians(), aspect, near)
}

/// A frustum as inward-facing planes (xyz normal, w distance), from a view-projection.
#[derive(Clone, Copy, Debug)]
pub struct Frustum {
    planes: [Vec4; 6],
    count: usize,
}

impl Frustum {
    /// Gribb-Hartmann extraction for a [0, 1] depth range; degenerate planes (the infinite far
    /// plane of a reversed projection) are dropped.
    pub fn from_matrix(m: Mat4) -> Frustum {
        let r0 = m.row(0);
        let r1 = m.row(1);
        let r2 = m.row(2);
        let r3 = m.row(3);
        let cand = [r3 + r0, r3 - r0, r3 + r1, r3 - r1, r2, r3 - r2];
        let mut planes = [Vec4::ZERO; 6];
        let mut count = 0;
        for p in cand {
            let l = p.xyz().length();
            if l > 1e-6 {
                planes[count] = p / l;
                count += 1;
            }
        }
        Frustum { planes, count }
    }

    pub fn intersects_sphere(&self, c: Vec3, r: f32) -> bool {
        self.planes[..self.count]
            .iter()
            .all(|p| p.xyz().dot(c) + p.w >= -r)
    }
}

/// World-space bounding sphere of a mesh sphere under a matrix.
pub fn transform_sphere(m: Mat4, c: Vec3, r: f32) -> (Vec3, f32) {
    let s = m
        .x_axis
        .truncate()
        .length()
        .max(m.y_axis.truncate().length())
        .max(m.z_axis.truncate().length());
    (m.transform_point3(c), r * s)
}

/// Split distances of `count` cascades between `near` and `far`: a blend between uniform and
/// logarithmic splits (Zhang et al. 2006, "Parallel-split shadow maps").
pub fn cascade_splits(near: f32, far: f32, count: usize, lambda: f32) -> Vec<f32> {
    (1..=count)
        .map(|i| {
            let f = i as f32 / count as f32;
            let log = near * (far / near).powf(f);
            let uni = near + (far - near) * f;
            lambda * log + (1.0 - lambda) * uni
        })
        .collect()
}

/// One fitted cascade.
#[derive(Clone, Copy, Debug)]
pub struct Cascade {
    pub view_proj: Mat4,
    /// View distance where this cascade ends.
    pub far: f32,
    /// World size of one shadow-map texel.
    pub texel: f32,
    /// The light-space box as (center, half extents) in light view space, for culling.
    pub light_view: Mat4,
    pub half: f32,
    pub depth_range: (f32, f32),
}

/// Fit a stable cascade around the view-frustum slice [n, f]: a bounding sphere whose radius
/// depends only on the slice (not on the camera's orientation), an orthographic box around it,
/// and its origin snapped to whole shadow texels in light space. Moving or turning the camera
/// then moves the shadow map by whole texels only, so edges do not shimmer (Valient 2007,
/// "Stable rendering of cascaded shadow maps", ShaderX6).
#[allow(clippy::too_many_arguments)]
pub fn fit_cascade(
    cam_pos: Vec3,
    cam_fwd: Vec3,
    fov_y_deg: f32,
    aspect: f32,
    n: f32,
    f: f32,
    sun_dir: Vec3,
    resolution: u32,
    caster_extent: f32,
) -> Cascade {
    // Bounding sphere of the slice: for a symmetric frustum the centre lies on the view axis.
    let t = (fov_y_deg.to_radians() * 0.5).tan();
    let k2 = t * t * (1.0 + aspect * aspect); // squared half-diagonal slope
    // Centre at distance z along the axis minimising the max distance to both end rectangles.
    let z = ((f * f - n * n) * (1.0 + k2) / (2.0 * (f - n))).clamp(n, f);
    let z = if z >= f { f } else { z };
    let r_far = ((f - z).powi(2) + f * f * k2).sqrt();
    let r_near = ((z - n).powi(2) + n * n * k2).sqrt();
    let mut radius = r_far.max(r_near);
    // Quantise the radius so float noise never changes the texel size.
    radius = (radius * 16.0).ceil() / 16.0;
    let center = cam_pos + cam_fwd * z;
    let up = if sun_dir.y.abs() > 0.99 {
        Vec3::Z
    } else {
        Vec3::Y
    };
    let light_rot = Mat4::look_at_rh(Vec3::ZERO, -sun_dir, up);
    let texel = 2.0 * radius / resolution as f32;
    let c = light_rot.transform_point3(center);
    let snapped = Vec3::new(
        (c.x / texel).floor() * texel,
        (c.y / texel).floor() * texel,
        c.z,
    );
    let near_d = -snapped.z - radius - caster_extent;
    let far_d = -snapped.z + radius;
    let proj = Mat4::orthographic_rh(
        snapped.x - radius,
        snapped.x + radius,
        snapped.y - radius,
        snapped.y + radius,
        near_d,
        far_d,
    );
    Cascade {
        view_proj: proj * light_rot,
        far: f,
        texel,
        light_view: light_rot,
        half: radius,
        depth_range: (near_d, far_d),
    }
}

/// The six cube-face view-projections of a point light (standard cube-map face order
/// +X, −X, +Y, −Y, +Z, −Z), depth range [near, radius].
pub fn point_faces(pos: Vec3, radius: f32) -> [Mat4; 6] {
    let proj = Mat4::perspective_rh(std::f32::consts::FRAC_PI_2, 1.0, 0.05, radius.max(0.1));
    let dirs = [
        (Vec3::X, Vec3::NEG_Y),
        (Vec3::NEG_X, Vec3::NEG_Y),
        (Vec3::Y, Vec3::Z),
        (Vec3::NEG_Y, Vec3::NEG_Z),
        (Vec3::Z, Vec3::NEG_Y),
        (Vec3::NEG_Z, Vec3::NEG_Y),
    ];
    dirs.map(|(d, up)| proj * Mat4::look_at_rh(pos, pos + d, up))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cascade_is_stable_under_rotation_and_moves_by_whole_texels() {
        let sun = Vec3::new(0.3, 0.8, 0.2).normalize();
        let a = fit_cascade(
            Vec3::ZERO,
            Vec3::NEG_Z,
            60.0,
            16.0 / 9.0,
            0.1,
            20.0,
            sun,
            1024,
            100.0,
        );
        let fwd = Vec3::new(0.5, 0.0, -0.5).normalize();
        let b = fit_cascade(
            Vec3::ZERO,
            fwd,
            60.0,
            16.0 / 9.0,
            0.1,
            20.0,
            sun,
            1024,
            100.0,
        );
        assert_eq!(a.half, b.half, "radius must not depend on orientation");
        assert_eq!(a.texel, b.texel);
        // A small camera move shifts the projection by a whole number of texels.
        let c = fit_cascade(
            Vec3::new(0.013, 0.0, 0.0),
            Vec3::NEG_Z,
            60.0,
            16.0 / 9.0,
            0.1,
            20.0,
            sun,
            1024,
            100.0,
        );
        let o = a.view_proj.transform_point3(Vec3::ZERO);
        let p = c.view_proj.transform_point3(Vec3::ZERO);
        let shift_texels = (p - o).truncate() * 0.5 * 1024.0;
        for s in [shift_texels.x, shift_texels.y] {
            assert!(
                (s - s.round()).abs() < 1e-2,
                "shift {s} is not whole texels"
            );
        }
    }

    #[test]
    fn slice_corners_lie_inside_cascade() {
        let sun = Vec3::new(-0.2, 0.6, 0.4).normalize();
        let fwd = Vec3::new(0.0, -0.3, -1.0).normalize();
        let (n, f) = (5.0, 40.0);
        let c = fit_cascade(
            Vec3::new(3.0, 10.0, 2.0),
            fwd,
            60.0,
            1.5,
            n,
            f,
            sun,
            1024,
            100.0,
        );
        let view = Mat4::look_at_rh(
            Vec3::new(3.0, 10.0, 2.0),
            Vec3::new(3.0, 10.0, 2.0) + fwd,
            Vec3::Y,
        );
        let inv = view.inverse();
        let t = 30.0f32.to_radians().tan();
        for d in [n, f] {
            for (sx, sy) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                let p = inv.transform_point3(Vec3::new(sx * t * 1.5 * d, sy * t * d, -d));
                let q = c.view_proj.transform_point3(p);
                assert!(
                    q.x.abs() <= 1.0 && q.y.abs() <= 1.0 && (0.0..=1.0).contains(&q.z),
                    "{q}"
                );
            }
        }
    }

    #[test]
    fn frustum_culls_behind() {
        let view = Mat4::look_at_rh(Vec3::ZERO, Vec3::NEG_Z, Vec3::Y);
        let f = Frustum::from_matrix(projection(60.0, 1.0, 0.1) * view);
        assert!(f.intersects_sphere(Vec3::new(0.0, 0.0, -10.0), 1.0));
        assert!(!f.intersects_sphere(Vec3::new(0.0, 0.0, 10.0), 1.0));
        assert!(
            f.intersects_sphere(Vec3::new(0.0, 0.0, -1e6), 1.0),
            "infinite far plane"
        );
    }
}
