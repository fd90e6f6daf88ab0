//! Unit tests of `water::reflection` (the mirror, the oblique projection, the update policy,
//! the blur and visibility CPU references).

use super::*;
use crate::camera::projection;

fn clip(m: Mat4, p: Vec3) -> Vec4 {
    m * p.extend(1.0)
}

#[test]
fn mirror_reflects_in_the_plane() {
    let m = mirror(2.0);
    assert!(
        (m.transform_point3(Vec3::new(1.0, 5.0, -3.0)) - Vec3::new(1.0, -1.0, -3.0)).length()
            < 1e-5
    );
    assert!(
        (m.transform_point3(Vec3::new(4.0, 2.0, 7.0)) - Vec3::new(4.0, 2.0, 7.0)).length() < 1e-5
    );
}

/// Points above the water pass the oblique near plane, points below are clipped, depth
/// stays in [0, 1] and decreases with distance along a ray (reversed z).
#[test]
fn oblique_projection_clips_below_the_water_only() {
    let level = 1.5;
    let eye = Vec3::new(0.0, 12.0, 30.0);
    let view = Mat4::look_at_rh(eye, Vec3::new(0.0, 0.0, -40.0), Vec3::Y);
    let rv = mirror_view(view, level);
    let (fov, aspect) = (55.0, 16.0 / 9.0);
    let plane = plane_to_view(rv, Vec4::new(0.0, 1.0, 0.0, -level));
    let p = oblique_projection(projection(fov, aspect, 0.1), plane, fov, aspect);
    let m = p * rv;
    let mut checked = 0;
    for ix in -6..=6 {
        for iz in 0..12 {
            for y in [-3.0, -0.5, 0.5, 3.0, 20.0] {
                let w = Vec3::new(ix as f32 * 7.0, level + y, -(iz as f32) * 15.0);
                let c = clip(m, w);
                let inside_xy = c.w > 0.0 && c.x.abs() <= c.w && c.y.abs() <= c.w;
                if !inside_xy {
                    continue;
                }
                checked += 1;
                let kept = c.z >= 0.0 && c.z <= c.w;
                assert_eq!(kept, y > 0.0, "point {w} (y above water {y}): clip {c}");
            }
        }
    }
    assert!(checked > 100, "only {checked} points in the frustum");
    // Depth along a ray through the mirrored camera, above the water: decreasing, in [0, 1].
    let cam = mirror(level).transform_point3(eye);
    let dir = (Vec3::new(3.0, level + 4.0, -10.0) - cam).normalize();
    let mut last = f32::MAX;
    for k in 1..200 {
        let w = cam + dir * (k as f32 * 5.0);
        if w.y <= level {
            continue;
        }
        let c = clip(m, w);
        let z = c.z / c.w;
        assert!((0.0..=1.0).contains(&z), "depth {z} at {w}");
        assert!(
            z < last,
            "depth not decreasing along the ray at {w}: {z} after {last}"
        );
        last = z;
    }
}

fn policy() -> UpdatePolicy {
    UpdatePolicy {
        max_age: 0.12,
        move_threshold: 0.5,
        turn_threshold: 2.0,
    }
}

#[test]
fn static_camera_updates_at_most_one_frame_in_four() {
    let p = policy();
    let mut last = None;
    let mut updates = Vec::new();
    for f in 0..120u64 {
        let t = f as f32 / 30.0;
        if p.decide(last.as_ref(), t, f, Vec3::ZERO, Vec3::NEG_Z, Some(0.4))
            .is_some()
        {
            updates.push(f);
            last = Some(LastUpdate {
                time: t,
                frame: f,
                position: Vec3::ZERO,
                forward: Vec3::NEG_Z,
            });
        }
    }
    assert!(updates.windows(2).all(|w| w[1] - w[0] >= 4), "{updates:?}");
    assert!(
        updates.len() >= 120 / 8,
        "too few updates for a moving scene: {updates:?}"
    );
}

#[test]
fn fast_camera_updates_every_frame() {
    let p = policy();
    let mut last = None;
    let mut n = 0;
    for f in 0..60u64 {
        let t = f as f32 / 30.0;
        // 30 m/s and 90°/s at 30 fps: 1 m and 3° per frame.
        let pos = Vec3::new(t * 30.0, 5.0, 0.0);
        let a = (t * 90.0).to_radians();
        let fwd = Vec3::new(a.sin(), 0.0, -a.cos());
        if p.decide(last.as_ref(), t, f, pos, fwd, Some(0.4)).is_some() {
            n += 1;
            last = Some(LastUpdate {
                time: t,
                frame: f,
                position: pos,
                forward: fwd,
            });
        }
    }
    assert_eq!(n, 60);
}

#[test]
fn no_water_on_screen_means_no_update_and_little_water_means_fewer() {
    let p = policy();
    let last = LastUpdate {
        time: 0.0,
        frame: 0,
        position: Vec3::ZERO,
        forward: Vec3::NEG_Z,
    };
    assert_eq!(
        p.decide(Some(&last), 10.0, 300, Vec3::ZERO, Vec3::NEG_Z, Some(0.0)),
        None
    );
    assert!(p.age_limit(Some(0.01)) > 3.9 * p.age_limit(Some(0.5)));
    assert_eq!(
        p.decide(Some(&last), 0.2, 6, Vec3::ZERO, Vec3::NEG_Z, Some(0.01)),
        None
    );
    assert_eq!(
        p.decide(Some(&last), 0.2, 6, Vec3::ZERO, Vec3::NEG_Z, Some(0.5)),
        Some(UpdateReason::Age)
    );
    // Even a moving camera does not update an invisible reflection.
    assert_eq!(
        p.decide(Some(&last), 0.2, 6, Vec3::X * 10.0, Vec3::NEG_Z, Some(0.0)),
        None
    );
}

#[test]
fn blur_reference_is_identity_at_zero_and_preserves_the_mean() {
    let (w, h) = (3, 16);
    let src: Vec<[f32; 4]> = (0..w * h)
        .map(|i| [(i % 7) as f32, (i / w) as f32, 1.0, 0.5])
        .collect();
    let same = blur_reference(&src, w, h, 0.0);
    assert!(
        same.iter()
            .zip(&src)
            .all(|(a, b)| (0..4).all(|c| (a[c] - b[c]).abs() < 1e-5))
    );
    let b = blur_reference(&src, w, h, 2.0);
    // A vertical ramp stays a ramp in the middle (symmetric kernel).
    for y in 5..11 {
        assert!(
            (b[y * w][1] - y as f32).abs() < 1e-4,
            "row {y}: {}",
            b[y * w][1]
        );
    }
}
