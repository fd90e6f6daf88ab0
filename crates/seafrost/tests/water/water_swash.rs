//! Swash and wet sand (issue 14 part 3, `seafrost::water::swash`): the GPU's cycle against its
//! CPU twin, and the island's beach in a rendered frame: the sand changes in a band above the
//! waterline only, mostly darker.

use crate::common;
use glam::Vec3;
use seafrost::scene::CameraPose;
use seafrost::water::swash::cpu::{foam, level, wetness};

const TEST_WGSL: &str = r#"
#import seafrost::common::{FullscreenOut, fullscreen_vertex}
#import seafrost::swash::{swash_level, swash_wetness, swash_foam}

@vertex
fn vs_fullscreen(@builtin(vertex_index) i: u32) -> FullscreenOut {
    return fullscreen_vertex(i);
}

// per texel: [l, q, drying, damp]
@group(0) @binding(0) var inputs: texture_2d<f32>;

@fragment
fn fs_cycle(in: FullscreenOut) -> @location(0) vec4u {
    let v = textureLoad(inputs, vec2i(in.position.xy), 0);
    return bitcast<vec4u>(vec4f(swash_level(v.y), swash_wetness(v.x, v.y, v.z, v.w), swash_foam(v.x, v.y), 0.0));
}
"#;

/// `level.wgsl` on the GPU is `swash::cpu`: the edge's level, the wetness and the foam over a
/// 64 × 32 grid of levels (−0.6 to 1.2 of the run-up) and cycle progress (0 to 1), with
/// drying times and damp floors varied, within 1e-5.
#[test]
fn gpu_cycle_matches_the_cpu_twin() {
    let gpu = common::gpu();
    let (pw, ph) = (64u32, 32u32);
    let inputs: Vec<[f32; 4]> = (0..pw * ph)
        .map(|i| {
            let (x, y) = (i % pw, i / pw);
            let l = -0.6 + 1.8 * x as f32 / (pw - 1) as f32;
            let q = y as f32 / ph as f32 + 0.013;
            [
                l,
                q,
                [0.3, 0.6, 2.0][i as usize % 3],
                [0.0, 0.35][i as usize % 2],
            ]
        })
        .collect();
    let tex = common::float_texture(&gpu, "inputs", pw, ph, &inputs);
    let out = common::run_fragment(&gpu, TEST_WGSL, "fs_cycle", pw, ph, &[&tex]);
    common::assert_no_gpu_errors(&gpu);
    let (mut worst, mut wet, mut foamy) = (0.0f32, 0, 0);
    for (g, v) in out.iter().zip(&inputs) {
        let c = [
            level(v[1]),
            wetness(v[0], v[1], v[2], v[3]),
            foam(v[0], v[1]),
        ];
        for k in 0..3 {
            worst = worst.max((g[k] - c[k]).abs());
        }
        wet += (c[1] > 0.5) as usize;
        foamy += (c[2] > 0.1) as usize;
    }
    eprintln!(
        "swash twin: worst {worst:.2e}, {wet} wet, {foamy} foamy of {}",
        pw * ph
    );
    assert!(worst < 1e-5, "{worst}");
    assert!(wet > 300 && foamy > 20, "{wet} {foamy}");
}

/// The island's east beach at 7 s from 4 m up, with and without the swash (refraction off,
/// below): thousands of pixels change, most of them darker (wet sand); of every 5th, those
/// whose ray meets the land before the sea are all at most 3 m above the sea (the top of the
/// run-up: nothing higher changes), and they outnumber those seen through the water (the sand
/// under the shallows, wet too) two to one.
#[test]
fn swash_changes_the_beach_above_the_waterline_only() {
    let loaded = seafrost::scene_file::island::island();
    let scene = loaded.scene;
    let mut s = loaded.settings;
    common::without_frame_wide_passes(&mut s);
    s.spray.enabled = false;
    // The water's screen-space refraction offsets its samples by a few pixels, so a water
    // pixel beside the beach could show changed sand that its own ray does not meet: off,
    // the water shows the scene straight behind it, where the CPU's ray meets the terrain.
    s.water.refraction = false;
    let size = (320, 180);
    let pose = CameraPose {
        position: Vec3::new(92.0, 4.0, -52.0),
        target: Vec3::new(78.0, 0.0, -66.0),
        roll: 0.0,
    };
    let gpu = common::gpu();
    let render = |s: &seafrost::render::RenderSettings| {
        let r = common::render_with_camera(&gpu, &scene, s.clone(), 7.0, size, pose);
        let px = common::read_hdr(&gpu, &r);
        common::assert_no_gpu_errors(&gpu);
        px
    };
    let with = render(&s);
    let mut off = s.clone();
    off.swash.enabled = false;
    let without = render(&off);
    let terrain = &scene.terrains[0];
    let sea = scene.sea.level;
    let inv = common::view_proj(&scene, &pose, size).inverse();
    let lum = |p: &[f32; 4]| 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
    let (mut changed, mut darker, mut checked, mut through_water) = (0, 0, 0, 0);
    let mut heights = (f32::MAX, f32::MIN);
    for (i, (a, b)) in without.iter().zip(&with).enumerate() {
        if a == b {
            continue;
        }
        changed += 1;
        darker += (lum(b) < lum(a)) as usize;
        if changed % 5 != 0 {
            continue;
        }
        let (x, y) = (i as u32 % size.0, i as u32 / size.0);
        let (o, dir) = common::pixel_ray(inv, x, y, size);
        // march to the terrain or the sea, whichever the ray meets first (0.1 m steps,
        // 0.25 m past 60 m, then halving)
        let above = |t: f32| {
            let p = o + dir * t;
            (p.y - terrain.height(p.x, p.z)).min(p.y - sea)
        };
        let (mut t, mut step) = (0.0, 0.1);
        while t < 800.0 && above(t) > 0.0 {
            step = if t < 60.0 { 0.1 } else { 0.25 };
            t += step;
        }
        let (mut lo, mut hi) = (t - step, t);
        for _ in 0..12 {
            let mid = 0.5 * (lo + hi);
            if above(mid) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let p = o + dir * hi;
        if p.y - sea < 1e-3 {
            // seen through the water (the sand under it, wet too): not placed here
            through_water += 1;
            continue;
        }
        let h = p.y - sea;
        heights = (heights.0.min(h), heights.1.max(h));
        assert!(
            h <= 3.0,
            "pixel ({x}, {y}) changed on land {h} m above the sea: {a:?} -> {b:?}"
        );
        checked += 1;
    }
    eprintln!(
        "swash: {changed} px changed, {darker} darker; of every 5th, {checked} on land from {:.2} to {:.2} m above the sea, {through_water} seen through the water",
        heights.0, heights.1
    );
    assert!(
        checked > 2 * through_water,
        "{checked} on land, {through_water} through the water"
    );
    assert!(changed > 2000, "{changed}");
    assert!(darker * 10 > changed * 6, "{darker} of {changed}");
    assert!(
        heights.1 > 0.5,
        "the swash reaches up the beach: {heights:?}"
    );
}
