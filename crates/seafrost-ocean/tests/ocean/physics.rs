//! Physics queries on the FFT frame (issue: "Queries").

use seafrost_ocean::{
    Body, BuoyancyParams, Footprint, Ocean, OceanFrame, OceanParams, Shape, WaterSurface,
};

/// A steep sea: strong wind and as much choppiness as the sea takes without folding
/// (min J ≈ 0.2; J − 1 is not quite linear in λ).
fn steep_sea() -> OceanFrame {
    let mut o = Ocean::new(OceanParams {
        wind_speed: 16.0,
        choppiness: 1.0,
        seed: 31,
        velocity: true,
        ..OceanParams::default()
    })
    .expect("valid");
    let jmin = o
        .step(6.0)
        .displacement_j()
        .iter()
        .map(|v| v[3])
        .fold(f32::INFINITY, f32::min);
    // Scale λ so that the most compressed texel gets close to folding.
    let lam = (0.97 / (1.0 - jmin)) as f64;
    let mut o = Ocean::new(OceanParams {
        choppiness: lam,
        ..o.params().clone()
    })
    .expect("valid");
    o.step(6.0).clone()
}

fn points(count: usize) -> Vec<[f32; 2]> {
    let mut r = seafrost_ocean::SplitMix64::new(77);
    (0..count)
        .map(|_| {
            [
                (r.next_f64() * 600.0 - 300.0) as f32,
                (r.next_f64() * 600.0 - 300.0) as f32,
            ]
        })
        .collect()
}

/// The displacement inversion puts the grid point's drawn position within 1 mm of the query
/// point on a steep sea.
#[test]
fn inversion_error_under_a_millimetre_on_a_steep_sea() {
    let f = steep_sea();
    let jmin = f
        .displacement_j()
        .iter()
        .map(|v| v[3])
        .fold(f32::INFINITY, f32::min);
    let dmax = f
        .displacement_j()
        .iter()
        .map(|v| v[0].hypot(v[2]))
        .fold(0.0f32, f32::max);
    assert!(jmin < 0.3 && jmin > 0.0, "not steep: min J = {jmin}");
    assert!(dmax > 1.0, "not choppy: max |λD| = {dmax}");
    let mut worst = 0.0f64;
    let mut iters = 0u32;
    for [x, z] in points(20_000) {
        let s = f.sample(x, z);
        let p = f.displaced_point(s.grid_point[0], s.grid_point[1]);
        let err = ((p[0] as f64 - x as f64).powi(2) + (p[2] as f64 - z as f64).powi(2)).sqrt();
        worst = worst.max(err);
        iters = iters.max(s.iterations);
        // The height is the height at that grid point.
        let h = f.sample_grid(s.grid_point[0], s.grid_point[1])[1];
        assert!((s.position[1] - h).abs() < 1e-5);
        assert_eq!(f.height_at(x, z), s.position[1]);
    }
    eprintln!(
        "steep sea: min J {jmin}, max chop {dmax} m, worst inversion error {worst} m, max iterations {iters}"
    );
    assert!(
        worst < 1e-3,
        "worst inversion error {worst} m (max iterations {iters})"
    );
}

/// Without choppiness the inversion is trivial and the height is the bilinear height.
#[test]
fn height_without_chop_is_the_bilinear_height() {
    let mut o = Ocean::new(OceanParams {
        choppiness: 0.0,
        seed: 2,
        ..OceanParams::default()
    })
    .expect("valid");
    let f = o.step(1.0);
    let n = f.size();
    let l = f.patch() as f32;
    for j in 0..n {
        for i in 0..n {
            let (x, z) = (i as f32 * l / n as f32, j as f32 * l / n as f32);
            // On texel centres the filter returns the texel.
            assert_eq!(f.height_at(x, z), f.displacement_j()[j * n + i][1]);
        }
    }
    // Between texels: the documented mix() formula.
    let (x, z) = (3.3f32, 7.9f32);
    let t = |i: i64, j: i64| f.texel(i, j)[1];
    let s = n as f32 / l;
    let (u, v) = (x * s, z * s);
    let (i0, j0) = (u.floor() as i64, v.floor() as i64);
    let (fx, fz) = (u - u.floor(), v - v.floor());
    let mix = |a: f32, b: f32, t: f32| a * (1.0 - t) + b * t;
    let want = mix(
        mix(t(i0, j0), t(i0 + 1, j0), fx),
        mix(t(i0, j0 + 1), t(i0 + 1, j0 + 1), fx),
        fz,
    );
    assert!((f.height_at(x, z) - want).abs() < 1e-5);
    // Periodic wrap, including far away and negative coordinates.
    assert!((f.height_at(x - 10.0 * l, z + 1000.0 * l) - f.height_at(x, z)).abs() < 1e-4);
}

/// Normal and velocity queries are consistent with the fields.
#[test]
fn normals_and_velocities() {
    let f = steep_sea();
    for [x, z] in points(2000) {
        let s = f.sample(x, z);
        let n = s.normal;
        let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        assert!((len - 1.0).abs() < 1e-5);
        assert!(n[1] > 0.0, "no folds on this sea");
        assert_eq!(f.normal_at(x, z), n);
        let v = f.velocity_at(x, z).expect("velocity enabled");
        assert!(v.iter().all(|c| c.is_finite() && c.abs() < 20.0));
    }
    // The best-fit plane of a small footprint is close to the tangent plane.
    let (x, z) = (12.0f32, -30.0f32);
    let plane = f
        .best_fit_plane(&Footprint::Disc {
            center: [x, z],
            radius: 0.05,
        })
        .expect("valid");
    let n = f.normal_at(x, z);
    let dot = plane.normal[0] * n[0] + plane.normal[1] * n[1] + plane.normal[2] * n[2];
    assert!(dot > 0.995, "plane {:?} vs normal {n:?}", plane.normal);
    assert!((plane.point[1] - f.height_at(x, z)).abs() < 0.01);
}

/// A best-fit plane averages the waves under a large footprint: flatter than the sea, and
/// its height is near the mean height under it.
#[test]
fn best_fit_plane_of_a_large_footprint() {
    let f = steep_sea();
    let fp = Footprint::Rect {
        center: [5.0, 5.0],
        half_extents: [6.0, 3.0],
        yaw: 0.4,
    };
    let p = f.best_fit_plane(&fp).expect("valid");
    let len = p.normal.iter().map(|v| v * v).sum::<f32>().sqrt();
    assert!((len - 1.0).abs() < 1e-5 && p.normal[1] > 0.8);
    // Compare with a dense least-squares fit over the rectangle.
    let (c, s) = (0.4f32.cos(), 0.4f32.sin());
    let m = 40;
    let mut pts = Vec::new();
    for i in 0..m {
        for j in 0..m {
            let a = (i as f32 + 0.5) / m as f32 * 2.0 - 1.0;
            let b = (j as f32 + 0.5) / m as f32 * 2.0 - 1.0;
            let (dx, dz) = (a * 6.0, b * 3.0);
            let (x, z) = (5.0 + dx * c - dz * s, 5.0 + dx * s + dz * c);
            pts.push((x, z, f.height_at(x, z)));
        }
    }
    let mean = pts.iter().map(|p| p.2 as f64).sum::<f64>() / pts.len() as f64;
    assert!(
        (p.point[1] as f64 - mean).abs() < 0.15,
        "{} vs dense mean {mean}",
        p.point[1]
    );
}

/// Queries are Sync: many threads querying one frame get the same answers as one thread.
#[test]
fn queries_from_many_threads() {
    let f = steep_sea();
    let pts = points(4000);
    let serial: Vec<f32> = pts.iter().map(|p| f.height_at(p[0], p[1])).collect();
    let parallel: Vec<Vec<f32>> = std::thread::scope(|s| {
        let handles: Vec<_> = pts
            .chunks(1000)
            .map(|c| {
                let f = &f;
                s.spawn(move || c.iter().map(|p| f.height_at(p[0], p[1])).collect())
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("no panic"))
            .collect()
    });
    assert_eq!(serial, parallel.concat());
}

/// Non-finite query coordinates give NaN, never a panic.
#[test]
fn non_finite_queries_do_not_panic() {
    let f = steep_sea();
    for (x, z) in [
        (f32::NAN, 0.0),
        (0.0, f32::INFINITY),
        (f32::NEG_INFINITY, f32::NAN),
        (f32::MAX, -f32::MAX),
    ] {
        let s = f.sample(x, z);
        let _ = f.height_at(x, z);
        let _ = f.normal_at(x, z);
        let _ = f.velocity_at(x, z);
        assert!(s.position[1].is_nan() || s.position[1].is_finite());
    }
}

/// Buoyancy on the simulated sea: a sphere at its equilibrium draft neither sinks nor rises
/// much, and a heavier one is pushed down; a box on the waves gets a finite torque.
#[test]
fn buoyancy_on_the_sea() {
    let f = steep_sea();
    let bp = BuoyancyParams::default();
    let (x, z) = (20.0f32, 10.0f32);
    let h = f.height_at(x, z);
    let r = 1.0f32;
    let half_volume = 2.0 / 3.0 * core::f32::consts::PI * r * r * r;
    let ball = Body {
        shape: Shape::Sphere { radius: r },
        center: [x, h, z],
        mass: bp.water_density * half_volume,
    };
    let b = f.buoyancy(&ball, &bp).expect("valid");
    let weight = ball.mass * bp.gravity;
    assert!(b.force[1].abs() < 0.3 * weight, "{b:?}");
    let heavy = Body {
        mass: 3.0 * ball.mass,
        ..ball
    };
    assert!(f.buoyancy(&heavy, &bp).expect("valid").force[1] < 0.0);
    let boat = Body {
        shape: Shape::Box {
            half_extents: [3.0, 0.5, 1.0],
            rotation: [0.0, 0.38268343, 0.0, 0.9238795],
        },
        center: [x, h, z],
        mass: 2000.0,
    };
    let b = f.buoyancy(&boat, &bp).expect("valid");
    assert!(b.submerged_volume > 0.0 && b.submerged_volume < 12.0);
    assert!(b.torque.iter().all(|t| t.is_finite()));
    // Fully out of the water: no buoyancy, only weight.
    let high = Body {
        center: [x, h + 50.0, z],
        ..boat
    };
    let b = f.buoyancy(&high, &bp).expect("valid");
    assert_eq!(b.submerged_volume, 0.0);
    assert!((b.force[1] + 2000.0 * bp.gravity).abs() < 1e-2);
}
