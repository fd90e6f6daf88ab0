//! Shore waves (issue 14 part 3): `shore.wgsl` against its CPU twin
//! (`seafrost_ocean::shore::ShoreWaves::sample`), and the island's field.

use crate::common;
use seafrost::water::shore::{ShoreField, ShoreSettings, bathymetry};
use seafrost_ocean::shore::{Bathymetry, ShoreWaves, Swell};

const TEST_WGSL: &str = r#"
#import seafrost::common::{FullscreenOut, fullscreen_vertex}
#import seafrost::shore::shore_wave

@vertex
fn vs_fullscreen(@builtin(vertex_index) i: u32) -> FullscreenOut {
    return fullscreen_vertex(i);
}

@group(0) @binding(0) var points: texture_2d<f32>; // xy = world (x, z), z = cos ωt, w = sin ωt
@group(0) @binding(1) var t0: texture_2d<f32>;
@group(0) @binding(2) var t1: texture_2d<f32>;
@group(0) @binding(3) var grid_tex: texture_2d<f32>; // texel (0, 0): the field's grid

@fragment
fn fs_shore(in: FullscreenOut) -> @location(0) vec4u {
    let q = textureLoad(points, vec2i(in.position.xy), 0);
    let grid = textureLoad(grid_tex, vec2i(0, 0), 0);
    let s = shore_wave(t0, t1, grid, vec4f(q.z, q.w, 0.0, 0.0), q.xy);
    // odd columns: the slope and breaking, even ones: height and displacement
    if ((u32(in.position.x) & 1u) == 1u) {
        return bitcast<vec4u>(vec4f(s.slope, s.breaking, s.depth));
    }
    return bitcast<vec4u>(vec4f(s.height, s.displacement, 0.0));
}
"#;

/// The GPU's shore waves are the CPU's: a swell at 30° over a 1:20 beach with a breaking
/// zone and land, sampled at 2048 points and four times (inside, on the edges, on land and
/// outside the grid), height, displacement and slope within 1e-5 m (f32 bilinear sums in
/// either order), breaking within 1e-6.
#[test]
fn gpu_shore_waves_match_the_cpu_twin() {
    let gpu = common::gpu();
    let b = Bathymetry::from_fn((120, 90), 1.5, [-40.0, -60.0], |x, z| {
        20.0 - 0.2 * (x + 0.3 * z).max(0.0) - 0.5 * (0.05 * z).sin()
    });
    let swell = Swell {
        period: 6.0,
        direction: [0.866, 0.5],
        amplitude: 0.5,
        ..Default::default()
    };
    let w = ShoreWaves::new(&b, &swell).unwrap();
    let (t0, t1) = w.texels();
    let (nx, nz) = (w.nx as u32, w.nz as u32);
    let tex0 = common::float_texture(&gpu, "t0", nx, nz, &t0);
    let tex1 = common::float_texture(&gpu, "t1", nx, nz, &t1);
    let grid = [[w.origin[0], w.origin[1], w.dx, 1.0]];
    let grid_tex = common::float_texture(&gpu, "grid", 1, 1, &grid);
    let (pw, ph) = (64u32, 32u32);
    let mut pts = Vec::new();
    let mut seed = 12345u32;
    let mut rnd = || {
        seed = seed.wrapping_mul(1664525).wrapping_add(1013904223);
        (seed >> 8) as f32 / (1u32 << 24) as f32
    };
    for i in 0..(pw * ph / 2) {
        // a little outside the grid on every side
        let x = -45.0 + 190.0 * rnd();
        let z = -65.0 + 145.0 * rnd();
        let t = [0.0, 1.3, 7.7, 100.25][i as usize % 4];
        let wt = (w.omega * t).rem_euclid(std::f64::consts::TAU);
        let p = [x, z, wt.cos() as f32, wt.sin() as f32];
        pts.push(p);
        pts.push(p);
    }
    let ptex = common::float_texture(&gpu, "points", pw, ph, &pts);
    let out = common::run_fragment(
        &gpu,
        TEST_WGSL,
        "fs_shore",
        pw,
        ph,
        &[&ptex, &tex0, &tex1, &grid_tex],
    );
    common::assert_no_gpu_errors(&gpu);
    let (mut worst, mut breaking_seen, mut land, mut outside) = (0.0f32, 0, 0, 0);
    for i in 0..(pw * ph / 2) as usize {
        let (g0, g1) = (out[2 * i], out[2 * i + 1]);
        let p = pts[2 * i];
        let t = [0.0, 1.3, 7.7, 100.25][i % 4];
        let c = w.sample(p[0], p[1], t);
        let d = [
            g0[0] - c.height,
            g0[1] - c.displacement[0],
            g0[2] - c.displacement[1],
            g1[0] - c.slope[0],
            g1[1] - c.slope[1],
        ];
        let e = d.iter().fold(0.0f32, |m, v| m.max(v.abs()));
        if e > 1e-3 && worst <= 1e-3 {
            eprintln!("first miss at {p:?} t {t}: gpu {g0:?} {g1:?} cpu {c:?}");
        }
        worst = worst.max(e);
        assert!((g1[2] - c.breaking).abs() < 1e-6, "breaking at {p:?}");
        breaking_seen += (c.breaking > 0.0) as u32;
        land += (g1[3] < 0.0) as u32;
        outside += (g1[3] >= 1e6) as u32;
    }
    eprintln!(
        "shore twin: worst {worst:.2e} over {} points ({breaking_seen} breaking, {land} over land, {outside} outside)",
        pw * ph / 2
    );
    assert!(worst < 1e-5, "worst {worst}");
    assert!(breaking_seen > 20 && land > 20 && outside > 20);
}

/// The island's field: the swell comes in (no error), breaks somewhere along the beach, and
/// is still water on land (the summit) and of deep-water height far out.
#[test]
fn the_island_has_breaking_shore_waves() {
    let gpu = common::gpu();
    let terrain = seafrost::scene_file::island::island_terrain();
    let s = ShoreSettings::default();
    let f = ShoreField::new(&gpu, &s, std::slice::from_ref(&terrain), 0.0).expect("a field");
    let w = &f.waves;
    let b = bathymetry(&terrain, 0.0, s.cell);
    assert_eq!((w.nx, w.nz), (b.nx, b.nz));
    let breaking = w.breaking.iter().filter(|&&v| v > 0.0).count();
    eprintln!("island: {} × {} cells, {breaking} breaking", w.nx, w.nz);
    assert!(breaking > 100, "{breaking} breaking cells");
    let summit = w.sample(-15.0, -25.0, 3.0);
    assert_eq!(summit.height, 0.0);
    common::assert_no_gpu_errors(&gpu);
}

/// No water on the dry beach: over the island's shore (every cell within 3 m of the
/// waterline's depth, at 4 points a cell) and 16 instants over 40 s, the surface the water
/// pass draws there (its vertex stage on the CPU: the FFT ocean's displacement, faded out
/// toward the waterline as `shore_fft_fade` does, plus the swell's height and displacement;
/// the grid's distance fade at its strongest, 1) never stands above the sand at the point it
/// is moved to, wherever that sand is more than 0.25 m above the sea. (The grid covers the
/// whole sea and runs on under the land, so no gap can open between sea and sand; what could
/// go wrong is the deep-water waves running up through the beach, which the fade prevents.)
#[test]
fn no_water_stands_on_the_dry_beach() {
    let gpu = common::gpu();
    let loaded = seafrost::scene_file::island::island();
    let (scene, s) = (loaded.scene, loaded.settings);
    let sea = scene.sea.level;
    let terrain = &scene.terrains[0];
    let field = ShoreField::new(&gpu, &s.shore, &scene.terrains, sea).expect("a field");
    let w = &field.waves;
    let mut ocean = seafrost_ocean::Ocean::new(s.water.ocean.clone()).expect("the ocean");
    let smooth = |a: f32, b: f32, x: f32| {
        let t = ((x - a) / (b - a)).clamp(0.0, 1.0);
        t * t * (3.0 - 2.0 * t)
    };
    let mut points = Vec::new();
    for j in 0..w.nz {
        for i in 0..w.nx {
            let d = w.depth[i + j * w.nx];
            if d.abs() > 3.0 {
                continue;
            }
            for (u, v) in [(0.25, 0.25), (0.75, 0.25), (0.25, 0.75), (0.75, 0.75)] {
                points.push([
                    w.origin[0] + (i as f32 + u) * w.dx,
                    w.origin[1] + (j as f32 + v) * w.dx,
                ]);
            }
        }
    }
    let (mut worst, mut over, mut near_dry) = (f32::MIN, 0, 0);
    for k in 0..16 {
        let t = k as f64 * 2.5;
        let frame = ocean.step(t * s.water.time_scale as f64);
        for p in &points {
            let fft = frame.sample_grid(p[0], p[1]);
            let depth = sea - terrain.height(p[0], p[1]);
            let ff = smooth(0.0, s.shore.fft_depth, depth);
            let sw = w.sample(p[0], p[1], t * s.water.time_scale as f64);
            let q = [
                p[0] + fft[0] * ff + sw.displacement[0],
                p[1] + fft[2] * ff + sw.displacement[1],
            ];
            let h = sea + fft[1] * ff + sw.height;
            let sand = terrain.height(q[0], q[1]);
            if sand > sea + 0.25 {
                near_dry += 1;
                worst = worst.max(h - sand);
                over += (h > sand) as usize;
            }
        }
    }
    eprintln!(
        "dry beach: {} points × 16 instants, {near_dry} moved over sand > 0.25 m up: water above it at {over}, highest water − sand {worst:.3} m",
        points.len()
    );
    assert!(near_dry > 1000, "{near_dry}");
    assert_eq!(over, 0, "water above the dry sand by up to {worst} m");
}

/// The surface the physics reads near the shore (`WaterNow` with the shore,
/// `water::shore::surface::Shored`) is the one the water pass draws there: over the island's
/// shallows (grid points 0.3–12 m deep, where the waves fade and the swell runs) at 4 instants,
/// each drawn point (the vertex stage on the CPU: the waves' displacement faded toward the
/// waterline, plus the swell) queried back by its world x, z gives the drawn height within
/// 2 mm (measured: see docs/INTERACTION.md), where the deep-water waves alone (the physics
/// before) were off by decimetres; in deep water the query is the waves' own, to the bit.
#[test]
fn the_physics_surface_at_the_shore_is_the_drawn_one() {
    use seafrost::water::WaterNow;
    use seafrost_ocean::WaterSurface;
    let gpu = common::gpu();
    let loaded = seafrost::scene_file::island::island();
    let (scene, s) = (loaded.scene, loaded.settings);
    let field = ShoreField::new(&gpu, &s.shore, &scene.terrains, scene.sea.level).expect("a field");
    let w = &field.waves;
    let fft_depth = s.shore.fft_depth;
    let mut ocean = seafrost_ocean::Ocean::new(s.water.ocean.clone()).expect("the ocean");
    let smooth = |a: f32, b: f32, x: f32| {
        let t = ((x - a) / (b - a)).clamp(0.0, 1.0);
        t * t * (3.0 - 2.0 * t)
    };
    let (mut shallow, mut deep) = (vec![], vec![]);
    for j in (0..w.nz).step_by(3) {
        for i in (0..w.nx).step_by(3) {
            let d = w.depth[i + j * w.nx];
            let p = [
                w.origin[0] + (i as f32 + 0.37) * w.dx,
                w.origin[1] + (j as f32 + 0.61) * w.dx,
            ];
            if (0.3..12.0).contains(&d) {
                shallow.push(p);
            } else if d > 12.5 && deep.len() < 2000 {
                deep.push(p);
            }
        }
    }
    // And beyond the field's grid.
    for k in 0..200 {
        let a = k as f32 * 0.1;
        let r = 0.8 * (w.nx as f32 * w.dx);
        let c = [
            w.origin[0] + 0.5 * w.nx as f32 * w.dx,
            w.origin[1] + 0.5 * w.nz as f32 * w.dx,
        ];
        deep.push([c[0] + r * a.cos(), c[1] + r * a.sin()]);
    }
    let (mut errs, mut errs_before) = (vec![], vec![]);
    for k in 0..4 {
        let t = 3.0 + k as f64 * 2.3;
        let frame = ocean.step(t).clone();
        let now = WaterNow::of(None, &frame, None).with_shore(Some((w, fft_depth, t)));
        for p in &shallow {
            let fft = frame.sample_grid(p[0], p[1]);
            let sw = w.sample(p[0], p[1], t);
            let ff = smooth(0.0, fft_depth, sw.depth);
            let x = p[0] + fft[0] * ff + sw.displacement[0];
            let z = p[1] + fft[2] * ff + sw.displacement[1];
            let h = fft[1] * ff + sw.height;
            errs.push((now.height_at(x, z) - h).abs());
            errs_before.push((frame.height_at(x, z) - h).abs());
        }
        for p in &deep {
            assert_eq!(
                now.sample(p[0], p[1]),
                frame.sample(p[0], p[1]),
                "deep water at {p:?} changed"
            );
        }
    }
    let pct = |v: &mut Vec<f32>, q: f64| {
        v.sort_by(f32::total_cmp);
        v[((v.len() - 1) as f64 * q) as usize]
    };
    let (p50, p99, max) = (
        pct(&mut errs, 0.5),
        pct(&mut errs, 0.99),
        pct(&mut errs, 1.0),
    );
    let (b50, b99) = (pct(&mut errs_before, 0.5), pct(&mut errs_before, 0.99));
    eprintln!(
        "{} shallow points × 4 instants: the physics' height − the drawn: median {p50:.2e} m, p99 {p99:.2e} m, max {max:.2e} m (the deep-water waves alone: median {b50:.3} m, p99 {b99:.3} m); {} deep or outside points unchanged",
        shallow.len(),
        deep.len()
    );
    assert!(shallow.len() > 1000 && deep.len() > 200);
    assert!(p99 < 2e-3, "p99 {p99} m");
    assert!(
        b99 > 10.0 * p99,
        "the shore changes nothing measurable: {b99} against {p99}"
    );
}

/// A crate moored in the island's shallows (about 4 m deep, where the waves fade and the swell
/// runs) floats on the surface drawn there once its twin takes the shore
/// (`Bodies::set_shore`): its centre stays 0.097 m above the drawn surface under it (0.1 at
/// rest) within 0.027 m RMS from 8 s to 20 s, against 0.21 m RMS when it rides the deep-water
/// waves alone (measured; limits: the rest height within 3 cm, 6 cm RMS, a third of the
/// deep-water figure).
#[test]
fn a_crate_in_the_shallows_floats_on_the_drawn_surface() {
    use seafrost::scene::{Buoyant, Floating, Follow, Object, Scene};
    use seafrost::water::WaterNow;
    use seafrost::water::float::bodies::Bodies;
    use seafrost_ocean::WaterSurface;
    let gpu = common::gpu();
    let loaded = seafrost::scene_file::island::island();
    let (island, s) = (loaded.scene, loaded.settings);
    let sea = island.sea.level;
    let field = ShoreField::new(&gpu, &s.shore, &island.terrains, sea).expect("a field");
    let w = &field.waves;
    // A point about 4 m deep with its neighbours 3–5 m deep.
    let at = (10..w.nz - 10)
        .flat_map(|j| (10..w.nx - 10).map(move |i| (i, j)))
        .find(|&(i, j)| {
            (-3..=3).all(|dj: i32| {
                (-3..=3).all(|di: i32| {
                    let d = w.depth[(i as i32 + di) as usize + (j as i32 + dj) as usize * w.nx];
                    (3.0..5.0).contains(&d)
                })
            })
        })
        .map(|(i, j)| [w.origin[0] + i as f32 * w.dx, w.origin[1] + j as f32 * w.dx])
        .expect("a spot 4 m deep");
    let b = Buoyant::crate_box(Follow::Animation, 0.0);
    let mut scene = Scene::default();
    let mut o = Object {
        name: "crate".into(),
        ..Object::default()
    };
    o.transform.translation = glam::Vec3::new(at[0], sea, at[1]);
    o.floating = Some(Floating {
        half_extents: [0.6, 0.6],
        draft: b.waterline(),
        tilt: 1.0,
        dynamic: Some(b),
    });
    scene.objects.push(o);
    scene.sea = island.sea.clone();
    let k = s.water.time_scale as f64;
    let mut ocean = seafrost_ocean::Ocean::new(s.water.ocean.clone()).expect("the ocean");
    let mut run = |shore: bool| {
        let mut bodies = Bodies::new();
        if shore {
            bodies.set_shore(Some((field.waves.clone(), s.shore.fft_depth)));
        }
        let mut above = vec![];
        for f in 0..=(20 * 30) {
            let t = f as f32 / 30.0;
            bodies.prepare(&scene, Some(&s.water), sea, t, 1.0 / 30.0);
            assert!(bodies.error.is_none(), "{:?}", bodies.error);
            if t < 8.0 {
                continue;
            }
            let c = bodies.pose(0).0.unwrap().w_axis;
            let frame = ocean.step(t as f64 * k).clone();
            let drawn = WaterNow::of(None, &frame, None).with_shore(Some((
                w,
                s.shore.fft_depth,
                t as f64 * k,
            )));
            above.push(c.y - sea - drawn.height_at(c.x, c.z));
        }
        let n = above.len() as f32;
        let mean = above.iter().sum::<f32>() / n;
        let rms = (above.iter().map(|a| (a - mean).powi(2)).sum::<f32>() / n).sqrt();
        (mean, rms)
    };
    let (with, without) = (run(true), run(false));
    eprintln!(
        "crate at {at:?} ({:.1} m deep): its centre above the drawn surface {:.3} m ± {:.3} m RMS with the shore, {:.3} ± {:.3} m on the deep-water waves",
        w.sample(at[0], at[1], 0.0).depth,
        with.0,
        with.1,
        without.0,
        without.1
    );
    // At rest its centre (the object's origin) lies above the water by minus its waterline.
    let rest = -b.waterline();
    assert!(
        (with.0 - rest).abs() < 0.03,
        "mean {} against {rest}",
        with.0
    );
    assert!(
        with.1 < 0.06,
        "it follows the drawn surface within {} m RMS",
        with.1
    );
    assert!(without.1 > 3.0 * with.1, "{without:?} against {with:?}");
}
