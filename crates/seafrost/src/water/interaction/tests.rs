//! The scheme on the CPU twin: a ring's energy only falls, and a moving pusher leaves Kelvin's
//! wedge. (The GPU against the twin: tests/water/water_interaction.rs.)

use super::InteractionSettings;
use super::kernel::taps;
use super::twin::{Field, StepParams};

/// A Gaussian mound of σ = 1 m released at rest in the middle of a 96-cell grid of 0.5 m
/// (the defaults otherwise): the scheme's discrete energy ([`Field::energy`]) falls at every
/// one of 900 steps (60 s), as the ring spreads, is damped and leaves through the borders,
/// which take nearly all of it.
#[test]
fn the_energy_of_a_single_ring_decays_monotonically() {
    let s = InteractionSettings {
        cells: 96,
        ..Default::default()
    };
    let n = s.grid_cells();
    let t = taps(s.taps);
    let mut f = Field::new(n);
    for j in 0..n {
        for i in 0..n {
            let (x, z) = (
                (i as f32 - n as f32 / 2.0) * s.cell_size,
                (j as f32 - n as f32 / 2.0) * s.cell_size,
            );
            let h = 0.2 * (-(x * x + z * z) / 2.0).exp();
            f.cells[j * n + i] = [h, h];
        }
    }
    let p = StepParams::new(&s, t.len(), [0, 0], &[]);
    let c = p.coef[1];
    let e0 = f.energy(&t, c);
    let mut last = e0;
    let mut rises = vec![];
    for k in 0..900 {
        f.step(&t, &p);
        let e = f.energy(&t, c);
        if e > last {
            rises.push((k, e / last - 1.0));
        }
        last = e;
    }
    eprintln!(
        "ring energy after 900 steps: {:.3e} of the start",
        last / e0
    );
    assert!(e0 > 0.0);
    assert!(
        rises.is_empty(),
        "the energy rose at steps (step, relative rise): {rises:?}"
    );
    assert!(last / e0 < 0.01, "the borders kept {}", last / e0);
}

/// A pusher (σ = 1.5 cells, the island boat's patches on the default grid) crossing still water along +x at
/// `speed` for 40 s on a 160-cell grid of `dx` that follows it (the pusher a quarter of the
/// grid from its front edge, moved in whole cells), its push ramped up over 3 s. Returns the
/// wake's half-angle by the shared measure (`seafrost_ocean::kelvin`), 1.5 to 7.8 transverse
/// wavelengths behind.
fn wake_angle(speed: f32, dx: f32) -> f32 {
    let s = InteractionSettings {
        cells: 160,
        cell_size: dx,
        ..Default::default()
    };
    let n = s.grid_cells();
    let t = taps(s.taps);
    let mut f = Field::new(n);
    let lead = (0.75 * n as f32) as i64;
    let origin_of = |x: f32| (x / dx).round() as i64 - lead;
    let mut origin = origin_of(0.0);
    let steps = (40.0 / s.step) as usize;
    let mut x = 0.0f32;
    for k in 0..steps {
        x = speed * k as f32 * s.step;
        let o = origin_of(x);
        let ramp = (k as f32 * s.step / 3.0).min(1.0);
        let push = [
            x / dx - o as f32,
            (n / 2) as f32,
            1.5,
            s.strength * ramp * ramp * (3.0 - 2.0 * ramp),
        ];
        let p = StepParams::new(&s, t.len(), [(o - origin) as i32, 0], &[push]);
        f.step(&t, &p);
        origin = o;
    }
    let h = f.heights();
    let g = seafrost_ocean::kelvin::Grid {
        h: &h,
        nx: n,
        nz: n,
        dx,
        origin: [origin as f32 * dx, -((n / 2) as f32) * dx],
    };
    let lambda = std::f32::consts::TAU * speed * speed / 9.81;
    let range = (1.5 * lambda, 7.8 * lambda);
    seafrost_ocean::kelvin::wake_angle(&g, x, speed, 9.81, s.border as usize, range)
}

/// Kelvin's half-angle, asin(1/3) = 19.47°, within 2°, measured on the height field: at the
/// island boat's speed (3.3 m/s) on the default 0.8 m cells, and at 2 m/s on 0.3 m cells
/// (measured 20.05° and 19.91°). Both put the transverse wave (2πU²/g: 8.7 and 8.5 cells) and
/// the cusp's inside the kernel's accurate band. Outside it the angle is wrong: the boat's
/// speed on 0.5 m cells (the transverse wave 14 cells long, 0.45 rad/cell, where the kernel's
/// waves are 8 % slow) measured 33.4°; a pusher of σ = 1 cell on 0.8 m cells, 21.5°
/// (docs/INTERACTION.md).
#[test]
fn a_moving_pusher_leaves_the_kelvin_wedge() {
    let kelvin = (1.0f32 / 3.0).asin().to_degrees();
    let cases = [(3.3f32, 0.8f32), (2.0, 0.3)];
    let angles: Vec<f32> = cases.iter().map(|&(u, dx)| wake_angle(u, dx)).collect();
    for (&(speed, dx), angle) in cases.iter().zip(&angles) {
        eprintln!("speed {speed} m/s, cells {dx} m: wake half-angle {angle:.2} deg");
    }
    for (&(speed, _), &angle) in cases.iter().zip(&angles) {
        assert!(
            (angle - kelvin).abs() < 2.0,
            "speed {speed}: {angle:.2} deg against {kelvin:.2}"
        );
    }
}

/// The surface the physics samples is the waves plus the field: heights add and the normal
/// tilts by the field's slope; outside the grid it is the waves alone.
#[test]
fn the_physics_surface_is_the_waves_plus_the_field() {
    use seafrost_ocean::WaterSurface;
    let mut ocean = seafrost_ocean::Ocean::new(seafrost_ocean::OceanParams {
        size: 16,
        ..Default::default()
    })
    .unwrap();
    let frame = ocean.step(1.0).clone();
    let n = 32;
    let mut h = vec![0.0f32; n * n];
    for j in 0..n {
        for i in 0..n {
            h[j * n + i] = 0.01 * i as f32;
        }
    }
    let snap = super::Snapshot {
        h,
        n,
        dx: 0.5,
        origin: [10.0, -5.0],
    };
    let both = super::surface::WaterNow::of(None, &frame, Some(&snap));
    let waves = super::surface::WaterNow::of(None, &frame, None);
    let (x, z) = (13.3, -1.2);
    let field = 0.01 * (x - 10.0) / 0.5;
    assert!((both.height_at(x, z) - waves.height_at(x, z) - field).abs() < 1e-5);
    // The field rises toward +x (0.02 per metre): the normal leans toward −x.
    assert!(both.normal_at(x, z)[0] < waves.normal_at(x, z)[0] - 0.01);
    assert_eq!(both.height_at(60.0, 60.0), waves.height_at(60.0, 60.0));
}

/// A pusher's own hollow is filled for the physics (to the ring around it), and the field
/// beyond 2σ is left as it was.
#[test]
fn a_body_floats_on_the_water_around_its_own_hollow() {
    let n = 48;
    let p = [24.0f32, 24.0, 2.0, 10.0];
    let mut h = vec![0.0f32; n * n];
    for j in 0..n {
        for i in 0..n {
            let (x, z) = (i as f32 - p[0], j as f32 - p[1]);
            let r2 = x * x + z * z;
            // a hollow under the pusher and a swell across the grid
            h[j * n + i] = -0.3 * (-r2 / 8.0).exp() + 0.05 * (0.3 * i as f32).sin();
        }
    }
    let before = h.clone();
    super::fill_hollows(&mut h, n, &[p]);
    let c = 24 * n + 24;
    assert!(
        before[c] < -0.25 && h[c].abs() < 0.06,
        "{} -> {}",
        before[c],
        h[c]
    );
    for j in 0..n {
        for i in 0..n {
            let r = ((i as f32 - p[0]).powi(2) + (j as f32 - p[1]).powi(2)).sqrt();
            if r >= 2.0 * p[2] {
                assert_eq!(h[j * n + i], before[j * n + i], "({i}, {j})");
            }
        }
    }
}

/// The row-wise step ([`Field::step`]) gives the cell-by-cell one's floats to the bit
/// ([`Field::step_naive`], the order interaction.wgsl sums in), with pushers near and over
/// the edges and grid moves of 0, 1 and 9 cells (more than the kernel's radius) either way.
#[test]
fn the_row_wise_step_is_the_cell_by_cell_one_to_the_bit() {
    for radius in [2u32, 6] {
        let s = InteractionSettings {
            cells: 48,
            taps: radius,
            ..Default::default()
        };
        let n = s.grid_cells();
        let t = taps(s.taps);
        let mut a = Field::new(n);
        for (k, c) in a.cells.iter_mut().enumerate() {
            let x = k as f32 * 0.37;
            *c = [0.05 * x.sin(), 0.04 * (1.3 * x).cos()];
        }
        let mut b = a.clone();
        let shifts = [[0, 0], [1, 0], [0, -1], [-9, 4], [3, 9], [60, 0], [0, 0]];
        for (k, &shift) in shifts.iter().enumerate() {
            let x = 5.0 + 7.3 * k as f32;
            let pushers = [
                [x, 20.0, 1.5, 12.0],
                [-2.0, 47.5, 2.2, 12.0],
                [30.0, x, 1.6, -3.0],
            ];
            let p = StepParams::new(&s, t.len(), shift, &pushers);
            a.step(&t, &p);
            b.step_naive(&t, &p);
            for (i, (u, v)) in a.cells.iter().zip(&b.cells).enumerate() {
                assert!(
                    u[0].to_bits() == v[0].to_bits() && u[1].to_bits() == v[1].to_bits(),
                    "radius {radius}, step {k}, cell {i}: {u:?} against {v:?}"
                );
            }
        }
        assert!(a.max_abs() > 1e-3, "the field is not trivially zero");
    }
}
