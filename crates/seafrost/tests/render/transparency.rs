//! Blended surfaces (`scene.transparent`): the blend against its CPU formula, the back-to-front
//! order from both sides, and the node skipped when nothing is blended.

use crate::common;
use glam::{Quat, Vec3};
use seafrost::render::{RenderSettings, Renderer};
use seafrost::scene::*;
use std::f32::consts::FRAC_PI_2;

const SIZE: (u32, u32) = (160, 90);

/// No sea, no bloom, a fixed exposure: the HDR target holds the scene's light as drawn.
fn settings(fog: bool) -> RenderSettings {
    let mut st = RenderSettings::default();
    if !fog {
        st.sky.fog_density = 0.0;
    }
    st.bloom.enabled = false;
    st.exposure.auto = false;
    st.exposure.fixed_ev = 0.0;
    st
}

fn base_scene(night: bool) -> Scene {
    let mut s = Scene {
        name: "transparency".into(),
        ..Default::default()
    };
    s.sea.enabled = false;
    s.sun = Sun {
        time_of_day: if night { 0.0 } else { 11.0 },
        ..Default::default()
    };
    s
}

/// A square of `size` metres at `z`, facing +z (toward a camera on +z).
fn quad(s: &mut Scene, name: &str, z: f32, size: f32, material: Material) -> usize {
    let mesh = s.add_mesh(MeshData::plane(name, size, 1));
    let mat = s.add_material(Material {
        name: name.into(),
        ..material
    });
    s.add_object(Object {
        name: name.into(),
        mesh,
        material: mat,
        transform: Transform {
            translation: Vec3::new(0.0, 1.5, z),
            rotation: Quat::from_rotation_x(FRAC_PI_2),
            scale: Vec3::ONE,
        },
        cast_shadows: true,
        ..Default::default()
    })
}

/// An unlit surface: black, rough, no specular, emitting `e`.
fn emissive(e: [f32; 3]) -> Material {
    Material {
        base_color: [0.0, 0.0, 0.0, 1.0],
        roughness: 1.0,
        f0: 0.0,
        emissive: e,
        double_sided: true,
        ..Default::default()
    }
}

fn look_from(s: &mut Scene, z: f32) {
    s.camera.path = CameraPath::fixed(Vec3::new(0.0, 1.5, z), Vec3::new(0.0, 1.5, 0.0));
}

fn hdr(gpu: &seafrost::gpu::Gpu, scene: &Scene, st: RenderSettings) -> (Renderer, Vec<[f32; 4]>) {
    let r = common::render_scene(gpu, scene, st, 0.0, SIZE);
    let px = common::read_hdr(gpu, &r);
    (r, px)
}

fn centre(px: &[[f32; 4]]) -> [f32; 3] {
    let p = px[(SIZE.1 / 2 * SIZE.0 + SIZE.0 / 2) as usize];
    [p[0], p[1], p[2]]
}

/// A red quad at opacity 0.5 in front of a blue wall, sun and sky light and fog on. The CPU
/// formula of a blended surface with its specular kept whole is `D·α + S + dst·(1 − α)` (D its
/// diffuse light and S its specular, both fogged, plus the fog it hides, `fog·α`). Each term is
/// measured from renders of opaque quads: the red one (D + S + fog), the same black (S + fog)
/// and black without any specular (fog), so where the quad covers the wall the frame must be
/// `0.5·red + 0.5·black − 0.5·fog-only + 0.5·wall`, lighting, shadows and fog included. An
/// additive quad adds `c·α` to the wall (its specular scaled too: it hides nothing).
#[test]
fn alpha_and_additive_blend_as_their_formulas() {
    let gpu = common::gpu();
    let red = Material {
        base_color: [0.8, 0.1, 0.1, 1.0],
        roughness: 0.4,
        ..Default::default()
    };
    let black = Material {
        base_color: [0.0, 0.0, 0.0, 1.0],
        ..red.clone()
    };
    let fog_only = Material {
        base_color: [0.0, 0.0, 0.0, 1.0],
        roughness: 1.0,
        f0: 0.0,
        ..Default::default()
    };
    let scene_of = |quad_material: Option<Material>| {
        let mut s = base_scene(false);
        quad(
            &mut s,
            "wall",
            -3.0,
            30.0,
            Material {
                base_color: [0.1, 0.2, 0.8, 1.0],
                ..Default::default()
            },
        );
        if let Some(m) = quad_material {
            quad(&mut s, "quad", 0.0, 2.0, m);
        }
        look_from(&mut s, 5.0);
        s
    };
    let scene_with = |blend: Blend, opacity: f32| {
        let mut s = base_scene(false);
        quad(
            &mut s,
            "wall",
            -3.0,
            30.0,
            Material {
                base_color: [0.1, 0.2, 0.8, 1.0],
                ..Default::default()
            },
        );
        if opacity > 0.0 {
            quad(
                &mut s,
                "quad",
                0.0,
                2.0,
                Material {
                    blend,
                    opacity,
                    ..red.clone()
                },
            );
        }
        look_from(&mut s, 5.0);
        s
    };
    for fog in [true, false] {
        let (_, wall) = hdr(&gpu, &scene_with(Blend::Opaque, 0.0), settings(fog));
        let (_, solid) = hdr(&gpu, &scene_with(Blend::Opaque, 1.0), settings(fog));
        let (_, dark) = hdr(&gpu, &scene_of(Some(black.clone())), settings(fog));
        let (_, fogged) = hdr(&gpu, &scene_of(Some(fog_only.clone())), settings(fog));
        let (r, half) = hdr(&gpu, &scene_with(Blend::Alpha, 0.5), settings(fog));
        let ran = r
            .stats
            .passes
            .iter()
            .find(|p| p.name == "scene.transparent");
        assert!(
            ran.is_some_and(|p| p.ran && p.draw_calls >= 1),
            "scene.transparent ran"
        );
        let mut checked = 0;
        let mut worst = 0.0f32;
        for i in 0..wall.len() {
            let (w, s, h) = (wall[i], solid[i], half[i]);
            // Only where the quad covers the wall (the quad is red, the wall blue).
            if s[0] < 2.0 * s[2] || (0..3).any(|c| (s[c] - w[c]).abs() < 1e-3) {
                continue;
            }
            let (b, f) = (dark[i], fogged[i]);
            for c in 0..3 {
                let want = 0.5 * s[c] + 0.5 * b[c] - 0.5 * f[c] + 0.5 * w[c];
                worst = worst.max((h[c] - want).abs() / want.max(1e-3));
            }
            checked += 1;
        }
        assert!(checked > 500, "the quad covers {checked} px");
        assert!(
            worst < 0.01,
            "fog {fog}: alpha blend off its formula by {worst}"
        );
        if !fog {
            // Additive: the wall plus half the quad's light.
            let (_, add) = hdr(&gpu, &scene_with(Blend::Additive, 0.5), settings(fog));
            let (w, s, a) = (centre(&wall), centre(&solid), centre(&add));
            for c in 0..3 {
                let want = w[c] + 0.5 * s[c];
                assert!(
                    (a[c] - want).abs() < 0.01 * want + 1e-3,
                    "additive channel {c}: {} against {want}",
                    a[c]
                );
            }
        }
    }
    common::assert_no_gpu_errors(&gpu);
}

/// Three overlapping quads (red, green, blue, each at opacity 0.5) between two grey walls:
/// seen from either side, the centre pixel is the back-to-front composite of the three over
/// the wall behind, in the order of their distance from that camera.
#[test]
fn overlapping_quads_draw_back_to_front_from_both_sides() {
    let gpu = common::gpu();
    let colors = [[0.9, 0.1, 0.1], [0.1, 0.9, 0.1], [0.1, 0.1, 0.9]];
    let zs = [-1.0, 0.0, 1.0];
    let wall = [0.2, 0.2, 0.2];
    for from in [6.0f32, -6.0] {
        let mut s = base_scene(true);
        // A wall behind the quads for each camera (each faces its camera).
        let far_wall = quad(&mut s, "wall", -from.signum() * 4.0, 40.0, emissive(wall));
        if from < 0.0 {
            s.objects[far_wall].transform.rotation = Quat::from_rotation_x(-FRAC_PI_2);
        }
        // Added in an order that is neither front-to-back nor back-to-front.
        for k in [1usize, 0, 2] {
            let m = Material {
                blend: Blend::Alpha,
                opacity: 0.5,
                ..emissive(colors[k])
            };
            quad(&mut s, &format!("q{k}"), zs[k], 3.0, m);
        }
        look_from(&mut s, from);
        let mut st = settings(false);
        st.sky.ambient = 0.0;
        let (_, px) = hdr(&gpu, &s, st);
        let got = centre(&px);
        // Back to front: farthest from the camera first.
        let mut order = [0usize, 1, 2];
        order.sort_by(|&a, &b| (zs[b] - from).abs().total_cmp(&(zs[a] - from).abs()));
        let mut want = wall;
        for &k in &order {
            for c in 0..3 {
                want[c] = 0.5 * colors[k][c] + 0.5 * want[c];
            }
        }
        // The wrong order would be far off: the reverse composite differs by > 0.1.
        for c in 0..3 {
            assert!(
                (got[c] - want[c]).abs() < 0.01 * want[c] + 2e-3,
                "from z = {from}: {got:?} against {want:?} (order {order:?})"
            );
        }
    }
    common::assert_no_gpu_errors(&gpu);
}

/// A scene without blended materials skips both transparent nodes.
#[test]
fn nothing_blended_skips_the_pass() {
    let gpu = common::gpu();
    let mut s = base_scene(false);
    quad(&mut s, "wall", -3.0, 30.0, Material::default());
    look_from(&mut s, 5.0);
    let r = common::render_scene(&gpu, &s, settings(true), 0.0, SIZE);
    assert!(
        !r.stats
            .passes
            .iter()
            .any(|p| p.name == "scene.transparent" && p.ran),
        "no blended material, no scene.transparent"
    );
    assert!(r.stats.skipped.iter().any(|n| n == "scene.transparent"));
}

/// An 8×1 texture: the left half transparent, the right half opaque (white).
fn half_alpha(s: &mut Scene) -> usize {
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
    s.textures.len() - 1
}

/// A cut-out material (`blend = "mask"`, glTF MASK): where the texture's alpha is under the
/// cutoff the quad is absent, in the view (the wall shows, exactly as without the quad) and in
/// the sun's shadow (the floor under the cut half is lit, under the solid half shadowed).
#[test]
fn a_mask_cuts_the_surface_and_its_shadow() {
    let gpu = common::gpu();
    let masked = |s: &mut Scene| Material {
        base_color: [0.8, 0.1, 0.1, 1.0],
        base_color_texture: Some(half_alpha(s)),
        blend: Blend::Mask,
        alpha_cutoff: 0.5,
        double_sided: true,
        ..Default::default()
    };
    // 1. In the view: a 3 m quad (not casting) 3 m in front of a lit wall.
    let view = |with: bool| {
        let mut s = base_scene(false);
        quad(&mut s, "wall", -3.0, 30.0, Material::default());
        if with {
            let m = masked(&mut s);
            let q = quad(&mut s, "quad", 0.0, 1.0, m);
            s.objects[q].transform.scale = Vec3::splat(3.0);
            s.objects[q].cast_shadows = false;
        }
        look_from(&mut s, 5.0);
        s
    };
    let (_, wall) = hdr(&gpu, &view(false), settings(true));
    let (_, cut) = hdr(&gpu, &view(true), settings(true));
    let (w, h) = SIZE;
    let pose = view(true).camera_at(0.0);
    let vp = common::view_proj(&view(true), &pose, SIZE);
    let px = |p: Vec3| {
        let c = vp * p.extend(1.0);
        let x = (c.x / c.w * 0.5 + 0.5) * w as f32;
        let y = (0.5 - c.y / c.w * 0.5) * h as f32;
        (x as usize, y as usize)
    };
    // Inside each half, away from its edges (the quad spans x in [-1.5, 1.5]).
    let (mut same, mut red, mut n_cut, mut n_solid) = (0, 0, 0, 0);
    for (half, x0, x1) in [(0, -1.2, -0.3), (1, 0.3, 1.2)] {
        let (a, b) = (px(Vec3::new(x0, 2.7, 0.0)), px(Vec3::new(x1, 0.3, 0.0)));
        for y in a.1..b.1 {
            for x in a.0..b.0 {
                let i = y * w as usize + x;
                let (p, q) = (cut[i], wall[i]);
                let eq = (0..3).all(|c| (p[c] - q[c]).abs() <= 1e-3 + 1e-3 * q[c]);
                if half == 0 {
                    n_cut += 1;
                    same += eq as usize;
                } else {
                    n_solid += 1;
                    red += (p[0] > 2.0 * p[2] && !eq) as usize;
                }
            }
        }
    }
    assert!(n_cut > 100 && n_solid > 100, "{n_cut} / {n_solid} px");
    assert_eq!(same, n_cut, "the cut half must show the wall alone");
    assert_eq!(red, n_solid, "the solid half must be the red quad");

    // 2. In the shadow: the quad lies flat 6 m above a floor, out of the camera's view.
    let shadow = |with: bool| {
        let mut s = base_scene(false);
        let floor = s.add_mesh(MeshData::plane("floor", 60.0, 4));
        let grey = s.add_material(Material::default());
        s.add_object(Object {
            name: "floor".into(),
            mesh: floor,
            material: grey,
            ..Default::default()
        });
        if with {
            let m = masked(&mut s);
            let q = quad(&mut s, "quad", 0.0, 1.0, m);
            s.objects[q].transform = Transform {
                translation: Vec3::new(0.0, 6.0, 0.0),
                rotation: Quat::IDENTITY,
                scale: Vec3::splat(3.0),
            };
        }
        s.camera.path = CameraPath::fixed(Vec3::new(0.0, 3.0, 9.0), Vec3::new(0.0, 0.0, 0.0));
        s
    };
    let scene = shadow(true);
    let (_, lit) = hdr(&gpu, &shadow(false), settings(false));
    let (_, sh) = hdr(&gpu, &scene, settings(false));
    let to_sun = scene.sun.direction_at(0.0);
    assert!(to_sun.y > 0.5, "the sun is high: {to_sun}");
    let pose = scene.camera_at(0.0);
    let inv = common::view_proj(&scene, &pose, SIZE).inverse();
    let (mut lit_ok, mut n_cut, mut dark, mut n_solid) = (0, 0, 0, 0);
    for y in 0..h {
        for x in 0..w {
            let (o, d) = common::pixel_ray(inv, x, y, SIZE);
            let Some(p) = common::hit_plane_y(o, d, 0.0) else {
                continue;
            };
            // Where the ray from this floor point to the sun crosses the quad's plane.
            let q = p + to_sun * (6.0 / to_sun.y);
            if q.z.abs() > 1.2 || q.x.abs() > 1.2 || q.x.abs() < 0.3 {
                continue;
            }
            let i = (y * w + x) as usize;
            let ratio = sh[i][1] / lit[i][1].max(1e-6);
            if q.x < 0.0 {
                n_cut += 1;
                lit_ok += (ratio > 0.98) as usize;
            } else {
                n_solid += 1;
                dark += (ratio < 0.6) as usize;
            }
        }
    }
    assert!(n_cut > 30 && n_solid > 30, "{n_cut} / {n_solid} floor px");
    assert_eq!(lit_ok, n_cut, "under the cut half the floor is lit");
    assert_eq!(dark, n_solid, "under the solid half it is in shadow");
    common::assert_no_gpu_errors(&gpu);
}
