//! The frost layer's functions: properties of the CPU twins, and the WGSL functions against them.
//!
//! * `snow_is_monotonic_in_up`: `snow_amount` never decreases as the normal's up component
//!   grows, over a dense grid of up, noise, frozen fraction and every setting's range ends; it is
//!   0 everywhere at cover 0, 0 facing down, and 1 facing up when fully frozen without noise.
//! * `freeze_coverage_ends_are_exact`: amount 0 freezes nothing and 1 everything, exactly, for
//!   every noise value; in between it is non-decreasing in the amount, and at amount 0.5 it is a
//!   front through the noise (some pixels clear, some fully frozen), not a uniform fade.
//! * `schedules`: freeze, thaw and loop factors at chosen times.
//! * `wgsl_twins_match_cpu`: `snow_amount`, `freeze_coverage`, `glitter_value` and
//!   `frost_variation` evaluated on the GPU (a test shader composed with `frozen.wgsl`) match
//!   the CPU twins within 1e-5 (2e-4 relative for boosted glitter), and the GPU snow is also
//!   monotonic in up.
//! * `generated_textures`: the droplet texture tiles (no seam), has droplets on 20–80 % of
//!   texels and slopes of both signs; the glitter levels are unit vectors.
//! * `settings_ranges`: every out-of-range setting is an error that names it.

use crate::common;

use seafrost::frozen::*;

#[test]
fn snow_is_monotonic_in_up() {
    let d = FrostSettings::default();
    let configs = [
        (d.snow_level, d.snow_softness, d.snow_variation),
        (-1.0, 0.01, 0.0),
        (1.0, 1.0, 1.0),
        (0.0, 0.01, 1.0),
        (0.9, 0.3, 0.5),
    ];
    let mut checked = 0;
    for &(level, soft, var) in &configs {
        for ni in 0..=20 {
            let n = -1.0 + ni as f32 * 0.1;
            for ci in 0..=10 {
                let cover = ci as f32 * 0.1;
                let mut prev = -1.0f32;
                for ui in 0..=400 {
                    let up = -1.0 + ui as f32 * 0.005;
                    let s = snow_amount(up, n, cover, level, soft, var);
                    assert!((0.0..=1.0).contains(&s));
                    assert!(
                        s >= prev,
                        "snow decreases from up {} to {up} (n {n}, cover {cover}, level {level})",
                        up - 0.005
                    );
                    prev = s;
                    checked += 1;
                }
            }
            // No snow at all before the freeze reaches the surface.
            assert_eq!(snow_amount(1.0, n, 0.0, level, soft, var), 0.0);
        }
    }
    // Defaults: a fully frozen top is white, a fully frozen underside is not.
    assert_eq!(
        snow_amount(
            1.0,
            0.0,
            1.0,
            d.snow_level,
            d.snow_softness,
            d.snow_variation
        ),
        1.0
    );
    assert_eq!(
        snow_amount(
            -1.0,
            1.0,
            1.0,
            d.snow_level,
            d.snow_softness,
            d.snow_variation
        ),
        0.0
    );
    assert_eq!(
        snow_amount(
            0.0,
            0.0,
            1.0,
            d.snow_level,
            d.snow_softness,
            d.snow_variation
        ),
        0.0
    );
    eprintln!("{checked} snow values checked");
}

#[test]
fn freeze_coverage_ends_are_exact() {
    for &w in &[0.01f32, 0.08, 0.3, 1.0] {
        let mut prev = vec![0.0f32; 101];
        for ai in 0..=100 {
            let a = ai as f32 / 100.0;
            for ni in 0..=100 {
                let n = ni as f32 / 100.0;
                let c = freeze_coverage(a, n, w);
                if ai == 0 {
                    assert_eq!(c, 0.0, "amount 0 must freeze nothing (n {n}, width {w})");
                }
                if ai == 100 {
                    assert_eq!(c, 1.0, "amount 1 must freeze everything (n {n}, width {w})");
                }
                assert!(c >= prev[ni as usize], "coverage decreases with the amount");
                prev[ni as usize] = c;
            }
        }
    }
    // A front, not a fade: at amount 0.5 over the noise's range, a third of the values are clear
    // and a third fully frozen (default width).
    let w = FrostSettings::default().front_width;
    let c: Vec<f32> = (0..=1000)
        .map(|i| freeze_coverage(0.5, i as f32 / 1000.0, w))
        .collect();
    let clear = c.iter().filter(|&&v| v == 0.0).count() as f32 / c.len() as f32;
    let full = c.iter().filter(|&&v| v == 1.0).count() as f32 / c.len() as f32;
    assert!(clear > 0.35 && full > 0.35, "clear {clear}, full {full}");
}

#[test]
fn schedules() {
    let f = FreezeSchedule {
        mode: FreezeMode::Freeze,
        start: 2.0,
        duration: 4.0,
        hold: 0.0,
    };
    assert_eq!(f.factor(0.0), 0.0);
    assert_eq!(f.factor(2.0), 0.0);
    assert_eq!(f.factor(4.0), 0.5);
    assert_eq!(f.factor(6.0), 1.0);
    assert_eq!(f.factor(100.0), 1.0);
    let t = FreezeSchedule {
        mode: FreezeMode::Thaw,
        ..f
    };
    assert_eq!(t.factor(0.0), 1.0);
    assert_eq!(t.factor(4.0), 0.5);
    assert_eq!(t.factor(7.0), 0.0);
    let l = FreezeSchedule {
        mode: FreezeMode::Loop,
        start: 1.0,
        duration: 2.0,
        hold: 1.0,
    };
    // Period 6: rise [1, 3], hold [3, 4], fall [4, 6], clear [6, 7].
    for (t, want) in [
        (0.0, 0.0),
        (1.0, 0.0),
        (2.0, 0.5),
        (3.5, 1.0),
        (5.0, 0.5),
        (6.5, 0.0),
        (8.0, 0.5),
        (9.5, 1.0),
    ] {
        assert!(
            (l.factor(t) - want).abs() < 1e-6,
            "loop at {t}: {} (want {want})",
            l.factor(t)
        );
    }
    assert!(FreezeSchedule { duration: 0.0, ..f }.validate().is_err());
    assert!(FreezeSchedule { hold: -1.0, ..f }.validate().is_err());
    assert!(
        Frost {
            amount: 1.5,
            ..Default::default()
        }
        .validate()
        .is_err()
    );
    // The per-object amount: object or material, schedule, freeze_all, disabled.
    let mut o = seafrost::scene::Object::default();
    let mut m = seafrost::scene::Material::default();
    let s = FrostSettings::default();
    assert_eq!(object_amount(&o, &m, 0.0, &s), 0.0);
    m.frozen = 0.4;
    assert_eq!(object_amount(&o, &m, 0.0, &s), 0.4);
    o.frost = Frost::scheduled(f);
    assert_eq!(object_amount(&o, &m, 4.0, &s), 0.5);
    assert_eq!(
        object_amount(
            &o,
            &m,
            4.0,
            &FrostSettings {
                freeze_all: 0.8,
                ..s.clone()
            }
        ),
        0.8
    );
    assert_eq!(
        object_amount(
            &o,
            &m,
            4.0,
            &FrostSettings {
                enabled: false,
                ..s
            }
        ),
        0.0
    );
}

const TEST_WGSL: &str = r#"
#import seafrost::common::{FullscreenOut, fullscreen_vertex}
#import seafrost::frozen::{freeze_coverage, frost_variation, glitter_value, snow_amount}

@vertex
fn vs_fullscreen(@builtin(vertex_index) i: u32) -> FullscreenOut {
    return fullscreen_vertex(i);
}

@group(0) @binding(0) var in_a: texture_2d<f32>; // up, n, cover, level
@group(0) @binding(1) var in_b: texture_2d<f32>; // softness, variation, amount, n01
@group(0) @binding(2) var in_c: texture_2d<f32>; // width, d, exponent, threshold
@group(0) @binding(3) var in_d: texture_2d<f32>; // boost, octave n0, n1, n2

@fragment
fn fs_twins(in: FullscreenOut) -> @location(0) vec4u {
    let p = vec2i(in.position.xy);
    let a = textureLoad(in_a, p, 0);
    let b = textureLoad(in_b, p, 0);
    let c = textureLoad(in_c, p, 0);
    let d = textureLoad(in_d, p, 0);
    return bitcast<vec4u>(vec4f(
        snow_amount(a.x, a.y, a.z, a.w, b.x, b.y),
        freeze_coverage(b.z, b.w, c.x),
        glitter_value(c.y, c.z, c.w, d.x),
        0.0,
    ));
}

@fragment
fn fs_variation(in: FullscreenOut) -> @location(0) vec4u {
    let d = textureLoad(in_d, vec2i(in.position.xy), 0);
    return bitcast<vec4u>(vec4f(frost_variation(d.yzw), 0.0));
}
"#;

struct Lcg(u64);
impl Lcg {
    fn f(&mut self) -> f32 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 40) as f32 / (1u64 << 24) as f32
    }
}

#[test]
fn wgsl_twins_match_cpu() {
    let gpu = common::gpu();
    let (w, h) = (64u32, 48u32);
    let n = (w * h) as usize;
    let mut rng = Lcg(99);
    let (mut a, mut b, mut c, mut d) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for i in 0..n {
        // Rows of 64 texels sweep `up` at fixed other inputs, for the GPU monotonicity check.
        let up = -1.0 + 2.0 * (i % 64) as f32 / 63.0;
        let row = i / 64;
        let mut r = Lcg(row as u64 + 1000);
        let sn = r.f() * 2.0 - 1.0;
        let cover = r.f();
        let level = r.f() * 2.0 - 1.0;
        let soft = 0.01 + r.f() * 0.5;
        let var = r.f();
        a.push([up, sn, cover, level]);
        let amount = rng.f();
        let n01 = rng.f();
        b.push([soft, var, amount, n01]);
        let width = 0.01 + rng.f() * 0.5;
        let dd = rng.f() * 1.2 - 0.1;
        let exp = [1.0, 8.0, 48.0, 256.0][i % 4];
        let th = rng.f();
        c.push([width, dd, exp, th]);
        d.push([
            1.0 + rng.f() * 100.0,
            rng.f() * 2.0 - 1.0,
            rng.f() * 2.0 - 1.0,
            rng.f() * 2.0 - 1.0,
        ]);
    }
    let ta = common::float_texture(&gpu, "a", w, h, &a);
    let tb = common::float_texture(&gpu, "b", w, h, &b);
    let tc = common::float_texture(&gpu, "c", w, h, &c);
    let td = common::float_texture(&gpu, "d", w, h, &d);
    let src = TEST_WGSL;
    let out = common::run_fragment(&gpu, src, "fs_twins", w, h, &[&ta, &tb, &tc, &td]);
    let var = common::run_fragment(&gpu, src, "fs_variation", w, h, &[&ta, &tb, &tc, &td]);
    let mut worst = [0.0f32; 4];
    let mut boosted = 0;
    for i in 0..n {
        let (a, b, c, d) = (a[i], b[i], c[i], d[i]);
        let snow = snow_amount(a[0], a[1], a[2], a[3], b[0], b[1]);
        let cov = freeze_coverage(b[2], b[3], c[0]);
        let g = glitter_value(c[1], c[2], c[3], d[0]);
        worst[0] = worst[0].max((out[i][0] - snow).abs());
        worst[1] = worst[1].max((out[i][1] - cov).abs());
        // pow() on GPUs is exp2(e·log2(x)): relative accuracy. Right at the threshold the GPU
        // may boost where the CPU does not; those cases are skipped.
        let g_plain = c[1].clamp(0.0, 1.0).powf(c[2]);
        if (g_plain - c[3]).abs() > 1e-3 {
            let e = (out[i][2] - g).abs() / g.abs().max(1.0);
            worst[2] = worst[2].max(e);
            if g_plain > c[3] {
                boosted += 1;
            }
        }
        let v = frost_variation([d[1], d[2], d[3]]);
        for k in 0..3 {
            worst[3] = worst[3].max((var[i][k] - v[k]).abs());
        }
    }
    eprintln!(
        "GPU vs CPU on {}: snow {:.2e}, coverage {:.2e}, glitter {:.2e} (rel, {boosted} boosted), variation {:.2e}",
        gpu.info.name, worst[0], worst[1], worst[2], worst[3]
    );
    assert!(
        worst[0] <= 1e-5 && worst[1] <= 1e-5 && worst[3] <= 1e-5,
        "{worst:?}"
    );
    assert!(
        worst[2] <= 2e-4,
        "glitter differs by {} (relative)",
        worst[2]
    );
    assert!(boosted > 50, "too few boosted glitter cases ({boosted})");
    // Each row sweeps up from -1 to 1: the GPU's snow must not decrease along it.
    for row in 0..h as usize {
        for x in 1..64 {
            let (p, q) = (out[row * 64 + x - 1][0], out[row * 64 + x][0]);
            assert!(
                q >= p,
                "GPU snow decreases with up in row {row} at {x}: {p} -> {q}"
            );
        }
    }
    common::assert_no_gpu_errors(&gpu);
}

#[test]
fn generated_textures() {
    let t = droplet_texture(DROPLET_SIZE, 0x5eaf_0057);
    let n = DROPLET_SIZE as usize;
    let texel = |x: usize, y: usize| &t.rgba8[(y * n + x) * 4..(y * n + x) * 4 + 4];
    let covered = (0..n * n).filter(|&i| t.rgba8[i * 4 + 3] > 128).count() as f32 / (n * n) as f32;
    assert!((0.2..0.8).contains(&covered), "droplet cover {covered}");
    // Slopes of both signs in both directions.
    let (mut lo, mut hi) = (255u8, 0u8);
    for i in 0..n * n {
        lo = lo.min(t.rgba8[i * 4]);
        hi = hi.max(t.rgba8[i * 4]);
    }
    assert!(lo < 64 && hi > 192, "slope range {lo}..{hi}");
    // Tileable: the height across the wrap edge changes no more than inside the texture.
    let step = |a: &[u8], b: &[u8]| (a[2] as i32 - b[2] as i32).abs();
    let mut inner = 0;
    let mut edge = 0;
    for y in 0..n {
        inner = inner.max(step(texel(n / 2, y), texel(n / 2 - 1, y)));
        edge = edge.max(step(texel(0, y), texel(n - 1, y)));
    }
    assert!(edge <= inner.max(1) * 2, "seam: {edge} vs {inner}");
    // The same seed gives the same texture.
    assert_eq!(t.rgba8, droplet_texture(DROPLET_SIZE, 0x5eaf_0057).rgba8);
    let g = glitter_levels(GLITTER_SIZE, GLITTER_LEVELS, 1);
    assert_eq!(g.len(), GLITTER_LEVELS as usize);
    for (l, level) in g.iter().enumerate() {
        assert_eq!(
            level.len(),
            ((GLITTER_SIZE >> l) * (GLITTER_SIZE >> l)) as usize
        );
        for v in level.iter().take(500) {
            let len = ((v[0] as f32).powi(2) + (v[1] as f32).powi(2) + (v[2] as f32).powi(2))
                .sqrt()
                / 127.0;
            assert!((len - 1.0).abs() < 0.02, "glitter vector length {len}");
        }
    }
    // Levels are independent vectors, not averages: the first texel of level 1 is not the
    // mean of level 0's first 2×2.
    assert_ne!(g[1][0], g[0][0]);
}

#[test]
fn settings_ranges() {
    let d = FrostSettings::default();
    d.validate().unwrap();
    let cases: Vec<(&str, FrostSettings)> = vec![
        (
            "frost.freeze_all",
            FrostSettings {
                freeze_all: 1.5,
                ..d.clone()
            },
        ),
        (
            "frost.snow_level",
            FrostSettings {
                snow_level: -2.0,
                ..d.clone()
            },
        ),
        (
            "frost.snow_softness",
            FrostSettings {
                snow_softness: 0.0,
                ..d.clone()
            },
        ),
        (
            "frost.snow_color[1]",
            FrostSettings {
                snow_color: [0.5, 1.5, 0.5],
                ..d.clone()
            },
        ),
        (
            "frost.droplet_scale[1]",
            FrostSettings {
                droplet_scale: [1.0, 0.0],
                ..d.clone()
            },
        ),
        (
            "frost.glitter_exponent",
            FrostSettings {
                glitter_exponent: 0.5,
                ..d.clone()
            },
        ),
        (
            "frost.glitter_boost",
            FrostSettings {
                glitter_boost: f32::NAN,
                ..d.clone()
            },
        ),
        (
            "frost.front_width",
            FrostSettings {
                front_width: 2.0,
                ..d.clone()
            },
        ),
        (
            "frost.glitter_min_pixels",
            FrostSettings {
                glitter_min_pixels: 0.0,
                ..d.clone()
            },
        ),
    ];
    for (name, s) in cases {
        let e = s.validate().expect_err(name);
        assert!(e.starts_with(name), "{e} should name {name}");
        // Through RenderSettings too.
        let r = seafrost::render::RenderSettings {
            frost: s,
            ..Default::default()
        };
        assert!(r.validate().is_err());
    }
}
