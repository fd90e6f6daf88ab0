//! Blended surfaces and the water (`scene_pass::transparent`): a transparent panel under the
//! water is seen through it (drawn before the water's refraction copy), one above it is drawn
//! over the water, and one hovering above it shows in the planar reflection.
//!
//! The panels are green light (emissive, at opacity 0.5) in a pool of plain water: a lit grey
//! floor 2 m down, small waves, no absorption or scattering, so green in a pixel can only come
//! from a panel (the floor and the sky are grey and blue).

use crate::common;
use glam::{Quat, Vec3};
use seafrost::render::RenderSettings;
use seafrost::scene::*;
use std::f32::consts::FRAC_PI_2;

/// Where the panel is: its centre's height, and its half height.
#[derive(Clone, Copy)]
pub(crate) struct Panel {
    y: f32,
    half: f32,
}

pub(crate) fn pool(panel: Option<Panel>) -> Scene {
    pool_with(panel, Blend::Alpha)
}

/// The pool with a panel of `blend` (`Mask`: its left half cut out by the texture's alpha).
fn pool_with(panel: Option<Panel>, blend: Blend) -> Scene {
    let mut s = Scene {
        name: "glass pool".into(),
        ..Default::default()
    };
    s.sea.enabled = true;
    s.sea.level = 0.0;
    let floor = s.add_mesh(MeshData::plane("floor", 200.0, 20));
    let grey = s.add_material(Material {
        name: "floor".into(),
        base_color: [0.5, 0.5, 0.5, 1.0],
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
    if let Some(p) = panel {
        let mesh = s.add_mesh(MeshData::plane("panel", 1.0, 1));
        let rgba8 = (0..8u8)
            .flat_map(|i| [255, 255, 255, if i < 4 { 0 } else { 255 }])
            .collect();
        s.textures.push(TextureData {
            name: "half".into(),
            width: 8,
            height: 1,
            rgba8,
            srgb: true,
        });
        let green = s.add_material(Material {
            name: "green glass".into(),
            base_color: [0.0, 0.0, 0.0, 1.0],
            base_color_texture: (blend == Blend::Mask).then_some(s.textures.len() - 1),
            roughness: 1.0,
            f0: 0.0,
            emissive: [0.0, 60.0, 0.0],
            blend,
            opacity: 0.5,
            double_sided: true,
            ..Default::default()
        });
        s.add_object(Object {
            name: "panel".into(),
            mesh,
            material: green,
            transform: Transform {
                translation: Vec3::new(0.0, p.y, -5.0),
                rotation: Quat::from_rotation_x(FRAC_PI_2),
                scale: Vec3::new(2.0, 1.0, 2.0 * p.half),
            },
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
        path: CameraPath::fixed(Vec3::new(0.0, 2.5, 3.0), Vec3::new(0.0, -0.5, -6.0)),
    };
    s
}

pub(crate) fn settings(reflection: bool) -> RenderSettings {
    let mut s = RenderSettings::default();
    let w = &mut s.water;
    w.reflection = reflection;
    w.caustics = false;
    w.foam_waves = false;
    w.foam_shore = false;
    w.absorption = [0.0; 3];
    w.scatter_color = [0.0; 3];
    w.crest_scatter = 0.0;
    w.ocean.wind_speed = 5.0;
    s.sun_shafts.enabled = false;
    s.camera_blur.enabled = false;
    s.object_blur.enabled = false;
    s.bloom.enabled = false;
    s
}

fn greenish(c: [f32; 4]) -> bool {
    c[1] > 3.0 && c[1] > 3.0 * c[0] && c[1] > 3.0 * c[2]
}

/// Rows of the green pixels of a render, with the row where the water plane meets the panel's
/// plane (below it: seen in or through the water).
fn green_rows(scene: &Scene, st: RenderSettings) -> (Vec<u32>, f32) {
    let (px, line) = green_pixels(scene, st);
    (px.into_iter().map(|(_, y)| y).collect(), line)
}

/// The green pixels (x, y) of a render, and the panel's waterline row.
fn green_pixels(scene: &Scene, st: RenderSettings) -> (Vec<(u32, u32)>, f32) {
    let gpu = common::gpu();
    let size = (common::W, common::H);
    let r = common::render_scene(&gpu, scene, st, 0.5, size);
    let hdr = common::read_hdr(&gpu, &r);
    common::assert_no_gpu_errors(&gpu);
    let rows = (0..hdr.len())
        .filter(|&i| greenish(hdr[i]))
        .map(|i| (i as u32 % size.0, i as u32 / size.0))
        .collect();
    // The waterline on the panel: (0, 0, −5) projected.
    let pose = scene.camera_at(0.0);
    let clip = common::view_proj(scene, &pose, size) * Vec3::new(0.0, 0.0, -5.0).extend(1.0);
    let y = (1.0 - clip.y / clip.w) * 0.5 * size.1 as f32;
    (rows, y)
}

#[test]
fn a_panel_under_the_water_is_seen_through_it() {
    // 1.2 m tall, its top 0.3 m under the surface (the waves here are a few cm).
    let (rows, line) = green_rows(&pool(Some(Panel { y: -0.9, half: 0.6 })), settings(false));
    let (none, _) = green_rows(&pool(None), settings(false));
    assert!(none.is_empty(), "green without a panel: {}", none.len());
    let below = rows.iter().filter(|&&r| r as f32 > line).count();
    assert!(
        below > 200,
        "the sunk panel shows in {below} water pixels (of {})",
        rows.len()
    );
}

#[test]
fn a_panel_above_the_water_is_over_it_and_in_its_reflection() {
    // 1 m tall, its bottom 1 m above the surface.
    let hover = Some(Panel { y: 1.5, half: 0.5 });
    let (direct, line) = green_rows(&pool(hover), settings(false));
    let above = direct.iter().filter(|&&r| (r as f32) < line).count();
    let below = direct.len() - above;
    assert!(above > 200, "the panel itself: {above} px");
    assert_eq!(
        below, 0,
        "no reflection asked for, yet {below} green water pixels"
    );
    let (with_refl, line) = green_rows(&pool(hover), settings(true));
    let mirrored = with_refl.iter().filter(|&&r| r as f32 > line).count();
    assert!(
        mirrored > 50,
        "the panel's reflection covers {mirrored} water pixels"
    );
}

/// A cut-out panel hovering above the water: its reflection, drawn without a prepass, cuts
/// the same half (the left one, on the screen's left: the camera looks along −z).
#[test]
fn a_cut_out_panel_is_cut_in_the_reflection_too() {
    let hover = Some(Panel { y: 1.5, half: 0.5 });
    let (px, line) = green_pixels(&pool_with(hover, Blend::Mask), settings(true));
    let mid = common::W / 2;
    let count = |below: bool, left: bool| {
        px.iter()
            .filter(|&&(x, y)| ((y as f32) > line) == below && (x < mid) == left)
            .count()
    };
    assert!(
        count(false, false) > 100,
        "the solid half: {}",
        count(false, false)
    );
    assert_eq!(count(false, true), 0, "the cut half shows in the view");
    assert!(
        count(true, false) > 30,
        "the solid half's reflection: {}",
        count(true, false)
    );
    assert_eq!(count(true, true), 0, "the cut half shows in the reflection");
}
