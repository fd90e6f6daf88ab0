//! Rolling waves (issue 14 part 4, `seafrost::water::rollers`): the GPU's cross-section
//! against its CPU twin, and the rollers of `scenes/surf.toml` in a rendered frame: drawn on
//! the crests the CPU finds, nowhere else.

use crate::common;
use glam::Vec3;
use seafrost::scene::CameraPose;
use seafrost::water::rollers::cpu::{Crests, section};
use seafrost::water::shore::ShoreField;

const TEST_WGSL: &str = r#"
#import seafrost::common::{FullscreenOut, fullscreen_vertex}
#import seafrost::roller::roller_section

@vertex
fn vs_fullscreen(@builtin(vertex_index) i: u32) -> FullscreenOut {
    return fullscreen_vertex(i);
}

// per texel: [s, a, b, depth]; the size and lean from texel (0, 0) of the second
@group(0) @binding(0) var inputs: texture_2d<f32>;
@group(0) @binding(1) var shape: texture_2d<f32>;

@fragment
fn fs_section(in: FullscreenOut) -> @location(0) vec4u {
    let q = textureLoad(inputs, vec2i(in.position.xy), 0);
    let k = textureLoad(shape, vec2i(0, 0), 0);
    return bitcast<vec4u>(roller_section(q.x, q.y, q.z, q.w, k.x, k.y));
}
"#;

/// `roller_section` on the GPU is `cpu::section`: 2048 sections (s over [0, 1], amplitudes
/// 0..1.5 m, breaking 0..1, depths 0..3 m: every branch of the shape) agree within 1e-5 m in
/// the offset and 1e-5 in the normal (f32 `sin`/`cos` differ in their last bits).
#[test]
fn gpu_section_matches_the_cpu_twin() {
    let gpu = common::gpu();
    let (pw, ph) = (64u32, 32u32);
    let (size, lean) = (1.1, 1.7);
    let mut seed = 977u32;
    let mut rnd = || {
        seed = seed.wrapping_mul(1664525).wrapping_add(1013904223);
        (seed >> 8) as f32 / (1u32 << 24) as f32
    };
    let inputs: Vec<[f32; 4]> = (0..pw * ph)
        .map(|i| {
            let s = (i % 37) as f32 / 36.0;
            [s, 1.5 * rnd(), rnd(), 3.0 * rnd()]
        })
        .collect();
    let tex = common::float_texture(&gpu, "inputs", pw, ph, &inputs);
    let shape = common::float_texture(&gpu, "shape", 1, 1, &[[size, lean, 0.0, 0.0]]);
    let out = common::run_fragment(&gpu, TEST_WGSL, "fs_section", pw, ph, &[&tex, &shape]);
    common::assert_no_gpu_errors(&gpu);
    let (mut worst_p, mut worst_n, mut curled) = (0.0f32, 0.0f32, 0);
    for (g, q) in out.iter().zip(&inputs) {
        let c = section(q[0], q[1], q[2], q[3], size, lean);
        worst_p = worst_p.max((g[0] - c[0]).abs().max((g[1] - c[1]).abs()));
        worst_n = worst_n.max((g[2] - c[2]).abs().max((g[3] - c[3]).abs()));
        curled += (c[0].hypot(c[1]) > 0.1) as usize;
    }
    eprintln!("roller section twin: offset {worst_p:.2e} m, normal {worst_n:.2e}, {curled} curled");
    assert!(worst_p < 1e-5 && worst_n < 1e-5, "{worst_p} {worst_n}");
    assert!(curled > 500, "{curled}");
}

fn repo_root() -> std::path::PathBuf {
    std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// `scenes/surf.toml` at 6 s from 7 m above the surf zone: the rollers change a few thousand
/// pixels, each of them seen along a ray that passes within the roller's reach (its forward
/// lean plus its height, and 1 m for the waves' own displacement) of a crest segment the CPU
/// finds at that time; most of them are brighter (foam). Switched off, nothing is drawn.
#[test]
fn rollers_are_drawn_on_the_breaking_crests_only() {
    let loaded = seafrost::scene_file::load_scene(&repo_root().join("scenes/surf.toml"))
        .expect("scenes/surf.toml loads");
    let scene = loaded.scene;
    let mut s = loaded.settings;
    common::without_frame_wide_passes(&mut s);
    s.spray.enabled = false;
    let size = (320, 180);
    let t = 6.0;
    let pose = CameraPose {
        position: Vec3::new(-216.0, 7.0, -18.0),
        target: Vec3::new(-229.0, 0.0, -32.0),
        roll: 0.0,
    };
    let gpu = common::gpu();
    let render = |s: &seafrost::render::RenderSettings| {
        let r = common::render_with_camera(&gpu, &scene, s.clone(), t, size, pose);
        let px = common::read_hdr(&gpu, &r);
        common::assert_no_gpu_errors(&gpu);
        px
    };
    let with = render(&s);
    let mut off = s.clone();
    off.rollers.enabled = false;
    let without = render(&off);

    // The crests, found again here on the CPU from the same field.
    let field = ShoreField::new(&gpu, &s.shore, &scene.terrains, scene.sea.level).expect("a field");
    let crests = Crests::new(&field.waves);
    let u = field.uniform((t * s.water.time_scale) as f64);
    let mut segs = Vec::new();
    let cam = [pose.position.x, pose.position.z];
    crests.segments((u[1][0], u[1][1]), cam, 60.0, usize::MAX, &mut segs);
    assert!(segs.len() > 50, "{} segments near the camera", segs.len());
    let r = &s.rollers;
    // The curl's radius is at most size × 1.25 (the variation along the crest) × the swell's
    // amplitude at the segment's end, which is its height there.
    let points: Vec<(Vec3, f32)> = segs
        .iter()
        .flat_map(|g| [[g[0], g[1]], [g[2], g[3]]])
        .map(|p| {
            let q = field
                .waves
                .sample(p[0], p[1], (t * s.water.time_scale) as f64);
            let radius = r.size * 1.25 * q.height.max(0.0);
            let reach = radius * (r.lean + 2.0) + 1.0;
            (Vec3::new(p[0], scene.sea.level + q.height, p[1]), reach)
        })
        .collect();
    let inv = common::view_proj(&scene, &pose, size).inverse();
    let lum = |p: &[f32; 4]| 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
    let (mut changed, mut brighter) = (0, 0);
    for (i, (a, b)) in without.iter().zip(&with).enumerate() {
        if a == b {
            continue;
        }
        changed += 1;
        brighter += (lum(b) > lum(a)) as usize;
        let (x, y) = (i as u32 % size.0, i as u32 / size.0);
        let (o, dir) = common::pixel_ray(inv, x, y, size);
        let near = points.iter().any(|(p, reach)| {
            let v = *p - o;
            let along = v.dot(dir).max(0.0);
            (v - dir * along).length() <= *reach
        });
        assert!(
            near,
            "pixel ({x}, {y}) changed away from every crest: {a:?} -> {b:?}"
        );
    }
    eprintln!(
        "rollers: {} segments, {changed} px changed, {brighter} brighter",
        segs.len()
    );
    assert!(changed > 1500, "{changed}");
    assert!(brighter * 10 > changed * 6, "{brighter} of {changed}");
}
