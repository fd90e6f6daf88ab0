//! Criterion benchmarks of the ocean (see docs/OCEAN.md, "Performance").
//!
//! `cargo bench -p seafrost-ocean --bench ocean -- --warm-up-time 1 --measurement-time 3`

use criterion::{Criterion, criterion_group, criterion_main};
use seafrost_ocean::{
    FftFloor, Footprint, Ocean, OceanParams, SinesOcean, WaterSurface, eval_sines,
};
use std::hint::black_box;

fn params(n: usize, threads: usize) -> OceanParams {
    OceanParams {
        size: n,
        patch: 128.0 * (n as f64 / 64.0).max(1.0),
        threads,
        seed: 1,
        ..OceanParams::default()
    }
}

/// Each step next to its FFT floor: the same rustfft calls (same plan, batches, scratch and
/// thread split, as many as the step makes: 2N length-N transforms per packed spectrum) with
/// nothing else. `step / floor` is what the spectrum fill, gathers and unpacking cost.
fn bench_steps(c: &mut Criterion) {
    let mut g = c.benchmark_group("step");
    for (n, threads) in [(64, 1), (256, 1), (512, 1), (512, 2)] {
        let mut ocean = Ocean::new(params(n, threads)).expect("valid params");
        let mut floor = FftFloor::new(n, ocean.packed_spectra(), threads);
        g.bench_function(format!("{n}x{n} threads={threads} fft floor"), |b| {
            b.iter(|| floor.run())
        });
        let mut t = 0.0;
        g.bench_function(format!("{n}x{n} threads={threads}"), |b| {
            b.iter(|| {
                t += 1.0 / 60.0;
                black_box(ocean.step(black_box(t)).displacement_j()[0])
            })
        });
    }
    let mut ocean = Ocean::new(OceanParams {
        velocity: true,
        ..params(64, 1)
    })
    .expect("valid params");
    let mut t = 0.0;
    g.bench_function("64x64 threads=1 +velocity", |b| {
        b.iter(|| {
            t += 1.0 / 60.0;
            black_box(ocean.step(black_box(t)).displacement_j()[0])
        })
    });
    g.finish();
}

fn steep() -> Ocean {
    Ocean::new(OceanParams {
        wind_speed: 15.0,
        choppiness: 1.0,
        seed: 3,
        ..OceanParams::default()
    })
    .expect("valid params")
}

fn bench_queries(c: &mut Criterion) {
    let mut ocean = steep();
    let frame = ocean.step(10.0).clone();
    let pts: Vec<[f32; 2]> = (0..1024)
        .map(|i| {
            let f = i as f32;
            [(f * 12.345) % 300.0 - 150.0, (f * 7.77) % 300.0 - 150.0]
        })
        .collect();
    let mut i = 0;
    c.bench_function("query/height_at (inversion)", |b| {
        b.iter(|| {
            i = (i + 1) & 1023;
            let p = pts[i];
            black_box(frame.height_at(black_box(p[0]), black_box(p[1])))
        })
    });
    c.bench_function("query/sample (height+normal+J)", |b| {
        b.iter(|| {
            i = (i + 1) & 1023;
            let p = pts[i];
            black_box(frame.sample(black_box(p[0]), black_box(p[1])))
        })
    });
    let rect = Footprint::Rect {
        center: [3.0, 4.0],
        half_extents: [4.0, 2.0],
        yaw: 0.3,
    };
    c.bench_function("query/best_fit_plane rect (9 samples)", |b| {
        b.iter(|| black_box(frame.best_fit_plane(black_box(&rect))))
    });
    let disc = Footprint::Disc {
        center: [3.0, 4.0],
        radius: 3.0,
    };
    c.bench_function("query/best_fit_plane disc (7 samples)", |b| {
        b.iter(|| black_box(frame.best_fit_plane(black_box(&disc))))
    });
    let sines = SinesOcean::new(&OceanParams::default(), 16).expect("valid");
    c.bench_function("sines/eval 16 waves", |b| {
        b.iter(|| black_box(eval_sines(sines.waves(), black_box([3.0, 4.0]), 1.5)))
    });
}

criterion_group!(benches, bench_steps, bench_queries);
criterion_main!(benches);
