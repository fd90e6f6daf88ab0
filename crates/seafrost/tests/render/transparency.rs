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

/// A red quad at opacity 0.5 in front of a blue wall, sun and sky light and fog on: where the
/// quad covers the wall, the frame is half the quad as an opaque surface plus half the wall
/// alone (the CPU formula `c·α + dst·(1 − α)`), lighting, shadows and fog included. An
/// additive quad adds `c·α` to the wall.
#[test]
fn alpha_and_additive_blend_as_their_formulas() {
    let gpu = common::gpu();
    let red = Material {
        base_color: [0.8, 0.1, 0.1, 1.0],
        roughness: 0.4,
        ..Default::default()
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
            for c in 0..3 {
                let want = 0.5 * s[c] + 0.5 * w[c];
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
