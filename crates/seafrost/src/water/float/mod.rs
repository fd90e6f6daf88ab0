//! Floating objects on the waves: kinematic ones posed on the best-fit plane (the seed:
//! "Physics samples best water plane fitting object", [`float_pose`]), dynamic ones simulated
//! as buoyant boxes ([`bodies`]).

pub mod blend;
pub mod bodies;
pub mod wake;

use glam::Vec3;

/// Place a floating object on the water: the plane that best fits its rectangular footprint
/// on `frame` (least squares over a 3×3 Gauss rule, `seafrost-ocean`'s physics query) gives
/// the height, and its normal the tilt. `m` is the object's animated matrix without floating.
pub fn float_pose(
    frame: &dyn seafrost_ocean::WaterSurface,
    m: glam::Mat4,
    f: &crate::scene::Floating,
    sea_level: f32,
) -> glam::Mat4 {
    use seafrost_ocean::Footprint;
    let (scale, rot, pos) = m.to_scale_rotation_translation();
    let fwd = rot * Vec3::X;
    let yaw = fwd.z.atan2(fwd.x);
    let fp = Footprint::Rect {
        center: [pos.x, pos.z],
        half_extents: [
            f.half_extents[0].max(0.01) * scale.x,
            f.half_extents[1].max(0.01) * scale.z,
        ],
        yaw,
    };
    let Ok(plane) = frame.best_fit_plane(&fp) else {
        return m;
    };
    let n = Vec3::from(plane.normal).normalize_or(Vec3::Y);
    // Height of the plane under the object's centre.
    let c = Vec3::from(plane.point);
    let y = c.y - (n.x * (pos.x - c.x) + n.z * (pos.z - c.z)) / n.y.max(0.2);
    let tilt =
        glam::Quat::from_rotation_arc(Vec3::Y, Vec3::Y.lerp(n, f.tilt.clamp(0.0, 1.0)).normalize());
    glam::Mat4::from_scale_rotation_translation(
        scale,
        tilt * rot,
        Vec3::new(pos.x, sea_level + y - f.draft, pos.z),
    )
}
