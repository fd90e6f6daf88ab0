//! The shadow test: boxes cast shadows onto a plane, from the sun (cascaded shadow maps) and
//! from a point light (cube faces). The CPU predicts, per pixel, from the light's position or
//! direction and the boxes alone, whether the ground point seen there is shadowed; every
//! pixel that is confidently in shadow must be black (ambient, fog and sky light are off),
//! and every pixel confidently lit must carry the full CPU-shaded light. Pixels within
//! `MARGIN` of a shadow edge (the PCF penumbra and the depth/normal-offset biases) are not
//! judged, nor are pixels that see a box itself.
//!
//! How far a filtered, biased shadow edge may move is set by the shadow map's texel: its
//! footprint `w` on the receiver (the cascade's texel for the sun, 2·distance/resolution for
//! a 90° cube face) and the light's elevation `e` above the ground, since a receiver offset
//! of one texel along the normal slides the edge by w/tan(e). The margin at a ground point is
//! 5 cm + 3·w/sin(e): the filter's half width plus the normal offset, with room to spare.

use crate::common;

use glam::Vec3;
use seafrost::render::lighting::{self, Surface};
use seafrost::render::{RenderSettings, Renderer, camera};
use seafrost::scene::*;

/// The margin (see the file's doc) for a receiver texel footprint `w` and a light elevation
/// with sine `sin_e`.
fn margin(w: f32, sin_e: f32) -> f32 {
    0.05 + 3.0 * w / sin_e.max(0.05)
}

struct Caster {
    min: Vec3,
    max: Vec3,
}

/// Half the side of the ground plane.
const GROUND_HALF: f32 = 60.0;

fn ground_material() -> Material {
    Material {
        name: "ground".into(),
        base_color: [0.5, 0.5, 0.5, 1.0],
        roughness: 0.7,
        ..Default::default()
    }
}

fn surface(m: &Material) -> Surface {
    Surface {
        albedo: Vec3::new(m.base_color[0], m.base_color[1], m.base_color[2]),
        normal: Vec3::Y,
        roughness: m.roughness,
        metallic: m.metallic,
        f0: m.f0,
        model: 1,
        translucency: 0.0,
        wrap: 0.0,
    }
}

/// Ground plane plus axis-aligned boxes (centre, half extents).
fn scene_with_boxes(boxes: &[(Vec3, Vec3)]) -> (Scene, Vec<Caster>) {
    let mut s = Scene {
        name: "shadow_test".into(),
        ..Default::default()
    };
    s.sea.enabled = false;
    let plane = s.add_mesh(MeshData::plane("ground", 2.0 * GROUND_HALF, 24));
    let ground = s.add_material(ground_material());
    let boxm = s.add_material(Material {
        name: "box".into(),
        base_color: [0.7, 0.2, 0.1, 1.0],
        ..Default::default()
    });
    s.add_object(Object {
        name: "ground".into(),
        mesh: plane,
        material: ground,
        ..Default::default()
    });
    let mut casters = Vec::new();
    for (i, &(c, h)) in boxes.iter().enumerate() {
        let mesh = s.add_mesh(MeshData::cuboid(&format!("box{i}"), h));
        s.add_object(Object {
            name: format!("box{i}"),
            mesh,
            material: boxm,
            transform: Transform::from_translation(c),
            ..Default::default()
        });
        casters.push(Caster {
            min: c - h,
            max: c + h,
        });
    }
    (s, casters)
}

fn settings() -> RenderSettings {
    let mut st = RenderSettings::default();
    st.sky.ambient = 0.0;
    st.sky.fog_density = 0.0;
    st.bloom.enabled = false;
    st.exposure.auto = false;
    st
}

/// Shadowed / lit / not judged, for the ground point `p` and a light toward `to_light(p)`
/// (unit direction, distance to the light).
#[derive(Clone, Copy, PartialEq, Debug)]
enum Class {
    Shadow,
    Lit,
    Skip,
}

fn classify(p: Vec3, m: f32, casters: &[Caster], to_light: &dyn Fn(Vec3) -> (Vec3, f32)) -> Class {
    let shadowed = |q: Vec3| {
        let (d, dist) = to_light(q);
        casters
            .iter()
            .any(|c| common::ray_hits_box(q, d, c.min, c.max, dist))
    };
    let centre = shadowed(p);
    let probes = [
        (m, 0.0),
        (-m, 0.0),
        (0.0, m),
        (0.0, -m),
        (0.7 * m, 0.7 * m),
        (-0.7 * m, 0.7 * m),
        (0.7 * m, -0.7 * m),
        (-0.7 * m, -0.7 * m),
    ];
    if probes
        .iter()
        .all(|&(dx, dz)| shadowed(p + Vec3::new(dx, 0.0, dz)) == centre)
    {
        if centre { Class::Shadow } else { Class::Lit }
    } else {
        Class::Skip
    }
}

/// Check every judged pixel; `light(p, v)` is the CPU radiance from the light at ground
/// point `p` seen from direction `v` when unshadowed, `texel(p)` the shadow map's texel
/// footprint at `p`.
#[allow(clippy::too_many_arguments)]
fn check_shadows(
    gpu: &seafrost::gpu::Gpu,
    name: &str,
    scene: &Scene,
    r: &Renderer,
    hdr: &[[f32; 4]],
    casters: &[Caster],
    to_light: &dyn Fn(Vec3) -> (Vec3, f32),
    light: &dyn Fn(Vec3, Vec3) -> Vec3,
    texel: &dyn Fn(Vec3) -> f32,
) {
    let size = r.size();
    let pose = scene.camera_at(0.0);
    let inv = common::view_proj(scene, &pose, size).inverse();
    let (mut n_shadow, mut n_lit, mut bad_shadow, mut bad_lit) = (0, 0, Vec::new(), Vec::new());
    let mut worst_lit = 0.0f32;
    // What the CPU predicted, for a person to look at: red = shadow, green = lit, blue = not
    // judged, black = not ground.
    let mut overlay = vec![0u8; (size.0 * size.1 * 3) as usize];
    for y in 0..size.1 {
        for x in 0..size.0 {
            let (o, d) = common::pixel_ray(inv, x, y, size);
            let Some(p) = common::hit_plane_y(o, d, 0.0) else {
                continue;
            };
            if p.x.abs() > GROUND_HALF - 0.5 || p.z.abs() > GROUND_HALF - 0.5 {
                continue; // past the ground's edge: sky
            }
            // Pixels that see a box (or nearly: its silhouette) are not ground.
            let t_ground = (p - o).length();
            if casters.iter().any(|c| {
                common::ray_hits_box(
                    o,
                    d,
                    c.min - Vec3::splat(0.05),
                    c.max + Vec3::splat(0.05),
                    t_ground,
                )
            }) {
                continue;
            }
            let g = Vec3::from_slice(&hdr[(y * size.0 + x) as usize][..3]);
            let expected = light(p, (pose.position - p).normalize());
            if expected.max_element() < 1e-3 {
                continue; // beyond the light's reach: says nothing about shadows
            }
            let m = margin(texel(p), to_light(p).0.y);
            let class = classify(p, m, casters, to_light);
            let o = ((y * size.0 + x) * 3) as usize;
            overlay[o..o + 3].copy_from_slice(match class {
                Class::Shadow => &[200, 0, 0],
                Class::Lit => &[0, 160, 0],
                Class::Skip => &[0, 0, 200],
            });
            match class {
                Class::Shadow => {
                    n_shadow += 1;
                    // Black, where unshadowed it would be `expected`.
                    if g.max_element() > 0.01 * expected.max_element() {
                        bad_shadow.push(format!("({x}, {y}) world {p:.2}: {g:.4} in predicted shadow (lit would be {expected:.4})"));
                    }
                }
                Class::Lit => {
                    n_lit += 1;
                    let err =
                        ((g - expected).abs() / expected.max(Vec3::splat(1e-4))).max_element();
                    worst_lit = worst_lit.max(err);
                    // f16 storage and f32 shading: 1 %.
                    if err > 0.01 {
                        bad_lit.push(format!(
                            "({x}, {y}) world {p:.2}: {g:.4}, expected lit {expected:.4}"
                        ));
                    }
                }
                Class::Skip => {}
            }
        }
    }
    let out = common::output_dir();
    common::save_rgb8(
        &out.join(format!("shadow_{name}.png")),
        size.0,
        size.1,
        &common::read_output_rgb8(gpu, r),
    );
    common::save_rgb8(
        &out.join(format!("shadow_{name}.prediction.png")),
        size.0,
        size.1,
        &overlay,
    );
    eprintln!(
        "{name}: {n_shadow} pixels in predicted shadow ({} not black), {n_lit} lit ({} wrong, worst relative error {worst_lit:.2e})",
        bad_shadow.len(),
        bad_lit.len()
    );
    assert!(
        n_shadow >= 400 && n_lit >= 5000,
        "{name}: the view judges too few pixels ({n_shadow} shadowed, {n_lit} lit)"
    );
    let show = |v: &[String]| v[..v.len().min(12)].join("\n");
    assert!(
        bad_shadow.is_empty(),
        "{name}: {} pixels lit where the CPU predicts shadow:\n{}",
        bad_shadow.len(),
        show(&bad_shadow)
    );
    assert!(
        bad_lit.is_empty(),
        "{name}: {} lit pixels differ from the CPU (shadow acne or light leaks):\n{}",
        bad_lit.len(),
        show(&bad_lit)
    );
}

#[test]
fn sun_shadow_matches_analytic_prediction() {
    let gpu = common::gpu();
    // A standing box and a floating slab (its shadow is detached from it: no peter-panning
    // and no light leaking under it).
    let (mut scene, casters) = scene_with_boxes(&[
        (Vec3::new(0.0, 1.0, 0.0), Vec3::new(0.5, 1.0, 0.5)),
        (Vec3::new(-3.0, 1.4, 2.5), Vec3::new(0.9, 0.1, 0.7)),
    ]);
    // 14:00: the sun ~49° high toward +x/−z, so shadows fall toward −x/+z.
    scene.sun = Sun {
        time_of_day: 14.0,
        ..Default::default()
    };
    scene.camera = Camera {
        fov_y_deg: 55.0,
        near: 0.1,
        far: 200.0,
        fps: 30.0,
        path: CameraPath::fixed(Vec3::new(2.0, 5.5, 6.5), Vec3::new(-1.8, 0.0, 1.4)),
    };
    let st = settings();
    let sun = scene.sun.direction_at(0.0);
    assert!(sun.y > 0.6, "the test needs a high sun: {sun}");
    let sun_color = seafrost::render::sky::sun_transmittance(sun, st.sky.rayleigh, st.sky.mie)
        * scene.sun.intensity;
    let r = common::render_scene(&gpu, &scene, st, 0.0, (common::W, common::H));
    let hdr = common::read_hdr(&gpu, &r);
    common::assert_no_gpu_errors(&gpu);
    let surf = surface(&scene.materials[0]);
    // The cascades as the renderer fits them, for the texel size at each receiver.
    let pose = scene.camera_at(0.0);
    let fwd = (pose.target - pose.position).normalize();
    let sh = &r.settings.shadows;
    let aspect = common::W as f32 / common::H as f32;
    let mut prev = scene.camera.near;
    let cascades: Vec<_> = camera::cascade_splits(
        scene.camera.near,
        sh.distance,
        sh.cascades as usize,
        sh.split_lambda,
    )
    .into_iter()
    .map(|f| {
        let c = camera::fit_cascade(
            pose.position,
            fwd,
            scene.camera.fov_y_deg,
            aspect,
            prev,
            f,
            sun,
            sh.cascade_resolution,
            300.0,
        );
        prev = f;
        c
    })
    .collect();
    let texel = |p: Vec3| {
        let depth = (p - pose.position).dot(fwd);
        cascades
            .iter()
            .find(|c| depth < c.far)
            .map_or(1.0, |c| c.texel)
    };
    check_shadows(
        &gpu,
        "sun",
        &scene,
        &r,
        &hdr,
        &casters,
        &|_| (sun, f32::INFINITY),
        &|_p, v| lighting::shade(&surf, v, sun) * sun_color,
        &texel,
    );
}

#[test]
fn point_light_shadow_matches_analytic_prediction() {
    let gpu = common::gpu();
    let (mut scene, casters) = scene_with_boxes(&[
        (Vec3::new(0.0, 0.6, 0.0), Vec3::new(0.6, 0.6, 0.4)),
        (Vec3::new(-2.5, 0.4, 2.0), Vec3::new(0.4, 0.4, 0.4)),
    ]);
    // Midnight (no sun), one shadow-casting point light.
    scene.sun = Sun {
        time_of_day: 0.0,
        ..Default::default()
    };
    let light = PointLight {
        name: "lamp".into(),
        position: Vec3::new(1.6, 2.2, -0.8),
        color: [1.0, 0.9, 0.8],
        intensity: 30.0,
        radius: 14.0,
        cast_shadows: true,
        ..Default::default()
    };
    scene.point_lights.push(light.clone());
    scene.camera = Camera {
        fov_y_deg: 60.0,
        near: 0.1,
        far: 200.0,
        fps: 30.0,
        path: CameraPath::fixed(Vec3::new(2.0, 9.0, 6.0), Vec3::new(-1.0, 0.0, 0.5)),
    };
    let r = common::render_scene(&gpu, &scene, settings(), 0.0, (common::W, common::H));
    let hdr = common::read_hdr(&gpu, &r);
    common::assert_no_gpu_errors(&gpu);
    let surf = surface(&scene.materials[0]);
    let lp = light.position;
    let to_light = move |p: Vec3| {
        let d = lp - p;
        (d.normalize(), d.length())
    };
    let radiance = move |p: Vec3, v: Vec3| {
        let d = lp - p;
        let d2 = d.dot(d);
        if d2 >= light.radius * light.radius {
            return Vec3::ZERO;
        }
        lighting::shade(&surf, v, d / d2.sqrt())
            * Vec3::from(light.color)
            * light.intensity
            * lighting::point_falloff(d2, light.radius)
    };
    let res = r.settings.shadows.point_resolution as f32;
    let texel = move |p: Vec3| 2.0 * (lp - p).length() / res;
    check_shadows(
        &gpu, "point", &scene, &r, &hdr, &casters, &to_light, &radiance, &texel,
    );
}

/// Point-shadow faces whose light and casters are those they were drawn with are kept, not
/// drawn again (`shadow::FaceKey`), and the picture is the one drawing them gives: a second
/// frame of a still scene keeps all six faces and is bit-identical to the first; moving one
/// box redraws only the faces that see it and renders, bit for bit, what a fresh renderer
/// renders for the moved scene.
#[test]
fn point_shadow_faces_are_kept_while_nothing_moves() {
    use seafrost::render::FrameInput;
    use seafrost::shadow::{POINT_FACES_DRAWN, POINT_FACES_KEPT};
    let gpu = common::gpu();
    let (mut scene, _) = scene_with_boxes(&[
        (Vec3::new(0.0, 0.6, 0.0), Vec3::new(0.6, 0.6, 0.4)),
        (Vec3::new(-2.5, 0.4, 2.0), Vec3::new(0.4, 0.4, 0.4)),
    ]);
    scene.sun = Sun {
        time_of_day: 0.0,
        ..Default::default()
    };
    scene.point_lights.push(PointLight {
        name: "lamp".into(),
        position: Vec3::new(1.6, 2.2, -0.8),
        color: [1.0, 0.9, 0.8],
        intensity: 30.0,
        radius: 14.0,
        cast_shadows: true,
        ..Default::default()
    });
    scene.camera = Camera {
        fov_y_deg: 60.0,
        near: 0.1,
        far: 200.0,
        fps: 30.0,
        path: CameraPath::fixed(Vec3::new(2.0, 9.0, 6.0), Vec3::new(-1.0, 0.0, 0.5)),
    };
    let size = (common::W, common::H);
    let input = FrameInput::from_scene(&scene, 0.0, 0, 30.0, false);
    let mut r = Renderer::new(&gpu, &scene, size, settings()).unwrap();
    let faces = |r: &Renderer| {
        let c = |n: &str| r.stats.counters.iter().find(|c| c.0 == n).map(|c| c.1);
        (c(POINT_FACES_DRAWN), c(POINT_FACES_KEPT))
    };
    r.render(&gpu, &scene, &input).unwrap();
    assert_eq!(faces(&r), (Some(6.0), Some(0.0)));
    let first = common::read_output_rgb8(&gpu, &r);
    r.render(&gpu, &scene, &input).unwrap();
    assert_eq!(
        faces(&r),
        (Some(0.0), Some(6.0)),
        "a still frame keeps every face"
    );
    assert!(
        common::read_output_rgb8(&gpu, &r) == first,
        "kept faces changed the picture"
    );

    // move the first box (not animated: its pose now and a frame ago are the same, so only
    // the comparison with what the faces hold can see it)
    scene.objects[1].transform = Transform::from_translation(Vec3::new(0.5, 0.6, 0.3));
    r.render(&gpu, &scene, &input).unwrap();
    let (drawn, kept) = faces(&r);
    let (drawn, kept) = (drawn.unwrap(), kept.unwrap());
    eprintln!("after moving a box: {drawn} faces drawn, {kept} kept");
    assert!(drawn >= 1.0 && kept >= 1.0 && drawn + kept == 6.0);
    let moved = common::read_output_rgb8(&gpu, &r);
    assert!(moved != first, "the moved box's shadow did not move");
    let fresh = common::render_scene(&gpu, &scene, settings(), 0.0, size);
    assert!(
        common::read_output_rgb8(&gpu, &fresh) == moved,
        "kept faces differ from drawing them all"
    );
    common::assert_no_gpu_errors(&gpu);
}

/// The sun's cascades are kept the same way: a second frame of a still scene keeps every
/// cascade and is bit-identical; moving the standing box redraws the cascades it is in and
/// renders what a fresh renderer renders for the moved scene.
#[test]
fn sun_cascades_are_kept_while_nothing_moves() {
    use seafrost::render::FrameInput;
    use seafrost::shadow::SUN_CASCADES_KEPT;
    let gpu = common::gpu();
    let (mut scene, _) = scene_with_boxes(&[
        (Vec3::new(0.0, 1.0, 0.0), Vec3::new(0.5, 1.0, 0.5)),
        (Vec3::new(-3.0, 1.4, 2.5), Vec3::new(0.9, 0.1, 0.7)),
    ]);
    scene.sun = Sun {
        time_of_day: 14.0,
        ..Default::default()
    };
    scene.camera = Camera {
        fov_y_deg: 55.0,
        near: 0.1,
        far: 200.0,
        fps: 30.0,
        path: CameraPath::fixed(Vec3::new(2.0, 5.5, 6.5), Vec3::new(-1.8, 0.0, 1.4)),
    };
    let size = (common::W, common::H);
    let input = FrameInput::from_scene(&scene, 0.0, 0, 30.0, false);
    let mut r = Renderer::new(&gpu, &scene, size, settings()).unwrap();
    let kept = |r: &Renderer| {
        r.stats
            .counters
            .iter()
            .find(|c| c.0 == SUN_CASCADES_KEPT)
            .map(|c| c.1)
    };
    let cascades = r.settings.shadows.cascades as f64;
    r.render(&gpu, &scene, &input).unwrap();
    assert_eq!(kept(&r), Some(0.0));
    let first = common::read_output_rgb8(&gpu, &r);
    r.render(&gpu, &scene, &input).unwrap();
    assert_eq!(
        kept(&r),
        Some(cascades),
        "a still frame keeps every cascade"
    );
    assert!(
        common::read_output_rgb8(&gpu, &r) == first,
        "kept cascades changed the picture"
    );
    scene.objects[1].transform = Transform::from_translation(Vec3::new(0.6, 1.0, 0.4));
    r.render(&gpu, &scene, &input).unwrap();
    let k = kept(&r).unwrap();
    eprintln!("after moving the box: {k} of {cascades} cascades kept");
    assert!(k < cascades);
    let moved = common::read_output_rgb8(&gpu, &r);
    assert!(moved != first, "the moved box's shadow did not move");
    let fresh = common::render_scene(&gpu, &scene, settings(), 0.0, size);
    assert!(
        common::read_output_rgb8(&gpu, &fresh) == moved,
        "kept cascades differ from drawing them all"
    );
    common::assert_no_gpu_errors(&gpu);
}
