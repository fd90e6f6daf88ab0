//! Properties of the Tessendorf FFT ocean (issue: "Tessendorf properties", "Dispersion").

use crate::common::{fft2_real, reference_fields, spectrum_at};
use seafrost_ocean::{Cutoff, Ocean, OceanParams, Spectrum, Spreading, WaterSurface};

fn ocean(p: OceanParams) -> Ocean {
    Ocean::new(p).expect("valid parameters")
}

fn max_abs(v: impl Iterator<Item = f64>) -> f64 {
    v.fold(0.0, |m, x| m.max(x.abs()))
}

/// Every output field is the real part of a Hermitian spectrum: the independent complex
/// reference transform has a negligible imaginary part, and the packed outputs (two real
/// fields per complex FFT) agree with the reference fields one by one.
#[test]
fn real_fields_are_real_and_match_the_reference() {
    for (spectrum, depth) in [
        (Spectrum::phillips(), None),
        (Spectrum::jonswap(), None),
        (Spectrum::tma(), Some(8.0)),
    ] {
        let mut o = ocean(OceanParams {
            size: 32,
            patch: 100.0,
            spectrum,
            depth,
            choppiness: 0.8,
            seed: 11,
            ..OceanParams::default()
        });
        let t = 3.7;
        let f = o.step(t).clone();
        let refs = reference_fields(&o, t);
        for (w, r) in refs.iter().enumerate() {
            let re = max_abs(r.iter().map(|c| c.re));
            let im = max_abs(r.iter().map(|c| c.im));
            assert!(re > 0.0, "field {w} is zero");
            assert!(
                im <= 1e-12 * re,
                "field {w}: imaginary residue {im} vs {re}"
            );
        }
        let lam = 0.8f64;
        let d = f.displacement_j();
        let s = f.slopes();
        let get = |w: usize, i: usize| refs[w][i].re;
        type Check<'a> = (&'a str, Box<dyn Fn(usize) -> (f64, f64) + 'a>);
        let checks: [Check; 6] = [
            ("h", Box::new(|i| (d[i][1] as f64, get(0, i)))),
            ("λDx", Box::new(|i| (d[i][0] as f64, lam * get(1, i)))),
            ("λDz", Box::new(|i| (d[i][2] as f64, lam * get(2, i)))),
            ("∂h/∂x", Box::new(|i| (s[i][0] as f64, get(3, i)))),
            ("∂h/∂z", Box::new(|i| (s[i][1] as f64, get(4, i)))),
            (
                "J",
                Box::new(|i| {
                    let a = 1.0 + lam * get(5, i);
                    let b = 1.0 + lam * get(6, i);
                    let c = lam * get(7, i);
                    (d[i][3] as f64, a * b - c * c)
                }),
            ),
        ];
        for (name, c) in checks.iter() {
            let (mut err, mut scale) = (0.0f64, 0.0f64);
            for i in 0..32 * 32 {
                let (ours, reference) = c(i);
                err = err.max((ours - reference).abs());
                scale = scale.max(reference.abs());
            }
            assert!(
                err <= 2e-5 * scale.max(1e-3),
                "{spectrum:?} {name}: error {err} (scale {scale})"
            );
        }
    }
}

/// Parseval: the mean of h² over the grid equals Σ|H(k,t)|².
#[test]
fn parseval() {
    let mut o = ocean(OceanParams {
        seed: 5,
        ..OceanParams::default()
    });
    for t in [0.0, 1.25, 40.0] {
        let f = o.step(t).clone();
        let n = f.size();
        let mean_h2 = f
            .displacement_j()
            .iter()
            .map(|v| (v[1] as f64).powi(2))
            .sum::<f64>()
            / (n * n) as f64;
        let sum: f64 = spectrum_at(&o, t).iter().map(|c| c.norm_sqr()).sum();
        assert!(
            (mean_h2 / sum - 1.0).abs() < 1e-4,
            "t={t}: mean h² {mean_h2} vs Σ|H|² {sum}"
        );
    }
}

/// Integral of S over the grid's band |kx|, |kz| < πN/L by fine midpoint quadrature.
fn band_integral(o: &Ocean) -> f64 {
    let p = o.params();
    let kmax = core::f64::consts::PI * p.size as f64 / p.patch;
    let m = 1200;
    let h = 2.0 * kmax / m as f64;
    let mut s = 0.0;
    for i in 0..m {
        for j in 0..m {
            let kx = -kmax + (i as f64 + 0.5) * h;
            let kz = -kmax + (j as f64 + 0.5) * h;
            s += o.spectrum().density(kx, kz);
        }
    }
    s * h * h
}

/// Over many seeds the mean energy ⟨h²⟩ matches the spectrum: the discrete sum Σ S(k)Δk² over
/// the grid's modes (within 3 %), and that sum matches the continuous integral of S over the
/// band the grid represents (within 3 %).
#[test]
fn mean_energy_matches_the_spectrum_integral() {
    for spectrum in [Spectrum::phillips(), Spectrum::jonswap()] {
        let base = OceanParams {
            size: 32,
            patch: 400.0,
            spectrum,
            choppiness: 0.0,
            ..OceanParams::default()
        };
        let o0 = ocean(base.clone());
        let n = base.size;
        let dk = core::f64::consts::TAU / base.patch;
        let mut discrete = 0.0;
        for a in 0..n {
            for b in 0..n {
                if a == n / 2 || b == n / 2 {
                    continue; // Nyquist modes are not simulated
                }
                let [kx, kz] = o0.wave_vector(a, b);
                discrete += o0.spectrum().density(kx, kz) * dk * dk;
            }
        }
        let seeds = 300;
        let mut mean = 0.0;
        for seed in 0..seeds {
            let mut o = ocean(OceanParams {
                seed,
                ..base.clone()
            });
            let f = o.step(0.0);
            mean += f
                .displacement_j()
                .iter()
                .map(|v| (v[1] as f64).powi(2))
                .sum::<f64>()
                / (n * n) as f64;
        }
        mean /= seeds as f64;
        let continuous = band_integral(&o0);
        assert!(
            (mean / discrete - 1.0).abs() < 0.03,
            "{spectrum:?}: ensemble ⟨h²⟩ {mean} vs Σ S Δk² {discrete}"
        );
        assert!(
            (discrete / continuous - 1.0).abs() < 0.03,
            "{spectrum:?}: Σ S Δk² {discrete} vs ∫S {continuous}"
        );
    }
}

/// Phillips' |k̂·ŵ|² gives modes perpendicular to the wind no energy at all.
#[test]
fn crosswind_modes_carry_no_energy_for_phillips() {
    for (wind, perpendicular) in [
        (
            [1.0, 0.0],
            Box::new(|_m: i64, n: i64| n != 0 && _m == 0) as Box<dyn Fn(i64, i64) -> bool>,
        ),
        ([0.0, -2.0], Box::new(|m: i64, n: i64| m != 0 && n == 0)),
        ([1.0, 1.0], Box::new(|m: i64, n: i64| m != 0 && m == -n)),
    ] {
        let mut o = ocean(OceanParams {
            wind_dir: wind,
            seed: 9,
            ..OceanParams::default()
        });
        let n = o.size();
        let signed = |i: usize| {
            if i < n / 2 {
                i as i64
            } else {
                i as i64 - n as i64
            }
        };
        let h0 = o.initial_amplitudes().to_vec();
        let mut cross = 0usize;
        for a in 0..n {
            for b in 0..n {
                if perpendicular(signed(a), signed(b)) {
                    cross += 1;
                    assert_eq!(h0[a * n + b], [0.0, 0.0], "mode ({a},{b})");
                }
            }
        }
        assert!(cross > 0);
        // And in the simulated height field.
        let f = o.step(2.0);
        let h: Vec<f64> = f.displacement_j().iter().map(|v| v[1] as f64).collect();
        let spec = fft2_real(&h, n);
        let total: f64 = spec.iter().map(|c| c.norm_sqr()).sum();
        let mut cross_e = 0.0;
        for a in 0..n {
            for b in 0..n {
                if perpendicular(signed(a), signed(b)) {
                    cross_e += spec[a * n + b].norm_sqr();
                }
            }
        }
        assert!(
            cross_e < 1e-10 * total,
            "crosswind energy {cross_e} of {total}"
        );
    }
}

/// J ≡ 1 (exactly) at λ = 0, and mean(J) = 1 for any λ (the Jacobian's perturbation has no
/// mean: ∂xDx and ∂zDz have zero mean and Σ (kx²kz²/k² − (kxkz/k)²)|H|² = 0).
#[test]
fn jacobian_is_one_without_chop_and_averages_to_one() {
    let mut o = ocean(OceanParams {
        choppiness: 0.0,
        wind_speed: 20.0,
        ..OceanParams::default()
    });
    let f = o.step(5.0);
    assert!(
        f.displacement_j()
            .iter()
            .all(|v| v[3] == 1.0 && v[0] == 0.0 && v[2] == 0.0)
    );
    for (lam, spectrum) in [
        (0.5, Spectrum::phillips()),
        (1.0, Spectrum::jonswap()),
        (2.5, Spectrum::phillips()),
    ] {
        let mut o = ocean(OceanParams {
            choppiness: lam,
            spectrum,
            seed: 4,
            ..OceanParams::default()
        });
        let f = o.step(1.0);
        let js: Vec<f64> = f.displacement_j().iter().map(|v| v[3] as f64).collect();
        let mean = js.iter().sum::<f64>() / js.len() as f64;
        let spread = js.iter().map(|j| (j - 1.0).abs()).fold(0.0, f64::max);
        assert!(spread > 0.05, "λ={lam}: J barely varies ({spread})");
        assert!((mean - 1.0).abs() < 1e-5, "λ={lam}: mean J {mean}");
    }
}

/// The choppy displacement sharpens crests: crests are compressed (J < 1 where h > 0).
#[test]
fn crests_are_compressed() {
    let mut o = ocean(OceanParams {
        choppiness: 1.0,
        seed: 2,
        ..OceanParams::default()
    });
    let f = o.step(0.0);
    let d = f.displacement_j();
    let n = d.len() as f64;
    let mh = d.iter().map(|v| v[1] as f64).sum::<f64>() / n;
    let cov = d
        .iter()
        .map(|v| (v[1] as f64 - mh) * (v[3] as f64 - 1.0))
        .sum::<f64>()
        / n;
    assert!(cov < 0.0, "cov(h, J) = {cov}");
}

/// The field tiles seamlessly: queries repeat exactly with period L, and the step across the
/// seam is as small as any step inside the patch.
#[test]
fn the_field_tiles_seamlessly() {
    let mut o = ocean(OceanParams {
        seed: 8,
        ..OceanParams::default()
    });
    let f = o.step(3.0).clone();
    let l = f.patch() as f32;
    for i in 0..200 {
        let x = (i as f32 * 1.37) % 128.0;
        let z = (i as f32 * 2.91) % 128.0;
        let a = f.sample_grid(x, z);
        let b = f.sample_grid(x + l, z - 2.0 * l);
        for k in 0..4 {
            assert!(
                (a[k] - b[k]).abs() <= 1e-4 * (1.0 + a[k].abs()),
                "{a:?} vs {b:?}"
            );
        }
    }
    let n = f.size();
    let d = f.displacement_j();
    let (mut inner, mut seam) = (0.0f64, 0.0f64);
    for j in 0..n {
        for i in 0..n - 1 {
            inner += (d[j * n + i + 1][1] - d[j * n + i][1]).abs() as f64;
        }
        seam += (d[j * n][1] - d[j * n + n - 1][1]).abs() as f64;
    }
    inner /= (n * (n - 1)) as f64;
    seam /= n as f64;
    assert!(seam < 1.5 * inner, "seam step {seam} vs inner step {inner}");
}

/// Dispersion: the forward FFT of the simulated height at several times equals
/// h̃₀(k)e^{iωt} + h̃₀*(−k)e^{−iωt} with ω = √(g k tanh kD), mode by mode.
#[test]
fn each_mode_advances_with_the_dispersion_relation() {
    for depth in [None, Some(3.0)] {
        let mut o = ocean(OceanParams {
            size: 32,
            patch: 60.0,
            depth,
            seed: 21,
            ..OceanParams::default()
        });
        let n = o.size();
        for t in [0.0, 0.7, 13.0] {
            let h: Vec<f64> = o
                .step(t)
                .displacement_j()
                .iter()
                .map(|v| v[1] as f64)
                .collect();
            let got = fft2_real(&h, n);
            let want = spectrum_at(&o, t);
            let scale = want.iter().map(|c| c.norm()).fold(0.0, f64::max);
            for (g, w) in got.iter().zip(&want) {
                assert!(
                    (g - w).norm() < 1e-5 * scale,
                    "depth {depth:?} t={t}: {g} vs {w}"
                );
            }
        }
        // ω(k) itself.
        for k in [0.1, 1.0, 5.0] {
            let w = o.spectrum().omega(k);
            let d = depth.unwrap_or(f64::INFINITY);
            assert!((w * w - 9.81 * k * (k * d).tanh()).abs() < 1e-12 * w * w);
        }
    }
}

/// With against-wind suppression off (0), each simulated mode is a single travelling wave: its
/// complex amplitude turns by e^{iωΔt} between two frames, and the waves travel downwind.
#[test]
fn modes_rotate_by_omega_dt_and_travel_downwind() {
    let mut o = ocean(OceanParams {
        size: 32,
        patch: 200.0,
        spectrum: Spectrum::Phillips {
            amplitude: seafrost_ocean::PHILLIPS_PM_AMPLITUDE,
            against_wind: 0.0,
        },
        seed: 6,
        ..OceanParams::default()
    });
    let n = o.size();
    let (t1, dt) = (2.0, 0.1);
    let h1: Vec<f64> = o
        .step(t1)
        .displacement_j()
        .iter()
        .map(|v| v[1] as f64)
        .collect();
    let h2: Vec<f64> = o
        .step(t1 + dt)
        .displacement_j()
        .iter()
        .map(|v| v[1] as f64)
        .collect();
    let (s1, s2) = (fft2_real(&h1, n), fft2_real(&h2, n));
    let big = s1.iter().map(|c| c.norm()).fold(0.0, f64::max);
    let mut checked = 0;
    for a in 0..n {
        for b in 0..n {
            if s1[a * n + b].norm() < 0.05 * big {
                continue;
            }
            let [kx, kz] = o.wave_vector(a, b);
            let w = o.spectrum().omega((kx * kx + kz * kz).sqrt());
            let ratio = s2[a * n + b] / s1[a * n + b];
            // The e^{ik·x} component with energy turns by e^{iωdt} (k̂·ŵ < 0: the wave moves
            // towards −k, i.e. downwind) or by e^{−iωdt} (its mirror, k̂·ŵ > 0).
            let sign = if kx < 0.0 { 1.0 } else { -1.0 };
            let expect = rustfft::num_complex::Complex64::from_polar(1.0, sign * w * dt);
            assert!(
                (ratio - expect).norm() < 1e-3,
                "mode ({a},{b}): {ratio} vs {expect}"
            );
            checked += 1;
        }
    }
    assert!(checked >= 4, "only {checked} modes checked");
}

/// With a loop period T the frames repeat: t and t + T give the same surface.
#[test]
fn loop_period_repeats() {
    let mut o = ocean(OceanParams {
        loop_period: Some(20.0),
        seed: 3,
        ..OceanParams::default()
    });
    let a = o.step(0.0).clone();
    let b = o.step(20.0).clone();
    assert_eq!(
        a.displacement_j(),
        b.displacement_j(),
        "t = 0 and t = T differ"
    );
    let c = o.step(7.3).clone();
    let d = o.step(47.3).clone();
    let err = c
        .displacement_j()
        .iter()
        .zip(d.displacement_j())
        .map(|(x, y)| (x[1] - y[1]).abs())
        .fold(0.0f32, f32::max);
    assert!(err < 1e-5, "t and t + 2T differ by {err}");
}

/// The velocity fields are the time derivative of the displaced surface point.
#[test]
fn velocity_is_the_time_derivative() {
    let mut o = ocean(OceanParams {
        velocity: true,
        seed: 12,
        ..OceanParams::default()
    });
    let (t, dt) = (4.0, 1e-3);
    let v = o.step(t).velocity().expect("velocity enabled").to_vec();
    let a = o.step(t - dt).displacement_j().to_vec();
    let b = o.step(t + dt).displacement_j().to_vec();
    let mut err = 0.0f64;
    let mut scale = 0.0f64;
    for i in 0..v.len() {
        for (c, k) in [(0usize, 0usize), (1, 1), (2, 2)] {
            let fd = (b[i][k] as f64 - a[i][k] as f64) / (2.0 * dt);
            err = err.max((fd - v[i][c] as f64).abs());
            scale = scale.max((v[i][c] as f64).abs());
        }
    }
    assert!(
        err < 2e-3 * scale,
        "velocity vs finite difference: {err} (scale {scale})"
    );
    // Without velocities there are none.
    let mut plain = ocean(OceanParams::default());
    assert!(plain.step(1.0).velocity().is_none());
    assert!(plain.frame().velocity_at(1.0, 2.0).is_none());
}

/// Slopes are spectral derivatives of the height: compare with a fourth-order central
/// difference on a smooth (well-resolved) sea.
#[test]
fn slopes_agree_with_the_height_field() {
    let mut o = ocean(OceanParams {
        size: 128,
        patch: 500.0,
        cutoff: Cutoff::Length(8.0),
        choppiness: 0.0,
        seed: 14,
        ..OceanParams::default()
    });
    let f = o.step(2.0);
    let n = f.size();
    let dx = 500.0 / n as f64;
    let d = f.displacement_j();
    let s = f.slopes();
    let (mut err, mut scale) = (0.0f64, 0.0f64);
    for j in 0..n {
        for i in 0..n {
            let at = |o: usize| d[j * n + (i + o) % n][1] as f64;
            let fd = (-at(2) + 8.0 * at(1) - 8.0 * at(n - 1) + at(n - 2)) / (12.0 * dx);
            err = err.max((fd - s[j * n + i][0] as f64).abs());
            scale = scale.max((s[j * n + i][0] as f64).abs());
        }
    }
    assert!(
        err < 0.02 * scale,
        "∂h/∂x vs central difference: {err} (scale {scale})"
    );
    // λ = 0: the normal is (−∂h/∂x, 1, −∂h/∂z).
    for v in s.iter() {
        assert_eq!(v[2], -v[0]);
        assert_eq!(v[3], -v[1]);
    }
}

/// Spreading variants and swell build and give finite fields.
#[test]
fn spectra_and_spreading_variants_run() {
    for spreading in [
        Spreading::PositiveCosSquared,
        Spreading::Mitsuyasu { swell: 0.0 },
        Spreading::Mitsuyasu { swell: 1.0 },
        Spreading::Hasselmann { swell: 0.3 },
        Spreading::DonelanBanner,
    ] {
        for tma in [false, true] {
            let spectrum = if tma {
                Spectrum::Tma {
                    fetch: 50_000.0,
                    gamma: 3.3,
                    spreading,
                }
            } else {
                Spectrum::Jonswap {
                    fetch: 50_000.0,
                    gamma: 3.3,
                    spreading,
                }
            };
            let mut o = ocean(OceanParams {
                size: 16,
                spectrum,
                depth: if tma { Some(10.0) } else { None },
                ..OceanParams::default()
            });
            let f = o.step(1.0);
            let var = f
                .displacement_j()
                .iter()
                .map(|v| (v[1] as f64).powi(2))
                .sum::<f64>();
            assert!(var > 0.0 && var.is_finite(), "{spreading:?} tma={tma}");
            assert!(f.slopes().iter().flatten().all(|v| v.is_finite()));
        }
    }
    // A flat sea without wind.
    let mut o = ocean(OceanParams {
        wind_speed: 0.0,
        ..OceanParams::default()
    });
    assert!(
        o.step(1.0)
            .displacement_j()
            .iter()
            .all(|v| v[1] == 0.0 && v[3] == 1.0)
    );
    assert_eq!(o.frame().height_at(3.0, 4.0), 0.0);
}
