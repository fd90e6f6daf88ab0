//! The sum-of-sines (Gerstner) low-spec path, CPU side.
//!
//! The CPU-vs-GPU comparison (same waves, same points, `eval_sines_many` against the
//! `ocean_sines_eval` compute shader of `sines_eval_compute_wgsl`) needs a GPU context and
//! lives with the renderer's GPU tests.

use seafrost_ocean::{
    OceanParams, SineWave, SinesOcean, Spectrum, SpectrumModel, WaterSurface, eval_sines,
    eval_sines_many,
};

fn wave(dir: [f32; 2], k: f32, a: f32, chop: f32) -> SineWave {
    SineWave {
        dir,
        k,
        omega: (9.81 * k).sqrt(),
        amplitude: a,
        phase: 0.3,
        chop,
        pad: 0.0,
    }
}

/// One wave is an exact Gerstner wave.
#[test]
fn a_single_wave_is_a_gerstner_wave() {
    let (k, a, lam) = (0.2f32, 1.5f32, 0.8f32);
    let w = wave([1.0, 0.0], k, a, lam);
    for (x, t) in [(0.0f32, 0.0f32), (3.0, 1.0), (-10.0, 7.5)] {
        let s = eval_sines(&[w], [x, 2.0], t);
        let th = k * x - w.omega * t + w.phase;
        assert!((s.offset[1] - a * th.cos()).abs() < 1e-5);
        assert!((s.offset[0] + lam * a * th.sin()).abs() < 1e-5);
        assert_eq!(s.offset[2], 0.0);
        assert!((s.jacobian - (1.0 - lam * a * k * th.cos())).abs() < 1e-5);
        assert!((s.velocity[1] - a * w.omega * th.sin()).abs() < 1e-4);
    }
    // Crests (θ = 0) are compressed, troughs stretched.
    let crest = eval_sines(&[SineWave { phase: 0.0, ..w }], [0.0, 0.0], 0.0);
    assert!(crest.jacobian < 1.0 && crest.offset[1] == a);
}

/// The normal is the normal of the displaced surface P(p) = (p.x + Dx, h, p.z + Dz), checked
/// by finite differences; J = 1 without chop.
#[test]
fn normal_and_jacobian_match_the_displaced_surface() {
    let sines = SinesOcean::new(
        &OceanParams {
            choppiness: 0.9,
            seed: 4,
            ..OceanParams::default()
        },
        24,
    )
    .expect("valid");
    let w = sines.waves();
    let t = 3.0f32;
    let pos = |x: f64, z: f64| {
        let s = eval_sines(w, [x as f32, z as f32], t);
        [
            x + s.offset[0] as f64,
            s.offset[1] as f64,
            z + s.offset[2] as f64,
        ]
    };
    let e = 1e-2;
    for (x, z) in [(1.0, 2.0), (-30.0, 14.0), (55.5, -8.25)] {
        let px = [pos(x + e, z), pos(x - e, z)];
        let pz = [pos(x, z + e), pos(x, z - e)];
        let tx: Vec<f64> = (0..3).map(|i| (px[0][i] - px[1][i]) / (2.0 * e)).collect();
        let tz: Vec<f64> = (0..3).map(|i| (pz[0][i] - pz[1][i]) / (2.0 * e)).collect();
        // ∂P/∂z × ∂P/∂x
        let n = [
            tz[1] * tx[2] - tz[2] * tx[1],
            tz[2] * tx[0] - tz[0] * tx[2],
            tz[0] * tx[1] - tz[1] * tx[0],
        ];
        let l = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        let s = eval_sines(w, [x as f32, z as f32], t);
        for i in 0..3 {
            assert!(
                (n[i] / l - s.normal[i] as f64).abs() < 2e-3,
                "{n:?} vs {:?}",
                s.normal
            );
        }
        // J = the area ratio of the horizontal map = tx.x·tz.z − tx.z·tz.x
        let j = tx[0] * tz[2] - tx[2] * tz[0];
        assert!((j - s.jacobian as f64).abs() < 2e-3);
    }
    let flat = SinesOcean::new(
        &OceanParams {
            choppiness: 0.0,
            ..OceanParams::default()
        },
        8,
    )
    .expect("valid");
    assert_eq!(eval_sines(flat.waves(), [4.0, 5.0], 1.0).jacobian, 1.0);
}

/// Σ a²/2 equals the spectrum's variance over the band [2π/L, πN/L] of the FFT grid, and the
/// directions follow the wind.
#[test]
fn waves_are_drawn_from_the_spectrum() {
    for spectrum in [
        Spectrum::Phillips {
            amplitude: seafrost_ocean::PHILLIPS_PM_AMPLITUDE,
            against_wind: 0.0,
        },
        Spectrum::jonswap(),
    ] {
        let p = OceanParams {
            spectrum,
            wind_dir: [0.6, 0.8],
            ..OceanParams::default()
        };
        let sines = SinesOcean::new(&p, 32).expect("valid");
        let var: f64 = sines
            .waves()
            .iter()
            .map(|w| (w.amplitude as f64).powi(2) / 2.0)
            .sum();
        let m = SpectrumModel::new(&p);
        let (k0, k1) = (
            core::f64::consts::TAU / p.patch,
            core::f64::consts::PI * p.size as f64 / p.patch,
        );
        let (nk, nt) = (1000, 360);
        let mut band = 0.0;
        for i in 0..nk {
            let u0 = k0 * (k1 / k0).powf(i as f64 / nk as f64);
            let u1 = k0 * (k1 / k0).powf((i + 1) as f64 / nk as f64);
            let k = 0.5 * (u0 + u1);
            for j in 0..nt {
                let th = (j as f64 + 0.5) / nt as f64 * core::f64::consts::TAU;
                band +=
                    m.density(k * th.cos(), k * th.sin()) * k * (u1 - u0) * core::f64::consts::TAU
                        / nt as f64;
            }
        }
        assert!(
            (var / band - 1.0).abs() < 0.01,
            "{spectrum:?}: {var} vs {band}"
        );
        let downwind = sines
            .waves()
            .iter()
            .filter(|w| w.dir[0] * 0.6 + w.dir[1] * 0.8 > 0.0)
            .count();
        if let Spectrum::Phillips { .. } = spectrum {
            assert_eq!(downwind, 32, "no waves against the wind with suppression 0");
        } else {
            assert!(downwind >= 28, "{downwind} of 32 downwind");
        }
        for w in sines.waves() {
            let len = (w.dir[0] * w.dir[0] + w.dir[1] * w.dir[1]).sqrt();
            assert!((len - 1.0).abs() < 1e-6);
            assert!(w.k as f64 >= k0 * 0.999 && w.k as f64 <= k1 * 1.001);
            assert!((w.omega as f64 - m.omega(w.k as f64)).abs() < 1e-4 * w.omega as f64);
        }
    }
}

/// Same seed, same waves; another seed, other phases.
#[test]
fn sines_are_deterministic() {
    let p = OceanParams {
        seed: 10,
        ..OceanParams::default()
    };
    let a = SinesOcean::new(&p, 16).expect("valid");
    let b = SinesOcean::new(&p, 16).expect("valid");
    assert_eq!(a, b);
    let c = SinesOcean::new(&OceanParams { seed: 11, ..p }, 16).expect("valid");
    assert_ne!(a.waves(), c.waves());
}

/// Rebasing the epoch keeps the surface: waves at epoch E with time t = waves at 0 with E + t.
#[test]
fn epoch_rebasing() {
    let s = SinesOcean::new(&OceanParams::default(), 16).expect("valid");
    let epoch = 1000.0;
    let rebased = s.waves_at_epoch(epoch);
    let u = s.uniform(epoch);
    assert_eq!(u.count, 16);
    assert_eq!(&u.waves[..16], &rebased[..]);
    assert_eq!(std::mem::size_of_val(&u), 2064);
    let pts: Vec<[f32; 2]> = (0..50)
        .map(|i| [i as f32 * 1.7, -(i as f32) * 0.9])
        .collect();
    let a = eval_sines_many(&rebased, &pts, 0.25);
    // Reference in f64 at absolute time 1000.25.
    for (p, sa) in pts.iter().zip(&a) {
        let mut h = 0.0f64;
        for w in s.waves() {
            let th = w.k as f64 * (w.dir[0] as f64 * p[0] as f64 + w.dir[1] as f64 * p[1] as f64)
                - w.omega as f64 * 1000.25
                + w.phase as f64;
            h += w.amplitude as f64 * th.cos();
        }
        assert!(
            (sa.offset[1] as f64 - h).abs() < 1e-3,
            "{} vs {h}",
            sa.offset[1]
        );
    }
}

/// Physics on the sines surface: inversion under a millimetre, velocity = d/dt of position.
#[test]
fn sines_surface_queries() {
    let s = SinesOcean::new(
        &OceanParams {
            wind_speed: 14.0,
            choppiness: 1.0,
            seed: 8,
            ..OceanParams::default()
        },
        32,
    )
    .expect("valid");
    let surf = s.surface(2.0);
    let mut worst = 0.0f64;
    for i in 0..2000 {
        let (x, z) = (
            (i as f32 * 0.731) % 90.0 - 45.0,
            (i as f32 * 0.377) % 90.0 - 45.0,
        );
        let q = surf.sample(x, z);
        let e = eval_sines(s.waves(), q.grid_point, 2.0);
        let px = q.grid_point[0] as f64 + e.offset[0] as f64;
        let pz = q.grid_point[1] as f64 + e.offset[2] as f64;
        worst = worst.max(((px - x as f64).powi(2) + (pz - z as f64).powi(2)).sqrt());
        assert_eq!(q.position[1], e.offset[1]);
    }
    assert!(worst < 1e-3, "worst inversion error {worst}");
    // Surface-point velocity = time derivative of the displaced position of a grid point.
    let p = [3.0f32, 4.0f32];
    let dt = 1e-3f32;
    let a = eval_sines(s.waves(), p, 2.0 - dt);
    let b = eval_sines(s.waves(), p, 2.0 + dt);
    let v = eval_sines(s.waves(), p, 2.0).velocity;
    for (i, c) in [(0usize, 0usize), (1, 1), (2, 2)] {
        let fd = (b.offset[c] - a.offset[c]) / (2.0 * dt);
        assert!(
            (fd - v[i]).abs() < 0.02 * (1.0 + v[i].abs()),
            "{fd} vs {}",
            v[i]
        );
    }
    let plane = surf
        .best_fit_plane(&seafrost_ocean::Footprint::Disc {
            center: [1.0, 1.0],
            radius: 2.0,
        })
        .expect("valid");
    assert!(plane.normal[1] > 0.5);
}
