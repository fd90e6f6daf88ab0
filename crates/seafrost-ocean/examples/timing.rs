//! Quick step/query timings without criterion: min and median over many runs (the minimum is
//! robust to other load on the machine).
//!
//! `cargo run --release -p seafrost-ocean --example timing` (every case), or
//! `... --example timing -- N THREADS [velocity]` for one step size and thread count.

use seafrost_ocean::{FftFloor, Footprint, Ocean, OceanParams, WaterSurface};
use std::hint::black_box;
use std::time::Instant;

/// CPU time (user + system) of this process in seconds, from /proc/self/stat (Linux; None
/// elsewhere). Unlike wall time it does not count time the process waited for a core.
fn cpu_time() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/self/stat").ok()?;
    let rest = &s[s.rfind(')')? + 2..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks: f64 = f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?;
    Some(ticks / 100.0)
}

fn stats(mut v: Vec<f64>) -> (f64, f64) {
    v.sort_by(|a, b| a.total_cmp(b));
    (v[0], v[v.len() / 2])
}

/// Min and median wall time of `reps` calls of `f` (after 5 warm-up calls), and the process
/// CPU time per call.
fn time_it(reps: usize, mut f: impl FnMut(usize)) -> (f64, f64, f64) {
    let mut v = Vec::with_capacity(reps);
    let c0 = cpu_time();
    for i in 0..reps + 5 {
        let t0 = Instant::now();
        f(i);
        if i >= 5 {
            v.push(t0.elapsed().as_secs_f64());
        }
    }
    let cpu = cpu_time().zip(c0).map(|(b, a)| (b - a) / (reps + 5) as f64);
    let (min, med) = stats(v);
    (min, med, cpu.unwrap_or(f64::NAN))
}

/// A step and its FFT floor (the same rustfft calls alone, see `FftFloor`), interleaved in
/// rounds so that both see the same load; prints both and the ratio of the minima.
fn time_step(n: usize, threads: usize, velocity: bool) {
    let mut o = Ocean::new(OceanParams {
        size: n,
        patch: 128.0 * (n as f64 / 64.0).max(1.0),
        threads,
        velocity,
        seed: 1,
        ..OceanParams::default()
    })
    .expect("valid");
    let mut floor = FftFloor::new(n, o.packed_spectra(), threads);
    let reps = (40_000_000 / (n * n)).clamp(200, 40000) / 4;
    let (mut s, mut fl) = ((f64::MAX, 0.0, 0.0), (f64::MAX, 0.0, 0.0));
    for round in 0..4 {
        let a = time_it(reps, |i| {
            black_box(o.step((round * reps + i) as f64 * 0.016));
        });
        let b = time_it(reps, |_| floor.run());
        // Keep the round with the smallest minimum of each.
        if a.0 < s.0 {
            s = a;
        }
        if b.0 < fl.0 {
            fl = b;
        }
    }
    println!(
        "step {n}x{n} threads={threads} velocity={velocity}: wall min {:.1} us, median {:.1} us; \
         CPU per step {:.1} us | fft floor: min {:.1} us, median {:.1} us, CPU {:.1} us | \
         step/floor (min) {:.2}",
        s.0 * 1e6,
        s.1 * 1e6,
        s.2 * 1e6,
        fl.0 * 1e6,
        fl.1 * 1e6,
        fl.2 * 1e6,
        s.0 / fl.0
    );
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if let [n, threads, rest @ ..] = &args[..] {
        let (Ok(n), Ok(threads)) = (n.parse(), threads.parse()) else {
            eprintln!("usage: timing [N THREADS [velocity]]");
            std::process::exit(2);
        };
        time_step(n, threads, rest.first().is_some_and(|v| v == "velocity"));
        return;
    }
    time_step(64, 1, false);
    time_step(64, 1, true);
    time_step(256, 1, false);
    time_step(512, 1, false);
    time_step(512, 2, false);
    let mut o = Ocean::new(OceanParams {
        wind_speed: 15.0,
        seed: 3,
        ..OceanParams::default()
    })
    .expect("valid");
    let f = o.step(10.0).clone();
    let batch = 1000;
    let mut v = Vec::new();
    let mut mv = Vec::new();
    for r in 0..200 {
        let t0 = Instant::now();
        for i in 0..batch {
            let x = (i as f32 * 12.345 + r as f32) % 300.0 - 150.0;
            let z = (i as f32 * 7.77) % 300.0 - 150.0;
            black_box(f.height_at(black_box(x), black_box(z)));
        }
        v.push(t0.elapsed().as_secs_f64() / batch as f64);
        let fp = Footprint::Rect {
            center: [r as f32, 4.0],
            half_extents: [4.0, 2.0],
            yaw: 0.3,
        };
        let t0 = Instant::now();
        for _ in 0..100 {
            black_box(f.best_fit_plane(black_box(&fp)).ok());
        }
        mv.push(t0.elapsed().as_secs_f64() / 100.0);
    }
    let (min, med) = stats(v);
    println!(
        "height_at: min {:.0} ns, median {:.0} ns",
        min * 1e9,
        med * 1e9
    );
    let (min, med) = stats(mv);
    println!(
        "best_fit_plane rect: min {:.2} us, median {:.2} us",
        min * 1e6,
        med * 1e6
    );
}
