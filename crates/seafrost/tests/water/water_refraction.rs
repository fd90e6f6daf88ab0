//! The water's refraction: the masked bump offset (no leaks) and chromatic dispersion.
//!
//! Both run the real renderer on a small pool: a lit floor 2 m under the sea, a post standing
//! out of the water whose above-water part is pure green light, a white wall behind it. The
//! water keeps only refraction: no reflection (the sky instead), no caustics, no foam, no
//! absorption or scattering, so that a water pixel is the refracted scene times (1 − fresnel)
//! plus the sky and the sun's glitter, the same with and without refraction.
//!
//! * `no_refraction_leaks`: with the largest refraction offset, no water pixel shows the green
//!   of the post's above-water part. The measure can see the green through water: the same
//!   post sunk below the surface shows up in many water pixels.
//! * `dispersion_offsets_come_out_in_order`: on the floor's grey ramp, the change that
//!   refraction with dispersion makes to each channel, regressed on the change without
//!   dispersion, has slopes 1 − k (red) < 1 (green) < 1 + k (blue), k = `dispersion_amount`:
//!   red bends least, blue most, as documented.

use crate::common;

use glam::Vec3;
use seafrost::gpu::readback;
use seafrost::render::RenderSettings;
use seafrost::scene::{
    Camera, CameraPath, Material, MeshData, Object, Scene, Sun, TextureData, Transform,
};

/// The pool. `post_top` is the height of the green part's base (None: no post, no wall).
fn pool(post_top: Option<f32>) -> Scene {
    let mut s = Scene {
        name: "pool".into(),
        ..Default::default()
    };
    s.sea.enabled = true;
    s.sea.level = 0.0;
    // Grey stripes along x, identical in R, G and B.
    let w = 256u32;
    let rgba8: Vec<u8> = (0..w * 4)
        .flat_map(|i| {
            let x = (i % w) as f32 / w as f32;
            let v = (140.0 + 100.0 * (x * std::f32::consts::TAU).sin()) as u8;
            [v, v, v, 255]
        })
        .collect();
    let ramp = s.textures.len();
    s.textures.push(TextureData {
        name: "ramp".into(),
        width: w,
        height: 4,
        rgba8,
        srgb: false,
    });
    // A sinusoid of 4 m period along x (smooth: a small shift changes a pixel in proportion
    // to the shift); the floor reaches the horizon.
    let mut floor = MeshData::plane("floor", 200.0, 20);
    for uv in &mut floor.uvs {
        uv[0] *= 0.25; // plane uvs are in metres
    }
    let floor = s.add_mesh(floor);
    let grey = s.add_material(Material {
        name: "ramp".into(),
        base_color_texture: Some(ramp),
        roughness: 0.9,
        ..Default::default()
    });
    s.add_object(Object {
        name: "floor".into(),
        mesh: floor,
        material: grey,
        transform: Transform::from_translation(Vec3::new(0.0, -2.0, -6.0)),
        ..Default::default()
    });
    let dark = s.add_material(Material {
        name: "post".into(),
        base_color: [0.1, 0.08, 0.07, 1.0],
        roughness: 0.8,
        ..Default::default()
    });
    let green = s.add_material(Material {
        name: "green".into(),
        base_color: [0.0, 0.0, 0.0, 1.0],
        emissive: [0.0, 60.0, 0.0],
        ..Default::default()
    });
    if let Some(top) = post_top {
        let low = s.add_mesh(MeshData::cylinder("post.low", 0.3, 2.0 + top, 16));
        let high = s.add_mesh(MeshData::cylinder("post.high", 0.3, 2.5, 16));
        s.add_object(Object {
            name: "post.low".into(),
            mesh: low,
            material: dark,
            transform: Transform::from_translation(Vec3::new(0.0, -2.0, -5.0)),
            ..Default::default()
        });
        s.add_object(Object {
            name: "post.high".into(),
            mesh: high,
            material: green,
            transform: Transform::from_translation(Vec3::new(0.0, top, -5.0)),
            ..Default::default()
        });
    }
    if post_top.is_some() {
        let wall = s.add_mesh(MeshData::cuboid("wall", Vec3::new(10.0, 4.0, 0.3)));
        let white = s.add_material(Material {
            name: "white".into(),
            base_color: [0.9, 0.9, 0.9, 1.0],
            emissive: [2.0, 2.0, 2.0],
            ..Default::default()
        });
        s.add_object(Object {
            name: "wall".into(),
            mesh: wall,
            material: white,
            transform: Transform::from_translation(Vec3::new(0.0, 0.0, -16.0)),
            ..Default::default()
        });
    }
    s.sun = Sun {
        time_of_day: 12.0,
        ..Default::default()
    };
    s.camera = Camera {
        fov_y_deg: 55.0,
        near: 0.1,
        far: 500.0,
        fps: 30.0,
        path: CameraPath::fixed(Vec3::new(0.0, 2.5, 3.0), Vec3::new(0.0, -1.0, -6.0)),
    };
    s
}

/// Only the refraction (see the module docs).
fn settings(refraction: bool, dispersion: bool, strength: f32) -> RenderSettings {
    let mut s = RenderSettings::default();
    let w = &mut s.water;
    w.reflection = false;
    w.caustics = false;
    w.foam_waves = false;
    w.foam_shore = false;
    w.absorption = [0.0; 3];
    w.scatter_color = [0.0; 3];
    w.crest_scatter = 0.0;
    w.refraction = refraction;
    w.refraction_strength = strength;
    w.dispersion = dispersion;
    // Small waves: crests stay well under the green part's base (0.5 m).
    w.ocean.wind_speed = 5.0;
    s.sun_shafts.enabled = false;
    s.camera_blur.enabled = false;
    s.object_blur.enabled = false;
    s
}

fn greenish(c: [f32; 4]) -> bool {
    // Only the post is this bright in green: the white wall and the lit floor reach a few units.
    c[1] > 20.0 && c[1] > 4.0 * c[0] && c[1] > 4.0 * c[2]
}

/// Water pixels showing the green post, outside the post's own pixels.
fn green_in_water(tag: &str, scene: &Scene, s: RenderSettings) -> usize {
    let gpu = common::gpu();
    let r = common::render_scene(&gpu, scene, s, 0.5, (common::W, common::H));
    let hdr = common::read_hdr(&gpu, &r);
    let ids = readback::read_r32(&gpu, &r.targets().id).expect("ids");
    common::save_rgb8(
        &common::output_dir().join(format!("pool_{tag}.png")),
        common::W,
        common::H,
        &common::read_output_rgb8(&gpu, &r),
    );
    let post = scene
        .objects
        .iter()
        .position(|o| o.name == "post.high")
        .expect("post") as u32
        + 1;
    common::assert_no_gpu_errors(&gpu);
    let bad: Vec<usize> = (0..hdr.len())
        .filter(|&i| ids[i] != post && greenish(hdr[i]))
        .collect();
    eprintln!(
        "green pixels at {:?}",
        bad.iter()
            .take(12)
            .map(|i| (i % common::W as usize, i / common::W as usize))
            .collect::<Vec<_>>()
    );
    bad.len()
}

#[test]
fn no_refraction_leaks() {
    let above = green_in_water("above", &pool(Some(0.5)), settings(true, true, 0.2));
    let sunk = green_in_water("sunk", &pool(Some(-2.0)), settings(true, true, 0.2));
    eprintln!("green in water pixels: post above the water {above}, post sunk {sunk}");
    assert!(
        sunk > 50,
        "the measure does not see the post through the water ({sunk} pixels)"
    );
    assert_eq!(
        above, 0,
        "{above} water pixels show the post's above-water part"
    );
    let plain = green_in_water("plain", &pool(Some(0.5)), settings(true, false, 0.2));
    assert_eq!(
        plain, 0,
        "{plain} water pixels show the post without dispersion"
    );
}

#[test]
fn dispersion_offsets_come_out_in_order() {
    let gpu = common::gpu();
    let scene = pool(None);
    let render = |refraction, dispersion| {
        let r = common::render_scene(
            &gpu,
            &scene,
            settings(refraction, dispersion, 0.2),
            0.5,
            (common::W, common::H),
        );
        common::save_rgb8(
            &common::output_dir().join(format!("pool_disp_{refraction}_{dispersion}.png")),
            common::W,
            common::H,
            &common::read_output_rgb8(&gpu, &r),
        );
        common::read_hdr(&gpu, &r)
    };
    let dispersed = render(true, true);
    let refracted = render(true, false);
    let straight = render(false, false);
    common::assert_no_gpu_errors(&gpu);
    // Per channel c: (dispersed − straight) regressed on (refracted − straight), the same
    // channel's change without dispersion, so that the light's colour cancels out.
    let mut slopes = [0.0f64; 3];
    let mut n = 0;
    for c in 0..3 {
        let (mut xy, mut xx) = (0.0f64, 0.0f64);
        for i in 0..straight.len() {
            let x = (refracted[i][c] - straight[i][c]) as f64;
            if x.abs() < 1e-3 {
                continue;
            }
            xy += x * (dispersed[i][c] - straight[i][c]) as f64;
            xx += x * x;
            n += (c == 1) as usize;
        }
        slopes[c] = xy / xx;
    }
    assert!(n > 2000, "refraction changed only {n} pixels");
    let k = RenderSettings::default().water.dispersion_amount as f64;
    eprintln!(
        "{n} pixels: offset scales R {:.3}, G {:.3}, B {:.3} (expected {:.3}, 1, {:.3})",
        slopes[0],
        slopes[1],
        slopes[2],
        1.0 - k,
        1.0 + k
    );
    assert!(
        slopes[0] < slopes[1] && slopes[1] < slopes[2],
        "offsets not in the order R < G < B: {slopes:?}"
    );
    assert!(
        (slopes[1] - 1.0).abs() < 1e-3,
        "green moved with dispersion: {}",
        slopes[1]
    );
    // Within 0.15: nearest-texel sampling, the stripes' curvature and the mask's fallbacks
    // (most often for blue, whose samples go farthest) bias the estimate.
    assert!(
        (slopes[0] - (1.0 - k)).abs() < 0.15 && (slopes[2] - (1.0 + k)).abs() < 0.15,
        "offset scales {slopes:?}, expected 1 ∓ {k}"
    );
}
