//! Underwater, continued: the god rays' shafts behind an occluder, and image references of
//! the island under the water (FLIP against `tests/reference/`, on both backends).
//!
//! * `occluders_cut_the_god_rays`: in the deep pool, 8 m down looking along the sea, the rays
//!   that `water.god_rays` adds (the HDR frame with them minus the frame without) lose nearly
//!   all their light under an opaque plate 2 m down, and under a plate with a 3 m slot they
//!   are a shaft in the slot's shadow: bright in the middle columns, dark at the sides.
//! * `objects_above_show_in_snells_window_where_refraction_puts_them`: 3 m under a calm sea
//!   looking up, a red box 3 m above the water and 2 m to the side shows through the surface
//!   inside Snell's window only, and at the view angle that refraction gives (15.7° from the
//!   vertical for its centre), not along the straight line (18.4°).
//! * `island_under_the_pier` / `island_looking_up`: the island's default settings (god rays,
//!   caustics, meniscus, distortion on), under the pier looking along it, and looking up at
//!   Snell's window with the pier's planks and posts in it.

use super::underwater::{Frame, H, W, luma, pixel_ray, pool, px, render, settings};
use crate::common;

use glam::Vec3;
use seafrost::scene::{CameraPath, Material, MeshData, Object, Scene, Transform};

/// Add a box (centre, half size) of `material` to `s`.
fn add_box(s: &mut Scene, name: &str, centre: Vec3, half: Vec3, material: usize) {
    let mesh = s.add_mesh(MeshData::cuboid(name, half));
    s.add_object(Object {
        name: name.into(),
        mesh,
        material,
        transform: Transform::from_translation(centre),
        ..Default::default()
    });
}

/// The pool with opaque boxes (centre, half size) in the water.
fn pool_with(boxes: &[(Vec3, Vec3)]) -> Scene {
    let eye = Vec3::new(0.0, -8.0, 0.0);
    let mut s = pool(eye, eye + Vec3::new(0.0, -1.5, 10.0), 60.0);
    let material = s.objects[0].material;
    for (k, (c, half)) in boxes.iter().enumerate() {
        add_box(&mut s, &format!("plate{k}"), *c, *half, material);
    }
    s
}

/// The pool seen from `eye` toward `target` on a calm sea (no detail normals), with and
/// without a box of `colour` (and `emissive`) at `centre`: the two HDR frames and the scene
/// with the box (for its pixel rays).
fn with_and_without_a_box(
    (eye, target, fov): (Vec3, Vec3, f32),
    (centre, half): (Vec3, f32),
    colour: [f32; 3],
    emissive: [f32; 3],
) -> (Frame, Frame, Scene) {
    let make = |with_box: bool| {
        let mut s = pool(eye, target, fov);
        if with_box {
            let m = s.add_material(Material {
                name: "box".into(),
                base_color: [colour[0], colour[1], colour[2], 1.0],
                roughness: 0.8,
                emissive,
                ..Default::default()
            });
            add_box(&mut s, "box", centre, Vec3::splat(half), m);
        }
        s
    };
    let mut st = settings(1.0);
    st.water.detail = false;
    let (with, _) = render(&make(true), st.clone());
    let (without, _) = render(&make(false), st);
    (with, without, make(true))
}

/// Luma that `water.god_rays` adds, per pixel, and the frame's own luma without them.
fn rays(scene: &Scene) -> (Vec<f32>, Vec<f32>) {
    let mut s = settings(4.0);
    s.underwater.god_rays = true;
    let (on, _) = render(scene, s.clone());
    s.underwater.god_rays = false;
    let (off, _) = render(scene, s);
    let l = |f: &Frame, i: usize| luma(Vec3::from_slice(&f.hdr[i][..3]));
    let n = (W * H) as usize;
    (
        (0..n).map(|i| l(&on, i) - l(&off, i)).collect(),
        (0..n).map(|i| l(&off, i)).collect(),
    )
}

/// Mean of the added light over columns `x0..x1`, in the lower half (the water below the eye).
fn band(r: &[f32], x0: u32, x1: u32) -> f32 {
    let mut sum = 0.0;
    let mut n = 0;
    for y in H / 2..H {
        for x in x0..x1 {
            sum += r[(y * W + x) as usize];
            n += 1;
        }
    }
    sum / n as f32
}

#[test]
fn occluders_cut_the_god_rays() {
    let (open, frame) = rays(&pool_with(&[]));
    let (plate, _) = rays(&pool_with(&[(
        Vec3::new(0.0, -2.0, 0.0),
        Vec3::new(100.0, 0.2, 100.0),
    )]));
    // A 3 m slot along the view (x in [-1.5, 1.5]) between two plates.
    let (slot, _) = rays(&pool_with(&[
        (Vec3::new(-51.5, -2.0, 0.0), Vec3::new(50.0, 0.2, 100.0)),
        (Vec3::new(51.5, -2.0, 0.0), Vec3::new(50.0, 0.2, 100.0)),
    ]));
    let all = |r: &[f32]| band(r, 0, W);
    let (e_open, e_plate, e_slot) = (all(&open), all(&plate), all(&slot));
    let background = all(&frame);
    let fifth = W / 5;
    let middle = band(&slot, 2 * fifth, 3 * fifth);
    let sides = 0.5 * (band(&slot, 0, fifth) + band(&slot, W - fifth, W));
    eprintln!(
        "god rays added (mean luma, lower half): open {e_open:.5}, under a plate {e_plate:.5}, \
         under a slot {e_slot:.5}; the frame without rays {background:.5}; the slot's middle fifth {middle:.5}, its side fifths {sides:.5}"
    );
    // Visible: on average over the lower half at least 2 % of the light of the water behind
    // them (measured 4.8 %; 8-bit output steps are 0.4 %), and far more along their ridges.
    assert!(
        e_open > 0.02 * background,
        "no rays in the open: {e_open} on {background}"
    );
    assert!(
        e_plate < 0.1 * e_open,
        "the plate should cut the rays: {e_plate} vs {e_open}"
    );
    assert!(
        e_slot > 2.0 * e_plate && e_slot < 0.8 * e_open,
        "the slot lets some through: {e_slot} (plate {e_plate}, open {e_open})"
    );
    assert!(
        middle > 3.0 * sides.max(0.0),
        "a shaft in the slot's shadow: middle {middle} vs sides {sides}"
    );
}

/// The view angle from the vertical (degrees) at which a point `side` metres to the side and
/// `up` metres above the water is seen from `depth` metres below a flat surface: the ray
/// leaves the water where 3·tan θw + 3·tan θa = side, with sin θa = 1.33 sin θw (bisection).
fn refracted_angle(depth: f32, up: f32, side: f32) -> f32 {
    let reach = |tw: f32| {
        let sa = (1.33 * tw.sin()).min(0.9999);
        depth * tw.tan() + up * (sa / (1.0 - sa * sa).sqrt())
    };
    let (mut lo, mut hi) = (0.0f32, (1.0f32 / 1.33).asin() - 1e-4);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if reach(mid) < side {
            lo = mid
        } else {
            hi = mid
        }
    }
    (0.5 * (lo + hi)).to_degrees()
}

#[test]
fn objects_above_show_in_snells_window_where_refraction_puts_them() {
    let (depth, up, side) = (3.0f32, 3.0f32, 2.0f32);
    let eye = Vec3::new(0.0, -depth, 0.0);
    let (with, without, scene) = with_and_without_a_box(
        (eye, eye + Vec3::new(0.0, 10.0, -0.05), 110.0),
        (Vec3::new(side, up, 0.0), 0.4),
        [0.9, 0.02, 0.02],
        [0.0; 3],
    );
    let redness = |c: Vec3| c.x - c.y.max(c.z);
    let (mut n, mut angle_sum, mut outside) = (0usize, 0.0f32, 0usize);
    for y in 0..H {
        for x in 0..W {
            let gain = redness(px(&with, x, y)) - redness(px(&without, x, y));
            if gain > 0.02 {
                let (dir, _) = pixel_ray(&scene, x, y);
                let a = dir.y.clamp(-1.0, 1.0).acos().to_degrees();
                n += 1;
                angle_sum += a;
                if a > 50.0 {
                    outside += 1;
                }
            }
        }
    }
    let mean = angle_sum / n.max(1) as f32;
    let want = refracted_angle(depth, up, side);
    let straight = (side / (depth + up)).atan().to_degrees();
    eprintln!(
        "box through the window: {n} red pixels, mean view angle {mean:.2}° (refraction: \
         {want:.2}°, straight line: {straight:.2}°), {outside} outside 50°"
    );
    assert!(
        n > 30,
        "the box does not show through the surface ({n} pixels)"
    );
    assert_eq!(outside, 0, "red where total internal reflection holds");
    assert!(
        (mean - want).abs() < 1.5 && (mean - want).abs() < (mean - straight).abs(),
        "seen at {mean:.2}°, refraction puts it at {want:.2}° (straight: {straight:.2}°)"
    );
}

/// Total internal reflection shows the underwater scene where the mirror puts it: 3 m down, a
/// green box 6 m down and 14 m aside is reflected by the surface at 57.3° from the vertical
/// (the mirror image 6 m above the surface), beyond the critical angle.
#[test]
fn total_internal_reflection_shows_objects_where_the_mirror_puts_them() {
    let (depth, box_depth, side) = (3.0f32, 6.0f32, 14.0f32);
    let eye = Vec3::new(0.0, -depth, 0.0);
    // Looking 75° from the vertical toward +x: the box (102°) low in the frame, its
    // reflection (57°) high.
    let a = 75f32.to_radians();
    let look = Vec3::new(a.sin(), a.cos(), 0.0);
    let (with, without, scene) = with_and_without_a_box(
        (eye, eye + look * 10.0, 90.0),
        (Vec3::new(side, -box_depth, 0.0), 1.0),
        [0.02, 0.9, 0.02],
        [0.0, 4.0, 0.0],
    );
    let greenness = |c: Vec3| c.y - c.x.max(c.z);
    let want = (side / (depth + box_depth)).atan().to_degrees();
    let (mut n, mut sum) = (0usize, 0.0f32);
    for y in 0..H {
        for x in 0..W {
            let (dir, _) = pixel_ray(&scene, x, y);
            if dir.y <= 0.05 {
                continue; // the box itself and the water below the eye
            }
            let gain = greenness(px(&with, x, y)) - greenness(px(&without, x, y));
            if gain > 0.02 {
                n += 1;
                sum += dir.y.clamp(-1.0, 1.0).acos().to_degrees();
            }
        }
    }
    let mean = sum / n.max(1) as f32;
    eprintln!(
        "box in the total internal reflection: {n} green pixels above the eye, mean view angle \
         {mean:.2}° (the mirror: {want:.2}°)"
    );
    assert!(n > 10, "the box is not in the reflection ({n} pixels)");
    assert!(
        (mean - want).abs() < 3.0,
        "reflected at {mean:.2}°, the mirror puts it at {want:.2}°"
    );
}

/// The island with its own settings and a fixed camera, one frame at `time`, against the
/// reference `name`.
fn island_image(name: &str, eye: Vec3, target: Vec3, time: f32) {
    let seafrost::scene_file::Loaded {
        mut scene,
        settings,
    } = seafrost::scene_file::island::island();
    scene.camera.path = CameraPath::fixed(eye, target);
    let gpu = common::gpu();
    let r = common::render_scene(&gpu, &scene, settings, time, (W, H));
    let rgb = common::read_output_rgb8(&gpu, &r);
    common::assert_no_gpu_errors(&gpu);
    common::save_rgb8(
        &common::output_dir().join(format!("{name}.latest.png")),
        W,
        H,
        &rgb,
    );
    common::check_reference(name, W, H, &rgb);
}

#[test]
fn island_under_the_pier() {
    island_image(
        "underwater_pier",
        Vec3::new(106.03, -3.0, 10.58),
        Vec3::new(108.58, -5.0, 19.16),
        10.0,
    );
}

#[test]
fn island_looking_up() {
    island_image(
        "underwater_up",
        Vec3::new(106.03, -3.0, 10.58),
        Vec3::new(108.58, 2.0, 19.16),
        10.0,
    );
}
