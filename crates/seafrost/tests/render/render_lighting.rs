//! CPU references for the lighting math, compared with GPU evaluations.
//!
//! * `wgsl_lighting_matches_cpu_twin`: a test-only fragment shader composed from
//!   `seafrost::lighting` (imported) evaluates `shade()` and `point_falloff()` over a grid of
//!   angles, roughness, metalness, fresnel, albedo and shading models (f32 results, stored
//!   bit-exact in an Rgba32Uint target, which unlike Rgba32Float the GL backend can render to); every texel must match `render::lighting` within a tight relative tolerance.
//! * `nine_point_lights_over_two_passes_match_one_cpu_sum`: the real renderer draws a flat
//!   plane lit by 9 point lights (7 in the base pass, 2 in one additive pass), sun, ambient, fog and
//!   shadows off; the linear HDR target must equal, pixel by pixel, the CPU sum of the 9
//!   lights at each pixel's world position.

use crate::common;

use glam::{Mat3, Quat, Vec3};
use seafrost::render::lighting::{self, Surface};
use seafrost::render::{RenderSettings, Renderer};
use seafrost::scene::*;

/// The test entry points; they import `seafrost::lighting`. Five parameter textures, one texel
/// per case.
const TEST_WGSL: &str = r#"
#import seafrost::common::{FullscreenOut, fullscreen_vertex}
#import seafrost::lighting::{Surface, d_ggx, f_schlick, filtered_roughness, point_falloff, shade, v_smith}

@vertex
fn vs_fullscreen(@builtin(vertex_index) i: u32) -> FullscreenOut {
    return fullscreen_vertex(i);
}

@group(0) @binding(0) var in_n: texture_2d<f32>;   // normal.xyz, roughness
@group(0) @binding(1) var in_v: texture_2d<f32>;   // view.xyz, metallic
@group(0) @binding(2) var in_l: texture_2d<f32>;   // light.xyz, f0
@group(0) @binding(3) var in_a: texture_2d<f32>;   // albedo.rgb, model
@group(0) @binding(4) var in_x: texture_2d<f32>;   // translucency, wrap, dist², radius

fn case_surface(p: vec2i) -> Surface {
    let n = textureLoad(in_n, p, 0);
    let v = textureLoad(in_v, p, 0);
    let l = textureLoad(in_l, p, 0);
    let a = textureLoad(in_a, p, 0);
    let x = textureLoad(in_x, p, 0);
    var s: Surface;
    s.albedo = a.rgb;
    s.normal = n.xyz;
    s.roughness = n.w;
    s.metallic = v.w;
    s.reflectance = l.w;
    s.model = u32(a.w);
    s.translucency = x.x;
    s.wrap = x.y;
    return s;
}

// rgb = shade(s, v, l), a = point_falloff(dist², radius)
@fragment
fn fs_shade(in: FullscreenOut) -> @location(0) vec4u {
    let p = vec2i(in.position.xy);
    let s = case_surface(p);
    let v = textureLoad(in_v, p, 0).xyz;
    let l = textureLoad(in_l, p, 0).xyz;
    let x = textureLoad(in_x, p, 0);
    return bitcast<vec4u>(vec4f(shade(s, v, l), point_falloff(x.z, x.w)));
}

// The terms on their own: D_GGX, V_Smith, F_Schlick (red), N·L.
@fragment
fn fs_terms(in: FullscreenOut) -> @location(0) vec4u {
    let p = vec2i(in.position.xy);
    let s = case_surface(p);
    let v = textureLoad(in_v, p, 0).xyz;
    let l = textureLoad(in_l, p, 0).xyz;
    let h = normalize(v + l);
    let a = max(s.roughness * s.roughness, 0.002);
    let nov = max(dot(s.normal, v), 1e-4);
    let nol = max(dot(s.normal, l), 0.0);
    return bitcast<vec4u>(vec4f(d_ggx(max(dot(s.normal, h), 0.0), a), v_smith(nov, nol, a), f_schlick(vec3f(s.reflectance), max(dot(v, h), 0.0)).x, nol));
}

// The specular anti-aliasing filter: in_n = (∂n/∂x, roughness), in_v = (∂n/∂y, strength).
@fragment
fn fs_filter(in: FullscreenOut) -> @location(0) vec4u {
    let p = vec2i(in.position.xy);
    let a = textureLoad(in_n, p, 0);
    let b = textureLoad(in_v, p, 0);
    return bitcast<vec4u>(vec4f(filtered_roughness(a.w, a.xyz, b.xyz, b.w), 0.0, 0.0, 0.0));
}
"#;

struct Case {
    s: Surface,
    v: Vec3,
    l: Vec3,
    dist2: f32,
    radius: f32,
}

/// Unit vector at polar angle `theta` from `n`'s frame axis y, azimuth `phi` (degrees), in the
/// frame rotated by `frame`.
fn dir(frame: Mat3, theta_deg: f32, phi_deg: f32) -> Vec3 {
    let (t, p) = (theta_deg.to_radians(), phi_deg.to_radians());
    (frame * Vec3::new(t.sin() * p.cos(), t.cos(), t.sin() * p.sin())).normalize()
}

/// The grid: 3 models × 4 roughness × 3 metalness × 6 light angles × 3 view angles × 3
/// azimuths = 1944 cases, in a tilted frame so that no vector is axis-aligned. Albedo, f0,
/// translucency, wrap and the falloff distance cycle through their own lists.
fn cases() -> Vec<Case> {
    let frame = Mat3::from_quat(Quat::from_euler(glam::EulerRot::YXZ, 0.4, 0.3, -0.2));
    let albedos = [
        Vec3::new(0.8, 0.8, 0.8),
        Vec3::new(0.7, 0.08, 0.05),
        Vec3::new(1.0, 0.77, 0.34),
        Vec3::new(0.1, 0.25, 0.7),
        Vec3::new(0.2, 0.5, 0.1),
    ];
    let f0s = [0.02, 0.04, 0.08];
    let foliage = [(0.0, 0.0), (0.3, 0.5), (0.6, 1.0), (1.0, 0.25)];
    let mut out = Vec::new();
    let mut k = 0usize;
    for model in 0..3u32 {
        for roughness in [0.15f32, 0.3, 0.6, 1.0] {
            for metallic in [0.0f32, 0.5, 1.0] {
                for theta_l in [0.0f32, 30.0, 60.0, 85.0, 110.0, 160.0] {
                    for theta_v in [0.0f32, 45.0, 80.0] {
                        for phi in [0.0f32, 90.0, 180.0] {
                            let radius = [2.0f32, 5.0, 10.0, 25.0][k % 4];
                            // From very near (the 1e-4 clamp) to beyond the radius.
                            let frac = [0.0005f32, 0.05, 0.2, 0.5, 0.8, 0.95, 1.1][k % 7];
                            let (translucency, wrap) = foliage[k % foliage.len()];
                            out.push(Case {
                                s: Surface {
                                    albedo: albedos[k % albedos.len()],
                                    normal: dir(frame, 0.0, 0.0),
                                    roughness,
                                    metallic,
                                    f0: f0s[k % f0s.len()],
                                    model,
                                    translucency,
                                    wrap,
                                },
                                v: dir(frame, theta_v, 0.0),
                                l: dir(frame, theta_l, phi),
                                dist2: (frac * radius).powi(2),
                                radius,
                            });
                            k += 1;
                        }
                    }
                }
            }
        }
    }
    out
}

#[test]
fn wgsl_lighting_matches_cpu_twin() {
    let gpu = common::gpu();
    let cases = cases();
    let (w, h) = (64u32, cases.len().div_ceil(64) as u32);
    let n = (w * h) as usize;
    let pad = |v: Vec<[f32; 4]>| {
        let mut v = v;
        v.resize(n, [0.0, 1.0, 0.0, 0.5]);
        v
    };
    let tex = |label, f: &dyn Fn(&Case) -> [f32; 4]| {
        common::float_texture(&gpu, label, w, h, &pad(cases.iter().map(f).collect()))
    };
    let t_n = tex("n", &|c| c.s.normal.extend(c.s.roughness).to_array());
    let t_v = tex("v", &|c| c.v.extend(c.s.metallic).to_array());
    let t_l = tex("l", &|c| c.l.extend(c.s.f0).to_array());
    let t_a = tex("a", &|c| c.s.albedo.extend(c.s.model as f32).to_array());
    let t_x = tex("x", &|c| [c.s.translucency, c.s.wrap, c.dist2, c.radius]);
    let src = TEST_WGSL;
    let inputs = [&t_n, &t_v, &t_l, &t_a, &t_x];
    let shaded = common::run_fragment(&gpu, src, "fs_shade", w, h, &inputs);
    let terms = common::run_fragment(&gpu, src, "fs_terms", w, h, &inputs);

    // f32 on both sides, and the GPU's pow/sqrt/division are within a few ulp: 1e-4 relative
    // (plus 1e-6 absolute near 0). Only near the peak of a sharp lobe does the input's last
    // bit matter: an ulp of N·H (6e-8) changes D_GGX by a factor 4·N·H²·(1−a²)/d (up to ~8000
    // at roughness 0.15) and pow(N·H, e) by e (~4000). That propagated error, 2 ulps through
    // the lobe's condition number, is added to the case's tolerance.
    let mut worst = (0.0f32, String::new());
    let mut failures = Vec::new();
    let mut nonzero = 0;
    for (i, c) in cases.iter().enumerate() {
        let cpu = lighting::shade(&c.s, c.v, c.l);
        let fall = lighting::point_falloff(c.dist2, c.radius);
        let g = shaded[i];
        let hv = (c.v + c.l).normalize();
        let noh = c.s.normal.dot(hv).max(0.0);
        let a = (c.s.roughness * c.s.roughness).max(0.002);
        let a2 = a * a;
        let cond_ggx = 4.0 * noh * noh * (1.0 - a2) / (noh * noh * (a2 - 1.0) + 1.0);
        let cond_blinn = (2.0 / (a * a) - 2.0).max(1.0);
        let cond = if c.s.model == 0 {
            cond_blinn.max(cond_ggx)
        } else {
            cond_ggx
        };
        let lobe_rel = 1e-4 + 2.0 * f32::EPSILON * cond;
        let mut check = |what: &str, gv: f32, cv: f32, rel: f32| {
            let err = (gv - cv).abs() / (cv.abs() + 1e-6);
            if err / rel > worst.0 && cv.abs() > 1e-6 {
                worst = (
                    err / rel,
                    format!(
                        "case {i} {what}: gpu {gv} cpu {cv}, error {err:.2e}, tolerance {rel:.2e}"
                    ),
                );
            }
            if !common::close(gv, cv, rel, 1e-6) {
                failures.push(format!(
                    "case {i} {what}: gpu {gv} cpu {cv} (model {} rough {} metal {} n·l {:.3} n·v {:.3})",
                    c.s.model,
                    c.s.roughness,
                    c.s.metallic,
                    c.s.normal.dot(c.l),
                    c.s.normal.dot(c.v)
                ));
            }
        };
        for ch in 0..3 {
            check(
                ["shade.r", "shade.g", "shade.b"][ch],
                g[ch],
                cpu[ch],
                lobe_rel,
            );
        }
        check("point_falloff", g[3], fall, 1e-4);
        // The terms, where the light is above the surface.
        let nol = c.s.normal.dot(c.l);
        if nol > 0.0 {
            let nov = c.s.normal.dot(c.v).max(1e-4);
            check(
                "d_ggx",
                terms[i][0],
                lighting::d_ggx(noh, a),
                1e-4 + 2.0 * f32::EPSILON * cond_ggx,
            );
            check("v_smith", terms[i][1], lighting::v_smith(nov, nol, a), 1e-4);
            check(
                "f_schlick",
                terms[i][2],
                lighting::f_schlick(Vec3::splat(c.s.f0), c.v.dot(hv).max(0.0)).x,
                1e-4,
            );
        }
        if cpu.max_element() > 1e-4 {
            nonzero += 1;
        }
    }
    eprintln!(
        "lighting: {} cases, {nonzero} lit, worst error/tolerance {:.3} ({})",
        cases.len(),
        worst.0,
        worst.1
    );
    assert!(
        nonzero > cases.len() / 2,
        "too few lit cases ({nonzero}): the grid tests little"
    );
    assert!(
        failures.is_empty(),
        "{} mismatches, first 20:\n{}",
        failures.len(),
        failures[..failures.len().min(20)].join("\n")
    );
    common::assert_no_gpu_errors(&gpu);
}

/// The geometric specular anti-aliasing filter (`filtered_roughness`) in WGSL against its CPU
/// twin over 5 roughness × 7 derivative sizes × 3 strengths × 4 directions (420 cases), from
/// no change of the normal to far past the clamp.
#[test]
fn specular_filter_matches_cpu_twin() {
    let gpu = common::gpu();
    let mut cases = Vec::new();
    for r in [0.02f32, 0.1, 0.3, 0.7, 1.0] {
        for m in [0.0f32, 0.003, 0.02, 0.1, 0.3, 1.0, 5.0] {
            for k in [0.0f32, 0.5, 1.0] {
                for d in 0..4 {
                    let a = d as f32 * 1.3 + 0.2;
                    let dx = Vec3::new(a.cos(), 0.3 * a.sin(), a.sin()).normalize() * m;
                    let dy = Vec3::new(-a.sin(), 0.5, a.cos()).normalize() * m * 0.7;
                    cases.push((r, dx, dy, k));
                }
            }
        }
    }
    let (w, h) = (64u32, cases.len().div_ceil(64) as u32);
    let n = (w * h) as usize;
    let tex = |label, f: &dyn Fn(&(f32, Vec3, Vec3, f32)) -> [f32; 4]| {
        let mut v: Vec<[f32; 4]> = cases.iter().map(f).collect();
        v.resize(n, [0.0, 0.0, 0.0, 0.5]);
        common::float_texture(&gpu, label, w, h, &v)
    };
    let t_n = tex("dndx", &|c| c.1.extend(c.0).to_array());
    let t_v = tex("dndy", &|c| c.2.extend(c.3).to_array());
    let t_0 = tex("unused", &|_| [0.0; 4]);
    let got = common::run_fragment(
        &gpu,
        TEST_WGSL,
        "fs_filter",
        w,
        h,
        &[&t_n, &t_v, &t_0, &t_0, &t_0],
    );
    let mut worst = 0.0f32;
    let mut widened = 0;
    for (i, &(r, dx, dy, k)) in cases.iter().enumerate() {
        let cpu = lighting::filtered_roughness(r, dx, dy, k);
        let err = (got[i][0] - cpu).abs() / cpu.max(1e-3);
        worst = worst.max(err);
        assert!(
            err < 1e-5,
            "case {i} (roughness {r}, |dn| {}, strength {k}): gpu {} cpu {cpu}",
            dx.length(),
            got[i][0]
        );
        assert!(cpu >= r - 1e-6, "the filter never makes a surface smoother");
        if cpu > r + 1e-3 {
            widened += 1;
        }
    }
    eprintln!(
        "specular filter: {} cases, {widened} widened, worst relative error {worst:.2e}",
        cases.len()
    );
    assert!(
        widened > cases.len() / 4,
        "the grid tests little ({widened})"
    );
    common::assert_no_gpu_errors(&gpu);
}

/// A flat plane seen from straight above, lit by `lights` only.
fn multipass_scene(model: ShadingModel, lights: &[PointLight]) -> Scene {
    let mut s = Scene {
        name: "multipass".into(),
        ..Default::default()
    };
    s.sea.enabled = false;
    let plane = s.add_mesh(MeshData::plane("plane", 40.0, 16));
    let mat = s.add_material(Material {
        name: "plane".into(),
        model,
        base_color: [0.6, 0.5, 0.4, 1.0],
        roughness: 0.35,
        metallic: 0.0,
        f0: 0.04,
        translucency: 0.4,
        wrap: 0.5,
        ..Default::default()
    });
    s.add_object(Object {
        name: "plane".into(),
        mesh: plane,
        material: mat,
        cast_shadows: false,
        ..Default::default()
    });
    s.point_lights = lights.to_vec();
    // Midnight: the sun is 60° below the horizon, so it neither lights nor casts.
    s.sun = Sun {
        time_of_day: 0.0,
        ..Default::default()
    };
    s.camera = Camera {
        fov_y_deg: 60.0,
        near: 0.1,
        far: 100.0,
        fps: 30.0,
        path: CameraPath::fixed(Vec3::new(0.3, 7.0, -0.2), Vec3::new(0.3, 0.0, -0.2)),
    };
    s
}

fn nine_lights() -> Vec<PointLight> {
    let colors = [
        [1.0, 0.7, 0.4],
        [0.5, 0.7, 1.0],
        [0.6, 1.0, 0.5],
        [1.0, 0.5, 0.8],
        [1.0, 1.0, 1.0],
        [0.9, 0.2, 0.1],
        [0.2, 0.3, 1.0],
        [0.8, 0.8, 0.3],
        [0.4, 1.0, 1.0],
    ];
    (0..9)
        .map(|i| {
            let (gx, gz) = ((i % 3) as f32 - 1.0, (i / 3) as f32 - 1.0);
            PointLight {
                name: format!("light{i}"),
                position: Vec3::new(
                    gx * 4.5 + 0.3 * gz,
                    0.6 + 0.35 * i as f32,
                    gz * 2.6 - 0.2 * gx,
                ),
                color: colors[i],
                intensity: 3.0 + i as f32,
                radius: 4.0 + 0.5 * i as f32,
                cast_shadows: false,
                ..Default::default()
            }
        })
        .collect()
}

fn multipass_settings() -> RenderSettings {
    let mut st = RenderSettings::default();
    st.sky.ambient = 0.0;
    st.sky.fog_density = 0.0;
    st.bloom.enabled = false;
    st.exposure.auto = false;
    st.exposure.fixed_ev = 0.0;
    st
}

#[test]
fn nine_point_lights_over_two_passes_match_one_cpu_sum() {
    let gpu = common::gpu();
    let lights = nine_lights();
    let size = (common::W, common::H);
    for model in [
        ShadingModel::Ggx,
        ShadingModel::BlinnPhong,
        ShadingModel::Foliage,
    ] {
        let scene = multipass_scene(model, &lights);
        let pose = scene.camera_at(0.0);
        let r: Renderer = common::render_scene(&gpu, &scene, multipass_settings(), 0.0, size);
        let counter = |name: &str| r.stats.counters.iter().find(|c| c.0 == name).map(|c| c.1);
        assert_eq!(
            counter("point_lights_visible"),
            Some(9.0),
            "all 9 lights must be in view"
        );
        assert_eq!(
            counter("light_passes"),
            Some(2.0),
            "9 lights must take 2 passes (7 and 2)"
        );
        let hdr = common::read_hdr(&gpu, &r);
        common::assert_no_gpu_errors(&gpu);

        let model_id = match model {
            ShadingModel::BlinnPhong => 0,
            ShadingModel::Ggx => 1,
            ShadingModel::Foliage => 2,
        };
        let m = &scene.materials[0];
        let surf = Surface {
            albedo: Vec3::new(m.base_color[0], m.base_color[1], m.base_color[2]),
            normal: Vec3::Y,
            roughness: m.roughness,
            metallic: m.metallic,
            f0: m.f0,
            model: model_id,
            translucency: m.translucency,
            wrap: m.wrap,
        };
        let inv = common::view_proj(&scene, &pose, size).inverse();
        let cpu_light = |p: Vec3, l: &PointLight| -> Vec3 {
            let v = (pose.position - p).normalize();
            let d = l.position - p;
            let d2 = d.dot(d);
            if d2 >= l.radius * l.radius {
                return Vec3::ZERO;
            }
            let dir = d / d2.sqrt();
            lighting::shade(&surf, v, dir)
                * Vec3::from(l.color)
                * l.intensity
                * lighting::point_falloff(d2, l.radius)
        };
        // The HDR target is f16, written three times (the base pass and two additive blends).
        // Mesa's lavapipe and llvmpipe convert f32 to f16 by truncation (measured: a single
        // pass is off by −0.5 ulp on average, never more than 1 ulp), so each write may lose
        // up to one f16 ulp (2⁻¹⁰ relative): 3 ulps, plus 1e-4 for the f32 shading math.
        let (rel, abs) = (3.0 * 2f32.powi(-10) + 1e-4, 1e-5);
        let mut worst = 0.0f32;
        let mut failures = Vec::new();
        let (mut lit_by_last_pass, mut sensitive) = (0, 0);
        for y in 0..size.1 {
            for x in 0..size.0 {
                let (o, d) = common::pixel_ray(inv, x, y, size);
                let p = common::hit_plane_y(o, d, 0.0).expect("every pixel sees the plane");
                let per: Vec<Vec3> = lights.iter().map(|l| cpu_light(p, l)).collect();
                let sum: Vec3 = per.iter().sum();
                let g = hdr[(y * size.0 + x) as usize];
                for ch in 0..3 {
                    let err = (g[ch] - sum[ch]).abs() / (rel * sum[ch].abs() + abs);
                    worst = worst.max(err);
                    if !common::close(g[ch], sum[ch], rel, abs) && failures.len() < 20 {
                        failures.push(format!(
                            "pixel ({x}, {y}) world {p:.3} ch {ch}: gpu {} cpu {}",
                            g[ch], sum[ch]
                        ));
                    }
                }
                // The test must see the third pass: the 9th light alone changes the pixel well
                // beyond the tolerance.
                if per[8].max_element() > sum.max_element() * 0.05 {
                    lit_by_last_pass += 1;
                }
                if (0..3).any(|c| !common::close(sum[c] - per[8][c], sum[c], rel * 3.0, abs)) {
                    sensitive += 1;
                }
            }
        }
        eprintln!(
            "multipass {model:?}: worst error/tolerance {worst:.3}; {lit_by_last_pass} pixels lit by the 9th light"
        );
        assert!(
            failures.is_empty(),
            "{model:?}: HDR differs from the CPU sum of 9 lights:\n{}",
            failures.join("\n")
        );
        assert!(
            lit_by_last_pass > 2000 && sensitive > 2000,
            "{model:?}: the third pass barely matters ({lit_by_last_pass}, {sensitive} pixels)"
        );
    }
}
