//! What the shore waves' one-off solve costs on the CPU (`seafrost::water::shore`), for
//! docs/PERFORMANCE.md:
//!
//! ```text
//! cargo run --release -p seafrost --example shore_cost
//! ```
//!
//! The island's `[render.shore]` over its terrain, as `ShoreField::new` does it when a renderer
//! is made: the bathymetry (the terrain's height function at every cell), the eikonal solve
//! and the amplitudes (`ShoreWaves::new`: fast sweeping, then shoaling and refraction), the
//! hand-over to the FFT ocean (`scale_amplitude`) and the two textures' texels. Each step's
//! minimum and median over 7 repeats; the GPU upload is not timed. Then the rollers' CPU side:
//! finding the breaking cells once, and the crest segments of a frame. Last, the physics
//! queries on the drawn surface (`water::shore::surface::Shored`, as `WaterNow` and the bodies'
//! twin make them): in deep water (the waves' own sample), and in the shallows (the solve).

use seafrost::water::rollers::{MAX_SEGMENTS, cpu::Crests};
use seafrost::water::shore::{bathymetry, hand_over};
use seafrost_ocean::shore::ShoreWaves;
use std::time::Instant;

fn main() {
    let loaded = seafrost::scene_file::island::island();
    let s = loaded.settings.shore;
    let terrain = loaded
        .scene
        .terrains
        .first()
        .expect("the island has a terrain")
        .clone();
    let level = loaded.scene.sea.level;
    let swell = s.swell();
    let mut times: [Vec<f64>; 4] = Default::default();
    let mut cells = (0, 0);
    for _ in 0..7 {
        let t0 = Instant::now();
        let bathy = bathymetry(&terrain, level, s.cell);
        let t1 = Instant::now();
        let mut waves = ShoreWaves::new(&bathy, &swell).expect("the island's swell comes in");
        let t2 = Instant::now();
        hand_over(&mut waves, &s);
        let t3 = Instant::now();
        let texels = waves.texels();
        let t4 = Instant::now();
        std::hint::black_box(&texels);
        cells = (waves.nx, waves.nz);
        for (i, (a, b)) in [(t0, t1), (t1, t2), (t2, t3), (t3, t4)].iter().enumerate() {
            times[i].push((*b - *a).as_secs_f64() * 1e3);
        }
    }
    println!(
        "shore solve, island ({}x{} cells of {} m), 7 repeats, min / median ms:",
        cells.0, cells.1, s.cell
    );
    let mut total = (0.0, 0.0);
    for (name, t) in ["bathymetry", "ShoreWaves::new", "scale_amplitude", "texels"]
        .iter()
        .zip(times.iter_mut())
    {
        t.sort_by(f64::total_cmp);
        println!("  {name:<16} {:8.2} / {:8.2}", t[0], t[t.len() / 2]);
        total.0 += t[0];
        total.1 += t[t.len() / 2];
    }
    println!("  {:<16} {:8.2} / {:8.2}", "all", total.0, total.1);

    // The rollers' CPU side (`water::rollers::cpu`): the breaking cells found once, then the
    // crest segments of every frame (120 frames over 12 s, all within reach).
    let bathy = bathymetry(&terrain, level, s.cell);
    let mut waves = ShoreWaves::new(&bathy, &swell).expect("the island's swell comes in");
    hand_over(&mut waves, &s);
    let t0 = Instant::now();
    let crests = Crests::new(&waves);
    let made = t0.elapsed().as_secs_f64() * 1e3;
    let mut per_frame = Vec::new();
    let mut segs = Vec::new();
    let mut count = 0;
    for f in 0..120 {
        let wt = (waves.omega * f as f64 * 0.1).rem_euclid(std::f64::consts::TAU);
        segs.clear();
        let t = Instant::now();
        crests.segments(
            (wt.cos() as f32, wt.sin() as f32),
            [0.0; 2],
            1e4,
            MAX_SEGMENTS,
            &mut segs,
        );
        per_frame.push(t.elapsed().as_secs_f64() * 1e3);
        count += segs.len();
    }
    per_frame.sort_by(f64::total_cmp);
    queries(&loaded.settings.water.ocean, &waves, s.fft_depth);
    println!(
        "rollers: Crests::new {made:.2} ms ({} breaking cells); segments per frame min / median {:.3} / {:.3} ms, {} segments on average",
        crests.cells(),
        per_frame[0],
        per_frame[per_frame.len() / 2],
        count / 120
    );
}

/// ns per `height_at` on the shored surface of the island at 10 s: deep-water points (beyond
/// twice `fft_depth`), shallow ones, and the deep ones on the waves alone; minimum of 5
/// repeats of each set.
fn queries(ocean: &seafrost_ocean::OceanParams, waves: &ShoreWaves, fft_depth: f32) {
    use seafrost::water::shore::surface::Shored;
    use seafrost_ocean::WaterSurface;
    let mut o = seafrost_ocean::Ocean::new(ocean.clone()).expect("the island's ocean");
    let frame = o.step(10.0);
    let shored = Shored {
        base: frame,
        shore: waves,
        fft_depth,
        t: 10.0,
    };
    let (mut deep, mut shallow) = (vec![], vec![]);
    for j in 0..400 {
        for i in 0..400 {
            let (x, z) = (-300.0 + i as f32 * 1.5, -300.0 + j as f32 * 1.5);
            let d = waves.depth(x, z);
            if d >= 2.0 * fft_depth && d < 1e5 && deep.len() < 20_000 {
                deep.push((x, z));
            } else if d > 0.5 && d < fft_depth && shallow.len() < 20_000 {
                shallow.push((x, z));
            }
        }
    }
    let time = |pts: &[(f32, f32)], w: &dyn WaterSurface| {
        (0..5)
            .map(|_| {
                let t = Instant::now();
                let mut sum = 0.0f32;
                for &(x, z) in pts {
                    sum += w.height_at(x, z);
                }
                std::hint::black_box(sum);
                t.elapsed().as_secs_f64() * 1e9 / pts.len() as f64
            })
            .fold(f64::MAX, f64::min)
    };
    println!(
        "height_at, ns a query (min of 5): deep water {:.0} (the waves alone {:.0}), {} points; shallows {:.0}, {} points",
        time(&deep, &shored),
        time(&deep, frame),
        deep.len(),
        time(&shallow, &shored),
        shallow.len()
    );
}
