//! Determinism (issue: "The same seed gives the same bytes with 1 thread and with 2").

use crate::common::fnv1a;
use seafrost_ocean::{Ocean, OceanFrame, OceanParams, SinesOcean, Spectrum, eval_sines};

fn bytes(f: &OceanFrame) -> Vec<u8> {
    let mut v = f.displacement_j_bytes().to_vec();
    v.extend_from_slice(f.slopes_bytes());
    if let Some(vel) = f.velocity() {
        v.extend_from_slice(bytemuck::cast_slice(vel));
    }
    v
}

fn run(p: &OceanParams, t: f64) -> Vec<u8> {
    let mut o = Ocean::new(p.clone()).expect("valid");
    bytes(o.step(t))
}

#[test]
fn same_bytes_with_one_two_and_more_threads() {
    for (n, velocity, spectrum) in [
        (16, false, Spectrum::phillips()),
        (64, true, Spectrum::jonswap()),
        (128, false, Spectrum::phillips()),
    ] {
        let p = OceanParams {
            size: n,
            velocity,
            spectrum,
            seed: 1234,
            ..OceanParams::default()
        };
        let one = run(
            &OceanParams {
                threads: 1,
                ..p.clone()
            },
            9.5,
        );
        for threads in [2, 3, 8] {
            let many = run(
                &OceanParams {
                    threads,
                    ..p.clone()
                },
                9.5,
            );
            assert!(one == many, "N={n}: {threads} threads differ from 1");
        }
        // Changing the thread count of a live ocean changes nothing either.
        let mut o = Ocean::new(p.clone()).expect("valid");
        o.set_threads(2).expect("valid");
        assert!(bytes(o.step(9.5)) == one);
    }
}

#[test]
fn same_bytes_for_the_same_seed_and_different_for_another() {
    let p = OceanParams {
        seed: 99,
        ..OceanParams::default()
    };
    assert!(run(&p, 3.0) == run(&p, 3.0));
    assert!(
        run(&p, 3.0)
            != run(
                &OceanParams {
                    seed: 100,
                    ..p.clone()
                },
                3.0
            )
    );
    // Stepping in another order gives the same frame (steps are stateless).
    let mut o = Ocean::new(p.clone()).expect("valid");
    o.step(100.0);
    o.step(-4.0);
    assert!(bytes(o.step(3.0)) == run(&p, 3.0));
    // step_into into a caller's frame gives the same bytes.
    let mut frame = OceanFrame::default();
    o.step_into(3.0, &mut frame);
    assert!(bytes(&frame) == run(&p, 3.0));
}

/// A wave's random amplitude depends only on (seed, m, n), not on N: the modes of a 32-grid
/// are found unchanged in a 64-grid over the same patch.
#[test]
fn amplitudes_do_not_depend_on_the_grid_size() {
    let p = OceanParams {
        seed: 5,
        cutoff: seafrost_ocean::Cutoff::Off,
        ..OceanParams::default()
    };
    let small = Ocean::new(OceanParams {
        size: 32,
        ..p.clone()
    })
    .expect("valid");
    let big = Ocean::new(OceanParams { size: 64, ..p }).expect("valid");
    for m in -15i64..16 {
        for q in -15i64..16 {
            let idx = |n: i64| (((m + n) % n) * n + (q + n) % n) as usize;
            assert_eq!(
                small.initial_amplitudes()[idx(32)],
                big.initial_amplitudes()[idx(64)]
            );
        }
    }
}

/// Golden hashes of two frames, recorded on x86-64 Linux. They pin the output bytes across
/// machines, operating systems and compilers: if one fails elsewhere, determinism across
/// machines is broken (or the algorithm changed on purpose — then update them).
#[test]
fn golden_hashes() {
    let a = run(
        &OceanParams {
            seed: 42,
            ..OceanParams::default()
        },
        1.5,
    );
    let b = run(
        &OceanParams {
            size: 32,
            spectrum: Spectrum::tma(),
            depth: Some(12.0),
            velocity: true,
            loop_period: Some(30.0),
            seed: 7,
            ..OceanParams::default()
        },
        123.25,
    );
    let sines = SinesOcean::new(&OceanParams::default(), 16).expect("valid");
    let s = eval_sines(sines.waves(), [3.0, -7.0], 2.5);
    let sbytes: Vec<u8> = bytemuck::cast_slice(sines.waves())
        .iter()
        .copied()
        .chain(
            s.offset
                .iter()
                .chain(&s.normal)
                .flat_map(|v| v.to_le_bytes()),
        )
        .collect();
    let got = [fnv1a(&a), fnv1a(&b), fnv1a(&sbytes)];
    assert_eq!(got, GOLDEN, "golden hashes changed: {got:#018x?}");
}

const GOLDEN: [u64; 3] = [
    0xfa5e_2b2f_b554_a6b1,
    // 2026-12-25: the lone velocity spectrum (∂Dz/∂t) at half size (module `step`): that
    // component moved by at most 2.4e-7 (of ~1 m/s), every other byte unchanged.
    0x3bec_aa7a_0f3f_85d3,
    0x7ce1_efdc_5940_d579,
];
