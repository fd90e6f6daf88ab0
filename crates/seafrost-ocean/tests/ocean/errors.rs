//! Every invalid parameter is a typed error, never a panic (issue: "Bad input").

use seafrost_ocean::{
    Cutoff, MAX_THREADS, Ocean, OceanError, OceanParams, SINES_MAX_WAVES, SinesOcean, Spectrum,
    Spreading,
};

fn err(p: OceanParams) -> OceanError {
    let e1 = p.validate().expect_err("should be invalid");
    // (compared as text: a NaN value is not equal to itself)
    let e2 = Ocean::new(p.clone()).expect_err("Ocean::new should fail");
    assert_eq!(e1.to_string(), e2.to_string());
    let e3 = SinesOcean::new(&p, 8).expect_err("SinesOcean::new should fail");
    assert_eq!(e1.to_string(), e3.to_string());
    e1
}

fn invalid_param(p: OceanParams, name: &str) {
    match err(p) {
        OceanError::InvalidParameter { name: got, .. } => assert_eq!(got, name),
        other => panic!("expected InvalidParameter({name}), got {other:?}"),
    }
}

fn d() -> OceanParams {
    OceanParams::default()
}

#[test]
fn defaults_are_valid() {
    d().validate().expect("defaults");
    for s in [Spectrum::phillips(), Spectrum::jonswap()] {
        OceanParams { spectrum: s, ..d() }
            .validate()
            .expect("valid");
    }
    OceanParams {
        spectrum: Spectrum::tma(),
        depth: Some(10.0),
        ..d()
    }
    .validate()
    .expect("valid");
    // Depth +∞ is deep water; wind 0 is a flat sea; λ = 0 a pure height field.
    OceanParams {
        depth: Some(f64::INFINITY),
        wind_speed: 0.0,
        choppiness: 0.0,
        ..d()
    }
    .validate()
    .expect("valid");
    for n in [16, 32, 64, 128, 256, 512, 1024] {
        OceanParams { size: n, ..d() }
            .validate()
            .expect("power of two in range");
    }
}

#[test]
fn grid_size() {
    for n in [0, 1, 2, 8, 15, 17, 48, 100, 1000, 2048, 4096, usize::MAX] {
        assert_eq!(
            err(OceanParams { size: n, ..d() }),
            OceanError::InvalidSize(n)
        );
    }
}

#[test]
fn real_parameters() {
    let nan = f64::NAN;
    let inf = f64::INFINITY;
    for v in [0.0, -1.0, nan, inf] {
        invalid_param(OceanParams { patch: v, ..d() }, "patch");
    }
    for v in [-0.1, -10.0, nan, inf, -inf] {
        invalid_param(
            OceanParams {
                wind_speed: v,
                ..d()
            },
            "wind_speed",
        );
    }
    invalid_param(
        OceanParams {
            wind_dir: [0.0, 0.0],
            ..d()
        },
        "wind_dir",
    );
    invalid_param(
        OceanParams {
            wind_dir: [nan, 1.0],
            ..d()
        },
        "wind_dir.x",
    );
    invalid_param(
        OceanParams {
            wind_dir: [1.0, inf],
            ..d()
        },
        "wind_dir.z",
    );
    invalid_param(
        OceanParams {
            wind_dir: [1e300, 1e300],
            ..d()
        },
        "wind_dir",
    );
    for v in [-0.01, nan, inf] {
        invalid_param(
            OceanParams {
                choppiness: v,
                ..d()
            },
            "choppiness",
        );
    }
    for v in [-1.0, nan, inf] {
        invalid_param(
            OceanParams {
                cutoff: Cutoff::Length(v),
                ..d()
            },
            "cutoff",
        );
    }
    for v in [0.0, -5.0, nan] {
        invalid_param(
            OceanParams {
                depth: Some(v),
                ..d()
            },
            "depth",
        );
    }
    for v in [0.0, -9.81, nan, inf] {
        invalid_param(OceanParams { gravity: v, ..d() }, "gravity");
    }
    for v in [0.0, -1.0, nan, inf] {
        invalid_param(
            OceanParams {
                loop_period: Some(v),
                ..d()
            },
            "loop_period",
        );
    }
}

/// Values past any sea: they made the water NaN (and `seafrost ocean` wrote all-NaN EXRs)
/// instead of being refused.
#[test]
fn values_past_any_sea_are_refused() {
    invalid_param(
        OceanParams {
            patch: 1e-300,
            ..d()
        },
        "patch",
    );
    invalid_param(
        OceanParams {
            patch: 1e300,
            ..d()
        },
        "patch",
    );
    invalid_param(
        OceanParams {
            wind_speed: 1e300,
            ..d()
        },
        "wind_speed",
    );
    invalid_param(
        OceanParams {
            spectrum: Spectrum::Phillips {
                amplitude: 1e300,
                against_wind: 1.0,
            },
            ..d()
        },
        "amplitude",
    );
    invalid_param(
        OceanParams {
            choppiness: 1e10,
            ..d()
        },
        "choppiness",
    );
    invalid_param(
        OceanParams {
            depth: Some(1e300),
            ..d()
        },
        "depth",
    );
    invalid_param(
        OceanParams {
            gravity: 1e300,
            ..d()
        },
        "gravity",
    );
    invalid_param(
        OceanParams {
            spectrum: Spectrum::Jonswap {
                fetch: 1e300,
                gamma: 3.3,
                spreading: Spreading::Mitsuyasu { swell: 0.0 },
            },
            ..d()
        },
        "fetch",
    );
    // Infinite depth is deep water, and allowed.
    OceanParams {
        depth: Some(f64::INFINITY),
        ..d()
    }
    .validate()
    .unwrap();
}

#[test]
fn spectrum_parameters() {
    let nan = f64::NAN;
    for a in [-1.0, nan] {
        invalid_param(
            OceanParams {
                spectrum: Spectrum::Phillips {
                    amplitude: a,
                    against_wind: 1.0,
                },
                ..d()
            },
            "amplitude",
        );
    }
    for w in [-0.1, 1.5, nan] {
        invalid_param(
            OceanParams {
                spectrum: Spectrum::Phillips {
                    amplitude: 1e-3,
                    against_wind: w,
                },
                ..d()
            },
            "against_wind",
        );
    }
    let j = |fetch: f64, gamma: f64, spreading: Spreading| OceanParams {
        spectrum: Spectrum::Jonswap {
            fetch,
            gamma,
            spreading,
        },
        ..d()
    };
    for f in [0.0, -1.0, nan, f64::INFINITY] {
        invalid_param(j(f, 3.3, Spreading::DonelanBanner), "fetch");
    }
    for g in [0.0, 0.99, nan] {
        invalid_param(j(1e5, g, Spreading::DonelanBanner), "gamma");
    }
    for s in [-1.0, nan] {
        invalid_param(j(1e5, 3.3, Spreading::Mitsuyasu { swell: s }), "swell");
        invalid_param(j(1e5, 3.3, Spreading::Hasselmann { swell: s }), "swell");
    }
    // TMA needs a finite depth.
    for depth in [None, Some(f64::INFINITY)] {
        assert_eq!(
            err(OceanParams {
                spectrum: Spectrum::tma(),
                depth,
                ..d()
            }),
            OceanError::TmaNeedsDepth
        );
    }
}

#[test]
fn threads_and_wave_counts() {
    for t in [0, MAX_THREADS + 1, usize::MAX] {
        assert_eq!(
            err(OceanParams { threads: t, ..d() }),
            OceanError::InvalidThreads {
                got: t,
                max: MAX_THREADS
            }
        );
    }
    let mut o = Ocean::new(d()).expect("valid");
    assert!(matches!(
        o.set_threads(0),
        Err(OceanError::InvalidThreads { .. })
    ));
    assert!(o.set_threads(MAX_THREADS).is_ok());
    for c in [0, SINES_MAX_WAVES + 1] {
        assert_eq!(
            SinesOcean::new(&d(), c).expect_err("invalid count"),
            OceanError::InvalidWaveCount {
                got: c,
                max: SINES_MAX_WAVES
            }
        );
    }
    assert!(SinesOcean::from_waves(Vec::new()).is_err());
}

#[test]
fn error_messages_name_the_parameter() {
    let e = OceanParams {
        wind_speed: -3.0,
        ..d()
    }
    .validate()
    .expect_err("invalid");
    assert_eq!(e.to_string(), "wind_speed = -3: must be in [0, 120] m/s");
    let e = OceanParams { size: 100, ..d() }
        .validate()
        .expect_err("invalid");
    assert_eq!(
        e.to_string(),
        "grid size must be a power of two from 16 to 1024, got 100"
    );
}

/// Extreme but valid parameters run without panicking and give finite output.
#[test]
fn extreme_valid_parameters_do_not_panic() {
    for p in [
        OceanParams {
            wind_speed: 80.0,
            patch: 5.0,
            size: 16,
            ..d()
        },
        OceanParams {
            wind_speed: 1e-3,
            patch: 1e5,
            size: 16,
            ..d()
        },
        OceanParams {
            patch: 1e-3,
            size: 16,
            ..d()
        },
        OceanParams {
            choppiness: 50.0,
            size: 16,
            ..d()
        },
        OceanParams {
            gravity: 1e-6,
            size: 16,
            ..d()
        },
        OceanParams {
            depth: Some(1e-6),
            size: 16,
            ..d()
        },
        OceanParams {
            loop_period: Some(1e-6),
            size: 16,
            ..d()
        },
        OceanParams {
            spectrum: Spectrum::Jonswap {
                fetch: 1e-3,
                gamma: 100.0,
                spreading: Spreading::Mitsuyasu { swell: 1e3 },
            },
            size: 16,
            ..d()
        },
        OceanParams {
            spectrum: Spectrum::tma(),
            depth: Some(1e-3),
            wind_speed: 1e-3,
            size: 16,
            ..d()
        },
    ] {
        let mut o = Ocean::new(p.clone()).expect("valid");
        for t in [0.0, 1e9, -5.0] {
            let f = o.step(t);
            assert!(
                f.displacement_j().iter().flatten().all(|v| v.is_finite()),
                "{p:?} t={t}"
            );
        }
        let _ = o.step(f64::NAN);
        let s = SinesOcean::new(&p, 4).expect("valid");
        assert!(s.waves().iter().all(|w| w.amplitude.is_finite()));
    }
}
